/* `wrinkle gl`: minimise the Ginzburg-Landau energy U_m + U_psi + U_nonlin
 * (docs/theory.md Secs. 4-5; paper Eqs. 10, 15, 16) of a complex wrinkle
 * amplitude on a polar annulus with L-BFGS, then measure winding, phase
 * defects and modulation lengths and compare with Eq. 17. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "si_options.h"

void cli_gl_energy_usage(FILE *f)
{
    char hoop[64], hs[64], um[64], msq[64], sh[64], ump[64], psip[64];
    CLI_NAMES(hoop, gl_hoop, wr_gl_hoop);
    CLI_NAMES(hs, gl_hoop_strain, wr_gl_hoop_strain);
    CLI_NAMES(um, gl_um_form, wr_gl_um_form);
    CLI_NAMES(msq, gl_msq, wr_gl_msq);
    CLI_NAMES(sh, gl_shear, wr_gl_shear);
    CLI_NAMES(ump, gl_um_prefactor, wr_gl_um_prefactor);
    CLI_NAMES(psip, gl_psi_prefactor, wr_gl_psi_prefactor);
    fprintf(f,
"                  [--hoop %s] [--hoop-strain %s]\n"
"                  [--um %s] [--msq %s] [--eta E]\n"
"                  [--shear %s] [--um-pref %s] [--psi-pref %s]\n"
"                  [--prefactors published|si]\n",
            hoop, hs, um, msq, sh, ump, psip);
}

static void help(FILE *f)
{
    char bc[64];
    CLI_NAMES(bc, gl_bc, wr_gl_bc);
    fputs(
"usage: wrinkle gl --tau T --bond BO (--eps E | --sqrt-bo-eps S)\n"
"                  [--stretch Y] [--rout R]\n"
"                  [--poisson NU] --rmin R0 --rmax R1 --nr N --ntheta M\n"
"                  [--sector K] [--carrier MA]\n"
"                  [--init slaved|pure|random|local]\n"
"                  [--in FILE.npy] [--noise A] [--seed S] [--max-evals K]\n"
"                  [--max-seconds SEC] [--ftol X] [--xtol X]\n"
"                  [--lbfgs-pairs N] [--precond linear|none]\n"
"                  [--precond-every K] [--starts K] [--start-noise A]\n"
"                  [--start-seed S]\n", f);
    cli_gl_energy_usage(f);
    fprintf(f, "                  [--bc %s] [--gradcheck]\n", bc);
    fputs(
"                  [--progress] [--progress-every N] [--out psi.npy] [--json]\n"
"       wrinkle gl --thickness M --young PA --gamma-out N/M --rho-g N/M3\n"
"                  --rin M [--rout-m M] [--poisson NU]\n"
"                  (--tau T | --gamma-in N/M) --rmin R0 --rmax R1 [...]\n"
"       wrinkle gl --from RELAX_DIR [...]   (GL energy of a relaxed sheet;\n"
"                  see wrinkle gl --from X --help)\n"
"       wrinkle gl --response RELAX_DIR [--modes 1,2,3,6] [...]\n"
"                  (the quadratic-response test; see --from X --help)\n"
"\n"
"Minimises the coarse-grained energy of Psi(r, theta), zeta = Re[Psi\n"
"e^{i m_a theta}], on [R0, R1] x [0, 2 pi/K) (nr uniform radii, ntheta\n"
"angles) for the Lame set-up (units of R_in and gamma_in; Y/gamma_in\n"
"default 1e4).  --carrier defaults to round(m_bar) at the middle radius.\n"
"--init: slaved 2 r Phi / m_a (default), pure state of Eq. 13 about the\n"
"middle radius, random, or local (slaved with the local wrinkle number\n"
"of each ring set to round(m_bar)); --in reads Psi from a complex128 (nr, ntheta)\n"
".npy file instead.  --noise A adds seeded complex Gaussian noise of\n"
"amplitude A times the slaved scale (default 0; 1 for --init random).\n"
"Energy options (see include/wrinkle/gl.h; the defaults are the forms of\n"
"the quadratic-response test of docs/gl.md): hoop term nonlocal (default:\n"
"the relaxed in-plane energy of the whole sheet out to --rout, inf by\n"
"default), ring-averaged or pointwise; hoop strain exact (default) or\n"
"expanded (Eq. 15); U_m exact (default, regulariser --eta) or covariant;\n"
"m^2 prefactor m_bar^2 (default) or m_a^2; shear term none (default: the\n"
"exact hoop strain holds it), Eq. 15 (1/8) or SI (1/16); U_m prefactor\n"
"B (SI, default) or B/2 (Eq. 10); U_psi prefactors the SI's 1/4 and 1/2\n"
"(default) or Eq. 16's; --prefactors published selects the published\n"
"prefactors with the former local forms (ring hoop, expanded strain,\n"
"covariant U_m: wr_gl_options_published), --prefactors si the SI U_m and\n"
"U_psi prefactors; options after it override it;\n"
"radial ends natural (default) or Dirichlet (held at the slaved amplitude,\n"
"or at the --in field).\n"
"--max-evals K bounds L-BFGS evaluations (default 2000; 0: no\n"
"minimisation), --max-seconds its wall time (default none), --lbfgs-pairs\n"
"the correction pairs L-BFGS keeps (default 10).  --precond linear\n"
"(default) minimises over the preconditioned variables of docs/gl.md (the\n"
"quadratic part of the energy per azimuthal mode, banded in r), none over\n"
"Psi itself; --precond-every K rebuilds the preconditioner and restarts\n"
"L-BFGS every K evaluations (default 0: never).  --starts K > 1 is the\n"
"global strategy, a multistart: run 1 from the initial field, run k from\n"
"it plus complex noise of amplitude A (--start-noise, default 0.1) times\n"
"the slaved scale with seed S + k (--start-seed, default 1), the lowest\n"
"final state kept (iterations, evaluations and seconds of all runs).\n"
"--sqrt-bo-eps S gives\n"
"eps = S^2/Bo.\n"
"--gradcheck compares the exact gradient of a random field with central\n"
"differences on 256 random components.  --out writes Psi and the radii\n"
"(FILE_r.npy).  Progress goes to stderr at most once a second with\n"
"--progress (as for wrinkle relax), every N-th iteration with\n"
"--progress-every N.  Old spellings (--maxeval, --maxtime, --memory,\n"
"--progress N) are accepted with a deprecation note.\n"
"Exit status 0 if the run completed (status ok, maxiter, maxtime or\n"
"roundoff, reported in the output), 1 on failure, 2 on bad usage.\n", f);
    cli_si_help(f);
    fputs(
"gl: --rmin, --rmax (and the radii of the output) stay in units of R_in;\n"
"without --rout-m the sheet is unbounded (as --rout inf).  The JSON's \"si\"\n"
"has R_in, R_out, rmin, rmax, L (TFT), L_residual, lambda (lambda_bar) in m\n"
"and initial_energy, energy {U_m, U_psi, U_nonlin, total} in J.\n", f);
}

struct opts {
    wr_params p;
    int have_tau, have_bo, have_eps, have_rmin, have_rmax, have_nr, have_nt;
    double rmin, rmax, noise, ftol, xtol, maxtime, eta, sqrt_bo_eps;
    int have_sbe, progress_tty;
    double last_progress;
    long nr, nt, sector, carrier, seed, maxeval, memory, progress;
    long precond_every, starts, start_seed;
    double start_noise;
    int precond; /* wr_gl_precond */
    const char *init, *in, *out;
    wr_gl_options gl;
    int gradcheck, json, progress_number_follows;
    wr_warnings warn;
    cli_si si;       /* SI input (si_options.h) */
    int exit_status; /* of a refused parse: CLI_EXIT_USAGE if 0 */
};

