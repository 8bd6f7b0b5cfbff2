/* `wrinkle gl --from RELAX_DIR` and `wrinkle gl --response RELAX_DIR`: the
 * options and the loaded state they share (gl_from_state.c loads a relaxed
 * sheet and demodulates it; cmd_gl_from.c parses the options and reports
 * its GL energy; gl_response.c runs the quadratic-response test on it).
 * Not installed. */
#ifndef WRINKLE_CLI_GL_FROM_H
#define WRINKLE_CLI_GL_FROM_H

#include "cli.h"

struct fopts {
    const char *dir, *out;
    double rmin, rmax, eta;
    long nt, carrier, band;
    int relax_bg, json, bg_given;
    wr_gl_options gl;
    /* --response: modes, amplitude, optional radial band [rb0, rb1] */
    int response, phase; /* phase: --perturb phase (else amplitude) */
    double *modes;
    size_t nmodes;
    double amp, rb0, rb1;
};

struct fstate {
    wr_relax *rx;
    wr_params p;
    size_t nr_in, nt_in, nr, i0;
    double *r_in, *ur, *ut, *z, *bg;
    wr_grid *g;
    double complex *psi;
    wr_gl_demod_info info;
    wr_relax_energy fvk;
    wr_tft_energies tft;
    int have_tft;
};

/* Read RELAX_DIR/checkpoint.wrc, make the GL grid and Psi (0 or an exit
 * status, the message printed). */
int gl_from_load(const struct fopts *o, struct fstate *st);
void gl_from_free(struct fstate *st);
/* The GL functional of the loaded sheet with options go. */
wr_status gl_from_make(const struct fopts *o, const struct fstate *st,
                       const wr_gl_options *go, wr_gl **gl);
/* The quadratic-response report (gl_response.c). */
int gl_response_report(const struct fopts *o, struct fstate *st);

#endif
