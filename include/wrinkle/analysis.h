/* Pattern analysis of a real field on a polar grid (docs/theory.md Secs.
 * 7, 8; paper SI Sec. 7B, 7D; main text Fig. 2, Eqs. 5, 12): wrinkle
 * number m(r), the two-peak Fourier estimate of ell_par / lambda,
 * demodulation to a complex amplitude Psi, wrinkle dislocations counted
 * where the amplitude is resolved (and inside buffers that cross the zone,
 * from the phase slip across them), ell_par(r) as the spacing of the
 * buffers (the paper's definition) and the widths of the smectic zones
 * between them, the extent of the wrinkled
 * zone (L_measured, and L_fit from the slaved amplitude of Eq. 5), and the
 * flat / defect-free / defect-rich classification.  "No value" is NaN.
 *
 * Input: a real field f[nr][ntheta] (C order, theta fastest) sampled at
 * caller-given strictly increasing radii r_i > 0 (any units) and uniform
 * angles theta_j = 2 pi j / ntheta; a simulated deflection zeta or the
 * intensity of an image resampled onto a polar grid (image.h).
 *
 * Per ring (fixed r) the library uses the discrete spectrum
 * F_k = sum_j f_j exp(-2 pi i j k / ntheta), k = 0..ntheta/2, and the power
 * P_k = |F_k|^2 with the slow modes k < highpass_kmin removed (the
 * "high-pass" of SI Sec. 7B: lighting gradients, tilt, the axisymmetric
 * part).  Derived per ring:
 *   - k_dom: the dominant mode, argmax P_k (an integer);
 *   - k_c:   the carrier, the power-weighted mean k in the band
 *            |k - k_c| <= b (fixed-point steps), b = band_frac * k_c; a
 *            ring with two dominant peaks k1 < k2 < 2 k1 (two families,
 *            below) starts from (k1 + k2) / 2 with b >= 0.75 (k2 - k1),
 *            so that the band holds both and their beats are the envelope
 *            (otherwise from k_dom); for cos(m theta) cos(n theta) and for
 *            cos k1 theta + cos k2 theta it is exactly m = (k1 + k2) / 2;
 *   - m_acf: the paper's estimate: circular autocorrelation of the high-passed
 *            ring (inverse FFT of P_k), first maximum after the first
 *            negative lag, located to sub-sample precision by fitting a
 *            cosine through the three samples about it (exact for a pure
 *            sinusoid; parabola where the cosine fit is undefined);
 *            m_acf = ntheta / (peak lag in samples) = 2 pi / period.
 *            It is biased upward where the amplitude is strongly modulated
 *            (the autocorrelation envelope pulls the peak in): by ~5% for
 *            cos(60 theta) cos(10 theta).
 * Wrinkled and flat rings ("no wrinkles").  A ring is wrinkled only if all
 * three hold: (i) its high-passed rms exceeds ring_amp_frac times the
 * largest ring rms of the field (relative); (ii) it exceeds amp_floor, an
 * absolute amplitude in the units of f (0 = no absolute test; callers that
 * know the sheet set it from wr_sheet_amplitude_scale(), so that a relaxed
 * sheet below onset, whose zeta is residual noise, is flat); (iii) its
 * spectrum has a peak: P(k_dom) >= peak_snr times the noise power per mode
 * (below).  White noise alone fails (iii) (its largest of N/2 modes is
 * about ln(N/2) times the mean, far below the default 25).  Flat rings have
 * m = NaN, Psi = 0, no zone width; every measurement there is NaN.  If no
 * ring is wrinkled the pattern class is "flat".
 *
 * Noise level.  Per ring, the noise power per mode is the median of P_k
 * over the modes k >= highpass_kmin outside the carrier band, divided by
 * ln 2 (the median of an exponential variable is ln 2 times its mean); or,
 * if noise_rms > 0 is given (rms per sample of the field's noise),
 * ntheta * noise_rms^2.  The noise rms of Psi is then
 * sigma_psi = sqrt(4 n_band P_noise) / ntheta (n_band modes in the band).
 *
 * Complex amplitude (Eq. 12, zeta = Re[Psi exp(i m_a theta)]): the analytic
 * signal of the ring restricted to the band about k_c (so that noise away
 * from the carrier is removed), z = (1/ntheta) sum_k 2 F_k exp(2 pi i jk/N),
 * then Psi = z exp(-i m_a theta) with an integer carrier m_a.
 *
 * Envelope: |Psi| on a ring smoothed by a circular moving average one local
 * wavelength (ntheta / k_c samples) wide, or a quarter of the two-peak
 * spacing (below) where that is shorter (so that the nodes of two families
 * two wavelengths apart, the paper's 55 / 92, are kept); E_max is its
 * largest value on the ring.
 *
 * Defects (docs/theory.md Sec. 8.4: a winding means something only where the
 * amplitude is resolved).  A grid node (ring i, angle j) is resolved if
 * |Psi| >= max(resolve_frac * E_max(ring i), resolve_snr * sigma_psi(ring
 * i)) and its ring is wrinkled.  For every plaquette between rings i, i+1
 * and angles j, j+1 (periodic) the phase differences of Psi along its four
 * edges, each wrapped to (-pi, pi], are summed counter-clockwise in the
 * (r, theta) plane ((i,j) -> (i+1,j) -> (i+1,j+1) -> (i,j+1) -> (i,j);
 * counter-clockwise in the Cartesian plane as well).
 *   - A plaquette whose four corners are resolved and whose sum is +-2 pi
 *     holds a resolved dislocation of sign +-1 at its centre.
 *   - Unresolved nodes are grouped into regions (8-connected, periodic in
 *     theta).  The plaquettes touching a region have, summed, the winding
 *     of the loop around the region, which passes through resolved nodes
 *     only: the region's charge q.  A region that touches the first or the
 *     last ring or a flat ring is open (its loop is not closed inside the
 *     data) and its charge is not counted (n_open_regions).  A closed region
 *     with q != 0 holds |q| resolved defects of sign q, placed at its node
 *     of smallest |Psi| (a dislocation core: |Psi| -> 0 at the core, so a
 *     core always sits in a small unresolved region).
 *   So spurious +-1 pairs from noise where |Psi| ~ 0 (amplitude-suppressed
 *   buffers, sign changes of a modulated real amplitude, whose phase jumps
 *   by pi) cancel in the region's loop, and true defects are counted once.
 *   - Inside an open region (a buffer crossing the zone, the paper's
 *     defect-rich zones) the phase slip across it is followed ring by ring:
 *     on each ring, the gap between the resolved nodes L and R that bound
 *     it has slip s = wrap(arg Psi(R) - arg Psi(L) - (k_c - m_a) dtheta)
 *     (measured phase difference against the carrier phase advance over
 *     the gap's width dtheta); along the gap the unwrapped slip S changes
 *     by -2 pi at each +1 dislocation inside it (+2 pi at a -1), which is
 *     placed between the two rings where S crossed an odd multiple of pi,
 *     at the middle of the gap.  A change counts once S is pi / 2 past that
 *     multiple (noise about a slip of pi, a sign change of the amplitude,
 *     does not count); gaps wider than WR_SLIP_MAX_GAP local wavelengths
 *     are not bridged, and a gap that splits or merges ends its track.
 *     These defects are in the count too (n_buffer_defects of them).
 * Sign convention: a +1 defect is one where the wrinkle number increases by
 * one going outward (an extra wrinkle is born); the net charge between two
 * resolved rings is m(outer) - m(inner).
 *
 * Buffers, ell_par and zones (SI Sec. 7 and the pure state after S24:
 * zeta ~ cos(m theta) cos(n theta) with n = pi r / ell_par, "the size of a
 * smectic region corresponds to a half-wavelength of the modulation
 * envelope"; docs/theory.md Sec. 8.5).  The envelope of a ring is split by
 * hysteresis: a buffer (an envelope node) starts where it falls below
 * envelope_lo * E_max and a smectic zone where it rises again above
 * envelope_hi * E_max; the buffer's centre is its envelope minimum.  With
 * N buffers on the ring:
 *   - ell_par / lambda = the mean distance between consecutive buffer
 *     centres in local wavelengths lambda = 2 pi r / k_c; round the ring the
 *     N distances sum to 2 pi, so it is k_c / N.  Rings with fewer than
 *     WR_MIN_BUFFERS buffers give unreliable spacings: NaN there
 *     (spacing_ok = 0; n_buffers still reported).  This is the quantity of
 *     Eq. 17 (whose Psi ~ cos(pi r_a theta / ell_par) has nodes ell_par
 *     apart) and for two families k1 < k2 it equals the two-peak value
 *     (k1 + k2) / (2 (k2 - k1)).
 *   - zone width / lambda = the mean edge-to-edge width of the smectic
 *     part of each zone: from the first to the last crossing, between the
 *     two buffer centres, of WR_ZONE_EDGE_FRAC (0.5) times the median of
 *     the zones' peak envelopes (one level per ring; the median, not
 *     E_max, so that noise does not lift it).
 *   - half-height width / lambda = the mean full width at half maximum of
 *     each zone about its own peak E_z (crossings interpolated linearly);
 *     the measure called ell_par here before (2/3 of the spacing for
 *     |cos n theta|; numbers from it are marked as such in the docs).
 * Zone widths need one buffer (N >= 1) and are NaN on a ring without any
 * (an unmodulated ring).
 * Known answers (tests/c/test_analysis.c): six sectors of duty d on m = 72
 * give spacing 12, widths 12 d; cos(m theta) cos(n theta) gives spacing
 * m / (2 n), half-height width (2/3) m / (2 n); cos k1 theta + cos k2 theta
 * gives spacing (k1 + k2) / (2 (k2 - k1)).
 *
 * Two-peak Fourier estimate (SI Sec. 7D): with fourier_split > 0, the
 * paper's rule: k1 = argmax P_k for k < split, k2 = argmax P_k for k > split
 * (the paper used 70 for its example).  With fourier_split = 0 (default):
 * one peak is k_dom, the other the largest mode outside k_dom's lobe (the
 * runs of strictly decreasing power on either side of k_dom, at least
 * k_dom +- 1); k1 < k2 are the two sorted.  Then
 * ell_par / lambda = (k1 + k2) / (2 (k2 - k1)).  If the weaker peak has no
 * power or less than two_peak_min_ratio of the power of the stronger, the
 * ring has no two-peak estimate: k1 = k2 = ell_par_over_lambda = NaN.
 *
 * Classification (docs/theory.md Secs. 7, 8): m_inner and m_outer are the
 * carriers k_c of the innermost and outermost wrinkled rings, dm = round
 * (m_outer - m_inner) the change of wrinkle number across the zone (a
 * two-family ring has a half-integer carrier: rounding each end alone
 * would turn 73.49 -> 73.51 into dm = 1).
 * "flat" if no ring is wrinkled; otherwise "defect-rich" if
 * |dm| >= max(1, defect_rich_threshold * m_inner) (m follows m_bar ~ r
 * rather than staying constant) or if the resolved defects number at least
 * max(1, defect_rich_threshold * m_mean) (scattered defects without a net
 * change of m); else "defect-free".  Default threshold 0.05: a defect-free
 * state keeps m constant (dm = 0, a stray defect or two); a defect-rich
 * state tracking m_bar between r_1 and r_2 has dm / m ~ (r_2 - r_1) / r_1,
 * 0.1 - 1 for the paper's wrinkled zones.  The raw plaquette count is never
 * used.
 *
 * Analyse once, measure many.  wr_analysis_create makes the plan of a grid
 * (radii, ntheta, parameters, FFTW plans); wr_field_analysis_create
 * analyses one field with it, once (as FFTW executes a plan made once):
 * the spectra and power of every ring, the flat tests, k_dom, k_c, m_acf,
 * the noise and the two peaks; the analytic signals, envelopes, automatic
 * carrier and the defect search are made by the first measure that needs
 * them and kept.  Each measure has two forms giving identical results: the
 * wr_field_analysis_* one reads the analysed field; the wr_analysis_* one
 * takes the field and analyses it into a temporary object first (one
 * measure of a field: no difference; several: analyse once).
 *
 * Thread safety: wr_analysis_create and _destroy call the FFTW planner and
 * must not run concurrently with any other FFTW planning in the process.
 * An analysed field has its own scratch memory and only reads its plan:
 * wr_field_analysis_* calls on distinct analysed fields (of one plan or
 * not) may run concurrently, calls on one may not.  The wr_analysis_*
 * measures record their failures on the plan: calls on one plan may not
 * run concurrently.
 */
