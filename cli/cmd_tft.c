/* `wrinkle tft`: TFT fields of the Lamé set-up and the paper's predictions
 * (docs/theory.md Secs. 1-3) at a list of radii, as a table or JSON. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "si_options.h"

static void help(FILE *f)
{
    fputs(
"usage: wrinkle tft (--tau T | --wrinkle-length LW) --bond BO\n"
"                   (--eps E | --sqrt-bo-eps S)\n"
"                   [--rout R] [--stretch Y] [--poisson NU] [--r R1,R2,...]\n"
"                   [--residual-m M] [--json]\n"
"       wrinkle tft --thickness M --young PA --gamma-out N/M --rho-g N/M3\n"
"                   --rin M [--rout-m M] [--poisson NU]\n"
"                   (--tau T | --gamma-in N/M | --wrinkle-length LW) [--r ...]\n"
"\n"
"Tension-field-theory fields and predictions of the Lame set-up.\n"
"Dimensionless input: tau = gamma_in/gamma_out, Bo = K R_in^2/gamma_in,\n"
"eps = B/(gamma_in R_in^2) (or --sqrt-bo-eps S: eps = S^2/Bo),\n"
"--stretch Y/gamma_in (default 1e4), --rout\n"
"R_out/R_in (default inf), --poisson (default 0.3).  Radii --r and the\n"
"wrinkle length --wrinkle-length are in units of R_in; the latter infers\n"
"tau from the measured extent of the wrinkles.  Dimensional input is in SI\n"
"units.  Output: lengths in units of R_in, stresses in units of gamma_in,\n"
"energies in units of gamma_in R_in^2.  With SI input the JSON's \"si\" has\n"
"R_in, R_out, L, L_residual, lambda (lambda_bar) in m and the E_residual*,\n"
"U_* energies in J.\n"
"\n"
"Residual tension-field state (wr_residual_eval, include/wrinkle/residual.h,\n"
"docs/theory.md Sec. 8.1): hoop stress -s(r) = -(eps m^2/r^2 + Bo r^2/m^2)\n"
"in the wrinkled zone for m = m_bar(r) (s = 2 sqrt(Bo eps)) or, with\n"
"--residual-m M, a constant M wrinkles (a defect-free state).  JSON:\n"
"L_residual (its extent), E_residual = U_stretch - W + int s Phi^2 dA (the\n"
"FvK relaxer's energy convention), its parts E_residual_stretch,\n"
"E_residual_boundary (-W), E_residual_slaved, and residual_m (null: m_bar);\n"
"null where there is no such state (and the energies for R_out = inf).\n"
"s_residual is 2 sqrt(Bo eps).\n", f);
    cli_si_help(f);
}

struct opts {
    wr_params p;
    int have_tau, have_bo, have_eps, json, dimensional;
    cli_si si; /* SI input (si_options.h) */
    wr_warnings warn;
    double sqrt_bo_eps;
    int have_sbe;
    double lw; /* wrinkle length, 0 if not given */
    double residual_m; /* --residual-m, NAN: m_bar(r) */
    double *r;
    size_t nr;
};

static int value(const char *a, const char *v, void *user)
{
    struct opts *o = user;
    int rc = cli_si_value(&o->si, a, v);
    if (rc != 1)
        return rc;
    rc = 0;
    if (!strcmp(a, "--tau")) {
        rc = cli_parse_double(a, v, &o->p.tau);
        o->have_tau = 1;
    } else if (!strcmp(a, "--bond")) {
        rc = cli_parse_double(a, v, &o->p.bo);
        o->have_bo = 1;
    } else if (!strcmp(a, "--eps")) {
        rc = cli_parse_double(a, v, &o->p.eps);
        o->have_eps = 1;
    } else if (!strcmp(a, "--sqrt-bo-eps")) {
        rc = cli_parse_double(a, v, &o->sqrt_bo_eps);
        o->have_sbe = 1;
    } else if (!strcmp(a, "--rout")) {
        rc = cli_parse_double_inf(a, v, &o->p.r_out);
    } else if (!strcmp(a, "--stretch")) {
        rc = cli_parse_double(a, v, &o->p.stretch);
    } else if (!strcmp(a, "--poisson")) {
        rc = cli_parse_double(a, v, &o->p.nu);
    } else if (!strcmp(a, "--r")) {
        free(o->r);
        o->r = NULL;
        rc = cli_parse_list(a, v, &o->r, &o->nr);
    } else if (!strcmp(a, "--residual-m")) {
        rc = cli_parse_double(a, v, &o->residual_m);
        if (rc == 0 && !(o->residual_m > 0)) {
            cli_error("tft: --residual-m %s must be > 0", v);
            rc = -1;
        }
    } else if (!strcmp(a, "--wrinkle-length")) {
        rc = cli_parse_double(a, v, &o->lw);
    } else {
        return 1;
    }
    return rc;
}

