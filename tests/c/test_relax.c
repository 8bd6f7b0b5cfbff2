/* Tests of the FvK relaxer (include/wrinkle/relax.h, docs/theory.md Sec. 6):
 * exact gradient, zero modes, Lamé limit, FIRE and damped convergence,
 * checkpoint/resume bit-identity and rejection of bad files, thread-count
 * independence, argument rejection, a reduced wrinkling run. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <omp.h>

#include "testutil.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static wr_params small_params(void)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 3.0;
    p.bo = 5.0;
    p.eps = 1e-3;
    p.stretch = 100.0;
    p.r_out = 3.0;
    p.nu = 0.3;
    return p;
}

static wr_relax_options small_options(size_t nr, size_t nt)
{
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = nr;
    o.ntheta = nt;
    return o;
}

static uint64_t rng_state = 12345;
static double urand(void)
{
    rng_state = rng_state * 6364136223846793005ull + 1442695040888963407ull;
    return (double)(rng_state >> 11) * 0x1.0p-53 * 2.0 - 1.0;
}

struct efn {
    wr_relax *rx;
    size_t n;
};

static double energy_of(const double *x, void *user)
{
    struct efn *e = user;
    wr_relax_energy en;
    wr_relax_energy_eval(e->rx, x, x + e->n, x + 2 * e->n, &en, NULL, NULL,
                         NULL);
    return en.total;
}

/* Done-when 1: gradient = central differences to <= 1e-6 relative. */
static void test_gradient(void **state)
{
    (void)state;
    wr_params p = small_params();
    wr_relax_options o = small_options(12, 16);
    o.fine_fraction = 0.6;
    wr_relax *rx;
    assert_ok(wr_relax_create(&p, &o, &rx));
    const size_t n = 12 * 16;
    double *x = malloc(3 * n * sizeof *x), *g = malloc(3 * n * sizeof *g);
    for (size_t k = 0; k < n; k++) {
        x[k] = 0.02 * urand();
        x[n + k] = 0.02 * urand();
        x[2 * n + k] = 0.05 * urand();
    }
    wr_relax_energy e;
    assert_ok(wr_relax_energy_eval(rx, x, x + n, x + 2 * n, &e, g, g + n,
                                   g + 2 * n));
    assert_close(e.total, e.stretch + e.bend + e.substrate + e.boundary, 1e-14,
                 0);
    struct efn ef = {rx, n};
    double err = wr_test_gradcheck(energy_of, &ef, x, 3 * n, g, NULL, 0, 1e-6,
                                   1e-3);
    printf("gradient check: max relative error %.3g\n", err);
    assert_true(err <= 1e-6);
    free(x);
    free(g);
    wr_relax_destroy(rx);
}

/* Done-when 2: rigid rotation (u_theta = omega r) and in-plane translation
 * (u_r = a cos theta, u_theta = -a sin theta) cost no energy, alone or
 * superposed on a generic deformed, deflected state (the discrete strains
 * are linear in u, and the dead-load work of the translation sums to 0). */
