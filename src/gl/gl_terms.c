/* The table of the Ginzburg-Landau energy's terms (gl.h; descriptors in
 * gl_term.h), and the per-object term storage built from it: U_m (Eq. 10,
 * term_um.c), U_psi (Eq. 16, term_psi.c), and U_nonlin (Eq. 15) as its
 * hoop term (term_hoop.c, with the non-local form's sheet in
 * gl_nonlocal.c) and its shear term (term_shear.c).
 *
 * Adding a term: write src/gl/term_NAME.c with a `const wr_gl_term_desc
 * wr_gl_term_NAME` (name; slot, i.e. which of u_m, u_psi, u_nonlin it adds
 * to and whose weight it takes; its per-ring coefficients and their
 * builder; an `active` test on the options if it is optional; its ring
 * stage: the unweighted energy of ring i and, when c->P is set, w times
 * its gradient added into P = dE/dPsi and T = dE/d(D Psi); its
 * preconditioner block if it has a quadratic part; optionally its own
 * objects (bytes, setup, release) and a whole-field stage), declare it
 * below (`extern const wr_gl_term_desc wr_gl_term_NAME;`; the built-in
 * ones are declared in gl_term.h, where the fused kernel sees them) and
 * put it in the table.  Everything else (allocation, memory
 * estimate, the loops of wr_gl_eval and of the preconditioner, finiteness
 * checks) follows from the table; the Makefile picks the file up.  The
 * position in the table is the order in which the gradient is
 * accumulated; the fused kernel of gl_energy.c only runs for the options
 * it was written for, so a new term makes it fall back to the generic
 * loop unless the kernel learns the term.  Give it a gradient test
 * (tests/c/test_gl.c checks every term against finite differences) and a
 * reference value, and document the sum in gl.h and docs/gl.md. */
#include <stdlib.h>

#include "gl_term.h"

const wr_gl_term_desc *const wr_gl_terms[] = {
    &wr_gl_term_um,    /* U_m          Eq. 10                */
    &wr_gl_term_psi,   /* U_psi        Eq. 16                */
    &wr_gl_term_hoop,  /* U_nonlin     Eq. 15, first term    */
    &wr_gl_term_shear, /* U_nonlin     Eq. 15, second term   */
};
const size_t wr_gl_nterms = sizeof wr_gl_terms / sizeof wr_gl_terms[0];

/* Doubles of the coefficients and of the per-ring energies of all terms on
 * nr rings. */
static size_t term_doubles(size_t nr, size_t *nk)
{
    size_t k = 0, e = 0;
    for (size_t t = 0; t < wr_gl_nterms; t++) {
        k += wr_gl_terms[t]->ncoef * nr + wr_gl_terms[t]->nscalar;
        e += wr_gl_terms[t]->nparts * nr;
    }
    *nk = k;
    return k + e;
}

size_t wr_gl_terms_bytes(const wr_grid *g, const wr_gl_options *o,
                         double r_out)
{
    size_t nk;
    size_t b = wr_bytes_add(wr_bytes(term_doubles(g->nr, &nk), sizeof(double)),
                            wr_bytes(wr_gl_nterms, sizeof(wr_gl_term_inst)));
    for (size_t t = 0; o && t < wr_gl_nterms; t++) {
        const wr_gl_term_desc *d = wr_gl_terms[t];
        if (d->bytes && (!d->active || d->active(o)))
            b = wr_bytes_add(b, d->bytes(g, o, r_out));
    }
    return b;
}

wr_status wr_gl_terms_create(wr_gl *gl, const wr_gl_background *bg)
{
    const size_t nr = gl->g->nr;
    size_t nk;
    const size_t nd = term_doubles(nr, &nk);
    gl->term = calloc(wr_gl_nterms, sizeof *gl->term);
    gl->kbuf = calloc(nd, sizeof(double));
    if (!gl->term || !gl->kbuf)
        return wr_fail(WR_ENOMEM, "wr_gl_create: out of memory");
    gl->nterm = wr_gl_nterms;
    gl->ebuf = gl->kbuf + nk;
    double *k = gl->kbuf, *e = gl->ebuf;
    for (size_t t = 0; t < wr_gl_nterms; t++) {
        const wr_gl_term_desc *d = wr_gl_terms[t];
        wr_gl_term_inst *ti = &gl->term[t];
        ti->d = d;
        ti->on = !d->active || d->active(&gl->o);
        ti->k = k;
        ti->e = e;
        k += d->ncoef * nr + d->nscalar;
        e += d->nparts * nr;
        d->coefficients(gl, ti->k);
    }
    for (size_t t = 0; t < wr_gl_nterms; t++) {
        wr_gl_term_inst *ti = &gl->term[t];
        if (ti->on && ti->d->setup)
            WR_TRY(ti->d->setup(gl, ti->k, bg, &ti->state));
    }
    return WR_OK;
}

void wr_gl_terms_destroy(wr_gl *gl)
{
    for (size_t t = 0; gl->term && t < gl->nterm; t++)
        if (gl->term[t].d->release)
            gl->term[t].d->release(gl->term[t].state);
    free(gl->term);
    free(gl->kbuf);
    gl->term = NULL;
    gl->kbuf = gl->ebuf = NULL;
}

void *wr_gl_term_state(const wr_gl *gl, const wr_gl_term_desc *d)
{
    for (size_t t = 0; t < gl->nterm; t++)
        if (gl->term[t].d == d)
            return gl->term[t].state;
    return NULL;
}
