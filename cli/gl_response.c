/* `wrinkle gl --response RELAX_DIR`: the quadratic-response test of the GL
 * functional against the relaxed FvK sheet (docs/gl.md; physics.md
 * Sec. 9.3 (c)).
 *
 * The sheet's zeta is perturbed by an amplitude modulation of azimuthal
 * mode n that keeps the ring mean of |Psi|^2,
 *     zeta -> zeta (1 + a w(r) cos n theta) / sqrt(1 + a^2 w(r)^2 / 2),
 * w = 1 (the whole sheet) or sin^2 over a radial band; the in-plane field
 * is re-eliminated exactly (wr_relax_eliminate_inplane) and
 *     c_fvk(n) = (E(a) + E(-a) - 2 E(0)) / (2 a^2)
 * from symmetric differences (again with 2a, as a check of the quadratic
 * regime).  The demodulated Psi of the same sheet, perturbed by the same
 * factor, gives c_gl(n) for the options given and for every hoop form x
 * U_m form x prefactor pair. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "gl_from.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define TRY(x)                                                               \
    do {                                                                     \
        wr_status s_ = (x);                                                  \
        if (s_ != WR_OK)                                                     \
            return s_;                                                       \
    } while (0)

static double window(const struct fopts *o, double r)
{
    if (!isfinite(o->rb0))
        return 1.0;
    if (r <= o->rb0 || r >= o->rb1)
        return 0.0;
    double s = sin(M_PI * (r - o->rb0) / (o->rb1 - o->rb0));
    return s * s;
}

/* The perturbation's factor on Psi at (r, theta): the amplitude
 * modulation (real), or the phase modulation e^{i a w sin n theta}. */
static double complex factor(const struct fopts *o, double r, double th,
                             int n, double a)
{
    double w = window(o, r);
    if (o->phase)
        return cexp(I * a * w * sin(n * th));
    return (1.0 + a * w * cos(n * th)) / sqrt(1.0 + 0.5 * a * a * w * w);
}

/* The perturbed zeta: zeta times the amplitude factor, or zeta plus
 * Re[Psi (f - 1) e^{i m_a theta}] for the phase modulation (Psi the
 * demodulated field, on the relaxer's grid). */
static void perturb_zeta(const struct fopts *o, const struct fstate *st,
                         int n, double a, double *z)
{
    const size_t nr = st->nr_in, nt = st->nt_in;
    const double ma = (double)st->info.carrier;
    for (size_t i = 0; i < nr; i++)
        for (size_t j = 0; j < nt; j++) {
            const double th = 2.0 * M_PI * (double)j / (double)nt;
            const double complex f = factor(o, st->r_in[i], th, n, a);
            const size_t k = i * nt + j;
            if (!o->phase) {
                z[k] = st->z[k] * creal(f);
                continue;
            }
            const double complex ps = (i >= st->i0 && i < st->i0 + st->nr)
                                          ? st->psi[(i - st->i0) * nt + j]
                                          : 0.0;
            z[k] = st->z[k] + creal(ps * (f - 1.0) * cexp(I * ma * th));
        }
}

/* The sheet at zeta (u from the baseline), in-plane field eliminated. */
static wr_status fvk_energy(struct fstate *st, const double *ur,
                            const double *ut, const double *z, double *buf,
                            double *E, double *res)
{
    const size_t m = st->nr_in * st->nt_in;
    TRY(wr_relax_set_state(st->rx, ur, ut, z));
    TRY(wr_relax_eliminate_inplane(st->rx, res));
    TRY(wr_relax_get_state(st->rx, buf, buf + m, buf + 2 * m));
    wr_relax_energy e;
    TRY(wr_relax_energy_eval(st->rx, buf, buf + m, buf + 2 * m, &e, NULL,
                                NULL, NULL));
    *E = e.total;
    return WR_OK;
}