static void test_zero_modes(void **state)
{
    (void)state;
    wr_params p = small_params();
    wr_relax_options o = small_options(20, 32);
    wr_relax *rx;
    assert_ok(wr_relax_create(&p, &o, &rx));
    const size_t nr = 20, nt = 32, n = nr * nt;
    double r[20];
    assert_ok(wr_relax_radii(rx, r));
    double *x = malloc(3 * n * sizeof *x), *y = malloc(3 * n * sizeof *y);
    double *base = malloc(3 * n * sizeof *base);
    for (size_t k = 0; k < 3 * n; k++)
        base[k] = 1e-3 * urand();
    wr_relax_energy e0, e;
    assert_ok(wr_relax_energy_eval(rx, base, base + n, base + 2 * n, &e0, NULL,
                                   NULL, NULL));
    const double omega = 0.01, a = 0.02;
    for (int mode = 0; mode < 2; mode++) {
        for (size_t i = 0; i < nr; i++)
            for (size_t j = 0; j < nt; j++) {
                size_t k = i * nt + j;
                double th = 2.0 * M_PI * (double)j / (double)nt;
                x[k] = mode ? a * cos(th) : 0.0;
                x[n + k] = mode ? -a * sin(th) : omega * r[i];
                x[2 * n + k] = 0.0;
            }
        assert_ok(wr_relax_energy_eval(rx, x, x + n, x + 2 * n, &e, NULL, NULL,
                                       NULL));
        printf("%s alone: E = %.3g (stretch %.3g, boundary %.3g)\n",
               mode ? "translation" : "rotation", e.total, e.stretch, e.boundary);
        assert_close(e.total, 0.0, 0, 1e-15);
        for (size_t k = 0; k < 3 * n; k++)
            y[k] = base[k] + x[k];
        assert_ok(wr_relax_energy_eval(rx, y, y + n, y + 2 * n, &e, NULL, NULL,
                                       NULL));
        printf("%s on a generic state: E = %.17g vs %.17g\n",
               mode ? "translation" : "rotation", e.total, e0.total);
        assert_close(e.total, e0.total, 1e-12, 1e-18);
    }
    memset(x, 0, 3 * n * sizeof *x);
    assert_ok(wr_relax_energy_eval(rx, x, x + n, x + 2 * n, &e, NULL, NULL, NULL));
    assert_close(e.total, 0.0, 0, 0);
    free(x);
    free(y);
    free(base);
    wr_relax_destroy(rx);
}

/* Relax an axisymmetric (zeta = 0) annulus from the undeformed state and
 * compare the midpoint stresses and nodal u_r with wr_lame_eval. */
static void lame_case(double tau, double r_out, size_t nr,
                      wr_relax_integrator integ, double tol)
{
    wr_params p = small_params();
    p.tau = tau;
    p.r_out = r_out;
    p.stretch = 1e3;
    wr_relax_options o = small_options(nr, 8);
    o.zeta_noise = 0.0;
    o.init = WR_RELAX_INIT_ZERO;
    o.integrator = integ;
    o.fine_fraction = 1.0;
    if (integ == WR_RELAX_DAMPED) {
        o.dt_max = 1.0;
        o.damping = 0.02;
    }
    wr_relax *rx;
    assert_ok(wr_relax_create(&p, &o, &rx));
    wr_relax_run_options ro;
    assert_ok(wr_relax_run_options_default(&ro));
    ro.ftol = 1e-10;
    ro.etol = 0.0;
    ro.max_steps = 400000;
    wr_relax_result res;
    assert_ok(wr_relax_run(rx, &ro, &res));
    assert_int_equal(res.stop, WR_RELAX_STOP_FORCE);
    double *rm = malloc(nr * sizeof *rm), *srr = malloc(nr * sizeof *srr);
    double *stt = malloc(nr * sizeof *stt), *ur = malloc(nr * 8 * sizeof *ur);
    double *r = malloc(nr * sizeof *r);
    assert_ok(wr_relax_stresses(rx, rm, srr, stt));
    assert_ok(wr_relax_get_state(rx, ur, NULL, NULL));
    assert_ok(wr_relax_radii(rx, r));
    double err_s = 0.0, err_u = 0.0, umax = 0.0;
    for (size_t c = 0; c + 1 < nr; c++) {
        wr_lame_point lp;
        assert_ok(wr_lame_eval(&p, rm[c], &lp));
        double scale = fmax(fabs(lp.sigma_rr), fabs(lp.sigma_tt));
        err_s = fmax(err_s, fabs(srr[c] - lp.sigma_rr) / scale);
        err_s = fmax(err_s, fabs(stt[c] - lp.sigma_tt) / scale);
    }
    for (size_t i = 0; i < nr; i++) {
        wr_lame_point lp;
        assert_ok(wr_lame_eval(&p, r[i], &lp));
        err_u = fmax(err_u, fabs(ur[i * 8] - lp.u_r));
        umax = fmax(umax, fabs(lp.u_r));
    }
    printf("Lame tau = %g, R_out = %g, nr = %zu, %s: %llu steps, stress error "
           "%.3g, u_r error %.3g (relative)\n", tau, r_out, nr,
           integ == WR_RELAX_FIRE ? "FIRE" : "damped",
           (unsigned long long)res.steps, err_s, err_u / umax);
    assert_true(err_s <= tol);
    assert_true(err_u / umax <= tol);
    free(rm);
    free(srr);
    free(stt);
    free(ur);
    free(r);
    wr_relax_destroy(rx);
}