#ifndef WRINKLE_ANALYSIS_H
#define WRINKLE_ANALYSIS_H

#include "common.h"
#include "params.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct wr_analysis wr_analysis;

typedef struct wr_analysis_params {
    size_t highpass_kmin;        /* modes k < kmin removed (default 3, >= 1) */
    double ring_amp_frac;        /* flat ring: rms / largest ring rms (0.05)  */
    double band_frac;            /* carrier band half-width / k_c (0.5)      */
    double envelope_hi;          /* sector threshold / ring E_max (0.7)      */
    double envelope_lo;          /* buffer threshold / ring E_max (0.4)      */
    double two_peak_min_ratio;   /* weaker / stronger peak power (0.05)      */
    double fourier_split;        /* paper's k split of the two peaks; 0 = auto */
    double defect_rich_threshold;/* relative change of m, defects per
                                    wrinkle (default 0.05)                  */
    double amp_floor;            /* absolute flat-ring rms; 0 = none (0)     */
    double peak_snr;             /* flat ring: P(k_dom) / noise power (25)   */
    double noise_rms;            /* field noise per sample; 0 = estimate (0) */
    double resolve_frac;         /* resolved node: |Psi| / E_max (0.2)       */
    double resolve_snr;          /* resolved node: |Psi| / sigma_psi (4)     */
} wr_analysis_params;

