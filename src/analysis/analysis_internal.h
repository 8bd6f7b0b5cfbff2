/* Private part of the pattern-analysis module (analysis.h).  Two objects:
 * the plan (wr_analysis: grid, parameters, FFTW plans; analysis.c) and the
 * analysed field (wr_field_analysis: everything measured from one field,
 * built once by analysis_field.c and read by every measure).  The files,
 * each calling only the ones above it in this list:
 *   analysis.c             the plan, parameters, the two-peak formula
 *   analysis_ring.c        one ring: spectrum, high-passed power, carrier,
 *                          noise, autocorrelation, analytic signal, envelope
 *   analysis_defect_list.c a growing, sortable list of defects
 *   analysis_field.c       the analysed field (rings, then on demand the
 *                          analytic signals, envelopes, automatic carrier,
 *                          Psi); wrinkle numbers, amplitudes, two peaks
 *   analysis_buffers.c     defects inside buffers crossing the zone
 *   analysis_defects.c     demodulation, the defect search, classification
 *   analysis_zones.c       buffers, ell_par, zone widths
 *   analysis_extent.c      extent of the wrinkled zone
 * Not installed. */
#ifndef WRINKLE_ANALYSIS_INTERNAL_H
#define WRINKLE_ANALYSIS_INTERNAL_H

#include <fftw3.h>

#include "internal.h"
#include "wrinkle/analysis.h"

/* The plan: read only after wr_analysis_create, except msg. */
struct wr_analysis {
    size_t nr, nt, nk;        /* rings, angles, nt / 2 + 1 modes          */
    double *r;                /* radii (copy)                              */
    wr_analysis_params p;
    fftw_plan r2c, c2r, c2b;  /* made on fftw_malloc'ed arrays: the field's
                                 own (equally aligned) buffers run them    */
    char msg[256];
};

/* A growing list of defects. */
typedef struct wr_an_defects {
    wr_defect *d;
    size_t n, cap;
} wr_an_defects;

/* One analysed field.  Per ring i: the spectrum spec + i nk and its
 * high-passed power pw + i nk (every ring); the per-ring quantities (NaN
 * on flat rings).  On demand (have_analytic): the band-limited analytic
 * signal z + i nt (0 on flat rings) and its smoothed envelope env + i nt
 * with maximum emax[i] (wrinkled rings); (have_ma) the automatic carrier;
 * (have_defects) the defect search. */
struct wr_field_analysis {
    const wr_analysis *a;
    size_t nr, nt, nk;
    double *rbuf;             /* scratch: real ring, nt                   */
    fftw_complex *kbuf;       /* scratch: half spectrum, nk               */
    fftw_complex *cbuf;       /* scratch: complex ring, nt                */
    double *tmp;              /* scratch, nt                              */
    fftw_complex *spec;       /* nr x nk                                  */
    double *pw;               /* nr x nk                                  */
    double *rms, *kdom, *kc, *macf; /* per ring, nr each (NaN if flat)    */
    double *noise;            /* per ring: noise power per mode            */
    double *sigpsi;           /* per ring: noise rms of Psi                */
    double *bw;               /* per ring: carrier band half-width         */
    double *swin;             /* per ring: envelope smoothing, samples     */
    wr_fourier_peaks *tp;     /* per ring: two-peak estimate               */
    unsigned char *flat;      /* per ring                                 */
    int have_analytic;
    _Complex double *z;       /* nr x nt                                  */
    double *env;              /* nr x nt                                  */
    double *emax;             /* nr                                       */
    int have_ma;
    long ma;                  /* dominant mode of the ring-summed power   */
    int have_defects;
    wr_an_defects defects;    /* sorted                                   */
    size_t n_open, n_buffer;  /* open regions, defects found inside them  */
    char msg[256];
};

/* Record the thread's last message on the plan (if a) and return s. */
wr_status wr_an_fail(wr_analysis *a, wr_status s);
/* Record the thread's last message on the field (if F) and return s. */
wr_status wr_an_field_fail(wr_field_analysis *F, wr_status s);

/* --- analysis_ring.c: one ring of the field F --- */