/* Done-when 3: without wrinkles the relaxed state is the exact Lamé state
 * to <= 1e-3 relative: tau < 2 (all tensile), and an axisymmetric run of a
 * compressed case (tau = 4, which would wrinkle) with zeta = 0. */
static void test_lame(void **state)
{
    (void)state;
    lame_case(1.5, 3.0, 121, WR_RELAX_FIRE, 1e-3);
    lame_case(1.5, 3.0, 121, WR_RELAX_DAMPED, 1e-3);
    lame_case(4.0, 8.0, 241, WR_RELAX_FIRE, 1e-3);
}

/* A small wrinkling case for the trajectory tests. */
static wr_relax *wrinkly_pc(wr_relax_integrator integ, wr_relax_precond pc,
                            size_t nr, size_t nt)
{
    wr_params p = small_params();
    wr_relax_options o = small_options(nr, nt);
    o.zeta_noise = 1e-3;
    o.seed = 7;
    o.integrator = integ;
    if (pc == WR_RELAX_PRECOND_HOOP)
        o.precond = pc;
    wr_relax *rx;
    assert_ok(wr_relax_create(&p, &o, &rx));
    return rx;
}

static wr_relax *wrinkly(wr_relax_integrator integ, size_t nr, size_t nt)
{
    return wrinkly_pc(integ, WR_RELAX_PRECOND_LINEAR, nr, nt);
}

static wr_relax_run_options steps_only(uint64_t max_steps)
{
    wr_relax_run_options ro;
    wr_relax_run_options_default(&ro);
    ro.max_steps = max_steps;
    ro.ftol = 0.0;
    ro.etol = 0.0;
    ro.history_every = 10;
    return ro;
}

static void assert_same_state(wr_relax *a, wr_relax *b)
{
    size_t nr, nt, na, nb;
    assert_ok(wr_relax_shape(a, &nr, &nt));
    size_t n = 3 * nr * nt;
    double *xa = malloc(n * sizeof *xa), *xb = malloc(n * sizeof *xb);
    assert_ok(wr_relax_get_state(a, xa, xa + nr * nt, xa + 2 * nr * nt));
    assert_ok(wr_relax_get_state(b, xb, xb + nr * nt, xb + 2 * nr * nt));
    assert_memory_equal(xa, xb, n * sizeof *xa);
    assert_ok(wr_relax_history(a, &na, NULL, 0));
    assert_ok(wr_relax_history(b, &nb, NULL, 0));
    assert_int_equal(na, nb);
    double *ha = malloc(8 * na * sizeof *ha), *hb = malloc(8 * nb * sizeof *hb);
    assert_ok(wr_relax_history(a, &na, ha, na));
    assert_ok(wr_relax_history(b, &nb, hb, nb));
    assert_memory_equal(ha, hb, 8 * na * sizeof *ha);
    free(xa);
    free(xb);
    free(ha);
    free(hb);
}

/* Done-when 6: a run interrupted by a checkpoint and resumed from the file
 * ends bit-identically to an uninterrupted run (both integrators).  The
 * resumed handle (made by the reader) writes checkpoints too: its file at
 * step 400 holds the uninterrupted run's state. */
