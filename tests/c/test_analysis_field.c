/* Tests of the analysed field (analysis.h "Analyse once, measure many";
 * src/analysis/analysis_field.c): one field analysed once, every measure
 * read from it.
 *  - Known answers from one analysed field: a dislocation of sign +1 at
 *    (1.5, 1.0) on m = 40 (zeta = tanh(|z - z0| / 0.05) cos(40 theta +
 *    arg(z - z0)): m = 40 inside r = 1.5, 41 outside, one defect there,
 *    dm = net charge = 1); cos(72 theta) cos(6 theta) (peaks 66 and 78:
 *    ell_par / lambda = 144 / 24 = 6 by the two peaks and as the spacing
 *    72 / 12 of its 12 buffers; Psi = cos(6 theta) on the carrier 72).
 *  - Every measure of the analysed field is bit for bit the field-taking
 *    wr_analysis_* one, on those fields, a defect-rich noisy one and a flat
 *    one, whatever the order the measures are asked in.
 *  - The field is not kept: overwriting it after wr_field_analysis_create
 *    changes nothing; two analysed fields of one plan used in turn, or in
 *    parallel threads, give their own results.
 *  - Every argument rejection, with the message naming the argument. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#define NT 512
#define NR 41

static void radii(double *r)
{
    for (size_t i = 0; i < NR; i++)
        r[i] = 1.0 + (double)i / (double)(NR - 1);
}

/* kind 0: the dislocation; 1: cos 72 theta cos 6 theta; 2: six dislocations
 * on m = 30 at r = 1.3 .. 1.8 with uniform noise of amplitude 0.3 (defect
 * rich); 3: noise of amplitude 1e-3 only (flat). */
static void field(int kind, const double *r, double *f)
{
    uint64_t seed = 4242 + (uint64_t)kind;
    for (size_t i = 0; i < NR; i++)
        for (size_t j = 0; j < NT; j++) {
            double th = 2 * M_PI * (double)j / NT, v = 0;
            double complex z = r[i] * cexp(I * th);
            if (kind == 0) {
                double complex z0 = 1.5 * cexp(1.0 * I);
                v = tanh(cabs(z - z0) / 0.05) * cos(40 * th + carg(z - z0));
            } else if (kind == 1) {
                v = cos(72 * th) * cos(6 * th);
            } else if (kind == 2) {
                double ph = 30 * th, amp = 1;
                for (int k = 0; k < 6; k++) {
                    double complex zk = (1.3 + 0.1 * k) * cexp(I * (1.0 * k));
                    ph += carg(z - zk);
                    amp *= tanh(cabs(z - zk) / 0.05);
                }
                v = amp * cos(ph) + 0.3 * wr_test_urand(&seed);
            } else {
                v = 1e-3 * wr_test_urand(&seed);
            }
            f[i * NT + j] = v;
        }
}

/* Everything measured on one field. */
typedef struct all {
    double macf[NR], mdom[NR], mc[NR], amp[NR], ell[NR];
    unsigned char wr[NR];
    size_t nb[NR];
    wr_fourier_peaks fp[NR];
    wr_ring_zones z[NR];
    wr_analysis_summary sm;
    wr_wrinkle_extent ext;
    wr_defect d[64];
    size_t nd;
    long mu, mu72;
    double complex psi[NR * NT], psi72[NR * NT];
} all;

static all *new_all(void)
{
    all *x = calloc(1, sizeof *x);
    assert_non_null(x);
    return x;
}

