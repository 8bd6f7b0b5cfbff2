/* The relaxed sheet of `wrinkle gl --from RELAX_DIR` and `--response
 * RELAX_DIR` (gl_from.h): its checkpoint read, the GL grid of its radii in
 * [--rmin, --rmax], Psi demodulated from zeta (gl.h wr_gl_demodulate), the
 * background of its ring-averaged stresses (wr_gl_background_relax) when
 * asked, and the GL functional of it, used by the energy report
 * (cmd_gl_from.c) and the quadratic-response test (gl_response.c). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gl_from.h"

void gl_from_free(struct fstate *st)
{
    wr_relax_destroy(st->rx);
    wr_grid_destroy(st->g);
    free(st->r_in);
    free(st->ur);
    free(st->ut);
    free(st->z);
    free(st->bg);
    free(st->psi);
}

int gl_from_load(const struct fopts *o, struct fstate *st)
{
    size_t n = strlen(o->dir) + 32;
    char *path = malloc(n);
    if (!path) {
        cli_error("gl: out of memory");
        return CLI_EXIT_FAIL;
    }
    snprintf(path, n, "%s/checkpoint.wrc", o->dir);
    wr_status s = wr_relax_checkpoint_read(path, &st->rx);
    free(path);
    if (s != WR_OK)
        return cli_lib_error("gl: --from", s);
    wr_relax_shape(st->rx, &st->nr_in, &st->nt_in);
    wr_relax_params(st->rx, &st->p, NULL);
    size_t m = st->nr_in * st->nt_in;
    st->r_in = malloc(st->nr_in * sizeof *st->r_in);
    st->ur = malloc(m * sizeof *st->ur);
    st->ut = malloc(m * sizeof *st->ut);
    st->z = malloc(m * sizeof *st->z);
    if (!st->r_in || !st->ur || !st->ut || !st->z) {
        cli_error("gl: out of memory");
        return CLI_EXIT_FAIL;
    }
    wr_relax_radii(st->rx, st->r_in);
    wr_relax_get_state(st->rx, st->ur, st->ut, st->z);
    if ((s = wr_relax_energy_eval(st->rx, st->ur, st->ut, st->z, &st->fvk,
                                  NULL, NULL, NULL)) != WR_OK)
        return cli_lib_error("gl: FvK energy", s);
    st->have_tft = wr_tft_energies_eval(&st->p, &st->tft) == WR_OK;
    /* GL radii: the relaxer's in [rmin, rmax] */
    size_t i0 = st->nr_in, i1 = 0;
    for (size_t i = 0; i < st->nr_in; i++)
        if (st->r_in[i] >= o->rmin && st->r_in[i] <= o->rmax) {
            if (i0 == st->nr_in)
                i0 = i;
            i1 = i;
        }
    if (i0 == st->nr_in || i1 <= i0) {
        cli_error("gl: fewer than two relaxer radii lie in [%g, %g] (the "
                  "sheet has [%g, %g])", o->rmin, o->rmax, st->r_in[0],
                  st->r_in[st->nr_in - 1]);
        return CLI_EXIT_FAIL;
    }
    st->i0 = i0;
    st->nr = i1 - i0 + 1;
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = st->nr;
    gp.ntheta = o->nt > 0 ? (size_t)o->nt : st->nt_in;
    gp.radii = st->r_in + i0;
    if ((s = wr_grid_create(&gp, &st->g)) != WR_OK)
        return cli_lib_error("gl: grid", s);
    st->psi = malloc(st->nr * gp.ntheta * sizeof *st->psi);
    st->bg = malloc(4 * st->nr * sizeof *st->bg);
    if (!st->psi || !st->bg) {
        cli_error("gl: out of memory");
        return CLI_EXIT_FAIL;
    }
    wr_gl_demod_options dm;
    wr_gl_demod_options_default(&dm);
    dm.carrier = (int)o->carrier;
    dm.band = (int)o->band;
    if ((s = wr_gl_demodulate(st->g, st->nr_in, st->nt_in, st->r_in, st->z,
                              &dm, st->psi, &st->info)) != WR_OK)
        return cli_lib_error("gl: demodulation", s);
    if (o->relax_bg) {
        double *b = st->bg;
        size_t k = st->nr;
        if ((s = wr_gl_background_relax(st->rx, st->g, b, b + k, b + 2 * k,
                                        b + 3 * k)) != WR_OK)
            return cli_lib_error("gl: --background relax", s);
    }
    return 0;
}

wr_status gl_from_make(const struct fopts *o, const struct fstate *st,
                       const wr_gl_options *go, wr_gl **gl)
{
    if (!o->relax_bg)
        return wr_gl_create_lame(st->g, &st->p, go, gl);
    size_t k = st->nr;
    wr_gl_background bg = {st->p.eps, st->p.bo, st->p.stretch, st->bg,
                           st->bg + k, st->bg + 2 * k, st->bg + 3 * k, NULL,
                           st->p.nu, st->p.r_out};
    return wr_gl_create(st->g, &bg, go, gl);
}
