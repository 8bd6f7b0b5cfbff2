/* Tests of the options tables (include/wrinkle/options.h, src/core/
 * options.c, the tables of gl_minimize.c and relax_options.c): every
 * entry's default is what _default() gives and what the docs said before
 * the tables (pinned here), every bound refuses the values just outside it
 * with a message naming the option and the bound and takes the bound
 * itself, unknown names are refused with a suggestion, values round-trip
 * by name as text and as numbers (integers exactly to 2^64 - 1), and
 * wr_struct_size knows every struct of the public headers at its sizeof. */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

typedef struct pinned {
    const char *name;
    double value;
} pinned;

/* Every entry: _default()'s value is the table's, within bounds; the
 * values documented before the table are the table's. */
static void check_defaults(const wr_option_table *t, const void *d,
                           const pinned *pin, size_t npin)
{
    assert_ok(wr_option_check(t, d));
    for (size_t k = 0; k < wr_option_count(t); k++) {
        const wr_option_info *e = wr_option_at(t, k);
        assert_non_null(e->doc);
        assert_true(e->count >= 1);
        for (size_t j = 0; j < e->count; j++) {
            char name[80];
            double v;
            snprintf(name, sizeof name, e->count > 1 ? "%s[%zu]" : "%s",
                     e->name, j);
            assert_ok(wr_option_get_number(t, d, name, &v));
            assert_true(v == e->def);
        }
    }
    assert_null(wr_option_at(t, wr_option_count(t)));
    for (size_t k = 0; k < npin; k++) {
        const wr_option_info *e = NULL;
        assert_ok(wr_option_find(t, pin[k].name, &e));
        if (e->def != pin[k].value)
            fail_msg("%s: default %g, documented %g", pin[k].name, e->def,
                     pin[k].value);
    }
}

/* Refused with a message naming the option and the bound text; the
 * struct unchanged. */
static void refuse(const wr_option_table *t, void *o, const char *name,
                   const char *value, const char *bound)
{
    size_t n = wr_option_table_size(t);
    unsigned char *before = malloc(n);
    assert_non_null(before);
    memcpy(before, o, n);
    assert_status(wr_option_set(t, o, name, value), WR_EINVAL);
    const char *msg = wr_last_error();
    if (!strstr(msg, name) || !strstr(msg, bound))
        fail_msg("%s = %s: message '%s' lacks '%s'", name, value, msg, bound);
    assert_memory_equal(before, o, n);
    free(before);
}

/* Values just outside each finite bound are refused, the bound itself
 * (closed) is taken; an enum refuses the value past its last name. */
static void check_bounds(const wr_option_table *t, const void *d)
{
    size_t n = wr_option_table_size(t);
    void *o = malloc(n);
    assert_non_null(o);
    for (size_t k = 0; k < wr_option_count(t); k++) {
        const wr_option_info *e = wr_option_at(t, k);
        int isint = e->type != WR_OPTION_DOUBLE;
        char v[64], bound[64];
        memcpy(o, d, n);
        if (e->type == WR_OPTION_ENUM) {
            int m = 0;
            while (e->value_name(m))
                m++;
            snprintf(v, sizeof v, "%d", m);
            refuse(t, o, e->name, v, "one of");
            refuse(t, o, e->name, "no-such-name", e->value_name(0));
            assert_ok(wr_option_set(t, o, e->name, e->value_name(m - 1)));
            continue;
        }
        for (int side = 0; side < 2; side++) {
            double b = side ? e->max : e->min;
            int open = (e->flags & (side ? WR_OPTION_MAX_OPEN
                                         : WR_OPTION_MIN_OPEN)) != 0;
            if (!isfinite(b))
                continue;
            double step = isint ? 1.0 : 1e-3 * fmax(1.0, fabs(b));
            double out = open ? b : (side ? b + step : b - step);
            snprintf(bound, sizeof bound, "%.15g", b);
            snprintf(v, sizeof v, "%.17g", out);
            if (!((e->flags & WR_OPTION_ZERO) && out == 0))
                refuse(t, o, e->name, v, bound);
            if (!open) {
                snprintf(v, sizeof v, "%.17g", b);
                assert_ok(wr_option_set(t, o, e->name, v));
                assert_ok(wr_option_check(t, o));
            }
        }
        if (e->flags & WR_OPTION_ZERO) {
            assert_ok(wr_option_set(t, o, e->name, "0"));
            assert_ok(wr_option_check(t, o));
        }
        if (!isint)
            refuse(t, o, e->name, "nan", "finite");
    }
    free(o);
}