/* Choose names[k] for v; error message listing the names and -1 if none
 * matches. */
int cli_gl_pick(const char *opt, const char *v, const char *const *names,
                int n, int *out)
{
    char list[256];
    size_t used = 0;
    for (int k = 0; k < n; k++)
        if (!strcmp(v, names[k])) {
            *out = k;
            return 0;
        }
    list[0] = '\0';
    for (int k = 0; k < n && used < sizeof list; k++)
        used += (size_t)snprintf(list + used, sizeof list - used, "%s%s",
                                 k ? ", " : "", names[k]);
    cli_error("gl: %s: '%s' is not one of %s", opt, v, list);
    return -1;
}

/* The energy options take the names of the library's tables (names.h);
 * --prefactors is a preset of three of them: published (eq10, eq16, eq15:
 * value 0 of each enum) or si (value 1 of each). */
int cli_gl_energy_option(const char *a, const char *v, wr_gl_options *o)
{
    wr_status s;
    if (!strcmp(a, "--hoop"))
        s = wr_gl_hoop_from_name(v, &o->hoop);
    else if (!strcmp(a, "--hoop-strain"))
        s = wr_gl_hoop_strain_from_name(v, &o->hoop_strain);
    else if (!strcmp(a, "--um"))
        s = wr_gl_um_form_from_name(v, &o->um_form);
    else if (!strcmp(a, "--msq"))
        s = wr_gl_msq_from_name(v, &o->msq);
    else if (!strcmp(a, "--shear"))
        s = wr_gl_shear_from_name(v, &o->shear);
    else if (!strcmp(a, "--um-pref"))
        s = wr_gl_um_prefactor_from_name(v, &o->um_prefactor);
    else if (!strcmp(a, "--psi-pref"))
        s = wr_gl_psi_prefactor_from_name(v, &o->psi_prefactor);
    else if (!strcmp(a, "--prefactors")) {
        static const char *const pf[] = {"published", "si"};
        int k = 0;
        if (cli_gl_pick(a, v, pf, 2, &k))
            return -1;
        if (k == 0) /* the published forms: wr_gl_options_published */
            return wr_gl_options_published(o) == WR_OK ? 0 : -1;
        o->um_prefactor = WR_GL_UM_PREF_SI; /* the SI prefactors only */
        o->psi_prefactor = WR_GL_PSI_PREF_SI;
        return 0;
    } else
        return 1; /* not an energy option */
    return cli_parse_name(a, s);
}

