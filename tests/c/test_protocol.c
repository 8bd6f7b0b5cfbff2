/* Tests of the relaxation protocols (include/wrinkle/protocol.h): specs and
 * their errors, every protocol on a small case, ramp:1 = seed bit for bit,
 * multistart keeps the lowest of its seeds, resume mid-protocol is
 * bit-identical to an uninterrupted run.  The tau 5, Bo 20 comparison with
 * the imposed m = 34 state is `make check-slow` (studies/protocol_states.py --check lowest). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <zlib.h>

#include "testutil.h"

static wr_params small_params(void)
{
    wr_params p;
    wr_params_default(&p);
    p.tau = 6.0;
    p.bo = 30.0;
    p.eps = 3e-5;
    p.stretch = 1e3;
    p.r_out = 12.0;
    p.nu = 0.3;
    return p;
}

static wr_relax_options small_options(void)
{
    wr_relax_options o;
    wr_relax_options_default(&o);
    o.nr = 24;
    o.ntheta = 64;
    return o;
}

static wr_relax_run_options run_options(void)
{
    wr_relax_run_options ro;
    wr_relax_run_options_default(&ro);
    ro.max_steps = 20000;
    return ro;
}

static void state_of(const wr_relax *rx, double **x, size_t *n)
{
    size_t nr, nt;
    assert_int_equal(wr_relax_shape(rx, &nr, &nt), WR_OK);
    *n = 3 * nr * nt;
    *x = malloc(*n * sizeof **x);
    assert_non_null(*x);
    assert_int_equal(wr_relax_get_state(rx, *x, *x + nr * nt,
                                        *x + 2 * nr * nt), WR_OK);
}

static void run_spec(const char *spec, wr_protocol **out, wr_relax_result *res)
{
    wr_params p = small_params();
    wr_relax_options o = small_options();
    wr_relax_run_options ro = run_options();
    wr_protocol_options po;
    assert_int_equal(wr_protocol_parse(spec, &po), WR_OK);
    assert_int_equal(wr_protocol_create(&p, &o, &po, out), WR_OK);
    assert_int_equal(wr_protocol_run(*out, &ro, res), WR_OK);
}

static void test_specs(void **state)
{
    (void)state;
    wr_protocol_options po;
    char buf[160];
    assert_int_equal(wr_protocol_parse("seed", &po), WR_OK);
    assert_int_equal(po.kind, WR_PROTOCOL_SEED);
    assert_int_equal(wr_protocol_parse("ramp:6", &po), WR_OK);
    assert_int_equal(po.steps, 6);
    assert_int_equal(wr_protocol_parse("ramp:steps=3,start=0.5", &po), WR_OK);
    assert_int_equal(po.steps, 3);
    assert_true(po.start == 0.5);
    assert_int_equal(wr_protocol_format(&po, buf, sizeof buf), WR_OK);
    assert_string_equal(buf, "ramp:steps=3,start=0.5");
    assert_int_equal(wr_protocol_parse("lowest", &po), WR_OK);
    assert_int_equal(po.steps, 4);
    assert_int_equal(po.kicks, 2);
    assert_int_equal(po.seeded, 1);
    assert_int_equal(wr_protocol_format(&po, buf, sizeof buf), WR_OK);
    assert_string_equal(buf, "lowest:steps=4,kicks=2,start=0.25,amp=0.5,"
                             "decay=0.5,seeded=1");
    assert_int_equal(wr_protocol_parse("lowest:seeded=0", &po), WR_OK);
    assert_int_equal(po.seeded, 0);
    assert_int_equal(wr_protocol_parse("anneal:kicks=2,amp=0.3", &po), WR_OK);
    assert_int_equal(po.kicks, 2);
    /* the canonical spec prints each number with the fewest digits that
     * read back exactly (0.3, not 0.29999999999999999), so that a sweep's
     * protocol column holds it; 0.1 + 0.2 needs all 17 */
    assert_int_equal(wr_protocol_format(&po, buf, sizeof buf), WR_OK);
    assert_string_equal(buf, "anneal:kicks=2,amp=0.3,decay=0.5");
    po.amp = 0.1 + 0.2;
    assert_int_equal(wr_protocol_format(&po, buf, sizeof buf), WR_OK);
    assert_string_equal(buf, "anneal:kicks=2,amp=0.30000000000000004,decay=0.5");
    wr_protocol_options back;
    assert_int_equal(wr_protocol_parse(buf, &back), WR_OK);
    assert_true(back.amp == 0.1 + 0.2 && back.decay == 0.5);
    assert_int_equal(wr_protocol_parse("lowest:start=0.3,amp=0.3,decay=0.3",
                                       &po), WR_OK);
    assert_int_equal(wr_protocol_format(&po, buf, sizeof buf), WR_OK);
    assert_string_equal(buf, "lowest:steps=4,kicks=2,start=0.3,amp=0.3,"
                             "decay=0.3,seeded=1");
    po.start = 100.0; /* the largest values: not 1e+02 */
    po.amp = 10.0;
    po.decay = 1e-5;
    assert_int_equal(wr_protocol_format(&po, buf, sizeof buf), WR_OK);
    assert_string_equal(buf, "lowest:steps=4,kicks=2,start=100,amp=10,"
                             "decay=1e-05,seeded=1");
    assert_int_equal(wr_protocol_parse(buf, &back), WR_OK);
    assert_true(back.start == 100.0 && back.amp == 10.0 && back.decay == 1e-5);
    assert_int_equal(wr_protocol_parse("multistart:5", &po), WR_OK);
    assert_int_equal(po.starts, 5);
    const char *bad[][2] = {
        {"sed", "unknown protocol 'sed'"},
        {"ramp:0", "steps = 0 must be in 1..64"},
        {"ramp:x", "is not a number"},
        {"ramp:steps=2.5", "must be an integer"},
        {"anneal:temp=1", "has no parameter 'temp'"},
        {"anneal:decay=2", "decay = 2 must be in (0, 1]"},
        {"lowest:seeded=2", "seeded = 2 must be 0 or 1"},
        {"lowest:seeded=0.5", "must be an integer"},
        {"anneal:seeded=1", "has no parameter 'seeded'"},
        {"seed:3", "takes no parameters"},
        {"multistart:", "empty parameters"},
        {"multistart:starts=2,", "empty parameter"},
    };
    for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
        assert_int_equal(wr_protocol_parse(bad[k][0], &po), WR_EINVAL);
        if (!strstr(wr_last_error(), bad[k][1]))
            fail_msg("'%s': message '%s' lacks '%s'", bad[k][0],
                     wr_last_error(), bad[k][1]);
    }
    for (int k = 0; k < WR_PROTOCOL_COUNT; k++) {
        assert_non_null(wr_protocol_name(k));
        assert_non_null(wr_protocol_doc(k));
    }
    assert_null(wr_protocol_name(WR_PROTOCOL_COUNT));
    /* a ramp needs a target above its start */
    wr_params p = small_params();
    wr_relax_options o = small_options();
    wr_protocol *pr = NULL;
    p.tau = 2.1;
    assert_int_equal(wr_protocol_parse("ramp:3", &po), WR_OK);
    assert_int_equal(wr_protocol_create(&p, &o, &po, &pr), WR_EDOMAIN);
    assert_null(pr);
    po.steps = 0;
    p = small_params();
    assert_int_equal(wr_protocol_create(&p, &o, &po, &pr), WR_EINVAL);
}