static void test_checkpoint_resume(void **state)
{
    (void)state;
    const char *ck = "build/tests/relax_ck.wrc";
    const char *ck2 = "build/tests/relax_ck2.wrc";
    /* FIRE and damped with small_options' metric, then damped with the
     * hoop term (its P also depends on the zeta of the last refresh, which
     * the checkpoint carries) */
    for (int k = 0; k < 3; k++) {
        const wr_relax_integrator integ = k ? WR_RELAX_DAMPED : WR_RELAX_FIRE;
        const wr_relax_precond pc =
            k == 2 ? WR_RELAX_PRECOND_HOOP : WR_RELAX_PRECOND_LINEAR;
        wr_relax *a = wrinkly_pc(integ, pc, 24, 32);
        wr_relax_run_options ro = steps_only(400);
        wr_relax_result ra, rb;
        assert_status(wr_relax_run(a, &ro, &ra), WR_EMAXITER);
        assert_int_equal(ra.steps, 400);

        wr_relax *b = wrinkly_pc(integ, pc, 24, 32);
        wr_relax_run_options r1 = steps_only(170);
        r1.checkpoint_every = 170;
        r1.checkpoint_path = ck;
        assert_status(wr_relax_run(b, &r1, &rb), WR_EMAXITER);
        wr_relax_destroy(b);
        assert_ok(wr_relax_checkpoint_read(ck, &b));
        wr_relax_run_options r2 = ro;
        r2.checkpoint_every = 400;
        r2.checkpoint_path = ck2;
        remove(ck2);
        assert_status(wr_relax_run(b, &r2, &rb), WR_EMAXITER);
        assert_int_equal(rb.steps, 400);
        assert_int_equal(rb.steps_run, 230);
        assert_memory_equal(&ra.energy, &rb.energy, sizeof ra.energy);
        assert_same_state(a, b);
        wr_relax *c = NULL;
        assert_ok(wr_relax_checkpoint_read(ck2, &c));
        assert_same_state(a, c);
        printf("%s: resumed at 170, E(400) = %.17g in both runs\n",
               k == 2 ? "damped, hoop" : k ? "damped" : "FIRE",
               rb.energy.total);
        wr_relax_destroy(a);
        wr_relax_destroy(b);
        wr_relax_destroy(c);
    }
    remove(ck);
    remove(ck2);
}

static long file_size(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fclose(f);
    return n;
}

static void write_bytes(const char *path, const unsigned char *b, long n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(b, 1, (size_t)n, f), (size_t)n);
    fclose(f);
}

static unsigned char *read_bytes(const char *path, long *n)
{
    *n = file_size(path);
    unsigned char *b = malloc((size_t)*n);
    FILE *f = fopen(path, "rb");
    assert_int_equal(fread(b, 1, (size_t)*n, f), (size_t)*n);
    fclose(f);
    return b;
}

static void expect_reject(const char *path, const char *needle)
{
    wr_relax *rx = (wr_relax *)1;
    assert_status(wr_relax_checkpoint_read(path, &rx), WR_EFORMAT);
    assert_null(rx);
    printf("rejected: %s\n", wr_last_error());
    assert_non_null(strstr(wr_last_error(), needle));
}

/* Done-when 6: truncated, corrupted, foreign, future-version and trailing
 * garbage checkpoints are rejected with specific messages. */
static void test_checkpoint_reject(void **state)
{
    (void)state;
    const char *ck = "build/tests/relax_ck2.wrc", *bad = "build/tests/relax_bad.wrc";
    wr_relax *a = wrinkly(WR_RELAX_FIRE, 16, 16);
    wr_relax_run_options ro = steps_only(20);
    assert_status(wr_relax_run(a, &ro, NULL), WR_EMAXITER);
    assert_ok(wr_relax_checkpoint_write(a, ck));
    wr_relax_destroy(a);
    long n;
    unsigned char *b = read_bytes(ck, &n);
    write_bytes(bad, b, n / 2);
    expect_reject(bad, "truncated");
    write_bytes(bad, b, 20);
    expect_reject(bad, "truncated");
    b[n / 2] ^= 0x10;
    write_bytes(bad, b, n);
    expect_reject(bad, "corrupted");
    b[n / 2] ^= 0x10;
    unsigned char *c = malloc((size_t)n + 3);
    memcpy(c, b, (size_t)n);
    memcpy(c + n, "xyz", 3);
    write_bytes(bad, c, n + 3);
    expect_reject(bad, "trailing");
    free(c);
    b[8] = 99; /* version */
    write_bytes(bad, b, n);
    expect_reject(bad, "version");
    b[8] = 1;
    memcpy(b, "\x93NUMPY\x01\x00", 8); /* a foreign (numpy) file */
    write_bytes(bad, b, n);
    expect_reject(bad, "not a libwrinkle relaxer checkpoint");
    free(b);
    wr_relax *rx;
    assert_status(wr_relax_checkpoint_read("build/tests/no/such/file", &rx), WR_EIO);
    assert_status(wr_relax_checkpoint_read(NULL, &rx), WR_EINVAL);
    remove(ck);
    remove(bad);
}