static wr_status fvk_response(const struct fopts *o, struct fstate *st,
                              double *c, double *c2, double *res_max)
{
    const size_t nr = st->nr_in, nt = st->nt_in, m = nr * nt;
    double *u0 = malloc(2 * m * sizeof *u0), *z = malloc(m * sizeof *z);
    double *buf = malloc(3 * m * sizeof *buf);
    wr_status s = WR_OK;
    if (!u0 || !z || !buf) {
        s = WR_ENOMEM;
        goto done;
    }
    double E0, res;
    *res_max = 0.0;
    if ((s = fvk_energy(st, st->ur, st->ut, st->z, buf, &E0, &res)) != WR_OK)
        goto done;
    *res_max = res;
    memcpy(u0, buf, 2 * m * sizeof *u0);
    for (size_t k = 0; k < o->nmodes; k++) {
        const int n = (int)o->modes[k];
        double e[4];
        const double as[4] = {o->amp, -o->amp, 2 * o->amp, -2 * o->amp};
        for (int t = 0; t < 4; t++) {
            perturb_zeta(o, st, n, as[t], z);
            if ((s = fvk_energy(st, u0, u0 + m, z, buf, &e[t], &res)) != WR_OK)
                goto done;
            *res_max = fmax(*res_max, res);
        }
        c[k] = (e[0] + e[1] - 2.0 * E0) / (2.0 * o->amp * o->amp);
        c2[k] = (e[2] + e[3] - 2.0 * E0) / (8.0 * o->amp * o->amp);
    }
done:
    free(u0);
    free(z);
    free(buf);
    return s;
}

/* c_gl per mode (total and the three terms) for options go. */
static wr_status gl_response(const struct fopts *o, const struct fstate *st,
                             const wr_gl_options *go, double *c,
                             double (*parts)[3])
{
    wr_gl *gl = NULL;
    TRY(gl_from_make(o, st, go, &gl));
    const size_t nr = st->nr, nt = wr_grid_ntheta(st->g), m = nr * nt;
    const double *r = wr_grid_radii(st->g);
    double complex *p = malloc(m * sizeof *p);
    wr_status s = p ? WR_OK : WR_ENOMEM;
    wr_gl_energy e0;
    if (s == WR_OK)
        s = wr_gl_eval(gl, st->psi, &e0, NULL);
    for (size_t k = 0; k < o->nmodes && s == WR_OK; k++) {
        const int n = (int)o->modes[k];
        wr_gl_energy e[2];
        for (int t = 0; t < 2 && s == WR_OK; t++) {
            const double a = t ? -o->amp : o->amp;
            for (size_t i = 0; i < nr; i++)
                for (size_t j = 0; j < nt; j++)
                    p[i * nt + j] = st->psi[i * nt + j] *
                                    factor(o, r[i], 2.0 * M_PI * (double)j /
                                           (double)nt, n, a);
            s = wr_gl_eval(gl, p, &e[t], NULL);
        }
        if (s != WR_OK)
            break;
        const double d = 2.0 * o->amp * o->amp;
        c[k] = (e[0].total + e[1].total - 2.0 * e0.total) / d;
        if (parts) {
            parts[k][0] = (e[0].u_m + e[1].u_m - 2.0 * e0.u_m) / d;
            parts[k][1] = (e[0].u_psi + e[1].u_psi - 2.0 * e0.u_psi) / d;
            parts[k][2] = (e[0].u_nonlin + e[1].u_nonlin - 2.0 * e0.u_nonlin) / d;
        }
    }
    free(p);
    wr_gl_destroy(gl);
    return s;
}

/* The variants of the JSON: hoop (3) x U_m form (2) x U_m prefactor (2) x
 * U_psi (2) x hoop strain (2: expanded, exact) x shear (2: none, SI; the
 * Eq. 15 shear only as the chosen option); the text table's hoop columns are
 * the chosen options with each hoop form. */
#define NVAR 96

static void variant(const wr_gl_options *go, int v, wr_gl_options *vo)
{
    *vo = *go;
    vo->hoop = (wr_gl_hoop)(v % 3);
    vo->um_form = (wr_gl_um_form)((v / 3) % 2);
    vo->um_prefactor = (wr_gl_um_prefactor)((v / 6) % 2);
    vo->psi_prefactor = (wr_gl_psi_prefactor)((v / 12) % 2);
    vo->hoop_strain = (wr_gl_hoop_strain)((v / 24) % 2);
    vo->shear = (v / 48) % 2 ? WR_GL_SHEAR_SI : WR_GL_SHEAR_NONE;
}