/* Fill *p with the defaults listed above. */
WR_API void wr_analysis_params_default(wr_analysis_params *p);

/* Create an analysis object for fields of shape nr x ntheta at radii r[nr]
 * (strictly increasing, finite, > 0; copied).  p may be NULL (defaults).
 * Needs ntheta >= 16, nr >= 1, highpass_kmin < ntheta / 4,
 * 0 < ring_amp_frac < 1, 0 < band_frac <= 1,
 * 0 < envelope_lo < envelope_hi < 1, 0 <= two_peak_min_ratio <= 1,
 * 0 <= fourier_split < ntheta / 2, defect_rich_threshold > 0,
 * amp_floor >= 0, peak_snr >= 0, noise_rms >= 0, 0 <= resolve_frac < 1,
 * resolve_snr >= 0 (all finite). */
WR_API wr_status wr_analysis_create(size_t nr, size_t ntheta, const double *r,
                                    const wr_analysis_params *p,
                                    wr_analysis **out);
WR_API void wr_analysis_destroy(wr_analysis *a);
/* Detail message of the object's last failure ("" if none; never NULL). */
WR_API const char *wr_analysis_errmsg(const wr_analysis *a);

/* An analysed field (see "Analyse once, measure many" above). */
typedef struct wr_field_analysis wr_field_analysis;

