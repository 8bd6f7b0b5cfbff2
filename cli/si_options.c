/* SI input and output of `wrinkle tft`, `relax`, `gl` and `sweep`
 * (si_options.h): the shared parser of the SI options, the mixing check,
 * the conversion (wr_params_from_dimensional, params.h; paper Eq. 1,
 * docs/theory.md Sec. 1) and the way back to metres and joules
 * (wr_units_from_dimensional: length R_in, energy gamma_in R_in^2). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "si_options.h"

/* The SI options, in the order of the bits of cli_si.have. */
enum { SI_THICKNESS, SI_YOUNG, SI_GAMMA_OUT, SI_RHO_G, SI_RIN, SI_ROUT,
       SI_GAMMA_IN, SI_COUNT };
_Static_assert(CLI_SI_HAVE_GAMMA_IN == 1u << SI_GAMMA_IN, "the --gamma-in bit");
static const char *const si_names[SI_COUNT] = {
    "--thickness", "--young", "--gamma-out", "--rho-g", "--rin", "--rout-m",
    "--gamma-in"};

/* Options of the dimensionless mode only: with SI input the sheet's Bo,
 * eps, Y/gamma_in and R_out/R_in follow from the SI values. */
static const char *const dimensionless_only[] = {
    "--bond", "--bonds", "--bonds-follow", "--eps", "--sqrt-bo-eps",
    "--stretch", "--rout"};

void cli_si_init(cli_si *s)
{
    memset(s, 0, sizeof *s);
    s->d.poisson = 0.3;
    s->d.r_out = INFINITY;
}

void cli_si_free(cli_si *s)
{
    free(s->rin);
    s->rin = NULL;
    s->nrin = 0;
}

static double *si_field(cli_si *s, int k)
{
    switch (k) {
    case SI_THICKNESS: return &s->d.thickness;
    case SI_YOUNG: return &s->d.young;
    case SI_GAMMA_OUT: return &s->d.gamma_out;
    case SI_RHO_G: return &s->d.rho_g;
    case SI_RIN: return &s->d.r_in;
    case SI_ROUT: return &s->d.r_out;
    default: return &s->d.gamma_in;
    }
}

int cli_si_value(cli_si *s, const char *a, const char *v)
{
    for (size_t k = 0; k < sizeof dimensionless_only / sizeof *dimensionless_only; k++)
        if (!strcmp(a, dimensionless_only[k])) {
            s->dimensionless = dimensionless_only[k];
            return 1;
        }
    int k = 0;
    while (k < SI_COUNT && strcmp(a, si_names[k]))
        k++;
    if (k == SI_COUNT)
        return 1;
    s->given = 1;
    s->have |= 1u << k;
    if (k == SI_RIN && s->list_rin) {
        cli_si_free(s);
        if (cli_parse_list(a, v, &s->rin, &s->nrin))
            return -1;
        s->d.r_in = s->rin[0];
        return 0;
    }
    if (k == SI_ROUT) {
        s->have_rout = 1;
        return cli_parse_double_inf(a, v, &s->d.r_out);
    }
    return cli_parse_double(a, v, si_field(s, k));
}

void cli_si_usage(FILE *f, const char *indent, int with_tau)
{
    fprintf(f, "%s--thickness M --young PA --gamma-out N/M --rho-g N/M3\n"
            "%s--rin M [--rout-m M] [--poisson NU]%s\n", indent, indent,
            with_tau ? " (--tau T | --gamma-in N/M)" : "");
}

void cli_si_help(FILE *f)
{
    fputs(
"SI input (every value in SI units): --thickness t [m], --young E [Pa],\n"
"--poisson nu, --gamma-out [N/m] (the bath's surface tension), --rho-g\n"
"K = rho g [N/m^3] (water: 9.8e3, not the density 1000), --rin R_in [m],\n"
"--rout-m R_out [m], with --tau gamma_in/gamma_out or --gamma-in [N/m];\n"
"then Bo, eps, Y/gamma_in and R_out/R_in follow (Eq. 1) and --bond,\n"
"--eps, --sqrt-bo-eps, --stretch, --rout are refused.  Outputs stay in\n"
"units of R_in and gamma_in R_in^2; the JSON gains \"si\" (lengths in m,\n"
"energies in J = x gamma_in R_in^2, gamma_in = tau gamma_out) and the\n"
"text shows mm beside them.\n", f);
}