/* The measures of the analysed field fa, in order (order 0) or reversed. */
static void measure_field(wr_field_analysis *fa, int reversed, all *x)
{
    for (int k = 0; k < 10; k++) {
        switch (reversed ? 9 - k : k) {
        case 0:
            assert_ok(wr_field_analysis_wrinkle_number(fa, x->macf, x->mdom,
                                                       x->mc));
            break;
        case 1:
            assert_ok(wr_field_analysis_ring_amplitude(fa, x->amp, x->wr));
            break;
        case 2:
            assert_ok(wr_field_analysis_fourier_peaks(fa, x->fp));
            break;
        case 3:
            assert_ok(wr_field_analysis_zones(fa, x->z));
            break;
        case 4:
            assert_ok(wr_field_analysis_ell_par(fa, x->ell, x->nb));
            break;
        case 5:
            assert_ok(wr_field_analysis_summarize(fa, &x->sm));
            break;
        case 6:
            assert_ok(wr_field_analysis_defects(fa, x->d, 64, &x->nd));
            break;
        case 7:
            assert_ok(wr_field_analysis_extent(fa, &x->ext));
            break;
        case 8:
            assert_ok(wr_field_analysis_demodulate(fa, 72, (double *)x->psi72,
                                                   &x->mu72));
            break;
        default:
            assert_ok(wr_field_analysis_demodulate(fa, 0, (double *)x->psi,
                                                   &x->mu));
        }
    }
}

/* The same with the field-taking measures. */
static void measure_plain(wr_analysis *a, const double *f, all *x)
{
    assert_ok(wr_analysis_wrinkle_number(a, f, x->macf, x->mdom, x->mc));
    assert_ok(wr_analysis_ring_amplitude(a, f, x->amp, x->wr));
    assert_ok(wr_analysis_fourier_peaks(a, f, x->fp));
    assert_ok(wr_analysis_zones(a, f, x->z));
    assert_ok(wr_analysis_ell_par(a, f, x->ell, x->nb));
    assert_ok(wr_analysis_summarize(a, f, &x->sm));
    assert_ok(wr_analysis_defects(a, f, x->d, 64, &x->nd));
    assert_ok(wr_analysis_extent(a, f, &x->ext));
    assert_ok(wr_analysis_demodulate(a, f, 72, (double *)x->psi72, &x->mu72));
    assert_ok(wr_analysis_demodulate(a, f, 0, (double *)x->psi, &x->mu));
}

/* Bit for bit (NaNs included: the same operations give the same bits),
 * field by field (struct padding is not compared). */
#define SAME(a, b) assert_memory_equal(&(a), &(b), sizeof(a))
static void assert_same_summary(const wr_analysis_summary *x,
                                const wr_analysis_summary *y)
{
    SAME(x->n_wrinkled, y->n_wrinkled);
    SAME(x->n_defects, y->n_defects);
    SAME(x->net_charge, y->net_charge);
    SAME(x->n_open_regions, y->n_open_regions);
    SAME(x->m_mean, y->m_mean);
    SAME(x->m_inner, y->m_inner);
    SAME(x->m_outer, y->m_outer);
    SAME(x->dm, y->dm);
    SAME(x->defects_per_wrinkle, y->defects_per_wrinkle);
    SAME(x->pattern, y->pattern);
    SAME(x->n_buffer_defects, y->n_buffer_defects);
}

static void assert_same_defects(const wr_defect *x, const wr_defect *y,
                                size_t n)
{
    for (size_t k = 0; k < n; k++) {
        SAME(x[k].r, y[k].r);
        SAME(x[k].theta, y[k].theta);
        SAME(x[k].sign, y[k].sign);
        SAME(x[k].ir, y[k].ir);
        SAME(x[k].jt, y[k].jt);
    }
}