static int parse_choice(const char *a, const char *v, struct opts *o)
{
    int rc = cli_gl_energy_option(a, v, &o->gl);
    if (rc != 1)
        return rc;
    if (!strcmp(a, "--bc")) {
        rc = cli_parse_name(a, wr_gl_bc_from_name(v, &o->gl.bc_inner));
        o->gl.bc_outer = o->gl.bc_inner;
        return rc;
    }
    if (!strcmp(a, "--init")) {
        static const char *const in[] = {"slaved", "pure", "random", "local"};
        int k = 0;
        if (cli_gl_pick(a, v, in, 4, &k))
            return -1;
        o->init = in[k];
        return 0;
    }
    return 1; /* not a choice option */
}

static const cli_rename renames[] = {{"--maxeval", "--max-evals"},
                                     {"--maxtime", "--max-seconds"},
                                     {"--memory", "--lbfgs-pairs"},
                                     {"--progress", "--progress-every"}};

static int parse_value(const char *a, const char *v, void *user)
{
    struct opts *o = user;
    a = cli_renamed("gl", a, renames, sizeof renames / sizeof *renames);
    int si = cli_si_value(&o->si, a, v);
    if (si != 1)
        return si;
    if (!strcmp(a, "--sqrt-bo-eps")) {
        o->have_sbe = 1;
        return cli_parse_double(a, v, &o->sqrt_bo_eps);
    }
    if (!strcmp(a, "--tau")) { o->have_tau = 1; return cli_parse_double(a, v, &o->p.tau); }
    if (!strcmp(a, "--bond")) { o->have_bo = 1; return cli_parse_double(a, v, &o->p.bo); }
    if (!strcmp(a, "--eps")) { o->have_eps = 1; return cli_parse_double(a, v, &o->p.eps); }
    if (!strcmp(a, "--stretch")) return cli_parse_double(a, v, &o->p.stretch);
    if (!strcmp(a, "--rout")) return cli_parse_double_inf(a, v, &o->p.r_out);
    if (!strcmp(a, "--poisson")) return cli_parse_double(a, v, &o->p.nu);
    if (!strcmp(a, "--rmin")) { o->have_rmin = 1; return cli_parse_double(a, v, &o->rmin); }
    if (!strcmp(a, "--rmax")) { o->have_rmax = 1; return cli_parse_double(a, v, &o->rmax); }
    if (!strcmp(a, "--nr")) { o->have_nr = 1; return cli_parse_long(a, v, 2, 1L << 20, &o->nr); }
    if (!strcmp(a, "--ntheta")) { o->have_nt = 1; return cli_parse_long(a, v, 4, 1L << 24, &o->nt); }
    if (!strcmp(a, "--sector")) return cli_parse_long(a, v, 1, 1024, &o->sector);
    if (!strcmp(a, "--carrier")) return cli_parse_long(a, v, 1, 1L << 30, &o->carrier);
    if (!strcmp(a, "--seed")) return cli_parse_long(a, v, 0, 2147483647L, &o->seed);
    if (!strcmp(a, "--max-evals")) return cli_parse_long(a, v, 0, 2000000000L, &o->maxeval);
    if (!strcmp(a, "--lbfgs-pairs")) return cli_parse_long(a, v, 0, 1000, &o->memory);
    if (!strcmp(a, "--starts")) return cli_parse_long(a, v, 1, 1000000, &o->starts);
    if (!strcmp(a, "--start-seed")) return cli_parse_long(a, v, 0, 2147483647L, &o->start_seed);
    if (!strcmp(a, "--start-noise")) return cli_parse_double(a, v, &o->start_noise);
    if (!strcmp(a, "--precond-every"))
        return cli_parse_long(a, v, 0, 2000000000L, &o->precond_every);
    if (!strcmp(a, "--precond")) {
        wr_gl_precond pc;
        int rc = cli_parse_name(a, wr_gl_precond_from_name(v, &pc));
        if (rc == 0)
            o->precond = (int)pc;
        return rc;
    }
    if (!strcmp(a, "--progress-every")) return cli_parse_long(a, v, 0, 1L << 30, &o->progress);
    if (!strcmp(a, "--noise")) return cli_parse_double(a, v, &o->noise);
    if (!strcmp(a, "--max-seconds")) return cli_parse_double(a, v, &o->maxtime);
    if (!strcmp(a, "--ftol")) return cli_parse_double(a, v, &o->ftol);
    if (!strcmp(a, "--xtol")) return cli_parse_double(a, v, &o->xtol);
    if (!strcmp(a, "--eta")) return cli_parse_double(a, v, &o->eta);
    if (!strcmp(a, "--in")) { o->in = v; return 0; }
    if (!strcmp(a, "--out")) { o->out = v; return 0; }
    return parse_choice(a, v, o);
}