static void test_gl_min_table(void **state)
{
    (void)state;
    const wr_option_table *t = wr_gl_min_options_table();
    static const pinned pin[] = {
        {"ftol_rel", 1e-12}, {"xtol_rel", 1e-10}, {"maxeval", 20000},
        {"maxtime", 0}, {"memory", 10}, {"precond", WR_GL_PRECOND_LINEAR},
        {"precond_every", 0}, {"starts", 1}, {"start_noise", 0.1},
        {"start_seed", 1}};
    wr_gl_min_options d;
    assert_ok(wr_gl_min_options_default(&d));
    assert_string_equal(wr_option_table_name(t), "wr_gl_min_options");
    assert_int_equal(wr_option_table_size(t), sizeof d);
    assert_int_equal(wr_option_count(t), 10); /* all but monitor, user */
    assert_null(d.monitor);
    assert_null(d.user);
    check_defaults(t, &d, pin, sizeof pin / sizeof *pin);
    check_bounds(t, &d);
}

static void test_relax_table(void **state)
{
    (void)state;
    const wr_option_table *t = wr_relax_options_table();
    static const pinned pin[] = {
        {"nr", 160}, {"ntheta", 256}, {"r_fine", 0}, {"fine_fraction", 0.8},
        {"init", WR_RELAX_INIT_LAME}, {"seed", 1}, {"zeta_noise", 1e-4},
        {"integrator", WR_RELAX_AUTO}, {"dt_init", 0}, {"dt_max", 0},
        {"damping", 0.2}, {"mass_scale", 1},
        {"precond", WR_RELAX_PRECOND_LINEAR}, {"precond_every", 100},
        {"bending", WR_RELAX_BENDING_KIRCHHOFF}};
    wr_relax_options d, o;
    char buf[96];
    assert_ok(wr_relax_options_default(&d));
    assert_string_equal(wr_option_table_name(t), "wr_relax_options");
    assert_int_equal(wr_option_table_size(t), sizeof d);
    assert_int_equal(wr_option_count(t), 15); /* every field */
    check_defaults(t, &d, pin, sizeof pin / sizeof *pin);
    check_bounds(t, &d);
    /* an array: all elements, one, or one value for all */
    o = d;
    assert_ok(wr_relax_options_set(&o, "mass_scale", "1,2,3.5"));
    assert_true(o.mass_scale[0] == 1 && o.mass_scale[1] == 2 &&
                o.mass_scale[2] == 3.5);
    assert_ok(wr_option_get(t, &o, "mass_scale", buf, sizeof buf));
    assert_string_equal(buf, "1,2,3.5");
    assert_ok(wr_relax_options_set(&o, "mass_scale[1]", "4"));
    assert_true(o.mass_scale[1] == 4 && o.mass_scale[2] == 3.5);
    assert_ok(wr_option_get(t, &o, "mass_scale[2]", buf, sizeof buf));
    assert_string_equal(buf, "3.5");
    assert_ok(wr_relax_options_set(&o, "mass_scale", "0.5"));
    assert_true(o.mass_scale[0] == 0.5 && o.mass_scale[2] == 0.5);
    assert_status(wr_relax_options_set(&o, "mass_scale", "1,2"), WR_EINVAL);
    assert_status(wr_relax_options_set(&o, "mass_scale", "1,0,1"), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "mass_scale[1] = 0 must be finite "
                                            "and > 0"));
    assert_true(o.mass_scale[1] == 0.5);
    assert_status(wr_relax_options_set(&o, "mass_scale[3]", "1"), WR_EINVAL);
    /* the alias, the 0 of the automatic grid, uint64_t to its maximum */
    assert_ok(wr_relax_options_set(&o, "noise", "0"));
    assert_true(o.zeta_noise == 0);
    assert_ok(wr_relax_options_set(&o, "nr", "0"));
    assert_int_equal(o.nr, 0);
    assert_status(wr_relax_options_set(&o, "nr", "7"), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "nr = 7 must be 0 or in [8, "
                                            "1000000]"));
    assert_ok(wr_relax_options_set(&o, "seed", "18446744073709551615"));
    assert_true(o.seed == UINT64_MAX);
    assert_ok(wr_relax_options_set(&o, "integrator", "Damped"));
    assert_int_equal(o.integrator, WR_RELAX_DAMPED);
    assert_status(wr_relax_options_set(&o, "precond_every", "0"), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "precond_every = 0 must be >= 1"));
    assert_status(wr_relax_options_set(&o, "precond_evry", "5"), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "did you mean precond_every?"));
    /* the create refuses the automatic grid and what crosses fields */
    wr_params p;
    wr_relax *rx = NULL;
    assert_ok(wr_params_default(&p));
    p.tau = 4;
    p.bo = 1;
    p.eps = 1e-4;
    p.r_out = 8;
    o = d;
    o.nr = 0;
    assert_status(wr_relax_create(&p, &o, &rx), WR_EINVAL);
    assert_null(rx);
    o = d;
    o.r_fine = 9;
    assert_status(wr_relax_create(&p, &o, &rx), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "r_out = 8"));
}