static int parse(int argc, char **argv, struct opts *o)
{
    static const cli_command cmd = {"tft", help, NULL, value, 0};
    wr_params_default(&o->p);
    o->p.r_out = INFINITY;
    o->residual_m = NAN;
    cli_si_init(&o->si);
    if (cli_parse_args(&cmd, argc, argv, o, &o->json, NULL) != 0)
        return -1;
    o->dimensional = o->si.given;
    if (!o->dimensional &&
        cli_sqrt_bo_eps("tft", &o->p, o->sqrt_bo_eps, o->have_sbe, &o->have_eps))
        return -1;
    return 0;
}

/* Resolve tau (given, or inferred from the wrinkle length) and the rest. */
static int resolve(struct opts *o)
{
    wr_status s;
    int rc;
    if (o->lw != 0 && (o->have_tau || (o->si.have & CLI_SI_HAVE_GAMMA_IN))) {
        cli_error("tft: give either --tau/--gamma-in or --wrinkle-length");
        return CLI_EXIT_USAGE;
    }
    if (o->dimensional) {
        if (cli_si_resolve("tft", &o->si, o->p.tau, o->have_tau, o->p.nu,
                           INFINITY, o->lw != 0, &o->p, &rc) < 0)
            return rc;
        if (o->lw != 0) {
            o->si.d.tau = 1.0; /* placeholder, replaced below */
            s = wr_params_from_dimensional(&o->si.d, &o->p);
            if (s != WR_OK && s != WR_EDOMAIN)
                return cli_lib_error("tft: SI input", s);
        }
    } else {
        if (!o->have_bo || !o->have_eps) {
            cli_error("tft: --bond and --eps (or --sqrt-bo-eps) are required");
            return CLI_EXIT_USAGE;
        }
        if (!o->have_tau && o->lw == 0) {
            cli_error("tft: --tau or --wrinkle-length is required");
            return CLI_EXIT_USAGE;
        }
    }
    if (o->lw != 0) {
        double tau;
        double bo = o->p.bo, eps = o->p.eps, Y = o->p.stretch;
        s = wr_tft_tau_from_extent(o->lw, o->p.r_out, &tau);
        if (s != WR_OK)
            return cli_lib_error("tft: --wrinkle-length", s);
        if (o->dimensional) {
            /* gamma_in = tau gamma_out changes eps, Bo and Y/gamma_in. */
            double g_old = o->si.d.tau * o->si.d.gamma_out;
            double g_new = tau * o->si.d.gamma_out;
            bo *= g_old / g_new;
            eps *= g_old / g_new;
            Y *= g_old / g_new;
            o->si.d.tau = tau; /* the SI input with the inferred tau */
        }
        o->p.tau = tau;
        o->p.bo = bo;
        o->p.eps = eps;
        o->p.stretch = Y;
    }
    s = wr_params_validate(&o->p);
    if (s == WR_OK && o->dimensional)
        s = wr_units_from_dimensional(&o->si.d, &o->si.u);
    if (s != WR_OK)
        return cli_lib_error("tft", s);
    /* Plausibility: of the SI input (with the final tau) or of the
     * dimensionless parameters. */
    if ((s = cli_si_warnings(&o->si, &o->p, &o->warn)) != WR_OK)
        return cli_lib_error("tft", s);
    cli_warnings("tft", &o->warn);
    return CLI_EXIT_OK;
}