static void assert_same(const all *x, const all *y)
{
    SAME(x->macf, y->macf);
    SAME(x->mdom, y->mdom);
    SAME(x->mc, y->mc);
    SAME(x->amp, y->amp);
    SAME(x->ell, y->ell);
    SAME(x->wr, y->wr);
    SAME(x->nb, y->nb);
    SAME(x->fp, y->fp); /* three doubles: no padding */
    for (size_t i = 0; i < NR; i++) {
        SAME(x->z[i].ell_par_over_lambda, y->z[i].ell_par_over_lambda);
        SAME(x->z[i].zone_width_over_lambda, y->z[i].zone_width_over_lambda);
        SAME(x->z[i].halfheight_width_over_lambda,
             y->z[i].halfheight_width_over_lambda);
        SAME(x->z[i].n_buffers, y->z[i].n_buffers);
        SAME(x->z[i].spacing_ok, y->z[i].spacing_ok);
    }
    assert_same_summary(&x->sm, &y->sm);
    SAME(x->ext.L_measured, y->ext.L_measured);
    SAME(x->ext.L_fit, y->ext.L_fit);
    SAME(x->ext.fit_slope, y->ext.fit_slope);
    SAME(x->ext.fit_rings, y->ext.fit_rings);
    SAME(x->ext.amp_max, y->ext.amp_max);
    SAME(x->ext.threshold, y->ext.threshold);
    SAME(x->nd, y->nd);
    assert_same_defects(x->d, y->d, x->nd < 64 ? x->nd : 64);
    SAME(x->mu, y->mu);
    SAME(x->mu72, y->mu72);
    SAME(x->psi, y->psi);
    SAME(x->psi72, y->psi72);
}

static void test_known_answers(void **st)
{
    (void)st;
    double r[NR], *f = malloc(NR * NT * sizeof *f);
    all *x = new_all();
    radii(r);
    wr_analysis *a;
    assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
    field(0, r, f);
    wr_field_analysis *fa;
    assert_ok(wr_field_analysis_create(a, f, &fa));
    measure_field(fa, 0, x);
    for (size_t i = 0; i < NR; i++)
        if (fabs(r[i] - 1.5) > 0.15)
            assert_close(x->mdom[i], r[i] < 1.5 ? 40 : 41, 0, 0);
    assert_int_equal(x->nd, 1);
    assert_int_equal(x->d[0].sign, 1);
    assert_close(x->d[0].r, 1.5, 0, r[1] - r[0]);
    assert_close(x->d[0].theta, 1.0, 0, 3 * 2 * M_PI / NT);
    assert_int_equal(x->sm.n_defects, 1);
    assert_int_equal(x->sm.net_charge, 1);
    assert_int_equal(x->sm.dm, 1);
    assert_int_equal(x->mu, 40); /* 40 on more rings than 41 */
    wr_field_analysis_destroy(fa);

    field(1, r, f);
    assert_ok(wr_field_analysis_create(a, f, &fa));
    measure_field(fa, 1, x);
    for (size_t i = 0; i < NR; i++) {
        assert_close(x->fp[i].k1, 66, 0, 0);
        assert_close(x->fp[i].k2, 78, 0, 0);
        assert_close(x->fp[i].ell_par_over_lambda, 6.0, 1e-14, 0);
        assert_int_equal(x->z[i].n_buffers, 12);
        assert_close(x->z[i].ell_par_over_lambda, 6.0, 1e-12, 0);
        assert_close(x->ell[i], 6.0, 1e-12, 0);
        assert_close(x->mc[i], 72, 1e-12, 0);
    }
    /* Psi = cos(6 theta) (real) on the carrier 72; the automatic carrier
     * is one of the two equal peaks */
    assert_int_equal(x->mu72, 72);
    assert_true(x->mu == 66 || x->mu == 78);
    for (size_t j = 0; j < NT; j += 17) {
        double th = 2 * M_PI * (double)j / NT;
        assert_close(creal(x->psi72[7 * NT + j]), cos(6 * th), 0, 1e-12);
        assert_close(cimag(x->psi72[7 * NT + j]), 0, 0, 1e-12);
    }
    assert_int_equal(x->sm.n_defects, 0);
    assert_int_equal(x->sm.pattern, WR_PATTERN_DEFECT_FREE);
    wr_field_analysis_destroy(fa);
    wr_analysis_destroy(a);
    free(x);
    free(f);
}