int cli_si_resolve(const char *cmd, cli_si *s, double tau, int have_tau,
                   double nu, double rout_ratio, int tau_optional,
                   wr_params *p, int *exit_status)
{
    *exit_status = CLI_EXIT_USAGE;
    if (!s->given)
        return 0;
    if (s->dimensionless) {
        cli_error("%s: %s is an option of the dimensionless mode; with SI "
                  "input (--thickness, --young, ...) give %s", cmd,
                  s->dimensionless,
                  !strcmp(s->dimensionless, "--rout")
                      ? "the outer radius in metres as --rout-m"
                      : !strncmp(s->dimensionless, "--bonds", 7)
                            ? "the drop radii in metres as --rin R1,R2,..."
                            : "the SI quantities it follows from");
        return -1;
    }
    char missing[128] = "";
    size_t used = 0;
    for (int k = 0; k <= SI_RIN; k++)
        if (!(s->have & (1u << k)) && used < sizeof missing)
            used += (size_t)snprintf(missing + used, sizeof missing - used,
                                     "%s%s", used ? " " : "", si_names[k]);
    if (*missing) {
        cli_error("%s: SI input needs %s as well", cmd, missing);
        return -1;
    }
    int have_gin = (s->have >> SI_GAMMA_IN) & 1u;
    if (have_tau && have_gin) {
        cli_error("%s: give either --tau or --gamma-in, not both", cmd);
        return -1;
    }
    if (!have_tau && !have_gin && !tau_optional) {
        cli_error("%s: SI input needs --tau or --gamma-in", cmd);
        return -1;
    }
    s->d.tau = have_tau ? tau : 0.0;
    if (!have_gin)
        s->d.gamma_in = 0.0;
    s->d.poisson = nu;
    if (!s->have_rout)
        s->d.r_out = rout_ratio * s->d.r_in;
    if (!have_tau && !have_gin)
        return 1; /* tau follows later (tft --wrinkle-length) */
    wr_status st = wr_params_from_dimensional(&s->d, p);
    if (st == WR_OK)
        st = wr_units_from_dimensional(&s->d, &s->u);
    if (st != WR_OK) {
        char what[64];
        snprintf(what, sizeof what, "%s: SI input", cmd);
        *exit_status = cli_lib_error(what, st);
        return -1;
    }
    return 1;
}

wr_status cli_si_warnings(const cli_si *s, const wr_params *p, wr_warnings *w)
{
    return s->given ? wr_dimensional_warnings(&s->d, w)
                    : wr_params_warnings(p, w);
}

void cli_si_json_begin(FILE *f, const cli_si *s)
{
    if (!s->given)
        return;
    const wr_dimensional *d = &s->d;
    const char *k[] = {"thickness", "young", "poisson", "gamma_out",
                       "gamma_in", "rho_g", "r_in", "r_out"};
    double v[] = {d->thickness, d->young, d->poisson, d->gamma_out,
                  s->u.tension, d->rho_g, d->r_in, d->r_out};
    fputs(", \"si\": {\"input\": {", f);
    for (int i = 0; i < 8; i++) {
        fprintf(f, "%s\"%s\": ", i ? ", " : "", k[i]);
        json_number(f, v[i]);
    }
    fputs("}, \"units\": {\"length\": ", f);
    json_number(f, s->u.length);
    fputs(", \"tension\": ", f);
    json_number(f, s->u.tension);
    fputs(", \"energy\": ", f);
    json_number(f, s->u.energy);
    fputc('}', f);
}

void cli_si_json_length(FILE *f, const cli_si *s, const char *key, double x)
{
    if (!s->given)
        return;
    fprintf(f, ", \"%s\": ", key);
    json_number(f, x * s->u.length);
}

void cli_si_json_energy(FILE *f, const cli_si *s, const char *key, double e)
{
    if (!s->given)
        return;
    fprintf(f, ", \"%s\": ", key);
    json_number(f, e * s->u.energy);
}