/* A checkpoint written before the tables (by the tool of commit 3126b52:
 * `wrinkle relax --tau 4 --bond 1 --eps 1e-4 --rout 8 --stretch 1e3 --nr 8
 * --ntheta 4 --max-steps 5 --precond-every 7 --damping 0.3 --seed 5
 * --noise 0.01 --integrator fire`) loads with those options and is written
 * back byte for byte: the options block is the same layout. */
static void test_old_checkpoint(void **state)
{
    (void)state;
    static const char *in = "tests/c/data/checkpoint_v3.wrc";
    const char *out = "build/tests/options_checkpoint.wrc";
    FILE *f = fopen(in, "rb");
    if (!f)
        skip(); /* run from the source tree */
    static unsigned char a[1 << 16], b[1 << 16];
    size_t na = fread(a, 1, sizeof a, f);
    fclose(f);
    wr_relax *rx = NULL;
    wr_relax_options o;
    wr_params p;
    size_t nr, nt;
    assert_ok(wr_relax_checkpoint_read(in, &rx));
    assert_ok(wr_relax_params(rx, &p, &o));
    assert_ok(wr_relax_shape(rx, &nr, &nt));
    assert_true(nr == 8 && nt == 4 && o.nr == 8 && o.ntheta == 4);
    assert_true(o.precond_every == 7 && o.damping == 0.3 && o.seed == 5);
    assert_true(o.zeta_noise == 0.01 && o.integrator == WR_RELAX_FIRE);
    assert_true(o.precond == WR_RELAX_PRECOND_LINEAR);
    assert_true(o.bending == WR_RELAX_BENDING_KIRCHHOFF);
    assert_true(o.fine_fraction == 0.8 && o.mass_scale[2] == 1.0);
    assert_true(p.tau == 4 && p.r_out == 8 && p.stretch == 1e3);
    assert_ok(wr_relax_checkpoint_write(rx, out));
    wr_relax_destroy(rx);
    f = fopen(out, "rb");
    assert_non_null(f);
    size_t nb = fread(b, 1, sizeof b, f);
    fclose(f);
    assert_int_equal(na, nb);
    assert_memory_equal(a, b, na);
}

