/* `wrinkle gl --from RELAX_DIR`: the Ginzburg-Landau energy of a relaxed
 * FvK sheet (docs/theory.md Sec. 8, issue 13's energy test).  Reads the
 * relaxer checkpoint RELAX_DIR/checkpoint.wrc written by `wrinkle relax`
 * (parameters, radii, state), demodulates zeta onto a GL grid made of the
 * relaxer's radii in [--rmin, --rmax] (gl.h wr_gl_demodulate: one carrier
 * m_a, the band about it), takes the background from the TFT fields of the
 * parameters (default) or from the sheet's ring-averaged stresses
 * (wr_gl_background_relax), and prints U_m, U_psi, U_nonlin, their sum,
 * C_bar, the FvK energy breakdown and U_dom (wr_tft_energies_eval), and the
 * three GL terms for all twelve prefactor variants (Eq. 10 / SI U_m,
 * Eq. 16 / SI U_psi, Eq. 15 / SI / no shear). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gl_from.h"
#include "si_options.h"

static void help(FILE *f)
{
    fputs(
"usage: wrinkle gl --from RELAX_DIR [--rmin R0] [--rmax R1] [--ntheta M]\n"
"                  [--carrier MA] [--band NB] [--background tft|relax]\n", f);
    cli_gl_energy_usage(f);
    fputs(
"                  [--out psi.npy] [--json]\n"
"\n"
"GL energy of the relaxed sheet in RELAX_DIR (its checkpoint.wrc, written\n"
"by `wrinkle relax --out RELAX_DIR`).  The GL grid is the relaxer's radii\n"
"in [R0, R1] (default: all) with M angles (default: the relaxer's);\n"
"Psi = the analytic signal of zeta in the band |k - m_a| <= NB, times\n"
"e^{-i m_a theta} (--carrier default: the dominant mode; --band default\n"
"m_a/2).  --background tft (default): Lame TFT fields of the parameters,\n"
"|sigma_tt| = 2 sqrt(B K); relax: the sheet's ring-averaged sigma_rr,\n"
"|sigma_tt| and wasted length.  --prefactors sets --um-pref and\n"
"--psi-pref and --shear together (published: eq10, eq16, eq15; si: si,\n"
"si, si).  Output: U_m, U_psi, U_nonlin, total, C_bar, C_bar + total, the\n"
"FvK energy (stretch, bend, substrate, boundary, total), U_dom and the\n"
"exact finite-annulus U_dom, and \"variants\": the three terms for all\n"
"twelve prefactor combinations (shear eq15, si, none).  --out writes Psi (and FILE_r.npy).\n"
"\n"
"       wrinkle gl --response RELAX_DIR [--modes 1,2,3,6] [--amplitude A]\n"
"                  [--rband R0,R1] [--perturb amplitude|phase]\n"
"                  [the options above] [--json]\n"
"The quadratic-response test (docs/gl.md): zeta -> zeta (1 + a w(r) cos n\n"
"theta) / sqrt(1 + a^2 w^2 / 2) with a = +-A (default 0.02) and +-2A,\n"
"w = 1 (default) or sin^2 over the band [R0, R1]; the in-plane field is\n"
"re-eliminated exactly (wr_relax_eliminate_inplane) and c_fvk(n) = (E(a) +\n"
"E(-a) - 2 E(0)) / (2 a^2); Psi of the demodulated sheet, perturbed the same\n"
"way, gives c_gl(n) for the chosen options and for every hoop form (ring,\n"
"pointwise, nonlocal) x U_m form x prefactor pair.  --perturb phase: Psi ->\n"
"Psi e^{i a w sin n theta} instead (the local wrinkle number modulated by\n"
"a w n cos n theta), zeta by the same change of Re[Psi e^{i m_a theta}]\n"
"(the GL grid must then be the relaxer's: no --rmin, --rmax, --ntheta); it\n"
"tests U_m, the azimuthal U_psi and the hoop strain's phase part, and the\n"
"variants then also cover the shear term and both hoop strains.\n"
"Background: relax (default here).  JSON: response: [{n, c_fvk, c_fvk_2a,\n"
"c_gl, parts, variants: [{hoop, hoop_strain, shear, um_form, um, psi, c_gl,\n"
"ratio}]}].\n"
"Exit status 0 on success, 1 on failure, 2 on bad usage.\n", f);
}

static int parse_choice(const char *a, const char *v, struct fopts *o)
{
    static const char *const bg[] = {"tft", "relax"};
    int k = 0, rc = cli_gl_energy_option(a, v, &o->gl);
    if (rc != 1)
        return rc;
    if (strcmp(a, "--background") != 0)
        return 1;
    rc = cli_gl_pick(a, v, bg, 2, &k);
    o->relax_bg = k;
    o->bg_given = 1;
    return rc ? -1 : 0;
}

static int value(const char *a, const char *v, void *user)
{
    struct fopts *o = user;
    if (!strcmp(a, "--from") || !strcmp(a, "--response")) {
        if (o->dir) {
            cli_error("gl: give one of --from and --response, once");
            return -1;
        }
        o->dir = v;
        o->response = !strcmp(a, "--response");
    } else if (!strcmp(a, "--modes")) {
        free(o->modes);
        o->modes = NULL;
        if (cli_parse_list(a, v, &o->modes, &o->nmodes) != 0)
            return -1;
        for (size_t k = 0; k < o->nmodes; k++)
            if (!(o->modes[k] >= 1 && o->modes[k] <= 1e6 &&
                  o->modes[k] == floor(o->modes[k]))) {
                cli_error("gl: --modes takes integers from 1 to 1e6, not %g",
                          o->modes[k]);
                return -1;
            }
    } else if (!strcmp(a, "--amplitude")) {
        if (cli_parse_double(a, v, &o->amp) != 0)
            return -1;
        if (!(o->amp > 0 && o->amp <= 0.2)) {
            cli_error("gl: --amplitude %g must be in (0, 0.2]", o->amp);
            return -1;
        }
    } else if (!strcmp(a, "--perturb")) {
        if (!strcmp(v, "amplitude"))
            o->phase = 0;
        else if (!strcmp(v, "phase"))
            o->phase = 1;
        else {
            cli_error("gl: --perturb must be amplitude or phase, not '%s'", v);
            return -1;
        }
    } else if (!strcmp(a, "--rband")) {
        double *b = NULL;
        size_t nb = 0;
        if (cli_parse_list(a, v, &b, &nb) != 0)
            return -1;
        int ok = nb == 2 && b[0] < b[1];
        if (ok) {
            o->rb0 = b[0];
            o->rb1 = b[1];
        }
        free(b);
        if (!ok) {
            cli_error("gl: --rband takes R0,R1 with R0 < R1");
            return -1;
        }
    }
    else if (!strcmp(a, "--out"))
        o->out = v;
    else if (!strcmp(a, "--rmin"))
        return cli_parse_double(a, v, &o->rmin);
    else if (!strcmp(a, "--rmax"))
        return cli_parse_double(a, v, &o->rmax);
    else if (!strcmp(a, "--eta"))
        return cli_parse_double(a, v, &o->eta);
    else if (!strcmp(a, "--ntheta"))
        return cli_parse_long(a, v, 4, 1L << 24, &o->nt);
    else if (!strcmp(a, "--carrier"))
        return cli_parse_long(a, v, 1, 1L << 30, &o->carrier);
    else if (!strcmp(a, "--band"))
        return cli_parse_long(a, v, 1, 1L << 30, &o->band);
    else {
        int c = parse_choice(a, v, o);
        if (c == 1)
            cli_error("gl: option '%s' is not available with --from (see "
                      "wrinkle gl --from X --help)", a);
        return c ? -1 : 0;
    }
    return 0;
}

static int parse(int argc, char **argv, struct fopts *o)
{
    static const cli_command cmd = {"gl", help, NULL, value, 0};
    wr_gl_options_default(&o->gl);
    o->rmin = -INFINITY;
    o->rmax = INFINITY;
    o->amp = 0.02;
    o->rb0 = o->rb1 = NAN;
    if (cli_parse_args(&cmd, argc, argv, o, &o->json, NULL) != 0)
        return -1;
    if (!o->dir || !*o->dir) {
        cli_error("gl: %s needs a directory", o->response ? "--response"
                                                          : "--from");
        return -1;
    }
    if (o->out && cli_check_out_file("gl", "--out", o->out) != 0)
        return -1;
    if (!o->response && (o->modes || isfinite(o->rb0) || o->phase ||
                         o->amp != 0.02)) {
        cli_error("gl: --modes, --amplitude, --rband and --perturb belong to "
                  "--response");
        return -1;
    }
    if (o->response && o->out) {
        cli_error("gl: --out is not available with --response");
        return -1;
    }
    if (o->response && o->phase &&
        (isfinite(o->rmin) || isfinite(o->rmax) || o->nt > 0)) {
        cli_error("gl: --perturb phase needs the relaxer's grid (no --rmin, "
                  "--rmax, --ntheta)");
        return -1;
    }
    if (o->response && !o->bg_given)
        o->relax_bg = 1; /* the response test's background: the sheet's */
    if (o->response && !o->modes) {
        static const double dm[4] = {1, 2, 3, 6};
        o->modes = malloc(sizeof dm);
        if (!o->modes) {
            cli_error("gl: out of memory");
            return -1;
        }
        memcpy(o->modes, dm, sizeof dm);
        o->nmodes = 4;
    }
    if (!(o->rmin < o->rmax)) {
        cli_error("gl: --rmin %g must be below --rmax %g", o->rmin, o->rmax);
        return -1;
    }
    o->gl.eta = o->eta;
    return 0;
}