static int default_radii(struct opts *o, double L, int wrinkled)
{
    size_t n = 0;
    o->r = malloc(12 * sizeof *o->r);
    if (!o->r) {
        cli_error("tft: out of memory");
        return -1;
    }
    if (wrinkled) {
        for (int k = 0; k < 6; k++)
            o->r[n++] = 1.0 + k * (L - 1.0) / 6.0;
        const double f[] = {1.25, 1.5, 2.0};
        for (int k = 0; k < 3; k++)
            if (f[k] * L <= o->p.r_out)
                o->r[n++] = f[k] * L;
    } else {
        const double f[] = {1.0, 1.5, 2.0, 3.0};
        for (int k = 0; k < 4; k++)
            if (f[k] <= o->p.r_out)
                o->r[n++] = f[k];
    }
    o->nr = n;
    return 0;
}

struct row {
    double r;
    wr_tft_point t;
    double m_bar, bo_a, ell_bc, ell_bend, ell_par, ratio;
    int interior; /* strictly inside the wrinkled zone */
};

static int compute_row(const struct opts *o, double r, double L, int wrinkled,
                       struct row *w)
{
    wr_status s;
    w->r = r;
    if ((s = wr_tft_eval(&o->p, r, &w->t)) != WR_OK ||
        (s = wr_m_bar(&o->p, r, &w->m_bar)) != WR_OK ||
        (s = wr_bond_local(&o->p, r, &w->bo_a)) != WR_OK)
        return cli_lib_error("tft", s);
    w->interior = wrinkled && r < L;
    w->ell_bc = w->ell_bend = w->ell_par = w->ratio = NAN;
    if (w->interior) {
        if ((s = wr_ell_bc(&o->p, r, &w->ell_bc)) != WR_OK ||
            (s = wr_ell_bend(&o->p, r, &w->ell_bend)) != WR_OK ||
            (s = wr_ell_par(&o->p, r, &w->ell_par)) != WR_OK ||
            (s = wr_ell_par_over_lambda(&o->p, r, &w->ratio)) != WR_OK)
            return cli_lib_error("tft", s);
    }
    return 0;
}