/* Spectrum of ring (nt samples) into F->spec + i nk, its high-passed power
 * into F->pw + i nk; returns the ring's high-passed rms. */
double wr_an_ring_spectrum(wr_field_analysis *F, const double *ring,
                           size_t i);

/* Spectral tests and carrier of ring i (power in F->pw + i nk): marks the
 * ring flat if its spectrum has no peak, else sets kdom, kc, bw, swin,
 * macf, noise, sigpsi and tp of ring i. */
void wr_an_ring_carrier(wr_field_analysis *F, size_t i);

/* Band-limited analytic signal of ring i (from F->spec, carrier F->kc[i])
 * into F->cbuf. */
void wr_an_ring_analytic(wr_field_analysis *F, size_t i);

/* Smoothed envelope (over F->swin[i] samples) of the analytic signal in
 * F->cbuf (ring i) into y[nt]; returns its maximum. */
double wr_an_ring_envelope(wr_field_analysis *F, size_t i, double *y);

/* --- analysis_defect_list.c --- */

/* Append one defect; -1 if out of memory. */
int wr_an_push_defect(wr_an_defects *L, double r, double th, int sign,
                      size_t ir, size_t jt);
/* Order by ring, then angle, then sign. */
void wr_an_sort_defects(wr_an_defects *L);

/* --- analysis_field.c --- */

/* The start of every field-taking measure wr_analysis_*(a, f, ...): check
 * a, f (and out, named outname, unless outname is NULL), then analyse f
 * into a temporary object *F (the caller destroys it); failures are
 * recorded on a and named after fn. */
wr_status wr_an_prepare(wr_analysis *a, const double *f, const void *out,
                        const char *outname, const char *fn,
                        wr_field_analysis **F);

/* The start of every wr_field_analysis_* measure: check F (and out, named
 * outname, unless outname is NULL); failures recorded on F. */
wr_status wr_an_field_check(wr_field_analysis *F, const void *out,
                            const char *outname, const char *fn);

/* A measure with one output: fills out from F (failures named after fn). */
typedef wr_status (*wr_an_measure)(wr_field_analysis *F, void *out,
                                   const char *fn);

/* The two forms of a measure m with one output, named outname: on an
 * analysed field (wr_an_field_check, m, failures recorded on F) and on a
 * plan and a field (wr_an_prepare, m on the temporary object, failures
 * recorded on a). */
wr_status wr_an_measure_field(wr_field_analysis *F, wr_an_measure m,
                              void *out, const char *outname, const char *fn);
wr_status wr_an_measure_plain(wr_analysis *a, const double *f,
                              wr_an_measure m, void *out,
                              const char *outname, const char *fn);

/* Analytic signals and envelopes of every ring (once); failures named
 * after fn. */
wr_status wr_an_field_analytic(wr_field_analysis *F, const char *fn);

/* Dominant mode of the ring-summed high-passed power of the wrinkled rings
 * (once; 0 if there is none). */
long wr_an_field_auto_carrier(wr_field_analysis *F);

/* Psi of ring i with integer carrier ma (0 on flat rings) into dst[nt];
 * the analytic signals must be there (wr_an_field_analytic). */
void wr_an_field_ring_psi(const wr_field_analysis *F, size_t i, long ma,
                          _Complex double *dst);

/* --- analysis_buffers.c --- */

/* Node labels of the defect search: lab[q] = 0 for a resolved node, else
 * the unresolved region 1..nreg it belongs to; reg_open[k] != 0 if region
 * k + 1 is open (touches the first / last ring or a flat ring). */
typedef struct wr_an_regions {
    const size_t *lab;
    const unsigned char *reg_open;
} wr_an_regions;

/* Defects inside the open unresolved regions (buffers crossing the zone),
 * from the phase slip across them ring by ring (Psi of carrier ma,
 * psi[nr * nt]); appended to L, their number in *found. */
wr_status wr_an_buffer_defects(const wr_field_analysis *F,
                               const _Complex double *psi, long ma,
                               const wr_an_regions *rg, wr_an_defects *L,
                               size_t *found);

#endif
