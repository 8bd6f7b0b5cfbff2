/* Private part of the pattern-analysis module (analysis.h): the object and
 * the per-ring spectral quantities shared by analysis.c (spectra, wrinkle
 * numbers, two-peak estimate), analysis_defects.c (demodulation, defects,
 * classification), analysis_zones.c (envelope, buffers, ell_par, zone
 * widths) and analysis_buffers.c (defects inside buffers that cross the
 * zone, from the phase slip across them).  Not installed. */
#ifndef WRINKLE_ANALYSIS_INTERNAL_H
#define WRINKLE_ANALYSIS_INTERNAL_H

#include <fftw3.h>

#include "internal.h"
#include "wrinkle/analysis.h"

struct wr_analysis {
    size_t nr, nt, nk;        /* rings, angles, nt / 2 + 1 modes          */
    double *r;                /* radii (copy)                              */
    wr_analysis_params p;
    double *rbuf;             /* real ring, nt                            */
    fftw_complex *kbuf;       /* half spectrum, nk                        */
    fftw_complex *cbuf;       /* complex ring, nt                         */
    double *pw;               /* high-passed power of the current ring    */
    double *env;              /* envelope scratch, nt                     */
    fftw_complex *psi2;       /* two rings of Psi for plaquettes, 2 nt    */
    double *rms, *kdom, *kc, *macf; /* per ring, nr each (NaN if flat)    */
    double *noise;            /* per ring: noise power per mode            */
    double *sigpsi;           /* per ring: noise rms of Psi                */
    double *bw;               /* per ring: carrier band half-width         */
    double *swin;             /* per ring: envelope smoothing, samples     */
    unsigned char *flat;      /* per ring                                 */
    fftw_plan r2c, c2r, c2b;
    char msg[256];
};

/* Record the thread's last message on the object and return s. */
wr_status wr_an_fail(wr_analysis *a, wr_status s);

/* Validate f and compute rms, flat, kdom, kc, macf for every ring. */
wr_status wr_an_rings(wr_analysis *a, const double *f, const char *func);

/* Check a, f (and out, named outname, unless outname is NULL), then
 * wr_an_rings; failures are recorded on the object. */
wr_status wr_an_prepare(wr_analysis *a, const double *f, const void *out,
                        const char *outname, const char *fn);

/* Spectrum of ring i of f into a->kbuf and its high-passed power into a->pw. */
void wr_an_ring_spectrum(wr_analysis *a, const double *f, size_t i);

/* Band-limited analytic signal of ring i (spectrum already in a->kbuf,
 * carrier a->kc[i]) into a->cbuf. */
void wr_an_ring_analytic(wr_analysis *a, size_t i);

/* Smoothed envelope (over a->swin[i] samples) of the band-limited analytic
 * signal in a->cbuf (ring i) into y[nt]; returns its maximum. */
double wr_an_ring_envelope(wr_analysis *a, size_t i, double *y);

/* A growing list of defects. */
typedef struct wr_an_defects {
    wr_defect *d;
    size_t n, cap;
} wr_an_defects;

/* Append one defect; -1 if out of memory. */
int wr_an_push_defect(wr_an_defects *L, double r, double th, int sign,
                      size_t ir, size_t jt);

/* Node labels of the defect search: lab[q] = 0 for a resolved node, else
 * the unresolved region 1..nreg it belongs to; reg_open[k] != 0 if region
 * k + 1 is open (touches the first / last ring or a flat ring). */
typedef struct wr_an_regions {
    const size_t *lab;
    const unsigned char *reg_open;
} wr_an_regions;

/* Defects inside the open unresolved regions (buffers crossing the zone),
 * from the phase slip across them ring by ring (analysis_buffers.c; Psi of
 * carrier ma, psi[nr * nt]); appended to L, their number in *found. */
wr_status wr_an_buffer_defects(wr_analysis *a, const _Complex double *psi,
                               long ma, const wr_an_regions *rg,
                               wr_an_defects *L, size_t *found);

#endif