/* seed and ramp:1 equal wr_relax_create + wr_relax_run, bit for bit. */
static void test_seed_and_ramp1(void **state)
{
    (void)state;
    wr_params p = small_params();
    wr_relax_options o = small_options();
    wr_relax_run_options ro = run_options();
    wr_relax *rx = NULL;
    wr_relax_result ref;
    assert_int_equal(wr_relax_create(&p, &o, &rx), WR_OK);
    assert_int_equal(wr_relax_run(rx, &ro, &ref), WR_OK);
    double *x0;
    size_t n;
    state_of(rx, &x0, &n);
    const char *specs[] = {"seed", "ramp:1"};
    for (int k = 0; k < 2; k++) {
        wr_protocol *pr;
        wr_relax_result res;
        run_spec(specs[k], &pr, &res);
        double *x;
        size_t m;
        state_of(wr_protocol_relaxer(pr), &x, &m);
        assert_int_equal(m, n);
        assert_memory_equal(x, x0, n * sizeof *x);
        assert_true(res.energy.total == ref.energy.total);
        assert_int_equal(res.steps, ref.steps);
        size_t planned, done;
        wr_protocol_progress(pr, &planned, &done);
        assert_int_equal(planned, 1);
        assert_int_equal(done, 1);
        free(x);
        wr_protocol_destroy(pr);
    }
    free(x0);
    wr_relax_destroy(rx);
}

/* Every protocol converges; the kept energy is the lowest converged stage
 * at the target; multistart's stages are the seeded runs. */