static void print_json(const struct opts *o, double L,
                       const wr_residual_state *res, double tau_w, double lb,
                       const wr_tft_energies *e, int have_e, double eq6,
                       const struct row *rows)
{
    FILE *f = stdout;
    fputc('{', f);
    json_params(f, &o->p);
    fputs(", \"r_out\": ", f);
    json_number(f, o->p.r_out);
    fputs(", \"nu\": ", f);
    json_number(f, o->p.nu);
    fputs(", \"L\": ", f);
    json_number(f, L);
    fputs(", \"L_residual\": ", f);
    json_number(f, res->L);
    fputs(", \"s_residual\": ", f);
    json_number(f, 2.0 * sqrt(o->p.bo * o->p.eps));
    fputs(", \"residual_m\": ", f);
    json_number(f, o->residual_m);
    const char *rk[] = {"E_residual", "E_residual_stretch",
                        "E_residual_boundary", "E_residual_slaved"};
    double rv[] = {res->energy, res->u_stretch, res->e_boundary,
                   res->e_slaved};
    for (int j = 0; j < 4; j++) {
        fprintf(f, ", \"%s\": ", rk[j]);
        json_number(f, rv[j]);
    }
    fputs(", \"tau_threshold\": ", f);
    json_number(f, tau_w);
    fputs(", \"lambda_bar\": ", f);
    json_number(f, lb);
    fputs(", \"U_dom\": ", f);
    json_number(f, have_e ? e->u_dom : NAN);
    fputs(", \"U_lame\": ", f);
    json_number(f, have_e ? e->u_lame : NAN);
    fputs(", \"U_dom_exact\": ", f);
    json_number(f, have_e ? e->u_dom_exact : NAN);
    fputs(", \"U_lame_exact\": ", f);
    json_number(f, have_e ? e->u_lame_exact : NAN);
    fputs(", \"U_dom_eq6\": ", f);
    json_number(f, eq6);
    fputs(", \"points\": [", f);
    for (size_t i = 0; i < o->nr; i++) {
        const struct row *w = &rows[i];
        fputs(i ? ", {\"r\": " : "{\"r\": ", f);
        json_number(f, w->r);
        fputs(", \"zone\": ", f);
        json_string(f, wr_zone_name(w->t.zone));
        const char *k[] = {"sigma_rr", "sigma_tt", "u_r", "Phi2", "m_bar",
                           "Bo_a"};
        double v[] = {w->t.sigma_rr, w->t.sigma_tt, w->t.u_r, w->t.phi2,
                      w->m_bar, w->bo_a};
        for (int j = 0; j < 6; j++) {
            fprintf(f, ", \"%s\": ", k[j]);
            json_number(f, v[j]);
        }
        if (w->interior) {
            const char *k2[] = {"ell_bc", "ell_bend", "ell_par",
                                "ell_par_over_lambda"};
            double v2[] = {w->ell_bc, w->ell_bend, w->ell_par, w->ratio};
            for (int j = 0; j < 4; j++) {
                fprintf(f, ", \"%s\": ", k2[j]);
                json_number(f, v2[j]);
            }
        }
        fputc('}', f);
    }
    fputc(']', f);
    json_warnings(f, &o->warn);
    cli_si_json_begin(f, &o->si);
    cli_si_json_length(f, &o->si, "R_in", 1.0);
    cli_si_json_length(f, &o->si, "R_out", o->p.r_out);
    cli_si_json_length(f, &o->si, "L", L);
    cli_si_json_length(f, &o->si, "L_residual", res->L);
    cli_si_json_length(f, &o->si, "lambda", lb);
    for (int j = 0; j < 4; j++)
        cli_si_json_energy(f, &o->si, rk[j], rv[j]);
    const char *ek[] = {"U_dom", "U_lame", "U_dom_exact", "U_lame_exact"};
    double ev[] = {e->u_dom, e->u_lame, e->u_dom_exact, e->u_lame_exact};
    for (int j = 0; j < 4; j++)
        cli_si_json_energy(f, &o->si, ek[j], have_e ? ev[j] : NAN);
    cli_si_json_energy(f, &o->si, "U_dom_eq6", eq6);
    cli_si_json_end(f, &o->si);
    fputs("}\n", f);
}

