/* The terms of the Ginzburg-Landau energy (gl.h) as descriptors, one per
 * term and one file per term (term_*.c), listed in the table wr_gl_terms[]
 * of gl_terms.c (which says how to add one).  A descriptor gives the term's
 * name, its slot (the entry of the breakdown wr_gl_energy / wr_gl_term it
 * adds to, and so its weight), its per-ring coefficients (built once by
 * wr_gl_create), its pointwise energy and gradient on one ring, optional
 * whole-field stage and own objects, and its block of the minimiser's
 * preconditioner.  gl_energy.c and gl_precond.c loop over the table.  Not
 * installed. */
#ifndef WRINKLE_GL_TERM_H
#define WRINKLE_GL_TERM_H

#include "gl_private.h"

/* Slots: the breakdown entries (wr_gl_term) and their weights. */
#define WR_GL_NSLOTS 3
#define WR_GL_SLOT_BIT(s) (1u << (unsigned)(s))
#define WR_GL_SLOT_M WR_GL_SLOT_BIT(WR_GL_TERM_M)
#define WR_GL_SLOT_PSI WR_GL_SLOT_BIT(WR_GL_TERM_PSI)
#define WR_GL_SLOT_NONLIN WR_GL_SLOT_BIT(WR_GL_TERM_NONLIN)
#define WR_GL_SLOTS_ALL (WR_GL_SLOT_M | WR_GL_SLOT_PSI | WR_GL_SLOT_NONLIN)

/* Per-ring energies a term reports (its parts; gl_energy.c sums a slot
 * part by part, each ring's part over the slot's terms first). */
#define WR_GL_MAX_PARTS 2

/* Rings are processed in parallel (OpenMP) above this many grid points;
 * every per-point value is computed as in a serial loop and the per-ring
 * energies are added in ring order, so results are bit-identical for any
 * number of threads. */
#define WR_GL_OMP_MIN 16384

/* Band columns of a preconditioner block (half bandwidth 3, gl_precond.c). */
#define WR_GL_PC_BW 4

/* What a term's ring stage sees of ring i: Psi, D Psi (spectral d_theta)
 * and the neighbouring rings (p where absent), the accumulators of
 * dE/dPsi (P) and dE/d(D Psi) (T) as d/dRe + i d/dIm, both NULL without
 * gradient, the term's coefficients k (column c of ring i at k[c nr + i])
 * and its slot's weight w.  A term adds w times its gradient into P, T. */
typedef struct wr_gl_ring {
    const wr_gl *gl;
    const void *state; /* the term's own objects (setup), or NULL */
    size_t i, nr, nt;
    const double complex *p, *d, *up, *dn;
    double complex *P, *T;
    const double *k;
    double w;
} wr_gl_ring;

/* What a term's preconditioner block sees of free ring i and azimuthal
 * mode q (wavenumber kq, k2 = kq^2): the ring intensity rho = <|Psi|^2>,
 * its coefficients and weight as above. */
typedef struct wr_gl_pc_ring {
    const wr_gl *gl;
    size_t i, nr, nt, q;
    double kq, k2, rho;
    const double *k;
    double w;
} wr_gl_pc_ring;

typedef struct wr_gl_term_desc {
    const char *name;  /* short name ("u_m", "hoop", ...)                  */
    wr_gl_term slot;   /* breakdown entry and weight                       */
    size_t ncoef;      /* coefficients per ring (columns of nr values)     */
    size_t nscalar;    /* and of the whole term, after the columns         */
    size_t nparts;     /* per-ring energies the ring stage writes          */
    /* Whether the options select the term (NULL: always). */
    int (*active)(const wr_gl_options *o);
    /* Fill k (ncoef nr + nscalar values) from gl's grid, options and
     * background (create time; every term, active or not). */
    void (*coefficients)(const wr_gl *gl, double *k);
    /* Optional: bytes the term's own objects take on g for options o on a
     * sheet out to r_out; create them; release them (NULL-safe). */
    size_t (*bytes)(const wr_grid *g, const wr_gl_options *o, double r_out);
    wr_status (*setup)(const wr_gl *gl, const double *k,
                       const wr_gl_background *bg, void **state);
    void (*release)(void *state);
    /* Optional whole-field stage, before the ring stage: returns the
     * energy the term adds to its slot beyond its per-ring parts (0 if
     * none), and may leave per-ring data in its state for the ring stage
     * (grad: the gradient follows). */
    double (*field)(const wr_gl *gl, const double *k, void *state,
                    const double complex *psi, double w, int grad);
    /* Ring stage: the unweighted energies e[0 .. nparts-1] of ring i, and
     * with c->P the weighted gradient added into P, T. */
    void (*ring)(const wr_gl_ring *c, double *e);
    /* Preconditioner block (unscaled): add to d[0] (the real part a of
     * the rotated field), d[1] (c = i b) and d[2] (their coupling) the
     * term's quadratic part on ring i, mode q (NULL: none). */
    void (*pc_diag)(const wr_gl_pc_ring *c, double d[3]);
    /* Optional couplings between rings in the band A (2 nf unknowns of
     * the free rings [i0, i0 + nf), WR_GL_PC_BW columns), times inv_es. */
    void (*pc_band)(const wr_gl *gl, const double *k, double w, size_t i0,
                    size_t nf, double inv_es, double *A);
} wr_gl_term_desc;