void cli_si_json_energies(FILE *f, const cli_si *s, const char *key,
                          const char *const *k, const double *v, int n)
{
    if (!s->given)
        return;
    fprintf(f, ", \"%s\": {", key);
    for (int i = 0; i < n; i++) {
        fprintf(f, "%s\"%s\": ", i ? ", " : "", k[i]);
        json_number(f, v[i] * s->u.energy);
    }
    fputc('}', f);
}

void cli_si_json_end(FILE *f, const cli_si *s)
{
    if (s->given)
        fputc('}', f);
}

const char *cli_si_mm(const cli_si *s, double x, char *buf)
{
    buf[0] = '\0';
    if (s->given && isfinite(x)) {
        snprintf(buf, 40, " (%.4g mm)", 1e3 * x * s->u.length);
    }
    return buf;
}

const char *cli_si_mm_value(const cli_si *s, double x, char *buf)
{
    if (isfinite(x))
        snprintf(buf, 40, "%.4g mm", 1e3 * x * s->u.length);
    else
        snprintf(buf, 40, "-");
    return buf;
}

const char *cli_si_joule(const cli_si *s, double e, char *buf)
{
    buf[0] = '\0';
    if (s->given && isfinite(e))
        snprintf(buf, 40, " (%.6g J)", e * s->u.energy);
    return buf;
}

void cli_si_text_units(FILE *f, const cli_si *s)
{
    if (s->given)
        fprintf(f, "SI: R_in = %.6g mm, gamma_in = %.6g N/m; lengths x R_in, "
                "energies x gamma_in R_in^2 = %.6g J\n", 1e3 * s->u.length,
                s->u.tension, s->u.energy);
}

/* ---- sheet.json ---------------------------------------------------------- */

static const char *const sheet_si_keys[9] = {
    "thickness", "young", "poisson", "gamma_out", "rho_g", "r_in", "r_out",
    "tau", "gamma_in"};

static void sheet_si_values(const wr_dimensional *d, double v[9])
{
    const double x[9] = {d->thickness, d->young, d->poisson, d->gamma_out,
                         d->rho_g, d->r_in, d->r_out, d->tau, d->gamma_in};
    memcpy(v, x, sizeof x);
}

static void write_si(FILE *f, const void *ctx)
{
    const cli_si *s = ctx;
    double v[9];
    sheet_si_values(&s->d, v);
    fputs(", \"si\": {", f);
    cli_sheet_write_numbers(f, sheet_si_keys, v, 9);
    fputc('}', f);
}

int cli_si_write_sheet(const char *dir, const wr_params *p, const cli_si *s)
{
    return cli_write_sheet_json_extra(dir, p, s && s->given ? write_si : NULL,
                                      s);
}

/* |a - b| <= 1e-12 |b| for the six parameters. */
static int same_sheet(const wr_params *a, const wr_params *b)
{
    const double x[6] = {a->tau, a->bo, a->eps, a->stretch, a->r_out, a->nu};
    const double y[6] = {b->tau, b->bo, b->eps, b->stretch, b->r_out, b->nu};
    for (int k = 0; k < 6; k++)
        if (!(x[k] == y[k] || fabs(x[k] - y[k]) <= 1e-12 * fabs(y[k])))
            return 0;
    return 1;
}

int cli_si_read_sheet(const char *dir, const wr_params *p, cli_si *s)
{
    char path[4096], buf[2048];
    double v[9];
    if (!cli_sheet_text(dir, path, sizeof path, buf, sizeof buf))
        return 0;
    const char *o = strstr(buf, "\"si\": {");
    if (!o)
        return 0;
    if (cli_sheet_read_numbers(path, o, "si.", sheet_si_keys, 9, v))
        return -1;
    cli_si t;
    cli_si_init(&t);
    t.d = (wr_dimensional){.thickness = v[0], .young = v[1], .poisson = v[2],
                           .gamma_out = v[3], .rho_g = v[4], .r_in = v[5],
                           .r_out = v[6], .tau = v[7], .gamma_in = v[8]};
    wr_params q;
    if (wr_params_from_dimensional(&t.d, &q) != WR_OK ||
        wr_units_from_dimensional(&t.d, &t.u) != WR_OK || !same_sheet(&q, p))
        return 0;
    t.given = 1;
    t.have_rout = 1;
    t.have = (1u << SI_COUNT) - 1u;
    cli_si_free(s);
    *s = t;
    return 1;
}