static int flag(const char *a, void *user);
static const cli_command gl_cmd = {"gl", help, flag, parse_value, 0};

/* Flags; "--progress" without a number after it (the old --progress N is
 * the value option --progress-every N, see renames). */
static int flag(const char *a, void *user)
{
    struct opts *o = user;
    if (!strcmp(a, "--gradcheck"))
        o->gradcheck = 1;
    else if (!strcmp(a, "--progress") && !o->progress_number_follows)
        o->progress = -1; /* at most once a second */
    else
        return 0;
    return 1;
}

static int parse(int argc, char **argv, struct opts *o)
{
    wr_params_default(&o->p);
    wr_gl_options_default(&o->gl);
    o->sector = 1;
    o->maxeval = 2000;
    o->memory = 10;
    o->precond = WR_GL_PRECOND_LINEAR;
    o->starts = 1;
    o->start_noise = 0.1;
    o->start_seed = 1;
    o->noise = -1;
    o->ftol = 1e-12;
    o->xtol = 1e-10;
    o->init = "slaved";
    for (int i = 1; i + 1 < argc; i++) /* the old --progress N */
        if (!strcmp(argv[i], "--progress") && argv[i + 1][0] >= '0' &&
            argv[i + 1][0] <= '9')
            o->progress_number_follows = 1;
    cli_si_init(&o->si);
    if (cli_parse_args(&gl_cmd, argc, argv, o, &o->json, NULL) != 0)
        return -1;
    int si = cli_si_resolve("gl", &o->si, o->p.tau, o->have_tau, o->p.nu,
                            INFINITY, 0, &o->p, &o->exit_status);
    if (si < 0)
        return -1;
    if (si)
        o->have_tau = o->have_bo = o->have_eps = 1;
    if (cli_sqrt_bo_eps("gl", &o->p, o->sqrt_bo_eps, o->have_sbe, &o->have_eps))
        return -1;
    if (!o->have_tau || !o->have_bo || !o->have_eps) {
        cli_error("gl: --tau, --bond and --eps (or --sqrt-bo-eps) are required");
        return -1;
    }
    if (!o->have_rmin || !o->have_rmax || !o->have_nr || !o->have_nt) {
        cli_error("gl: --rmin, --rmax, --nr and --ntheta are required");
        return -1;
    }
    if (o->out && cli_check_out_file("gl", "--out", o->out) != 0)
        return -1;
    if (o->noise == -1)
        o->noise = !strcmp(o->init, "random") ? 1.0 : 0.0;
    if (o->noise < 0) {
        cli_error("gl: --noise %g must be >= 0", o->noise);
        return -1;
    }
    return 0;
}

struct state {
    wr_grid *g;
    wr_gl *gl;
    double complex *psi;
    size_t n;
};

/* --progress-every N (progress = N > 0) or --progress (progress = -1: at
 * most one line a second). */
static int monitor(const wr_gl_iter_info *it, void *user)
{
    struct opts *o = user;
    int show = o->progress > 0 ? it->iteration % o->progress == 0
                               : cli_now() - o->last_progress >= 1.0;
    if (show) {
        o->last_progress = cli_now();
        fprintf(stderr, "gl: iter %ld evals %ld energy %.12g grad_inf %.3g "
                "t %.2fs\n", it->iteration, it->evaluations, it->energy,
                it->grad_inf, it->seconds);
    }
    return 0;
}