void gl_from_free(struct fstate *st)
{
    wr_relax_destroy(st->rx);
    wr_grid_destroy(st->g);
    free(st->r_in);
    free(st->ur);
    free(st->ut);
    free(st->z);
    free(st->bg);
    free(st->psi);
}

int gl_from_load(const struct fopts *o, struct fstate *st)
{
    size_t n = strlen(o->dir) + 32;
    char *path = malloc(n);
    if (!path) {
        cli_error("gl: out of memory");
        return CLI_EXIT_FAIL;
    }
    snprintf(path, n, "%s/checkpoint.wrc", o->dir);
    wr_status s = wr_relax_checkpoint_read(path, &st->rx);
    free(path);
    if (s != WR_OK)
        return cli_lib_error("gl: --from", s);
    wr_relax_shape(st->rx, &st->nr_in, &st->nt_in);
    wr_relax_params(st->rx, &st->p, NULL);
    size_t m = st->nr_in * st->nt_in;
    st->r_in = malloc(st->nr_in * sizeof *st->r_in);
    st->ur = malloc(m * sizeof *st->ur);
    st->ut = malloc(m * sizeof *st->ut);
    st->z = malloc(m * sizeof *st->z);
    if (!st->r_in || !st->ur || !st->ut || !st->z) {
        cli_error("gl: out of memory");
        return CLI_EXIT_FAIL;
    }
    wr_relax_radii(st->rx, st->r_in);
    wr_relax_get_state(st->rx, st->ur, st->ut, st->z);
    if ((s = wr_relax_energy_eval(st->rx, st->ur, st->ut, st->z, &st->fvk,
                                  NULL, NULL, NULL)) != WR_OK)
        return cli_lib_error("gl: FvK energy", s);
    st->have_tft = wr_tft_energies_eval(&st->p, &st->tft) == WR_OK;
    /* GL radii: the relaxer's in [rmin, rmax] */
    size_t i0 = st->nr_in, i1 = 0;
    for (size_t i = 0; i < st->nr_in; i++)
        if (st->r_in[i] >= o->rmin && st->r_in[i] <= o->rmax) {
            if (i0 == st->nr_in)
                i0 = i;
            i1 = i;
        }
    if (i0 == st->nr_in || i1 <= i0) {
        cli_error("gl: fewer than two relaxer radii lie in [%g, %g] (the "
                  "sheet has [%g, %g])", o->rmin, o->rmax, st->r_in[0],
                  st->r_in[st->nr_in - 1]);
        return CLI_EXIT_FAIL;
    }
    st->i0 = i0;
    st->nr = i1 - i0 + 1;
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = st->nr;
    gp.ntheta = o->nt > 0 ? (size_t)o->nt : st->nt_in;
    gp.radii = st->r_in + i0;
    if ((s = wr_grid_create(&gp, &st->g)) != WR_OK)
        return cli_lib_error("gl: grid", s);
    st->psi = malloc(st->nr * gp.ntheta * sizeof *st->psi);
    st->bg = malloc(4 * st->nr * sizeof *st->bg);
    if (!st->psi || !st->bg) {
        cli_error("gl: out of memory");
        return CLI_EXIT_FAIL;
    }
    wr_gl_demod_options dm;
    wr_gl_demod_options_default(&dm);
    dm.carrier = (int)o->carrier;
    dm.band = (int)o->band;
    if ((s = wr_gl_demodulate(st->g, st->nr_in, st->nt_in, st->r_in, st->z,
                              &dm, st->psi, &st->info)) != WR_OK)
        return cli_lib_error("gl: demodulation", s);
    if (o->relax_bg) {
        double *b = st->bg;
        size_t k = st->nr;
        if ((s = wr_gl_background_relax(st->rx, st->g, b, b + k, b + 2 * k,
                                        b + 3 * k)) != WR_OK)
            return cli_lib_error("gl: --background relax", s);
    }
    return 0;
}