/* Results do not depend on the number of OpenMP threads (grid above the
 * serial threshold, 16384 nodes): FIRE and damped dynamics, both with the
 * default preconditioner (the damped path also runs the backup, decay and
 * drift sweeps; FIRE the mixing dot products). */
static void test_threads(void **state)
{
    (void)state;
    static const wr_relax_integrator integ[2] = {WR_RELAX_FIRE,
                                                 WR_RELAX_DAMPED};
    int saved = omp_get_max_threads();
    for (int k = 0; k < 2; k++) {
        wr_relax *a, *b;
        omp_set_num_threads(1);
        a = wrinkly(integ[k], 64, 256);
        wr_relax_run_options ro = steps_only(30);
        assert_status(wr_relax_run(a, &ro, NULL), WR_EMAXITER);
        omp_set_num_threads(2);
        b = wrinkly(integ[k], 64, 256);
        assert_status(wr_relax_run(b, &ro, NULL), WR_EMAXITER);
        omp_set_num_threads(saved);
        assert_same_state(a, b);
        wr_relax_destroy(a);
        wr_relax_destroy(b);
    }
}

/* Every public function rejects bad arguments with a specific message. */
static void test_rejections(void **state)
{
    (void)state;
    wr_params p = small_params();
    wr_relax_options o = small_options(16, 16);
    wr_relax *rx = NULL;
    assert_status(wr_relax_create(NULL, &o, &rx), WR_EINVAL);
    assert_status(wr_relax_create(&p, NULL, &rx), WR_EINVAL);
    assert_status(wr_relax_create(&p, &o, NULL), WR_EINVAL);
    wr_params q = p;
    q.r_out = INFINITY;
    assert_status(wr_relax_create(&q, &o, &rx), WR_EDOMAIN);
    q = p;
    q.nu = 0.7;
    assert_status(wr_relax_create(&q, &o, &rx), WR_EINVAL);
    wr_relax_options b;
#define BAD(stmt, st)                        \
    do {                                     \
        b = o;                               \
        stmt;                                \
        assert_status(wr_relax_create(&p, &b, &rx), st); \
        assert_null(rx);                     \
    } while (0)
    BAD(b.nr = 7, WR_EINVAL);
    BAD(b.ntheta = 3, WR_EINVAL);
    BAD(b.nr = 100000; b.ntheta = 100000, WR_ENOMEM);
    BAD(b.r_fine = 0.5, WR_EINVAL);
    BAD(b.r_fine = 4.0, WR_EINVAL);
    BAD(b.fine_fraction = 0.0, WR_EINVAL);
    BAD(b.fine_fraction = 1.5, WR_EINVAL);
    BAD(b.init = (wr_relax_init)5, WR_EINVAL);
    BAD(b.integrator = (wr_relax_integrator)5, WR_EINVAL);
    BAD(b.zeta_noise = -1.0, WR_EINVAL);
    BAD(b.zeta_noise = NAN, WR_EINVAL);
    BAD(b.dt_init = -1.0, WR_EINVAL);
    BAD(b.dt_init = NAN, WR_EINVAL);
    BAD(b.dt_init = 0.1; b.dt_max = 0.01, WR_EINVAL);
    BAD(b.dt_max = -0.5, WR_EINVAL);
    BAD(b.precond = (wr_relax_precond)5, WR_EINVAL);
    BAD(b.precond_every = 0, WR_EINVAL);
    BAD(b.damping = -1.0, WR_EINVAL);
    BAD(b.mass_scale[2] = 0.0, WR_EINVAL);
#undef BAD
    assert_ok(wr_relax_create(&p, &o, &rx));
    wr_relax_run_options ro, rb;
    assert_ok(wr_relax_run_options_default(&ro));
#define BADRUN(stmt)                                              \
    do {                                                          \
        rb = ro;                                                  \
        stmt;                                                     \
        assert_status(wr_relax_run(rx, &rb, NULL), WR_EINVAL);   \
    } while (0)
    BADRUN(rb.ftol = NAN);
    BADRUN(rb.etol = -1.0);
    BADRUN(rb.max_seconds = -1.0);
    BADRUN(rb.etol_window = 0);
    BADRUN(rb.etol_window = 1001);
    BADRUN(rb.history_every = 0);
    BADRUN(rb.checkpoint_every = 5);
#undef BADRUN
    assert_status(wr_relax_run(NULL, &ro, NULL), WR_EINVAL);
    assert_status(wr_relax_run(rx, NULL, NULL), WR_EINVAL);
    double buf[16 * 16 * 3] = {0};
    wr_relax_energy e;
    assert_status(wr_relax_energy_eval(rx, NULL, buf, buf, &e, NULL, NULL, NULL),
                  WR_EINVAL);
    assert_status(wr_relax_energy_eval(rx, buf, buf, buf, NULL, NULL, NULL, NULL),
                  WR_EINVAL);
    buf[5] = NAN;
    assert_status(wr_relax_set_state(rx, buf, buf + 256, buf + 512), WR_EINVAL);
    assert_status(wr_relax_set_state(rx, buf, NULL, buf + 512), WR_EINVAL);
    double Lm;
    assert_status(wr_relax_measure(rx, 1.5, &Lm, NULL, NULL, NULL), WR_EINVAL);
    assert_status(wr_relax_measure(NULL, 0.2, &Lm, NULL, NULL, NULL), WR_EINVAL);
    size_t nr, nt;
    assert_status(wr_relax_shape(rx, NULL, &nt), WR_EINVAL);
    assert_status(wr_relax_shape(NULL, &nr, &nt), WR_EINVAL);
    assert_status(wr_relax_radii(rx, NULL), WR_EINVAL);
    assert_status(wr_relax_params(NULL, NULL, NULL), WR_EINVAL);
    assert_status(wr_relax_get_state(NULL, buf, NULL, NULL), WR_EINVAL);
    assert_status(wr_relax_stresses(rx, buf, NULL, buf), WR_EINVAL);
    assert_status(wr_relax_history(rx, NULL, NULL, 0), WR_EINVAL);
    size_t nh;
    assert_ok(wr_relax_history(rx, &nh, NULL, 0));
    assert_status(wr_relax_history_write_csv(rx, NULL), WR_EINVAL);
    assert_status(wr_relax_write_vts(NULL, "x.vts"), WR_EINVAL);
    assert_status(wr_relax_write_vts(rx, "build/tests/no/such/dir/x.vts"), WR_EIO);
    assert_status(wr_relax_checkpoint_write(rx, NULL), WR_EINVAL);
    assert_status(wr_relax_options_default(NULL), WR_EINVAL);
    assert_status(wr_relax_run_options_default(NULL), WR_EINVAL);
    double r[16];
    assert_status(wr_relax_radii_default(1.0, 1.0, 0.5, 16, r), WR_EINVAL);
    assert_status(wr_relax_radii_default(3.0, 4.0, 0.5, 16, r), WR_EINVAL);
    assert_status(wr_relax_radii_default(3.0, 2.0, 0.0, 16, r), WR_EINVAL);
    assert_status(wr_relax_radii_default(3.0, 2.0, 0.5, 2, r), WR_EINVAL);
    assert_status(wr_relax_radii_default(3.0, 2.0, 0.5, 16, NULL), WR_EINVAL);
    assert_status(wr_relax_radii_default(INFINITY, 2.0, 0.5, 16, r), WR_EINVAL);
    /* A valid stretched grid: continuous spacing, ends exact. */
    assert_ok(wr_relax_radii_default(12.0, 4.0, 0.75, 16, r));
    assert_close(r[0], 1.0, 0, 0);
    assert_close(r[15], 12.0, 0, 0);
    /* round(0.75 * 15) = 11 uniform cells over [1, 4], then a constant
     * ratio q > 1 continuing the spacing 3/11. */
    assert_close(r[11], 4.0, 1e-14, 0);
    assert_close(r[11] - r[10], 3.0 / 11.0, 1e-12, 0);
    double q1 = (r[12] - r[11]) / (3.0 / 11.0), q2 = (r[14] - r[13]) / (r[13] - r[12]);
    assert_true(q1 > 1.0);
    assert_close(q2, q1, 1e-9, 0);
    wr_relax_destroy(rx);
    wr_relax_destroy(NULL);
}