static void test_protocols(void **state)
{
    (void)state;
    const char *specs[] = {"ramp:3", "anneal:2", "multistart:3",
                           "lowest:steps=2,kicks=1"};
    for (size_t k = 0; k < 4; k++) {
        wr_protocol *pr;
        wr_relax_result res;
        run_spec(specs[k], &pr, &res);
        size_t planned, done;
        wr_protocol_progress(pr, &planned, &done);
        assert_int_equal(planned, done);
        double lo = INFINITY;
        uint64_t steps = 0;
        wr_protocol_stage st;
        for (size_t s = 0; s < done; s++) {
            assert_int_equal(wr_protocol_stage_info(pr, s, &st), WR_OK);
            assert_true(st.converged);
            steps += st.steps;
            if (st.tau == 6.0)
                lo = fmin(lo, st.energy);
        }
        assert_int_equal(wr_protocol_stage_info(pr, done, &st), WR_EINVAL);
        assert_true(res.energy.total == lo);
        assert_int_equal(res.steps, steps);
        printf("  %-12s %zu stages, %llu steps, E %.12g\n", specs[k], done,
               (unsigned long long)steps, res.energy.total);
        if (k == 0) { /* ramp: taus increase to the target */
            wr_protocol_stage a, b;
            wr_protocol_stage_info(pr, 0, &a);
            wr_protocol_stage_info(pr, 1, &b);
            assert_true(a.tau > 2.0 && a.tau < b.tau && b.tau < 6.0);
        }
        if (k == 3) { /* lowest: the seeded run, the ramp, the kick of the
                       * lower; the kept state at or below the seeded one */
            const char *names[4];
            wr_protocol_stage t[4];
            for (size_t i = 0; i < 4; i++) {
                assert_int_equal(wr_protocol_stage_info(pr, i, &t[i]), WR_OK);
                names[i] = t[i].name;
            }
            assert_int_equal(done, 4);
            assert_string_equal(names[0], "seed 1");
            assert_true(t[1].tau < 6.0 && t[2].tau == 6.0);
            assert_non_null(strstr(names[3], "kick 1"));
            assert_true(res.energy.total <= t[0].energy);
            assert_true(res.energy.total <= t[2].energy);
            wr_protocol *ps;
            wr_relax_result rs;
            run_spec("seed", &ps, &rs);
            assert_true(t[0].energy == rs.energy.total);
            wr_protocol_destroy(ps);
        }
        if (k == 2) { /* multistart stage 2 is the seed-3 run */
            wr_params p = small_params();
            wr_relax_options o = small_options();
            wr_relax_run_options ro = run_options();
            o.seed = 3;
            wr_relax *rx;
            wr_relax_result r;
            assert_int_equal(wr_relax_create(&p, &o, &rx), WR_OK);
            assert_int_equal(wr_relax_run(rx, &ro, &r), WR_OK);
            wr_protocol_stage_info(pr, 2, &st);
            assert_true(st.energy == r.energy.total);
            assert_string_equal(st.name, "seed 3");
            wr_relax_destroy(rx);
        }
        wr_protocol_destroy(pr);
    }
}

struct stopper {
    uint64_t calls, at;
};

static int stop_at(const wr_relax_info *in, void *user)
{
    (void)in;
    struct stopper *s = user;
    return ++s->calls == s->at;
}

/* Interrupt a protocol at several points, checkpoint, resume: the result
 * equals an uninterrupted run bit for bit. */
static void test_resume(void **state)
{
    (void)state;
    const char *specs[] = {"ramp:3", "lowest:steps=2,kicks=1"};
    const char *ck = "build/tests/protocol.wrc";
    for (size_t k = 0; k < 2; k++) {
        wr_protocol *ref;
        wr_relax_result rres;
        run_spec(specs[k], &ref, &rres);
        double *x0;
        size_t n;
        state_of(wr_protocol_relaxer(ref), &x0, &n);
        wr_params p = small_params();
        wr_relax_options o = small_options();
        wr_protocol_options po;
        assert_int_equal(wr_protocol_parse(specs[k], &po), WR_OK);
        wr_protocol *pr;
        assert_int_equal(wr_protocol_create(&p, &o, &po, &pr), WR_OK);
        /* stop in the first stage, then twice more later */
        uint64_t at[] = {300, 1200, 900};
        int stops = 0;
        for (int round = 0;; round++) {
            wr_relax_run_options ro = run_options();
            struct stopper sp = {0, round < 3 ? at[round] : 0};
            ro.monitor = stop_at;
            ro.user = &sp;
            wr_relax_result res;
            wr_status s = wr_protocol_run(pr, &ro, &res);
            if (s == WR_OK) {
                assert_true(res.energy.total == rres.energy.total);
                assert_int_equal(res.steps, rres.steps);
                break;
            }
            assert_int_equal(s, WR_ESTOPPED);
            stops++;
            assert_int_equal(wr_protocol_checkpoint_write(pr, ck), WR_OK);
            assert_true(wr_protocol_checkpoint_exists(ck));
            wr_protocol_destroy(pr);
            pr = NULL;
            assert_int_equal(wr_protocol_checkpoint_read(ck, &pr), WR_OK);
        }
        assert_true(stops >= 2);
        double *x;
        size_t m;
        state_of(wr_protocol_relaxer(pr), &x, &m);
        assert_int_equal(m, n);
        assert_memory_equal(x, x0, n * sizeof *x);
        size_t d1, d2;
        wr_protocol_progress(pr, NULL, &d1);
        wr_protocol_progress(ref, NULL, &d2);
        assert_int_equal(d1, d2);
        for (size_t s = 0; s < d1; s++) {
            wr_protocol_stage a, b;
            wr_protocol_stage_info(pr, s, &a);
            wr_protocol_stage_info(ref, s, &b);
            assert_true(a.energy == b.energy);
            assert_int_equal(a.steps, b.steps);
            assert_string_equal(a.name, b.name);
        }
        /* a finished protocol's checkpoint reads back done */
        assert_int_equal(wr_protocol_checkpoint_write(pr, ck), WR_OK);
        wr_protocol *fin;
        assert_int_equal(wr_protocol_checkpoint_read(ck, &fin), WR_OK);
        wr_protocol_progress(fin, NULL, &d2);
        assert_int_equal(d2, d1);
        wr_protocol_destroy(fin);
        free(x);
        free(x0);
        wr_protocol_destroy(pr);
        wr_protocol_destroy(ref);
    }
    /* a corrupted side file is refused */
    FILE *fp = fopen("build/tests/protocol.wrc.protocol", "r+");
    assert_non_null(fp);
    fseek(fp, 20, SEEK_SET);
    fputc('#', fp);
    fclose(fp);
    wr_protocol *pr = NULL;
    assert_int_equal(wr_protocol_checkpoint_read(ck, &pr), WR_EFORMAT);
    assert_non_null(strstr(wr_last_error(), "corrupted"));
    assert_null(pr);
}