static int setup(struct opts *o, struct state *st)
{
    wr_status s;
    if ((s = cli_si_warnings(&o->si, &o->p, &o->warn)) != WR_OK)
        return cli_lib_error("gl", s);
    cli_warnings("gl", &o->warn);
    if (o->gl.carrier == 0 && o->carrier == 0) {
        double mb;
        if ((s = wr_m_bar(&o->p, 0.5 * (o->rmin + o->rmax), &mb)) != WR_OK)
            return cli_lib_error("gl: m_bar at the middle radius", s);
        o->carrier = lround(mb) > 0 ? lround(mb) : 1;
    }
    o->gl.carrier = (int)o->carrier;
    o->gl.eta = o->eta;
    wr_grid_params gp;
    wr_grid_params_default(&gp);
    gp.nr = (size_t)o->nr;
    gp.ntheta = (size_t)o->nt;
    gp.r_min = o->rmin;
    gp.r_max = o->rmax;
    gp.sector = (unsigned)o->sector;
    if ((s = wr_grid_create(&gp, &st->g)) != WR_OK)
        return cli_lib_error("gl: grid", s);
    if ((s = wr_gl_create_lame(st->g, &o->p, &o->gl, &st->gl)) != WR_OK)
        return cli_lib_error("gl: functional", s);
    st->n = gp.nr * gp.ntheta;
    st->psi = malloc(st->n * sizeof *st->psi);
    if (!st->psi) {
        cli_error("gl: out of memory");
        return CLI_EXIT_FAIL;
    }
    return 0;
}

/* Dirichlet ends (both, --bc dirichlet) are held at the slaved amplitude
 * 2 r Phi / m_a unless the field comes from --in. */
static void pin_ends(struct state *st)
{
    size_t nr = wr_grid_nr(st->g), nt = wr_grid_ntheta(st->g);
    const double *r = wr_grid_radii(st->g);
    double phi2[2];
    double *bg = malloc(nr * sizeof *bg);
    if (!bg)
        return;
    wr_gl_get_background(st->gl, NULL, bg, NULL, NULL, NULL);
    phi2[0] = bg[0];
    phi2[1] = bg[nr - 1];
    free(bg);
    wr_gl_options go;
    wr_gl_get_options(st->gl, &go);
    for (size_t j = 0; j < nt; j++) {
        st->psi[j] = 2.0 * r[0] * sqrt(phi2[0]) / go.carrier;
        st->psi[(nr - 1) * nt + j] = 2.0 * r[nr - 1] * sqrt(phi2[1]) / go.carrier;
    }
}

static int init_field(const struct opts *o, struct state *st)
{
    wr_status s;
    double scale = wr_gl_psi_scale(st->gl);
    if (o->in)
        s = wr_gl_psi_read(st->g, o->in, st->psi);
    else if (!strcmp(o->init, "pure"))
        s = wr_gl_init_pure(st->g, &o->p, 0.5 * (o->rmin + o->rmax),
                            o->gl.carrier, 1, st->psi, NULL);
    else if (!strcmp(o->init, "local"))
        s = wr_gl_init_local(st->gl, st->psi);
    else if (!strcmp(o->init, "random"))
        s = wr_gl_init_random(st->g, 0.0, 0, 0, st->psi);
    else
        s = wr_gl_init_slaved(st->gl, st->psi);
    if (s == WR_OK && o->noise > 0)
        s = wr_gl_init_random(st->g, o->noise * scale, (unsigned long)o->seed,
                              1, st->psi);
    if (s != WR_OK)
        return cli_lib_error("gl: initial field", s);
    if (o->gl.bc_inner == WR_GL_BC_DIRICHLET && !o->in)
        pin_ends(st);
    return 0;
}

static int gradcheck(const struct opts *o, struct state *st, double *err)
{
    double complex *x = malloc(st->n * sizeof *x);
    if (!x) {
        cli_error("gl: out of memory");
        return CLI_EXIT_FAIL;
    }
    wr_gl_init_slaved(st->gl, x);
    wr_status s = wr_gl_init_random(st->g, wr_gl_psi_scale(st->gl),
                                    (unsigned long)o->seed + 7919u, 1, x);
    if (s == WR_OK)
        s = wr_gl_gradcheck(st->gl, x, 256, (unsigned long)o->seed, err);
    free(x);
    return s == WR_OK ? 0 : cli_lib_error("gl: --gradcheck", s);
}

