/* Tests of names.c (include/wrinkle/names.h): every enum's name table is
 * indexed by the enum's values (pinned against the constants of the
 * headers), ends with NULL, and its inverse round-trips, ignores case and
 * rejects unknown names with a message listing the choices.  The CLI and
 * Python use these tables: tests/python/test_names.py compares them with
 * `wrinkle gl/relax --help` and the binding's keyword strings. */
#include <string.h>

#include "testutil.h"

/* count_<name>(): round trip of every name of one table; the number of
 * names. */
#define ROUND_TRIP(name, type)                                                \
    static int count_##name(void)                                             \
    {                                                                         \
        int k = 0;                                                            \
        for (; wr_##name##_name((type)k); k++) {                              \
            type v = (type)(k + 1);                                           \
            assert_ok(wr_##name##_from_name(wr_##name##_name((type)k), &v));  \
            assert_int_equal((int)v, k);                                      \
        }                                                                     \
        return k;                                                             \
    }
ROUND_TRIP(status, wr_status)
ROUND_TRIP(zone, wr_zone)
ROUND_TRIP(dtype, wr_dtype)
ROUND_TRIP(gl_um_form, wr_gl_um_form)
ROUND_TRIP(gl_msq, wr_gl_msq)
ROUND_TRIP(gl_hoop, wr_gl_hoop)
ROUND_TRIP(gl_hoop_strain, wr_gl_hoop_strain)
ROUND_TRIP(gl_shear, wr_gl_shear)
ROUND_TRIP(gl_bc, wr_gl_bc)
ROUND_TRIP(gl_term, wr_gl_term)
ROUND_TRIP(gl_um_prefactor, wr_gl_um_prefactor)
ROUND_TRIP(gl_psi_prefactor, wr_gl_psi_prefactor)
ROUND_TRIP(relax_integrator, wr_relax_integrator)
ROUND_TRIP(relax_precond, wr_relax_precond)
ROUND_TRIP(relax_bending, wr_relax_bending)
ROUND_TRIP(relax_init, wr_relax_init)
ROUND_TRIP(relax_stop, wr_relax_stop)
ROUND_TRIP(light, wr_light)

static void test_tables_match_the_enums(void **state)
{
    (void)state;
    assert_int_equal(count_status(), WR_EINTERRUPT + 1);
    assert_string_equal(wr_status_name(WR_EMAXTIME), "WR_EMAXTIME");
    assert_int_equal(count_zone(), 2);
    assert_string_equal(wr_zone_name(WR_ZONE_WRINKLED), "wrinkled");
    assert_int_equal(count_dtype(), 2);
    assert_string_equal(wr_dtype_name(WR_DTYPE_COMPLEX128), "complex128");
    assert_int_equal(count_gl_um_form(), 2);
    assert_string_equal(wr_gl_um_form_name(WR_GL_UM_EXACT), "exact");
    assert_int_equal(count_gl_msq(), 2);
    assert_string_equal(wr_gl_msq_name(WR_GL_MSQ_CARRIER), "carrier");
    assert_int_equal(count_gl_hoop(), 3);
    assert_string_equal(wr_gl_hoop_name(WR_GL_HOOP_POINTWISE), "pointwise");
    assert_string_equal(wr_gl_hoop_name(WR_GL_HOOP_NONLOCAL), "nonlocal");
    assert_int_equal(count_gl_hoop_strain(), 2);
    assert_string_equal(wr_gl_hoop_strain_name(WR_GL_HOOP_EXACT), "exact");
    assert_int_equal(count_gl_shear(), 3);
    assert_string_equal(wr_gl_shear_name(WR_GL_SHEAR_SI), "si");
    assert_string_equal(wr_gl_shear_name(WR_GL_SHEAR_NONE), "none");
    assert_int_equal(count_gl_bc(), 2);
    assert_string_equal(wr_gl_bc_name(WR_GL_BC_DIRICHLET), "dirichlet");
    assert_int_equal(count_gl_term(), 3);
    assert_string_equal(wr_gl_term_name(WR_GL_TERM_NONLIN), "nonlin");
    assert_int_equal(count_gl_um_prefactor(), 2);
    assert_string_equal(wr_gl_um_prefactor_name(WR_GL_UM_PREF_SI), "si");
    assert_int_equal(count_gl_psi_prefactor(), 2);
    assert_string_equal(wr_gl_psi_prefactor_name(WR_GL_PSI_PREF_EQ16), "eq16");
    assert_int_equal(count_relax_precond(), 3);
    assert_string_equal(wr_relax_precond_name(WR_RELAX_PRECOND_NONE), "none");
    assert_string_equal(wr_relax_precond_name(WR_RELAX_PRECOND_LINEAR), "linear");
    assert_string_equal(wr_relax_precond_name(WR_RELAX_PRECOND_HOOP), "hoop");
    assert_int_equal(count_relax_integrator(), 3);
    assert_string_equal(wr_relax_integrator_name(WR_RELAX_DAMPED), "damped");
    assert_string_equal(wr_relax_integrator_name(WR_RELAX_AUTO), "auto");
    assert_int_equal(count_relax_bending(), 2);
    assert_string_equal(wr_relax_bending_name(WR_RELAX_BENDING_KIRCHHOFF), "kirchhoff");
    assert_string_equal(wr_relax_bending_name(WR_RELAX_BENDING_LAPLACIAN), "laplacian");
    assert_int_equal(count_relax_init(), 2);
    assert_string_equal(wr_relax_init_name(WR_RELAX_INIT_ZERO), "zero");
    assert_int_equal(count_relax_stop(), 6);
    assert_int_equal(count_light(), 4);
    assert_string_equal(wr_light_name(WR_LIGHT_HOOP), "hoop");
    assert_string_equal(wr_light_name(WR_LIGHT_LAMP), "lamp");
    assert_string_equal(wr_light_name(WR_LIGHT_TILT), "tilt");
    assert_string_equal(wr_light_name(WR_LIGHT_HEIGHT), "height");
    assert_string_equal(wr_relax_stop_name(WR_RELAX_STOP_MONITOR), "monitor");
    assert_string_equal(wr_relax_stop_name(WR_RELAX_STOP_FORCE), "force");
    assert_string_equal(wr_relax_stop_name(WR_RELAX_STOP_ENERGY), "energy");
    assert_string_equal(wr_relax_stop_name(WR_RELAX_STOP_BOTH),
                        "force_and_energy");
    /* the stops of a converged run, and only they */
    for (int k = 0; wr_relax_stop_name((wr_relax_stop)k); k++)
        assert_int_equal(wr_relax_stop_converged((wr_relax_stop)k) != 0,
                         k == WR_RELAX_STOP_FORCE || k == WR_RELAX_STOP_ENERGY ||
                             k == WR_RELAX_STOP_BOTH);
    /* the older analysis.h function keeps "unknown" past the table */
    assert_string_equal(wr_pattern_class_name(WR_PATTERN_DEFECT_RICH), "defect-rich");
    assert_string_equal(wr_pattern_class_name(WR_PATTERN_FLAT), "flat");
    assert_string_equal(wr_pattern_class_name((wr_pattern_class)3), "unknown");
    wr_pattern_class pc = WR_PATTERN_DEFECT_RICH;
    assert_ok(wr_pattern_class_from_name("defect-free", &pc));
    assert_int_equal(pc, WR_PATTERN_DEFECT_FREE);
    assert_ok(wr_pattern_class_from_name("flat", &pc));
    assert_int_equal(pc, WR_PATTERN_FLAT);
    /* the sweeps' status names: one per wr_status, "unknown" past them */
    for (int k = 0; k <= WR_EINTERRUPT; k++) {
        wr_status v = WR_EFAILED;
        assert_ok(wr_sweep_status_from_name(wr_sweep_status_name(k), &v));
        assert_int_equal((int)v, k);
    }
    assert_string_equal(wr_sweep_status_name(WR_EINTERRUPT + 1), "unknown");
    assert_string_equal(wr_sweep_status_name(WR_EMAXITER), "max_steps");
}

static void test_lookup_rules(void **state)
{
    (void)state;
    wr_gl_shear sh = WR_GL_SHEAR_NONE;
    assert_ok(wr_gl_shear_from_name("EQ15", &sh)); /* case-insensitive */
    assert_int_equal(sh, WR_GL_SHEAR_EQ15);
    sh = WR_GL_SHEAR_NONE;
    assert_status(wr_gl_shear_from_name("eq16", &sh), WR_EINVAL);
    assert_int_equal(sh, WR_GL_SHEAR_NONE); /* unchanged on failure */
    assert_non_null(strstr(wr_last_error(), "'eq16' is not one of eq15, si, none"));
    assert_status(wr_gl_shear_from_name(NULL, &sh), WR_EINVAL);
    assert_status(wr_gl_shear_from_name("si", NULL), WR_EINVAL);
    assert_null(wr_gl_shear_name((wr_gl_shear)3));
    assert_null(wr_gl_shear_name((wr_gl_shear)-1));
    assert_null(wr_status_name((wr_status)13));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tables_match_the_enums),
        cmocka_unit_test(test_lookup_rules),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