/* A side file of lowest written before its seeded key existed (spec
 * without "seeded=") resumes the plan it was written with, ramp then
 * kicks: made here from a seeded=0 checkpoint by dropping the key and
 * recomputing the CRC32 line. */
static void test_old_lowest_side_file(void **state)
{
    (void)state;
    const char *spec = "lowest:steps=2,kicks=1,seeded=0";
    const char *ck = "build/tests/protocol_old.wrc";
    wr_protocol *ref;
    wr_relax_result rres;
    run_spec(spec, &ref, &rres);
    size_t nref;
    wr_protocol_progress(ref, &nref, NULL);
    assert_int_equal(nref, 3); /* no seeded stage */
    wr_params p = small_params();
    wr_relax_options o = small_options();
    wr_protocol_options po;
    assert_int_equal(wr_protocol_parse(spec, &po), WR_OK);
    wr_protocol *pr;
    assert_int_equal(wr_protocol_create(&p, &o, &po, &pr), WR_OK);
    wr_relax_run_options ro = run_options();
    struct stopper sp = {0, 1500}; /* in the ramp's second stage */
    ro.monitor = stop_at;
    ro.user = &sp;
    wr_relax_result res;
    assert_int_equal(wr_protocol_run(pr, &ro, &res), WR_ESTOPPED);
    assert_int_equal(wr_protocol_checkpoint_write(pr, ck), WR_OK);
    wr_protocol_destroy(pr);
    /* the side file as the earlier version wrote it */
    char path[256], text[1 << 16];
    snprintf(path, sizeof path, "%s.protocol", ck);
    FILE *fp = fopen(path, "r");
    assert_non_null(fp);
    size_t n = fread(text, 1, sizeof text - 1, fp);
    fclose(fp);
    text[n] = '\0';
    char *key = strstr(text, ",seeded=0"), *c = strstr(text, "crc32 ");
    assert_non_null(key);
    assert_non_null(c);
    memmove(key, key + 9, strlen(key + 9) + 1);
    c -= 9;
    uLong crc = crc32(crc32(0L, Z_NULL, 0), (const Bytef *)text,
                      (uInt)(c - text));
    snprintf(c, 32, "crc32 %08lx\n", (unsigned long)crc);
    fp = fopen(path, "w");
    assert_non_null(fp);
    fputs(text, fp);
    fclose(fp);
    assert_null(strstr(text, "seeded"));
    assert_int_equal(wr_protocol_checkpoint_read(ck, &pr), WR_OK);
    size_t planned;
    wr_protocol_progress(pr, &planned, NULL);
    assert_int_equal(planned, 3);
    ro = run_options();
    assert_int_equal(wr_protocol_run(pr, &ro, &res), WR_OK);
    assert_true(res.energy.total == rres.energy.total);
    assert_int_equal(res.steps, rres.steps);
    wr_protocol_destroy(pr);
    wr_protocol_destroy(ref);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_specs),
        cmocka_unit_test(test_seed_and_ramp1),
        cmocka_unit_test(test_protocols),
        cmocka_unit_test(test_resume),
        cmocka_unit_test(test_old_lowest_side_file),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