static const char *status_name(wr_status s)
{
    switch (s) {
    case WR_OK: return "ok";
    case WR_EMAXITER: return "maxiter";
    case WR_EMAXTIME: return "maxtime";
    case WR_ESTOPPED: return "stopped";
    case WR_EROUNDOFF: return "roundoff";
    case WR_ENUMERIC: return "numeric";
    default: return "failed";
    }
}

static void json_energy(FILE *f, const wr_gl_energy *e)
{
    fputs("{\"U_m\": ", f);
    json_number(f, e->u_m);
    fputs(", \"U_psi\": ", f);
    json_number(f, e->u_psi);
    fputs(", \"U_nonlin\": ", f);
    json_number(f, e->u_nonlin);
    fputs(", \"total\": ", f);
    json_number(f, e->total);
    fputc('}', f);
}

static void json_pairs(FILE *f, const double *r, const double *v, size_t n)
{
    fputc('[', f);
    int first = 1;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(v[i]))
            continue;
        fputs(first ? "[" : ", [", f);
        json_number(f, r[i]);
        fputs(", ", f);
        json_number(f, v[i]);
        fputc(']', f);
        first = 0;
    }
    fputc(']', f);
}

struct report {
    wr_gl_energy e0;
    wr_gl_min_result res;
    char msg[512];
    double gc;
    wr_gl_defect *def;
    size_t ndef, nstored;
    double *ell, *e17, *con;
    int *wind;
};

/* JSON "si": lengths (units of R_in) in m, energies in J. */
static void json_si(FILE *f, const struct opts *o, const struct report *R)
{
    double L = NAN, Lres = NAN, lb = NAN;
    if (!o->si.given)
        return;
    if (wr_tft_extent(&o->p, &L) != WR_OK)
        L = NAN;
    if (wr_tft_extent_residual(&o->p, -1.0, &Lres) != WR_OK)
        Lres = NAN;
    if (wr_lambda_bar(&o->p, &lb) != WR_OK)
        lb = NAN;
    const cli_si *si = &o->si;
    cli_si_json_begin(f, si);
    cli_si_json_length(f, si, "R_in", 1.0);
    cli_si_json_length(f, si, "R_out", o->p.r_out);
    cli_si_json_length(f, si, "rmin", o->rmin);
    cli_si_json_length(f, si, "rmax", o->rmax);
    cli_si_json_length(f, si, "L", L);
    cli_si_json_length(f, si, "L_residual", Lres);
    cli_si_json_length(f, si, "lambda", lb);
    const char *k[] = {"U_m", "U_psi", "U_nonlin", "total"};
    const wr_gl_energy *e[2] = {&R->e0, &R->res.energy};
    const char *name[2] = {"initial_energy", "energy"};
    for (int i = 0; i < 2; i++) {
        double v[] = {e[i]->u_m, e[i]->u_psi, e[i]->u_nonlin, e[i]->total};
        cli_si_json_energies(f, si, name[i], k, v, 4);
    }
    cli_si_json_end(f, si);
}

static void print_json(const struct opts *o, const struct state *st,
                       const struct report *R)
{
    FILE *f = stdout;
    const double *r = wr_grid_radii(st->g);
    size_t nr = wr_grid_nr(st->g);
    fputc('{', f);
    json_params(f, &o->p);
    fprintf(f, ", \"rmin\": %.17g, \"rmax\": %.17g, \"nr\": %ld, \"ntheta\": "
            "%ld, \"sector\": %ld, \"carrier\": %d, \"init\": ", o->rmin,
            o->rmax, o->nr, o->nt, o->sector, o->gl.carrier);
    json_string(f, o->in ? o->in : o->init);
    fputs(", \"initial_energy\": ", f);
    json_energy(f, &R->e0);
    fputs(", \"energy\": ", f);
    json_energy(f, &R->res.energy);
    fprintf(f, ", \"precond\": \"%s\", \"starts\": %ld, \"iterations\": %ld, "
            "\"evaluations\": %ld, \"status\": ",
            wr_gl_precond_name((wr_gl_precond)o->precond), o->starts,
            R->res.iterations, R->res.evaluations);
    json_string(f, status_name(R->res.status));
    fputs(", \"status_detail\": ", f);
    json_string(f, R->msg);
    fprintf(f, ", \"nlopt_result\": %d, \"grad_inf\": ", R->res.nlopt_result);
    json_number(f, R->res.grad_inf);
    fputs(", \"seconds\": ", f);
    json_number(f, R->res.seconds);
    fprintf(f, ", \"defect_count\": %zu, \"defects\": [", R->ndef);
    for (size_t k = 0; k < R->nstored; k++) {
        fputs(k ? ", {\"r\": " : "{\"r\": ", f);
        json_number(f, R->def[k].r);
        fputs(", \"theta\": ", f);
        json_number(f, R->def[k].theta);
        fprintf(f, ", \"charge\": %d}", R->def[k].charge);
    }
    fputs("], \"winding\": [", f);
    for (size_t i = 0; i < nr; i++)
        fprintf(f, i ? ", %d" : "%d", R->wind[i]);
    fputs("], \"ell_par_measured\": ", f);
    json_pairs(f, r, R->ell, nr);
    fputs(", \"modulation_contrast\": ", f);
    json_pairs(f, r, R->con, nr);
    fputs(", \"ell_par_eq17\": ", f);
    json_pairs(f, r, R->e17, nr);
    if (o->gradcheck) {
        fputs(", \"gradcheck_max_rel_err\": ", f);
        json_number(f, R->gc);
    }
    json_warnings(f, &o->warn);
    json_si(f, o, R);
    fputs("}\n", f);
}

