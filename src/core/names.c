/* The name tables of every public enum (include/wrinkle/names.h): one
 * table per enum, indexed by the enum's value, and its two look-ups. */
#include <stdio.h>
#include <string.h>
#include <strings.h>

#include "internal.h"

#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

static const char *name_of(const char *const *names, int n, int v)
{
    return v >= 0 && v < n ? names[v] : NULL;
}

static wr_status index_of(const char *func, const char *const *names, int n,
                          const char *s, int *k)
{
    char list[256];
    size_t used = 0;
    WR_TRY(wr_check_ptr(s, func, "name"));
    for (int i = 0; i < n; i++)
        if (strcasecmp(s, names[i]) == 0) {
            *k = i;
            return WR_OK;
        }
    list[0] = '\0';
    for (int i = 0; i < n && used < sizeof list; i++)
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s",
                                 i ? ", " : "", names[i]);
    return wr_fail(WR_EINVAL, "%s: '%s' is not one of %s", func, s, list);
}

/* The table of enum `type` and wr_<name>_from_name(). */
#define WR_NAMES_FROM(name, type, ...)                                       \
    static const char *const name##_names[] = {__VA_ARGS__};                 \
    wr_status wr_##name##_from_name(const char *s, type *out)                \
    {                                                                        \
        int k = 0;                                                           \
        WR_TRY(wr_check_ptr(out, "wr_" #name "_from_name", "out"));          \
        WR_TRY(index_of("wr_" #name "_from_name", name##_names,              \
                        COUNT(name##_names), s, &k));                        \
        *out = (type)k;                                                      \
        return WR_OK;                                                        \
    }

/* ... and wr_<name>_name(). */
#define WR_NAME_TABLE(name, type, ...)                                       \
    WR_NAMES_FROM(name, type, __VA_ARGS__)                                   \
    const char *wr_##name##_name(type v)                                     \
    {                                                                        \
        return name_of(name##_names, COUNT(name##_names), (int)v);           \
    }

WR_NAME_TABLE(status, wr_status, "WR_OK", "WR_EINVAL", "WR_EDOMAIN",
              "WR_ENOMEM", "WR_EIO", "WR_EFORMAT", "WR_ENUMERIC",
              "WR_ESTOPPED", "WR_EMAXITER", "WR_EMAXTIME", "WR_EROUNDOFF",
              "WR_EFAILED", "WR_EINTERRUPT")
WR_NAME_TABLE(zone, wr_zone, "flat", "wrinkled")
WR_NAME_TABLE(residual_m_kind, wr_residual_m_kind, "mbar", "constant",
              "function", "table", "hoop")
WR_NAME_TABLE(dtype, wr_dtype, "float64", "complex128")
WR_NAME_TABLE(gl_um_form, wr_gl_um_form, "covariant", "exact")
WR_NAME_TABLE(gl_msq, wr_gl_msq, "mbar", "carrier")
WR_NAME_TABLE(gl_hoop, wr_gl_hoop, "ring", "pointwise", "nonlocal")
WR_NAME_TABLE(gl_hoop_strain, wr_gl_hoop_strain, "expanded", "exact")
WR_NAME_TABLE(gl_shear, wr_gl_shear, "eq15", "si", "none")
WR_NAME_TABLE(gl_bc, wr_gl_bc, "natural", "dirichlet")
WR_NAME_TABLE(gl_term, wr_gl_term, "m", "psi", "nonlin")
WR_NAMES_FROM(pattern_class, wr_pattern_class, "defect-free", "defect-rich",
              "flat")
WR_NAME_TABLE(gl_um_prefactor, wr_gl_um_prefactor, "eq10", "si")
WR_NAME_TABLE(gl_psi_prefactor, wr_gl_psi_prefactor, "eq16", "si")
WR_NAME_TABLE(gl_precond, wr_gl_precond, "none", "linear")
WR_NAME_TABLE(relax_integrator, wr_relax_integrator, "fire", "damped", "auto")
WR_NAME_TABLE(relax_precond, wr_relax_precond, "none", "linear", "hoop")
WR_NAME_TABLE(relax_bending, wr_relax_bending, "kirchhoff", "laplacian")
WR_NAME_TABLE(relax_init, wr_relax_init, "lame", "zero")
WR_NAME_TABLE(relax_stop, wr_relax_stop, "force", "energy", "steps", "time",
              "monitor", "force_and_energy")
WR_NAME_TABLE(light, wr_light, "hoop", "lamp", "tilt", "height")

/* The sweeps' spelling of a case's status (results.csv, sweep.h). */
WR_NAMES_FROM(sweep_status, wr_status, "converged", "invalid", "domain",
              "no_memory", "io", "format", "numeric", "stopped", "max_steps",
              "max_seconds", "roundoff", "library", "interrupted")

const char *wr_sweep_status_name(int status)
{
    const char *s = name_of(sweep_status_names, COUNT(sweep_status_names),
                            status);
    return s ? s : "unknown";
}

/* The older analysis.h contract: "unknown", never NULL. */
const char *wr_pattern_class_name(wr_pattern_class c)
{
    const char *s = name_of(pattern_class_names, COUNT(pattern_class_names),
                            (int)c);
    return s ? s : "unknown";
}