static void test_same_as_plain(void **st)
{
    (void)st;
    double r[NR], *f = malloc(NR * NT * sizeof *f);
    all *x = new_all(), *y = new_all(), *w = new_all();
    radii(r);
    wr_analysis *a;
    assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
    for (int kind = 0; kind < 4; kind++) {
        field(kind, r, f);
        memset(x, 0, sizeof *x);
        memset(y, 0, sizeof *y);
        memset(w, 0, sizeof *w);
        measure_plain(a, f, x);
        wr_field_analysis *fa, *fb;
        assert_ok(wr_field_analysis_create(a, f, &fa));
        measure_field(fa, 0, y);
        assert_ok(wr_field_analysis_create(a, f, &fb));
        measure_field(fb, 1, w);
        assert_same(x, y);
        assert_same(x, w);
        /* asked again: the kept results */
        measure_field(fa, 1, y);
        assert_same(x, y);
        if (kind == 2) { /* defect rich, with defects in both signs */
            assert_true(x->sm.n_defects >= 4);
            assert_int_equal(x->sm.pattern, WR_PATTERN_DEFECT_RICH);
        }
        if (kind == 3)
            assert_int_equal(x->sm.pattern, WR_PATTERN_FLAT);
        wr_field_analysis_destroy(fa);
        wr_field_analysis_destroy(fb);
    }
    wr_analysis_destroy(a);
    free(x);
    free(y);
    free(w);
    free(f);
}

/* The field is not kept; analysed fields of one plan are independent (in
 * turn and in threads). */
static void test_independent(void **st)
{
    (void)st;
    double r[NR], *f0 = malloc(NR * NT * sizeof *f0),
                  *f2 = malloc(NR * NT * sizeof *f2);
    all *want[2] = {new_all(), new_all()}, *got[2] = {new_all(), new_all()};
    radii(r);
    field(0, r, f0);
    field(2, r, f2);
    wr_analysis *a;
    assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
    measure_plain(a, f0, want[0]);
    measure_plain(a, f2, want[1]);
    wr_field_analysis *fa[2];
    assert_ok(wr_field_analysis_create(a, f0, &fa[0]));
    assert_ok(wr_field_analysis_create(a, f2, &fa[1]));
    for (size_t q = 0; q < NR * NT; q++)
        f0[q] = f2[q] = 0; /* not read again */
    measure_field(fa[1], 0, got[1]);
    measure_field(fa[0], 1, got[0]);
    assert_same(want[0], got[0]);
    assert_same(want[1], got[1]);
    wr_field_analysis_destroy(fa[0]);
    wr_field_analysis_destroy(fa[1]);
    /* two threads, one plan */
    field(0, r, f0);
    field(2, r, f2);
    const double *fs[2] = {f0, f2};
    int ok[2] = {0, 0};
#pragma omp parallel for num_threads(2)
    for (int k = 0; k < 2; k++) {
        wr_field_analysis *fk;
        if (wr_field_analysis_create(a, fs[k], &fk) == WR_OK) {
            memset(got[k], 0, sizeof *got[k]);
            ok[k] = wr_field_analysis_summarize(fk, &got[k]->sm) == WR_OK &&
                    wr_field_analysis_defects(fk, got[k]->d, 64,
                                              &got[k]->nd) == WR_OK;
            wr_field_analysis_destroy(fk);
        }
    }
    for (int k = 0; k < 2; k++) {
        assert_true(ok[k]);
        assert_same_summary(&got[k]->sm, &want[k]->sm);
        assert_int_equal(got[k]->nd, want[k]->nd);
        assert_same_defects(got[k]->d, want[k]->d, want[k]->nd);
    }
    wr_analysis_destroy(a);
    for (int k = 0; k < 2; k++) {
        free(want[k]);
        free(got[k]);
    }
    free(f0);
    free(f2);
}