wr_status gl_from_make(const struct fopts *o, const struct fstate *st,
                       const wr_gl_options *go, wr_gl **gl)
{
    if (!o->relax_bg)
        return wr_gl_create_lame(st->g, &st->p, go, gl);
    size_t k = st->nr;
    wr_gl_background bg = {st->p.eps, st->p.bo, st->p.stretch, st->bg,
                           st->bg + k, st->bg + 2 * k, st->bg + 3 * k, NULL,
                           st->p.nu, st->p.r_out};
    return wr_gl_create(st->g, &bg, go, gl);
}

/* Names of the prefactor variants (names.h). */
static const char *um_name(int k)
{
    return wr_gl_um_prefactor_name((wr_gl_um_prefactor)k);
}
static const char *psi_name(int k)
{
    return wr_gl_psi_prefactor_name((wr_gl_psi_prefactor)k);
}
static const char *shear_name(int k) { return wr_gl_shear_name((wr_gl_shear)k); }

static void json_kv(FILE *f, const char *k, double v, int comma)
{
    fprintf(f, "%s\"%s\": ", comma ? ", " : "", k);
    json_number(f, v);
}

static void json_energy(FILE *f, const wr_gl_energy *e)
{
    json_kv(f, "U_m", e->u_m, 0);
    json_kv(f, "U_psi", e->u_psi, 1);
    json_kv(f, "U_nonlin", e->u_nonlin, 1);
    json_kv(f, "total", e->total, 1);
}