static void print_text(const struct opts *o, const struct state *st,
                       const struct report *R)
{
    const double *r = wr_grid_radii(st->g);
    size_t nr = wr_grid_nr(st->g);
    printf("GL on [%g, %g] x %ld x %ld (sector %ld), carrier m_a = %d, "
           "init %s\n", o->rmin, o->rmax, o->nr, o->nt, o->sector,
           o->gl.carrier, o->in ? o->in : o->init);
    if (o->gradcheck)
        printf("gradcheck max rel err %.3e (256 components)\n", R->gc);
    char b[2][40];
    cli_si_text_units(stdout, &o->si);
    if (o->si.given)
        printf("SI: radii [%.6g, %.6g] R_in = [%.6g, %.6g] mm\n", o->rmin,
               o->rmax, 1e3 * o->rmin * o->si.u.length,
               1e3 * o->rmax * o->si.u.length);
    printf("initial  U_m %.10g  U_psi %.10g  U_nonlin %.10g  total %.10g%s\n",
           R->e0.u_m, R->e0.u_psi, R->e0.u_nonlin, R->e0.total,
           cli_si_joule(&o->si, R->e0.total, b[0]));
    printf("final    U_m %.10g  U_psi %.10g  U_nonlin %.10g  total %.10g%s\n",
           R->res.energy.u_m, R->res.energy.u_psi, R->res.energy.u_nonlin,
           R->res.energy.total, cli_si_joule(&o->si, R->res.energy.total, b[1]));
    printf("status %s (%s), nlopt %d, %ld iterations, %ld evaluations, "
           "grad_inf %.3g, %.2f s\n", status_name(R->res.status), R->msg,
           R->res.nlopt_result, R->res.iterations, R->res.evaluations,
           R->res.grad_inf, R->res.seconds);
    printf("defects %zu\n%10s %8s %12s %10s %12s\n", R->ndef, "r", "winding",
           "ell_meas", "contrast", "ell_eq17");
    size_t step = nr > 24 ? nr / 24 : 1;
    for (size_t i = 0; i < nr; i += step)
        printf("%10.5f %8d %12.5g %10.3g %12.5g\n", r[i], R->wind[i],
               R->ell[i], R->con[i], R->e17[i]);
}

/* On entry mode[i] = p_i (NaN if unmodulated); on return the contrast
 * 2 |c_p| / c_0 of that Fourier mode of |Psi|^2 along ring i (direct sum). */
static void contrast(const struct state *st, double *mode)
{
    size_t nr = wr_grid_nr(st->g), nt = wr_grid_ntheta(st->g);
    for (size_t i = 0; i < nr; i++) {
        if (!isfinite(mode[i]))
            continue;
        double complex cp = 0;
        double c0 = 0;
        for (size_t j = 0; j < nt; j++) {
            double complex z = st->psi[i * nt + j];
            double a = creal(z) * creal(z) + cimag(z) * cimag(z);
            c0 += a;
            cp += a * cexp(-I * mode[i] * wr_grid_theta(st->g, j));
        }
        mode[i] = c0 > 0 ? 2.0 * cabs(cp) / c0 : NAN;
    }
}