/* By name and alias, as text and as numbers; exact integers; refusals. */
static void test_set_get(void **state)
{
    (void)state;
    const wr_option_table *t = wr_gl_min_options_table();
    wr_gl_min_options o;
    char buf[64];
    double x;
    assert_ok(wr_gl_min_options_default(&o));
    assert_ok(wr_gl_min_options_set(&o, "precond_every", "15"));
    assert_int_equal(o.precond_every, 15);
    assert_ok(wr_gl_min_options_set(&o, "max_evals", "77")); /* alias */
    assert_int_equal(o.maxeval, 77);
    assert_ok(wr_gl_min_options_set(&o, "precond", "NONE"));
    assert_int_equal(o.precond, WR_GL_PRECOND_NONE);
    assert_ok(wr_option_get(t, &o, "precond", buf, sizeof buf));
    assert_string_equal(buf, "none");
    assert_ok(wr_gl_min_options_set(&o, "precond", "1")); /* by value */
    assert_int_equal(o.precond, WR_GL_PRECOND_LINEAR);
    assert_ok(wr_gl_min_options_set(&o, "start_noise", "0.1"));
    assert_true(o.start_noise == 0.1);
    assert_ok(wr_option_get(t, &o, "start_noise", buf, sizeof buf));
    assert_string_equal(buf, "0.10000000000000001"); /* %.17g */
    assert_true(strtod(buf, NULL) == 0.1);
    /* unsigned long: exact to its maximum; negative and fractional refused */
    assert_ok(wr_gl_min_options_set(&o, "start_seed", "18446744073709551615"));
    assert_true(o.start_seed == 18446744073709551615ul);
    assert_ok(wr_option_get(t, &o, "start_seed", buf, sizeof buf));
    assert_string_equal(buf, "18446744073709551615");
    assert_status(wr_gl_min_options_set(&o, "start_seed", "18446744073709551616"),
                  WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "18446744073709551615"));
    assert_status(wr_gl_min_options_set(&o, "start_seed", "-1"), WR_EINVAL);
    assert_status(wr_gl_min_options_set(&o, "starts", "2.5"), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "not an integer"));
    assert_status(wr_gl_min_options_set(&o, "starts", " 2"), WR_EINVAL);
    assert_status(wr_gl_min_options_set(&o, "ftol_rel", "1e-3x"), WR_EINVAL);
    assert_status(wr_gl_min_options_set(&o, "ftol_rel", "1e999"), WR_EINVAL);
    assert_status(wr_gl_min_options_set(&o, "ftol_rel", ""), WR_EINVAL);
    assert_status(wr_gl_min_options_set(&o, "starts", "1,2"), WR_EINVAL);
    assert_status(wr_gl_min_options_set(&o, "starts[0]", "1"), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "not an array"));
    /* numbers */
    assert_ok(wr_option_set_number(t, &o, "memory", 7));
    assert_int_equal(o.memory, 7);
    assert_ok(wr_option_get_number(t, &o, "memory", &x));
    assert_true(x == 7);
    assert_status(wr_option_set_number(t, &o, "memory", 7.5), WR_EINVAL);
    assert_status(wr_option_set_number(t, &o, "memory", 1001), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "memory = 1001 must be in [0, 1000]"));
    assert_status(wr_option_set_number(t, &o, "ftol_rel", INFINITY), WR_EINVAL);
    assert_int_equal(o.memory, 7);
    /* a buffer too small is refused, and so are NULL arguments */
    assert_status(wr_option_get(t, &o, "start_seed", buf, 5), WR_EINVAL);
    assert_status(wr_gl_min_options_set(NULL, "starts", "1"), WR_EINVAL);
    assert_status(wr_gl_min_options_set(&o, NULL, "1"), WR_EINVAL);
    assert_status(wr_gl_min_options_set(&o, "starts", NULL), WR_EINVAL);
    assert_status(wr_option_set(NULL, &o, "starts", "1"), WR_EINVAL);
    assert_null(wr_option_at(NULL, 0));
    assert_int_equal(wr_option_count(NULL), 0);
    /* wr_option_check sees a field written directly */
    o.precond_every = -1;
    assert_status(wr_option_check(t, &o), WR_EINVAL);
    assert_non_null(strstr(wr_last_error(), "precond_every = -1 must be in "
                                            "[0, 2000000000]"));
}

