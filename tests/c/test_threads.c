/* Thread safety (issue "robustness"): independent evaluations run from two
 * POSIX threads at once give results bit-identical to serial runs -- the
 * TFT functions, and two GL objects sharing one grid, evaluated and
 * minimised concurrently (gl.h/grid.h thread-safety contract).  The
 * detail message of wr_last_error() is per thread (_Thread_local in
 * src/core/status.c): a failure in one thread neither overwrites nor clears the
 * message of another. */
#include <complex.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "testutil.h"

#define NR 400

#define WR_TRY_T(call)            \
    do {                          \
        wr_status s_ = (call);    \
        if (s_ != WR_OK)          \
            return s_;            \
    } while (0)

/* One job: TFT fields, energies and scales of one parameter set. */
typedef struct job {
    wr_params p;
    double r[NR];
    double srr[NR], stt[NR], ur[NR], phi2[NR], dphi2[NR];
    double ell_par[NR], bo_a[NR];
    wr_tft_energies e;
    double lambda, eq6;
    wr_status status;
} job;

static void setup_job(job *j, double tau, double bo, double r_out)
{
    memset(j, 0, sizeof *j);
    wr_params_default(&j->p);
    j->p.tau = tau;
    j->p.bo = bo;
    j->p.r_out = r_out;
    double L;
    wr_tft_extent(&j->p, &L);
    for (int i = 0; i < NR; i++) /* radii inside the wrinkled zone */
        j->r[i] = 1.0 + (L - 1.0) * (i + 0.5) / NR;
}

static wr_status run_job(job *j)
{
    WR_TRY_T(wr_tft_eval_array(&j->p, NR, j->r, NULL, j->srr, j->stt, j->ur,
                               j->phi2, j->dphi2));
    WR_TRY_T(wr_ell_par_array(&j->p, NR, j->r, j->ell_par));
    WR_TRY_T(wr_bond_local_array(&j->p, NR, j->r, j->bo_a));
    WR_TRY_T(wr_tft_energies_eval(&j->p, &j->e));
    WR_TRY_T(wr_lambda_bar(&j->p, &j->lambda));
    WR_TRY_T(wr_tft_energy_eq6(&j->p, &j->eq6));
    return WR_OK;
}

static void *thread_main(void *arg)
{
    job *j = arg;
    for (int rep = 0; rep < 20 && j->status == WR_OK; rep++)
        j->status = run_job(j);
    return NULL;
}

static void assert_same_job(const job *a, const job *b)
{
    /* Bitwise identity: memcmp of the result arrays and structs. */
    assert_memory_equal(a->srr, b->srr, sizeof a->srr);
    assert_memory_equal(a->stt, b->stt, sizeof a->stt);
    assert_memory_equal(a->ur, b->ur, sizeof a->ur);
    assert_memory_equal(a->phi2, b->phi2, sizeof a->phi2);
    assert_memory_equal(a->dphi2, b->dphi2, sizeof a->dphi2);
    assert_memory_equal(a->ell_par, b->ell_par, sizeof a->ell_par);
    assert_memory_equal(a->bo_a, b->bo_a, sizeof a->bo_a);
    assert_memory_equal(&a->e, &b->e, sizeof a->e);
    assert_memory_equal(&a->lambda, &b->lambda, sizeof a->lambda);
    assert_memory_equal(&a->eq6, &b->eq6, sizeof a->eq6);
}

static job serial[2], threaded[2];

static void test_tft_concurrent_equals_serial(void **state)
{
    (void)state;
    setup_job(&serial[0], 6.0, 27.0, 50.0);
    setup_job(&serial[1], 9.5, 3.0, 200.0);
    threaded[0] = serial[0];
    threaded[1] = serial[1];
    assert_ok(run_job(&serial[0]));
    assert_ok(run_job(&serial[1]));
    pthread_t t[2];
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_create(&t[k], NULL, thread_main, &threaded[k]),
                         0);
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_join(t[k], NULL), 0);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(threaded[k].status, WR_OK);
        assert_same_job(&serial[k], &threaded[k]);
    }
}

/* Two GL objects sharing one grid, each evaluated and minimised (a fixed
 * number of evaluations) in its own thread, equal serial runs bitwise. */
#define GNR 24
#define GNT 64

typedef struct gl_job {
    wr_gl *gl;
    double complex psi[GNR * GNT], grad[GNR * GNT];
    wr_gl_energy e;
    wr_gl_min_result res;
    wr_status status;
} gl_job;

static wr_status run_gl_job(gl_job *j, unsigned long seed)
{
    WR_TRY_T(wr_gl_init_random(wr_gl_grid(j->gl), 2.0 * wr_gl_psi_scale(j->gl),
                               seed, 0, j->psi));
    WR_TRY_T(wr_gl_eval(j->gl, j->psi, &j->e, j->grad));
    wr_gl_min_options mo;
    WR_TRY_T(wr_gl_min_options_default(&mo));
    mo.maxeval = 150;
    wr_status s = wr_gl_minimize(j->gl, j->psi, &mo, &j->res);
    return s == WR_EMAXITER || s == WR_OK ? WR_OK : s;
}