/* The form options of o as JSON members (no braces). */
static void json_forms(FILE *out, const wr_gl_options *o)
{
    const char *k[6] = {"hoop", "hoop_strain", "shear", "um_form", "um", "psi"};
    const char *v[6] = {wr_gl_hoop_name(o->hoop),
                        wr_gl_hoop_strain_name(o->hoop_strain),
                        wr_gl_shear_name(o->shear),
                        wr_gl_um_form_name(o->um_form),
                        wr_gl_um_prefactor_name(o->um_prefactor),
                        wr_gl_psi_prefactor_name(o->psi_prefactor)};
    for (int t = 0; t < 6; t++) {
        fprintf(out, "%s\"%s\": ", t ? ", " : "", k[t]);
        json_string(out, v[t]);
    }
}

int gl_response_report(const struct fopts *o, struct fstate *st)
{
    const size_t nm = o->nmodes;
    double *cf = calloc(nm, sizeof *cf), *cf2 = calloc(nm, sizeof *cf2);
    double *cg = calloc(nm, sizeof *cg), *cv = calloc(NVAR * nm, sizeof *cv);
    double (*parts)[3] = calloc(nm, sizeof *parts);
    double *ch = calloc(3 * nm, sizeof *ch); /* the three hoop forms */
    int rc = CLI_EXIT_FAIL;
    if (!cf || !cf2 || !cg || !cv || !parts || !ch) {
        cli_error("gl: out of memory");
        goto done;
    }
    /* modes below the Nyquist index of both grids (and an int) */
    const size_t ntmin = st->nt_in < wr_grid_ntheta(st->g) ? st->nt_in
                                                             : wr_grid_ntheta(st->g);
    for (size_t k = 0; k < nm; k++)
        if (!(o->modes[k] < 0.5 * (double)ntmin)) {
            cli_error("gl: --modes %g must be below ntheta/2 = %zu (the grid "
                      "cannot carry it)", o->modes[k], ntmin / 2);
            rc = CLI_EXIT_USAGE;
            goto done;
        }
    double res;
    wr_status s = fvk_response(o, st, cf, cf2, &res);
    if (s == WR_ENOMEM && !strstr(wr_last_error(), "memory")) {
        cli_error("gl --response: out of memory");
        goto done;
    }
    if (s != WR_OK) {
        rc = cli_lib_error("gl --response: FvK", s);
        if (s == WR_EINVAL) /* e.g. a checkpoint without the preconditioner */
            rc = CLI_EXIT_FAIL;
        goto done;
    }
    wr_gl_options go = o->gl;
    go.carrier = st->info.carrier;
    if ((s = gl_response(o, st, &go, cg, parts)) != WR_OK) {
        rc = cli_lib_error("gl --response: GL", s);
        goto done;
    }
    for (int v = 0; v < NVAR; v++) {
        wr_gl_options vo;
        variant(&go, v, &vo);
        if ((s = gl_response(o, st, &vo, cv + (size_t)v * nm, NULL)) != WR_OK) {
            rc = cli_lib_error("gl --response: GL variant", s);
            goto done;
        }
    }
    for (int h = 0; h < 3; h++) { /* the chosen options, each hoop form */
        wr_gl_options vo = go;
        vo.hoop = (wr_gl_hoop)h;
        if ((s = gl_response(o, st, &vo, ch + (size_t)h * nm, NULL)) != WR_OK) {
            rc = cli_lib_error("gl --response: GL hoop form", s);
            goto done;
        }
    }
    const double *r = wr_grid_radii(st->g);
    FILE *out = stdout;
    if (o->json) {
        fputs("{\"response_of\": ", out);
        json_string(out, o->dir);
        fprintf(out, ", \"relax_grid\": [%zu, %zu], \"gl_grid\": [%zu, %zu], "
                "\"carrier\": %d, \"amplitude\": ", st->nr_in, st->nt_in, st->nr,
                wr_grid_ntheta(st->g), st->info.carrier);
        json_number(out, o->amp);
        fputs(", \"perturb\": ", out);
        json_string(out, o->phase ? "phase" : "amplitude");
        fputs(", \"rband\": ", out);
        if (isfinite(o->rb0)) {
            fputc('[', out);
            json_number(out, o->rb0);
            fputs(", ", out);
            json_number(out, o->rb1);
            fputc(']', out);
        } else {
            fputs("null", out);
        }
        fputs(", \"background\": ", out);
        json_string(out, o->relax_bg ? "relax" : "tft");
        fputs(", \"inplane_residual\": ", out);
        json_number(out, res);
        fputs(", \"options\": {", out);
        json_forms(out, &go);
        fputs("}, \"response\": [", out);
        for (size_t k = 0; k < nm; k++) {
            fprintf(out, "%s{\"n\": %d, \"c_fvk\": ", k ? ", " : "",
                    (int)o->modes[k]);
            json_number(out, cf[k]);
            fputs(", \"c_fvk_2a\": ", out);
            json_number(out, cf2[k]);
            fputs(", \"c_gl\": ", out);
            json_number(out, cg[k]);
            fputs(", \"ratio\": ", out);
            json_number(out, cg[k] / cf[k]);
            fputs(", \"parts\": {\"U_m\": ", out);
            json_number(out, parts[k][0]);
            fputs(", \"U_psi\": ", out);
            json_number(out, parts[k][1]);
            fputs(", \"U_nonlin\": ", out);
            json_number(out, parts[k][2]);
            fputs("}, \"variants\": [", out);
            for (int v = 0; v < NVAR; v++) {
                wr_gl_options vo;
                variant(&go, v, &vo);
                fputs(v ? ", {" : "{", out);
                json_forms(out, &vo);
                fputs(", \"c_gl\": ", out);
                json_number(out, cv[(size_t)v * nm + k]);
                fputs(", \"ratio\": ", out);
                json_number(out, cv[(size_t)v * nm + k] / cf[k]);
                fputc('}', out);
            }
            fputs("]}", out);
        }
        fputs("]}\n", out);
    } else {
        printf("quadratic response of %s: GL grid %zu x %zu on [%g, %g], "
               "carrier %d, a = %g, %s, background %s, in-plane residual "
               "%.2g\n", o->dir, st->nr, wr_grid_ntheta(st->g), r[0],
               r[st->nr - 1], st->info.carrier, o->amp,
               isfinite(o->rb0) ? (o->phase ? "phase, band" : "band")
                                : (o->phase ? "phase, whole sheet" : "whole sheet"),
               o->relax_bg ? "relax" : "tft", res);
        printf("c_gl/c_fvk with U_m %s, prefactors %s/%s, hoop strain %s, "
               "shear %s:\n", wr_gl_um_form_name(go.um_form),
               wr_gl_um_prefactor_name(go.um_prefactor),
               wr_gl_psi_prefactor_name(go.psi_prefactor),
               wr_gl_hoop_strain_name(go.hoop_strain),
               wr_gl_shear_name(go.shear));
        printf("  n       c_fvk   c_fvk(2a)        c_gl   ratio    ring  "
               "pointwise  nonlocal\n");
        for (size_t k = 0; k < nm; k++) {
            double rv[3];
            for (int h = 0; h < 3; h++)
                rv[h] = ch[(size_t)h * nm + k] / cf[k];
            printf("%3d  %10.4e  %10.4e  %10.4e  %6.3f  %6.3f  %9.3f  %8.3f\n",
                   (int)o->modes[k], cf[k], cf2[k], cg[k], cg[k] / cf[k], rv[0],
                   rv[1], rv[2]);
        }
    }
    rc = fflush(stdout) == 0 ? CLI_EXIT_OK : CLI_EXIT_FAIL;
done:
    free(cf);
    free(cf2);
    free(cg);
    free(cv);
    free(parts);
    free(ch);
    return rc;
}