static int measure(struct state *st, struct report *R)
{
    size_t nr = wr_grid_nr(st->g);
    R->ell = malloc(nr * sizeof *R->ell);
    R->e17 = malloc(nr * sizeof *R->e17);
    R->con = malloc(nr * sizeof *R->con);
    R->wind = malloc(nr * sizeof *R->wind);
    if (!R->ell || !R->e17 || !R->con || !R->wind) {
        cli_error("gl: out of memory");
        return CLI_EXIT_FAIL;
    }
    wr_status s;
    if ((s = wr_gl_defects(st->g, st->psi, NULL, 0, &R->ndef)) != WR_OK)
        return cli_lib_error("gl: defects", s);
    R->nstored = R->ndef < 10000 ? R->ndef : 10000;
    R->def = malloc((R->nstored ? R->nstored : 1) * sizeof *R->def);
    if (!R->def) {
        cli_error("gl: out of memory");
        return CLI_EXIT_FAIL;
    }
    size_t cnt;
    if ((s = wr_gl_defects(st->g, st->psi, R->def, R->nstored, &cnt)) != WR_OK ||
        (s = wr_gl_winding(st->g, st->psi, R->wind)) != WR_OK ||
        (s = wr_gl_modulation_length(st->g, st->psi, R->ell, R->con)) != WR_OK ||
        (s = wr_gl_ell_par_eq17(st->gl, R->e17)) != WR_OK)
        return cli_lib_error("gl: measurements", s);
    contrast(st, R->con);
    return 0;
}

static int run(struct opts *o, struct state *st, struct report *R)
{
    int rc;
    if ((rc = setup(o, st)) != 0 || (rc = init_field(o, st)) != 0)
        return rc;
    if (o->gradcheck && (rc = gradcheck(o, st, &R->gc)) != 0)
        return rc;
    wr_status s = wr_gl_eval(st->gl, st->psi, &R->e0, NULL);
    if (s != WR_OK)
        return cli_lib_error("gl: initial energy", s);
    R->msg[0] = '\0';
    if (o->maxeval > 0) {
        wr_gl_min_options mo;
        wr_gl_min_options_default(&mo);
        mo.maxeval = o->maxeval;
        mo.maxtime = o->maxtime;
        mo.ftol_rel = o->ftol;
        mo.xtol_rel = o->xtol;
        mo.memory = (int)o->memory;
        mo.precond = o->precond;
        mo.precond_every = o->precond_every;
        mo.starts = (int)o->starts;
        mo.start_noise = o->start_noise;
        mo.start_seed = (unsigned long)o->start_seed;
        mo.monitor = o->progress != 0 ? monitor : NULL;
        mo.user = o;
        o->last_progress = cli_now();
        s = wr_gl_minimize(st->gl, st->psi, &mo, &R->res);
        snprintf(R->msg, sizeof R->msg, "%s",
                 s == WR_OK ? "converged" : wr_last_error());
        if (s == WR_EINVAL)
            return cli_lib_error("gl: minimiser", s);
        if (s != WR_OK && s != WR_EMAXITER && s != WR_EMAXTIME &&
            s != WR_EROUNDOFF)
            rc = CLI_EXIT_FAIL;
    } else {
        R->res.energy = R->e0;
        R->res.status = WR_OK;
        snprintf(R->msg, sizeof R->msg, "not minimised (--maxeval 0)");
        double complex *g = malloc(st->n * sizeof *g);
        if (g && wr_gl_eval(st->gl, st->psi, &R->e0, g) == WR_OK) {
            for (size_t k = 0; k < st->n; k++)
                R->res.grad_inf = fmax(R->res.grad_inf,
                                       fmax(fabs(creal(g[k])), fabs(cimag(g[k]))));
        }
        free(g);
    }
    int mrc = measure(st, R);
    if (mrc != 0)
        return mrc;
    if (o->out && (s = wr_gl_psi_write(st->g, o->out, NULL, st->psi)) != WR_OK)
        return cli_lib_error("gl: --out", s);
    if (o->json)
        print_json(o, st, R);
    else
        print_text(o, st, R);
    if (fflush(stdout) != 0)
        rc = CLI_EXIT_FAIL;
    return rc;
}

int cmd_gl(int argc, char **argv)
{
    if (cli_has_option(&gl_cmd, argc, argv, "--from") ||
        cli_has_option(&gl_cmd, argc, argv, "--response"))
        return cmd_gl_from(argc, argv);
    struct opts o;
    struct state st;
    struct report R;
    memset(&o, 0, sizeof o);
    memset(&st, 0, sizeof st);
    memset(&R, 0, sizeof R);
    if (parse(argc, argv, &o) != 0) {
        cli_si_free(&o.si);
        return o.exit_status ? o.exit_status : CLI_EXIT_USAGE;
    }
    int rc = run(&o, &st, &R);
    cli_si_free(&o.si);
    free(R.def);
    free(R.ell);
    free(R.e17);
    free(R.con);
    free(R.wind);
    free(st.psi);
    wr_gl_destroy(st.gl);
    wr_grid_destroy(st.g);
    return rc;
}