/* Analyse the field f[nr][ntheta] (finite; WR_EINVAL names the first bad
 * sample) with the plan a.  f is not kept (it may change afterwards); a
 * must outlive *out and is not changed.  Failures here go to
 * wr_last_error(); those of the measures on *out also to
 * wr_field_analysis_errmsg(*out). */
WR_API wr_status wr_field_analysis_create(const wr_analysis *a,
                                          const double *f,
                                          wr_field_analysis **out);
WR_API void wr_field_analysis_destroy(wr_field_analysis *fa);
/* Detail message of the analysed field's last failure ("" if none; never
 * NULL). */
WR_API const char *wr_field_analysis_errmsg(const wr_field_analysis *fa);

/* Per-ring wrinkle numbers; each output array has nr entries and may be NULL.
 * m_acf: the paper's autocorrelation estimate; m_dom: dominant mode k_dom;
 * m_carrier: the band centroid k_c.  Flat rings give NaN (also m_acf where
 * the autocorrelation has no peak).  The field must be finite (WR_EINVAL
 * names the first bad sample otherwise). */
WR_API wr_status wr_analysis_wrinkle_number(wr_analysis *a, const double *f,
                                            double *m_acf, double *m_dom,
                                            double *m_carrier);
WR_API wr_status wr_field_analysis_wrinkle_number(wr_field_analysis *fa,
                                                  double *m_acf, double *m_dom,
                                                  double *m_carrier);