/* Done-when 4, reduced: the defect-free case tau = 4, Bo = 1, eps = 1e-4,
 * R_out = 8 (Y = 1e3, nu = 0.3) on the CLI's automatic grid 106 x 96
 * relaxes to a wrinkle pattern with constant m (+-1) over the middle of
 * the wrinkled zone, L_measured within 10% of the TFT L, and an energy
 * between the exact TFT (U_dom) and Lamé energies of the annulus. */
static void test_wrinkles_reduced(void **state)
{
    (void)state;
    wr_params p;
    wr_params_default(&p);
    p.tau = 4.0;
    p.bo = 1.0;
    p.eps = 1e-4;
    p.stretch = 1e3;
    p.r_out = 8.0;
    p.nu = 0.3;
    wr_relax_options o = small_options(106, 96);
    wr_relax *rx;
    assert_ok(wr_relax_create(&p, &o, &rx));
    wr_relax_run_options ro;
    assert_ok(wr_relax_run_options_default(&ro));
    ro.max_steps = 30000;
    wr_relax_result res;
    assert_ok(wr_relax_run(rx, &ro, &res));
    double L, Lm, zmax, r[106], amp[106], m[106];
    wr_tft_energies te;
    assert_ok(wr_tft_extent(&p, &L));
    assert_ok(wr_tft_energies_eval(&p, &te));
    assert_ok(wr_relax_measure(rx, 0.0, &Lm, &zmax, amp, m));
    assert_ok(wr_relax_radii(rx, r));
    double mlo = 1e9, mhi = 0.0;
    for (size_t i = 0; i < 106; i++)
        if (r[i] >= 1.0 + 0.25 * (L - 1.0) && r[i] <= 1.0 + 0.75 * (L - 1.0)) {
            mlo = fmin(mlo, m[i]);
            mhi = fmax(mhi, m[i]);
        }
    printf("defect-free reduced: %llu steps, %.1f s, stop %d, E = %.8g "
           "(U_dom_exact %.8g, U_lame_exact %.8g), L_measured %.4f (TFT %.4f), "
           "m in [%g, %g], zeta_max %.3g\n", (unsigned long long)res.steps,
           res.seconds, (int)res.stop, res.energy.total, te.u_dom_exact,
           te.u_lame_exact, Lm, L, mlo, mhi, zmax);
    assert_true(mhi - mlo <= 2.0);
    assert_true(mlo >= 10.0 && mhi <= 22.0); /* between m_bar(1) and m_bar(L) */
    assert_close(Lm, L, 0.10, 0);
    assert_true(res.energy.total < te.u_lame_exact);
    assert_true(res.energy.total > te.u_dom_exact);
    wr_relax_destroy(rx);
}