static void test_unknown_names(void **state)
{
    (void)state;
    const wr_option_table *t = wr_gl_min_options_table();
    const wr_option_info *e = NULL;
    assert_status(wr_option_find(t, "precond_evry", &e), WR_EINVAL);
    assert_null(e);
    assert_non_null(strstr(wr_last_error(), "unknown option 'precond_evry' of "
                                            "wr_gl_min_options; did you mean "
                                            "precond_every?"));
    assert_status(wr_option_find(t, "xyzzy", &e), WR_EINVAL);
    assert_null(strstr(wr_last_error(), "did you mean"));
    assert_status(wr_option_find(t, "monitor", &e), WR_EINVAL);
    assert_ok(wr_option_find(t, "lbfgs_pairs", &e));
    assert_string_equal(e->name, "memory");
    assert_int_equal(wr_name_distance("precond_evry", "precond_every"), 1);
    assert_int_equal(wr_name_distance("ab", "ba"), 1);
    assert_int_equal(wr_name_distance("", "abc"), 3);
}

/* Every "typedef struct X {...} wr_y;" of the public headers is known to
 * wr_struct_size (the sizes of a few pinned to sizeof). */
static void test_struct_sizes(void **state)
{
    (void)state;
    DIR *dp = opendir("include/wrinkle");
    size_t seen = 0;
    if (!dp)
        skip(); /* run from the source tree */
    struct dirent *de;
    while ((de = readdir(dp)) != NULL) {
        char path[512], *text;
        size_t n = strlen(de->d_name);
        if (n < 3 || strcmp(de->d_name + n - 2, ".h") != 0)
            continue;
        snprintf(path, sizeof path, "include/wrinkle/%s", de->d_name);
        FILE *f = fopen(path, "r");
        assert_non_null(f);
        text = calloc(1, 1 << 20);
        assert_non_null(text);
        size_t got = fread(text, 1, (1 << 20) - 1, f);
        fclose(f);
        text[got] = '\0';
        for (char *p = strstr(text, "typedef struct "); p;
             p = strstr(p + 1, "typedef struct ")) {
            char *open = strchr(p, '{'), *semi = strchr(p, ';');
            if (!open || (semi && semi < open))
                continue; /* an opaque type */
            int depth = 0;
            char *q = open;
            for (; *q; q++)
                if (*q == '{')
                    depth++;
                else if (*q == '}' && --depth == 0)
                    break;
            char name[128];
            if (sscanf(q, "} %127[a-z0-9_];", name) == 1) {
                if (wr_struct_size(name) == 0)
                    fail_msg("wr_struct_size does not know %s (%s)", name,
                             path);
                seen++;
            }
        }
        free(text);
    }
    closedir(dp);
    assert_true(seen >= 39);
    assert_int_equal(wr_struct_size("wr_params"), sizeof(wr_params));
    assert_int_equal(wr_struct_size("wr_gl_min_options"),
                     sizeof(wr_gl_min_options));
    assert_int_equal(wr_struct_size("wr_relax_run_options"),
                     sizeof(wr_relax_run_options));
    assert_int_equal(wr_struct_size("wr_no_such"), 0);
    assert_int_equal(wr_struct_size(NULL), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gl_min_table),
        cmocka_unit_test(test_relax_table),
        cmocka_unit_test(test_old_checkpoint),
        cmocka_unit_test(test_set_get),
        cmocka_unit_test(test_unknown_names),
        cmocka_unit_test(test_struct_sizes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