static void test_rejections(void **st)
{
    (void)st;
    double r[NR], *f = malloc(NR * NT * sizeof *f), v[NR], psi[2 * NR * NT];
    radii(r);
    field(0, r, f);
    wr_analysis *a;
    assert_ok(wr_analysis_create(NR, NT, r, NULL, &a));
    wr_field_analysis *fa = (wr_field_analysis *)1;
    assert_status(wr_field_analysis_create(a, f, NULL), WR_EINVAL);
    assert_status(wr_field_analysis_create(NULL, f, &fa), WR_EINVAL);
    assert_null(fa);
    assert_status(wr_field_analysis_create(a, NULL, &fa), WR_EINVAL);
    f[3 * NT + 5] = NAN;
    assert_status(wr_field_analysis_create(a, f, &fa), WR_EINVAL);
    assert_null(fa);
    assert_non_null(strstr(wr_last_error(), "field[3][5]"));
    assert_non_null(strstr(wr_last_error(), "wr_field_analysis_create"));
    f[3 * NT + 5] = 0;
    assert_ok(wr_field_analysis_create(a, f, &fa));
    assert_string_equal(wr_field_analysis_errmsg(fa), "");
    wr_fourier_peaks fp[NR];
    wr_ring_zones z[NR];
    wr_analysis_summary sm;
    wr_wrinkle_extent e;
    size_t nd;
    long mu;
    assert_status(wr_field_analysis_wrinkle_number(NULL, v, v, v), WR_EINVAL);
    assert_status(wr_field_analysis_ring_amplitude(NULL, v, NULL), WR_EINVAL);
    assert_status(wr_field_analysis_ring_amplitude(fa, NULL, NULL), WR_EINVAL);
    assert_non_null(strstr(wr_field_analysis_errmsg(fa), "amp"));
    assert_status(wr_field_analysis_fourier_peaks(NULL, fp), WR_EINVAL);
    assert_status(wr_field_analysis_fourier_peaks(fa, NULL), WR_EINVAL);
    assert_status(wr_field_analysis_zones(NULL, z), WR_EINVAL);
    assert_status(wr_field_analysis_zones(fa, NULL), WR_EINVAL);
    assert_status(wr_field_analysis_ell_par(NULL, v, NULL), WR_EINVAL);
    assert_status(wr_field_analysis_ell_par(fa, NULL, NULL), WR_EINVAL);
    assert_non_null(strstr(wr_field_analysis_errmsg(fa), "ell_over_lambda"));
    assert_status(wr_field_analysis_summarize(NULL, &sm), WR_EINVAL);
    assert_status(wr_field_analysis_summarize(fa, NULL), WR_EINVAL);
    assert_status(wr_field_analysis_extent(NULL, &e), WR_EINVAL);
    assert_status(wr_field_analysis_extent(fa, NULL), WR_EINVAL);
    assert_status(wr_field_analysis_defects(NULL, NULL, 0, &nd), WR_EINVAL);
    assert_status(wr_field_analysis_defects(fa, NULL, 0, NULL), WR_EINVAL);
    assert_status(wr_field_analysis_defects(fa, NULL, 3, &nd), WR_EINVAL);
    assert_non_null(strstr(wr_field_analysis_errmsg(fa), "out"));
    assert_status(wr_field_analysis_demodulate(NULL, 0, psi, &mu), WR_EINVAL);
    assert_status(wr_field_analysis_demodulate(fa, 0, NULL, &mu), WR_EINVAL);
    assert_status(wr_field_analysis_demodulate(fa, -1, psi, &mu), WR_EINVAL);
    assert_status(wr_field_analysis_demodulate(fa, NT / 2, psi, &mu),
                  WR_EINVAL);
    assert_non_null(strstr(wr_field_analysis_errmsg(fa), "m_carrier"));
    /* a count query, then the list: the same */
    assert_ok(wr_field_analysis_defects(fa, NULL, 0, &nd));
    assert_int_equal(nd, 1);
    assert_ok(wr_field_analysis_demodulate(fa, 0, psi, NULL));
    wr_field_analysis_destroy(fa);
    wr_field_analysis_destroy(NULL);
    assert_string_equal(wr_field_analysis_errmsg(NULL), "");
    wr_analysis_destroy(a);
    free(f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_known_answers),
        cmocka_unit_test(test_same_as_plain),
        cmocka_unit_test(test_independent),
        cmocka_unit_test(test_rejections),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