/* Per-ring rms amplitude of the high-passed field (amp[nr], any ring) and
 * the wrinkled flag (wrinkled[nr], 1 or 0; may be NULL). */
WR_API wr_status wr_analysis_ring_amplitude(wr_analysis *a, const double *f,
                                            double *amp,
                                            unsigned char *wrinkled);
WR_API wr_status wr_field_analysis_ring_amplitude(wr_field_analysis *fa,
                                                  double *amp,
                                                  unsigned char *wrinkled);

typedef struct wr_fourier_peaks {
    double k1, k2;               /* the two dominant modes, k1 < k2 (or NaN) */
    double ell_par_over_lambda;  /* (k1 + k2) / (2 (k2 - k1)), or NaN       */
} wr_fourier_peaks;

/* ell_par / lambda = (k1 + k2) / (2 (k2 - k1)) (SI Sec. 7D), 0 < k1 < k2:
 * "the size of a smectic region corresponds to a half-wavelength of the
 * modulation envelope", and the envelope of two families k1, k2 has
 * k2 - k1 nodes round the ring, m = (k1 + k2) / 2 wrinkles.
 * The paper's example k1 = 55, k2 = 92 gives 147/74 = 1.986... */
WR_API wr_status wr_fourier_ell_par_over_lambda(double k1, double k2,
                                                double *out);

/* Two-peak estimate on every ring; out[nr].  NaN (the flag) where the
 * spectrum has no two dominant peaks (the weaker below two_peak_min_ratio
 * of the stronger, or no second peak). */
WR_API wr_status wr_analysis_fourier_peaks(wr_analysis *a, const double *f,
                                           wr_fourier_peaks *out);
WR_API wr_status wr_field_analysis_fourier_peaks(wr_field_analysis *fa,
                                                 wr_fourier_peaks *out);

/* Complex amplitude Psi (interleaved re, im; psi[2 * nr * ntheta]).
 * m_carrier > 0 is used as m_a; m_carrier == 0 chooses the dominant mode of
 * the ring-summed power spectrum; the value used is stored in *m_used (may be
 * NULL; 0 if no ring is wrinkled).  m_carrier must be < ntheta / 2. */
WR_API wr_status wr_analysis_demodulate(wr_analysis *a, const double *f,
                                        long m_carrier, double *psi,
                                        long *m_used);
WR_API wr_status wr_field_analysis_demodulate(wr_field_analysis *fa,
                                              long m_carrier, double *psi,
                                              long *m_used);

typedef struct wr_defect {
    double r, theta;  /* position (theta in [0, 2 pi)), see above        */
    int sign;         /* +1 or -1 (see the convention above)              */
    size_t ir, jt;    /* plaquette (rings ir, ir+1; angles jt, jt+1) or,
                         for a region's charge, the node (ir, jt)         */
} wr_defect;

/* Resolved defects of the field, ordered by ir then jt.  Up to cap of them
 * are written to out (out may be NULL if cap == 0); *count receives the
 * total, which may exceed cap (call again with a larger buffer). */
WR_API wr_status wr_analysis_defects(wr_analysis *a, const double *f,
                                     wr_defect *out, size_t cap,
                                     size_t *count);