static void print_table(const struct opts *o, double L, int wrinkled,
                        const wr_residual_state *res, double tau_w, double lb,
                        const wr_tft_energies *e, int have_e, double eq6,
                        const struct row *rows)
{
    printf("Lame set-up: tau = %.6g, Bo = %.6g, eps = %.6g (1/eps = %.4g), "
           "Y/gamma_in = %.4g, R_out/R_in = %.6g, nu = %.3g\n",
           o->p.tau, o->p.bo, o->p.eps, 1.0 / o->p.eps, o->p.stretch,
           o->p.r_out, o->p.nu);
    char b1[40], b2[40], b3[40];
    cli_si_text_units(stdout, &o->si);
    if (wrinkled)
        printf("wrinkled zone    1 < r < L = %.6f%s\n", L, cli_si_mm(&o->si, L, b1));
    else
        printf("wrinkled zone    none (tau below onset)\n");
    char mdesc[64];
    if (isnan(o->residual_m))
        snprintf(mdesc, sizeof mdesc, "m = m_bar(r), s = 2 sqrt(Bo eps) = %.4g",
                 2.0 * sqrt(o->p.bo * o->p.eps));
    else
        snprintf(mdesc, sizeof mdesc, "m = %.6g", o->residual_m);
    if (isfinite(res->L))
        printf("residual extent  L_res = %.6f%s (hoop stress -s(r) in the zone, "
               "%s; docs/theory.md Sec. 8.1)\n", res->L,
               cli_si_mm(&o->si, res->L, b1), mdesc);
    else
        printf("residual extent  none (no wrinkled zone with hoop stress "
               "-s(r), %s)\n", mdesc);
    if (isfinite(res->energy))
        printf("residual energy  E_res = %.10g%s = stretch %.8g + boundary "
               "%.8g + slaved wrinkles %.6g; E_res - U_dom_exact = %.6g\n",
               res->energy, cli_si_joule(&o->si, res->energy, b1), res->u_stretch, res->e_boundary, res->e_slaved,
               have_e ? res->energy - e->u_dom_exact : NAN);
    printf("threshold        tau_w = 2 + 4 sqrt(Bo eps) = %.6f%s\n", tau_w,
           o->p.tau > tau_w ? "" : "  (tau below threshold!)");
    printf("wavelength       lambda_bar = %.6g%s, sqrt(Bo eps) = %.4g\n", lb,
           cli_si_mm(&o->si, lb, b1), sqrt(o->p.bo * o->p.eps));
    if (have_e)
        printf("energies         U_lame = %.8g (exact %.8g)%s, U_dom = %.8g "
               "(exact %.8g)%s\n", e->u_lame, e->u_lame_exact,
               cli_si_joule(&o->si, e->u_lame_exact, b2), e->u_dom,
               e->u_dom_exact, cli_si_joule(&o->si, e->u_dom_exact, b3));
    if (isfinite(eq6))
        printf("Eq. 6            U_dom = %.8g%s (R_out-independent part)\n", eq6,
               cli_si_joule(&o->si, eq6, b1));
    printf("\n%8s %-8s %11s %11s %12s %11s %8s %9s %9s %9s %9s %9s\n", "r",
           "zone", "sigma_rr", "sigma_tt", "u_r", "Phi^2", "m_bar", "Bo_a",
           "ell_bc", "ell_bend", "ell_par", "ell/lam");
    for (size_t i = 0; i < o->nr; i++) {
        const struct row *w = &rows[i];
        printf("%8.4f %-8s %11.5g %11.5g %12.5g %11.5g %8.2f %9.4g", w->r,
               wr_zone_name(w->t.zone),
               w->t.sigma_rr, w->t.sigma_tt, w->t.u_r, w->t.phi2, w->m_bar,
               w->bo_a);
        if (w->interior)
            printf(" %9.4g %9.4g %9.4g %9.4g\n", w->ell_bc, w->ell_bend,
                   w->ell_par, w->ratio);
        else
            printf(" %9s %9s %9s %9s\n", "-", "-", "-", "-");
    }
}

int cmd_tft(int argc, char **argv)
{
    struct opts o;
    memset(&o, 0, sizeof o);
    int rc = CLI_EXIT_USAGE;
    struct row *rows = NULL;
    if (parse(argc, argv, &o) != 0)
        goto done;
    if ((rc = resolve(&o)) != CLI_EXIT_OK)
        goto done;
    double L = 1.0, tau_w, lb, eq6 = NAN;
    wr_tft_energies e;
    int wrinkled = wr_tft_extent(&o.p, &L) == WR_OK;
    if (!wrinkled)
        L = NAN;
    wr_residual_state res;
    wr_residual_m rm = {.kind = WR_RESIDUAL_M_BAR};
    if (!isnan(o.residual_m)) {
        rm.kind = WR_RESIDUAL_M_CONST;
        rm.m = o.residual_m;
    }
    wr_residual_eval(&o.p, &rm, &res); /* all NaN (JSON null) if none */
    wr_tft_threshold(&o.p, &tau_w);
    wr_lambda_bar(&o.p, &lb);
    int have_e = wr_tft_energies_eval(&o.p, &e) == WR_OK;
    if (o.p.tau >= 2.0)
        wr_tft_energy_eq6(&o.p, &eq6);
    rc = CLI_EXIT_FAIL;
    if (!o.r && default_radii(&o, L, wrinkled) != 0)
        goto done;
    rows = calloc(o.nr ? o.nr : 1, sizeof *rows);
    if (!rows) {
        cli_error("tft: out of memory");
        goto done;
    }
    for (size_t i = 0; i < o.nr; i++)
        if ((rc = compute_row(&o, o.r[i], L, wrinkled, &rows[i])) != 0)
            goto done;
    if (o.json)
        print_json(&o, L, &res, tau_w, lb, &e, have_e, eq6, rows);
    else
        print_table(&o, L, wrinkled, &res, tau_w, lb, &e, have_e, eq6, rows);
    rc = fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
done:
    free(rows);
    free(o.r);
    cli_si_free(&o.si);
    return rc;
}