/* The stopping rule.  Default (require_both, etol 1e-6 over 1000 steps):
 * a small wrinkling case whose force falls below ftol after a few hundred
 * steps runs on until the energy criterion holds too (never before the
 * window is full) and names both; `either` stops at the force; etol = 0
 * leaves the force alone; ftol = 0 with `either` stops on the energy; and
 * with both a step budget below the window cannot converge. */
static void test_stopping_rule(void **state)
{
    (void)state;
    wr_relax_run_options def;
    assert_ok(wr_relax_run_options_default(&def));
    assert_int_equal(def.require_both, 1);
    assert_close(def.etol, 1e-6, 0, 0);
    assert_int_equal(def.etol_window, 1000);
    assert_close(def.ftol, 1e-4, 0, 0);
    wr_relax_result both, either, eoff, energy, short_run;
    wr_relax *rx = wrinkly(WR_RELAX_AUTO, 24, 32);
    assert_ok(wr_relax_run(rx, &def, &both));
    wr_relax_destroy(rx);
    wr_relax_run_options ro = def;
    ro.require_both = 0;
    rx = wrinkly(WR_RELAX_AUTO, 24, 32);
    assert_ok(wr_relax_run(rx, &ro, &either));
    wr_relax_destroy(rx);
    ro = def;
    ro.etol = 0.0;
    rx = wrinkly(WR_RELAX_AUTO, 24, 32);
    assert_ok(wr_relax_run(rx, &ro, &eoff));
    wr_relax_destroy(rx);
    ro = def;
    ro.require_both = 0;
    ro.ftol = 0.0;
    rx = wrinkly(WR_RELAX_AUTO, 24, 32);
    assert_ok(wr_relax_run(rx, &ro, &energy));
    wr_relax_destroy(rx);
    ro = def;
    ro.max_steps = 900;
    rx = wrinkly(WR_RELAX_AUTO, 24, 32);
    assert_status(wr_relax_run(rx, &ro, &short_run), WR_EMAXITER);
    assert_non_null(strstr(wr_last_error(), "both needed"));
    wr_relax_destroy(rx);
    printf("stopping rule: both %llu steps (%s, force_inf %.3g, dE/E %.3g), "
           "either %llu (%s, dE/E %g), etol 0 %llu (%s), energy only %llu "
           "(%s), both within 900 steps: %s at force_inf %.3g\n",
           (unsigned long long)both.steps, wr_relax_stop_name(both.stop),
           both.force_inf, both.energy_change,
           (unsigned long long)either.steps, wr_relax_stop_name(either.stop),
           either.energy_change, (unsigned long long)eoff.steps,
           wr_relax_stop_name(eoff.stop), (unsigned long long)energy.steps,
           wr_relax_stop_name(energy.stop), wr_relax_stop_name(short_run.stop),
           short_run.force_inf);
    /* either: the force criterion is met first, inside the window */
    assert_int_equal(either.stop, WR_RELAX_STOP_FORCE);
    assert_true(either.steps < def.etol_window);
    assert_true(either.force_inf <= def.ftol);
    assert_true(isinf(either.energy_change));
    /* both: it keeps running past that and stops with both holding */
    assert_int_equal(both.stop, WR_RELAX_STOP_BOTH);
    assert_true(wr_relax_stop_converged(both.stop));
    assert_true(both.steps >= def.etol_window);
    assert_true(both.steps > either.steps);
    assert_true(both.force_inf <= def.ftol);
    assert_true(both.energy_change <= def.etol);
    assert_true(both.energy.total <= either.energy.total);
    /* etol = 0: no energy criterion, the same stop as either */
    assert_int_equal(eoff.stop, WR_RELAX_STOP_FORCE);
    assert_int_equal(eoff.steps, either.steps);
    /* ftol = 0, either: the energy criterion alone */
    assert_int_equal(energy.stop, WR_RELAX_STOP_ENERGY);
    assert_true(energy.steps >= def.etol_window);
    assert_true(energy.energy_change <= def.etol);
    /* both, 900 steps: the force held, the energy window was never full */
    assert_int_equal(short_run.stop, WR_RELAX_STOP_STEPS);
    assert_false(wr_relax_stop_converged(short_run.stop));
    assert_int_equal(short_run.steps, 900);
    assert_true(short_run.force_inf <= def.ftol);
    assert_true(isinf(short_run.energy_change));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gradient),
        cmocka_unit_test(test_zero_modes),
        cmocka_unit_test(test_lame),
        cmocka_unit_test(test_checkpoint_resume),
        cmocka_unit_test(test_checkpoint_reject),
        cmocka_unit_test(test_threads),
        cmocka_unit_test(test_rejections),
        cmocka_unit_test(test_stopping_rule),
        cmocka_unit_test(test_wrinkles_reduced),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