WR_API wr_status wr_field_analysis_defects(wr_field_analysis *fa,
                                           wr_defect *out, size_t cap,
                                           size_t *count);

#define WR_MIN_BUFFERS 6        /* buffers a ring needs for ell_par       */
#define WR_ZONE_EDGE_FRAC 0.5   /* zone edge / median zone peak           */
#define WR_SLIP_MAX_GAP 4.0     /* widest bridged gap, local wavelengths  */

/* Buffers and zones of one ring (see "Buffers, ell_par and zones" above). */
typedef struct wr_ring_zones {
    double ell_par_over_lambda;          /* buffer spacing k_c / N, NaN
                                            unless spacing_ok               */
    double zone_width_over_lambda;       /* edge-to-edge smectic width (NaN:
                                            no buffer)                      */
    double halfheight_width_over_lambda; /* FWHM about each zone's peak (NaN:
                                            no buffer)                      */
    size_t n_buffers;                    /* N (0 on flat / unmodulated rings) */
    int spacing_ok;                      /* N >= WR_MIN_BUFFERS             */
} wr_ring_zones;

/* Buffers and zones of every ring: out[nr].  SI Sec. 7: "the size of a
 * smectic region corresponds to a half-wavelength of the modulation
 * envelope" (n = pi r / ell_par). */
WR_API wr_status wr_analysis_zones(wr_analysis *a, const double *f,
                                   wr_ring_zones *out);
WR_API wr_status wr_field_analysis_zones(wr_field_analysis *fa,
                                         wr_ring_zones *out);

/* ell_par / lambda per ring, the buffer spacing of wr_analysis_zones (NaN
 * where the ring has fewer than WR_MIN_BUFFERS buffers); n_buffers[nr]
 * (may be NULL) receives N.  SI: "the size of a smectic region corresponds
 * to a half-wavelength of the modulation envelope". */
WR_API wr_status wr_analysis_ell_par(wr_analysis *a, const double *f,
                                     double *ell_over_lambda,
                                     size_t *n_buffers);
WR_API wr_status wr_field_analysis_ell_par(wr_field_analysis *fa,
                                           double *ell_over_lambda,
                                           size_t *n_buffers);

typedef enum wr_pattern_class {
    WR_PATTERN_DEFECT_FREE = 0,
    WR_PATTERN_DEFECT_RICH = 1,
    WR_PATTERN_FLAT = 2
} wr_pattern_class;

typedef struct wr_analysis_summary {
    size_t n_wrinkled;          /* rings that are not flat                  */
    size_t n_defects;           /* resolved defects of either sign          */
    long net_charge;            /* sum of their signs                       */
    size_t n_open_regions;      /* unresolved regions whose charge cannot be
                                   counted (touching the ends / flat rings)  */
    double m_mean;              /* mean carrier k_c over wrinkled rings      */
    double m_inner, m_outer;    /* k_c of the innermost / outermost
                                   wrinkled ring (NaN if none)               */
    long dm;                    /* round(m_outer - m_inner) (0 if
                                   none)                                     */
    double defects_per_wrinkle; /* n_defects / m_mean (NaN if no wrinkles)   */
    wr_pattern_class pattern;   /* see the classification rule above         */
    size_t n_buffer_defects;    /* of n_defects, those found inside open
                                   regions from the phase slip across them  */
} wr_analysis_summary;

/* Classification and the numbers it rests on. */
WR_API wr_status wr_analysis_summarize(wr_analysis *a, const double *f,
                                       wr_analysis_summary *s);
WR_API wr_status wr_field_analysis_summarize(wr_field_analysis *fa,
                                             wr_analysis_summary *s);

/* "defect-free" / "defect-rich" / "flat" ("unknown" for other values;
 * never NULL; the table and its inverse wr_pattern_class_from_name:
 * names.h). */
WR_API const char *wr_pattern_class_name(wr_pattern_class c);