/* The table (gl_terms.c), in the order the gradient is accumulated. */
extern const wr_gl_term_desc *const wr_gl_terms[];
extern const size_t wr_gl_nterms;

/* Term storage of an object (gl_terms.c): bytes for grid g (with the
 * terms' own objects for options o on a sheet out to r_out; o may be
 * NULL: none); coefficients and own objects of every term (wr_gl_create,
 * after the background); release (NULL-safe, also after a failed create). */
size_t wr_gl_terms_bytes(const wr_grid *g, const wr_gl_options *o,
                         double r_out);
wr_status wr_gl_terms_create(wr_gl *gl, const wr_gl_background *bg);
void wr_gl_terms_destroy(wr_gl *gl);
/* The own objects of gl's term d (NULL if it has none or is off). */
void *wr_gl_term_state(const wr_gl *gl, const wr_gl_term_desc *d);

/* The weights of the slots: weight_m, weight_psi, weight_nonlin. */
static inline void wr_gl_slot_weights(const wr_gl_options *o,
                                      double w[WR_GL_NSLOTS])
{
    w[WR_GL_TERM_M] = o->weight_m;
    w[WR_GL_TERM_PSI] = o->weight_psi;
    w[WR_GL_TERM_NONLIN] = o->weight_nonlin;
}

/* Coefficient columns of the built-in terms that the fused kernel of
 * gl_energy.c reads besides their own files. */
enum { WR_GL_UM_CM, WR_GL_UM_QM, WR_GL_UM_NCOEF };      /* term_um.c    */
enum { WR_GL_PSI_CTH, WR_GL_PSI_CRAD, WR_GL_PSI_NCOEF }; /* term_psi.c   */
enum { WR_GL_HOOP_CH, WR_GL_HOOP_KAP, WR_GL_HOOP_NCOEF }; /* term_hoop.c */
enum { WR_GL_SHEAR_CSH, WR_GL_SHEAR_NCOEF };            /* term_shear.c */
extern const wr_gl_term_desc wr_gl_term_um, wr_gl_term_psi, wr_gl_term_hoop,
    wr_gl_term_shear;

/* Function multi-versioning for the point loops (gl_energy.c, gl_ring.c): x86-64-v3 (AVX2, FMA)
 * next to the baseline where the compiler supports it; the CPU picks one
 * at load time (results are then the same for any thread count, and may
 * differ in the last bits between the two paths). */
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && \
    defined(__linux__) && !defined(WR_NO_TARGET_CLONES)
#define WR_TARGET_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define WR_TARGET_CLONES
#endif

/* The ring-averaged hoop residual H_i = kap_i <S>_i - Phi_i^2 of ring i
 * (term_hoop.c; also read by the fused kernel). */
double wr_gl_hoop_ring_residual(const wr_gl_ring *c);

/* D Psi of one ring, in place or from src (rows of the object's scratch;
 * gl_ring.c). */
void wr_gl_ring_dtheta(const wr_gl *gl, double complex *row);
void wr_gl_ring_dtheta_from(const wr_gl *gl, const double complex *src,
                            double complex *row);

/* i z and Im(conj(a) b) in real arithmetic (a complex product would go
 * through the C99 Annex G NaN-checking multiply).  Complex-gradient
 * identities (a, b complex, v real): grad_b Re(conj(Z) b) = Z,
 * grad |b|^2 = 2 b, grad_b Im(conj(a) b) = i a, grad_a Im(conj(a) b) =
 * -i b. */
static inline double complex wr_gl_mul_i(double complex z)
{
    return CMPLX(-cimag(z), creal(z));
}

static inline double wr_gl_im_conj_mul(double complex a, double complex b)
{
    return creal(a) * cimag(b) - cimag(a) * creal(b);
}

#endif