static int report(const struct fopts *o, struct fstate *st)
{
    wr_gl *gl = NULL;
    wr_gl_options go = o->gl;
    go.carrier = st->info.carrier;
    wr_status s = gl_from_make(o, st, &go, &gl);
    if (s != WR_OK)
        return cli_lib_error("gl: functional", s);
    wr_gl_energy e;
    double cbar = NAN;
    if ((s = wr_gl_eval(gl, st->psi, &e, NULL)) != WR_OK ||
        (s = wr_gl_c_bar(gl, &cbar)) != WR_OK) {
        wr_gl_destroy(gl);
        return cli_lib_error("gl: energy", s);
    }
    wr_gl_destroy(gl);
    wr_gl_energy var[12];
    for (int v = 0; v < 12; v++) {
        wr_gl_options vo = go;
        vo.um_prefactor = (wr_gl_um_prefactor)(v & 1);
        vo.psi_prefactor = (wr_gl_psi_prefactor)((v >> 1) & 1);
        vo.shear = (wr_gl_shear)(v >> 2);
        if ((s = gl_from_make(o, st, &vo, &gl)) != WR_OK ||
            (s = wr_gl_eval(gl, st->psi, &var[v], NULL)) != WR_OK) {
            wr_gl_destroy(gl);
            return cli_lib_error("gl: variant energy", s);
        }
        wr_gl_destroy(gl);
    }
    if (o->out && (s = wr_gl_psi_write(st->g, o->out, NULL, st->psi)) != WR_OK)
        return cli_lib_error("gl: --out", s);
    const double *r = wr_grid_radii(st->g);
    double udom = st->have_tft ? st->tft.u_dom : NAN;
    double udx = st->have_tft ? st->tft.u_dom_exact : NAN;
    const wr_relax_energy *f = &st->fvk;
    FILE *out = stdout;
    cli_si si; /* the run's SI input, if its sheet.json has one */
    cli_si_init(&si);
    if (cli_si_read_sheet(o->dir, &st->p, &si) < 0)
        return CLI_EXIT_FAIL;
    if (o->json) {
        fputs("{\"from\": ", out);
        json_string(out, o->dir);
        json_kv(out, "tau", st->p.tau, 1);
        json_kv(out, "Bo", st->p.bo, 1);
        json_kv(out, "eps", st->p.eps, 1);
        json_kv(out, "stretch", st->p.stretch, 1);
        json_kv(out, "nu", st->p.nu, 1);
        json_kv(out, "r_out", st->p.r_out, 1);
        fprintf(out, ", \"relax_grid\": [%zu, %zu], \"gl_grid\": {\"nr\": %zu, "
                "\"ntheta\": %zu", st->nr_in, st->nt_in, st->nr,
                wr_grid_ntheta(st->g));
        json_kv(out, "rmin", r[0], 1);
        json_kv(out, "rmax", r[st->nr - 1], 1);
        fprintf(out, "}, \"carrier\": %d, \"band\": %d", st->info.carrier,
                st->info.band);
        json_kv(out, "captured", st->info.captured, 1);
        fputs(", \"background\": ", out);
        json_string(out, o->relax_bg ? "relax" : "tft");
        fputs(", \"prefactors\": {\"um\": ", out);
        json_string(out, um_name(go.um_prefactor));
        fputs(", \"psi\": ", out);
        json_string(out, psi_name(go.psi_prefactor));
        fputs(", \"shear\": ", out);
        json_string(out, shear_name(go.shear));
        fputs("}, \"energy\": {", out);
        json_energy(out, &e);
        fputc('}', out);
        json_kv(out, "U_m", e.u_m, 1);
        json_kv(out, "U_psi", e.u_psi, 1);
        json_kv(out, "U_nonlin", e.u_nonlin, 1);
        json_kv(out, "total", e.total, 1);
        json_kv(out, "C_bar", cbar, 1);
        json_kv(out, "C_bar_plus_total", cbar + e.total, 1);
        fputs(", \"fvk\": {", out);
        json_kv(out, "stretch", f->stretch, 0);
        json_kv(out, "bend", f->bend, 1);
        json_kv(out, "substrate", f->substrate, 1);
        json_kv(out, "boundary", f->boundary, 1);
        json_kv(out, "total", f->total, 1);
        fputc('}', out);
        json_kv(out, "u_dom", udom, 1);
        json_kv(out, "u_dom_exact", udx, 1);
        json_kv(out, "fvk_minus_u_dom_exact", f->total - udx, 1);
        fputs(", \"variants\": [", out);
        for (int v = 0; v < 12; v++) {
            fputs(v ? ", {\"um\": " : "{\"um\": ", out);
            json_string(out, um_name(v & 1));
            fputs(", \"psi\": ", out);
            json_string(out, psi_name((v >> 1) & 1));
            fputs(", \"shear\": ", out);
            json_string(out, shear_name(v >> 2));
            fputs(", ", out);
            json_energy(out, &var[v]);
            fputc('}', out);
        }
        fputc(']', out);
        if (si.given) { /* the run's SI input (sheet.json) */
            const char *ek[] = {"U_m", "U_psi", "U_nonlin", "total"};
            const double ev[] = {e.u_m, e.u_psi, e.u_nonlin, e.total};
            const char *fk[] = {"stretch", "bend", "substrate", "boundary",
                                "total"};
            const double fv[] = {f->stretch, f->bend, f->substrate,
                                 f->boundary, f->total};
            cli_si_json_begin(out, &si);
            cli_si_json_length(out, &si, "R_in", 1.0);
            cli_si_json_length(out, &si, "rmin", r[0]);
            cli_si_json_length(out, &si, "rmax", r[st->nr - 1]);
            cli_si_json_energies(out, &si, "energy", ek, ev, 4);
            cli_si_json_energies(out, &si, "fvk", fk, fv, 5);
            cli_si_json_energy(out, &si, "u_dom", udom);
            cli_si_json_energy(out, &si, "u_dom_exact", udx);
            cli_si_json_end(out, &si);
        }
        fputs("}\n", out);
    } else {
        printf("GL of %s: grid %zu x %zu on [%g, %g] (relaxer %zu x %zu), "
               "carrier %d, band %d (%.4f of the power), background %s\n",
               o->dir, st->nr, wr_grid_ntheta(st->g), r[0], r[st->nr - 1],
               st->nr_in, st->nt_in, st->info.carrier, st->info.band,
               st->info.captured, o->relax_bg ? "relax" : "tft");
        printf("U_m %.10g  U_psi %.10g  U_nonlin %.10g  total %.10g  (%s, %s, "
               "%s)\n", e.u_m, e.u_psi, e.u_nonlin, e.total,
               um_name(go.um_prefactor), psi_name(go.psi_prefactor),
               shear_name(go.shear));
        printf("C_bar %.10g  C_bar + total %.10g\n", cbar, cbar + e.total);
        printf("FvK: total %.12g = stretch %.12g + bend %.12g + substrate "
               "%.12g + boundary %.12g\n", f->total, f->stretch, f->bend,
               f->substrate, f->boundary);
        printf("U_dom %.12g, exact %.12g, E_FvK - U_dom_exact %.6g\n", udom,
               udx, f->total - udx);
        if (si.given) {
            double J = si.u.energy;
            cli_si_text_units(stdout, &si);
            printf("SI: GL total %.6g J, FvK total %.6g J, U_dom_exact %.6g J\n",
                   e.total * J, f->total * J, udx * J);
        }
    }
    return fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
}

int cmd_gl_from(int argc, char **argv)
{
    struct fopts o;
    struct fstate st;
    memset(&o, 0, sizeof o);
    memset(&st, 0, sizeof st);
    if (parse(argc, argv, &o) != 0) {
        free(o.modes);
        return CLI_EXIT_USAGE;
    }
    int rc = gl_from_load(&o, &st);
    if (rc == 0)
        rc = o.response ? gl_response_report(&o, &st) : report(&o, &st);
    gl_from_free(&st);
    free(o.modes);
    return rc;
}