/* Amplitude scale of the sheet (docs/theory.md Secs. 2-3, Eq. 5): the rms
 * sqrt(2) r Phi / m of slaved wrinkles at m = m_bar and wasted length
 * Phi^2 = gamma_in R_in / (Y r) (the TFT Phi^2 of Eq. 5 without its
 * logarithm), i.e. sqrt(2) (B/K)^(1/4) sqrt(gamma_in R_in / Y) =
 * sqrt(2) (eps/Bo)^(1/4) / sqrt(Y/gamma_in) in units of R_in.  "No
 * wrinkles" is measured against it: WR_SHEET_FLAT_FRAC (0.05) times this
 * scale is the amp_floor that wr_analysis_params_for_sheet sets. */
#define WR_SHEET_FLAT_FRAC 0.05
WR_API wr_status wr_sheet_amplitude_scale(const wr_params *p, double *scale);

/* Defaults (wr_analysis_params_default) with amp_floor =
 * WR_SHEET_FLAT_FRAC * wr_sheet_amplitude_scale(p), for fields of zeta in
 * units of R_in. */
WR_API wr_status wr_analysis_params_for_sheet(const wr_params *p,
                                              wr_analysis_params *out);

/* Extent of the wrinkled zone from the ring amplitude profile: the one
 * definition used by `wrinkle relax`, the sweeps and Python.
 *   L_measured: with A_max the largest ring rms and
 *     thr = max(ring_amp_frac * A_max, amp_floor) (of the params given, or
 *     the defaults), the largest radius where amp >= thr, interpolated
 *     linearly to the crossing with the next ring; NaN if no ring reaches
 *     thr or A_max is 0 ("flat": no wrinkles).
 *   L_fit (threshold-free): near its end the slaved amplitude
 *     rms^2 = 2 r^2 Phi^2 / m^2 with the TFT Phi^2 = ln(L/r) / (Y r) gives
 *     y(r) = amp^2 m^2 / r = (2/Y) ln(L/r): linear in ln r, vanishing at L.
 *     Least-squares line y = a - b ln r over the outer flank (rings outside
 *     the largest amplitude with fit_lo <= amp / A_max <= fit_hi, fit_lo =
 *     max(0.1, thr / A_max), fit_hi = 0.7); L_fit = exp(a / b); NaN with
 *     fewer than 3 rings or b <= 0.  fit_slope = b (2/Y for the TFT Phi).
 *     m[nr] is the wrinkle number per ring (NULL: constant m; NaN entries
 *     leave the ring out of the fit).
 * amp[nr] >= 0 finite, r strictly increasing; wrinkled[nr] (may be NULL:
 * all rings) marks the rings that count: the others are taken as amplitude
 * 0, so a field whose rings are all flat has L_measured = NaN. */
typedef struct wr_wrinkle_extent {
    double L_measured;  /* threshold definition (NaN: no wrinkles)        */
    double L_fit;       /* slaved-shape fit (NaN: no fit)                 */
    double fit_slope;   /* b of the fit (NaN: no fit)                     */
    size_t fit_rings;   /* rings used by the fit                          */
    double amp_max;     /* largest ring rms                               */
    double threshold;   /* thr used for L_measured                        */
} wr_wrinkle_extent;

WR_API wr_status wr_wrinkle_extent_measure(size_t nr, const double *r,
                                           const double *amp, const double *m,
                                           const unsigned char *wrinkled,
                                           const wr_analysis_params *p,
                                           wr_wrinkle_extent *out);

/* The extent of a field: wr_wrinkle_extent_measure on the object's ring
 * rms amplitudes (wr_analysis_ring_amplitude), wrinkled flags and carriers
 * k_c, with the object's parameters.  This is L_measured everywhere
 * (`wrinkle relax`, `wrinkle analyze`, the sweeps, wrinkle.analysis). */
WR_API wr_status wr_analysis_extent(wr_analysis *a, const double *f,
                                    wr_wrinkle_extent *out);
WR_API wr_status wr_field_analysis_extent(wr_field_analysis *fa,
                                          wr_wrinkle_extent *out);

#ifdef __cplusplus
}
#endif
#endif