static void *gl_thread(void *arg)
{
    gl_job *j = arg;
    j->status = run_gl_job(j, 11);
    return NULL;
}

static gl_job gser[2], gthr[2];

static void test_gl_concurrent_equals_serial(void **state)
{
    (void)state;
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = GNR;
    gp.ntheta = GNT;
    gp.r_min = 1.0;
    gp.r_max = 2.8;
    wr_grid *g;
    assert_ok(wr_grid_create(&gp, &g));
    wr_params p[2];
    wr_params_default(&p[0]);
    wr_params_default(&p[1]);
    p[0].r_out = 50;
    p[1].r_out = 80;
    p[1].tau = 7.5;
    wr_gl_options o;
    wr_gl_options_default(&o);
    wr_gl *objs[2];
    for (int k = 0; k < 2; k++) {
        o.carrier = 40 + 7 * k;
        assert_ok(wr_gl_create_lame(g, &p[k], &o, &objs[k]));
        gser[k].gl = gthr[k].gl = objs[k];
    }
    for (int k = 0; k < 2; k++)
        assert_ok(run_gl_job(&gser[k], 11));
    pthread_t t[2];
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_create(&t[k], NULL, gl_thread, &gthr[k]), 0);
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_join(t[k], NULL), 0);
    for (int k = 0; k < 2; k++) {
        assert_int_equal(gthr[k].status, WR_OK);
        assert_memory_equal(&gser[k].e, &gthr[k].e, sizeof gser[k].e);
        assert_memory_equal(gser[k].grad, gthr[k].grad, sizeof gser[k].grad);
        assert_memory_equal(gser[k].psi, gthr[k].psi, sizeof gser[k].psi);
        assert_int_equal(gser[k].res.evaluations, gthr[k].res.evaluations);
        assert_memory_equal(&gser[k].res.energy, &gthr[k].res.energy,
                            sizeof gser[k].res.energy);
    }
    /* the two objects really differ */
    assert_true(gser[0].e.total != gser[1].e.total);
    for (int k = 0; k < 2; k++)
        wr_gl_destroy(objs[k]);
    wr_grid_destroy(g);
}

/* Per-thread error messages: each thread fails with its own argument, waits
 * until the other thread has failed too, then checks its own message. */
typedef struct err_job {
    pthread_barrier_t *barrier;
    int which;
    char seen[512];
    wr_status status;
    int clear_other_ok;
} err_job;

static void *err_main(void *arg)
{
    err_job *j = arg;
    wr_params p;
    wr_params_default(&p);
    if (j->which == 0)
        p.tau = NAN;
    else
        p.eps = -1.0;
    j->status = wr_params_validate(&p);
    pthread_barrier_wait(j->barrier); /* both have failed */
    pthread_barrier_wait(j->barrier);
    snprintf(j->seen, sizeof j->seen, "%s", wr_last_error());
    pthread_barrier_wait(j->barrier);
    if (j->which == 1)
        wr_clear_error(); /* must not clear thread 0's message */
    pthread_barrier_wait(j->barrier);
    j->clear_other_ok = j->which == 1 ? wr_last_error()[0] == '\0'
                                      : strcmp(wr_last_error(), j->seen) == 0;
    return NULL;
}

static void test_error_message_per_thread(void **state)
{
    (void)state;
    pthread_barrier_t b;
    assert_int_equal(pthread_barrier_init(&b, NULL, 2), 0);
    wr_clear_error();
    err_job j[2] = {{&b, 0, "", WR_OK, 0}, {&b, 1, "", WR_OK, 0}};
    pthread_t t[2];
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_create(&t[k], NULL, err_main, &j[k]), 0);
    for (int k = 0; k < 2; k++)
        assert_int_equal(pthread_join(t[k], NULL), 0);
    pthread_barrier_destroy(&b);
    assert_int_equal(j[0].status, WR_EINVAL);
    assert_int_equal(j[1].status, WR_EINVAL);
    assert_non_null(strstr(j[0].seen, "tau"));
    assert_null(strstr(j[0].seen, "eps"));
    assert_non_null(strstr(j[1].seen, "eps"));
    assert_null(strstr(j[1].seen, "tau"));
    assert_true(j[0].clear_other_ok);
    assert_true(j[1].clear_other_ok);
    /* The main thread saw neither failure. */
    assert_string_equal(wr_last_error(), "");
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tft_concurrent_equals_serial),
        cmocka_unit_test(test_gl_concurrent_equals_serial),
        cmocka_unit_test(test_error_message_per_thread),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
