/* `wrinkle relax`: relax a Foppl-von Karman annulus of the Lamé set-up to a
 * wrinkle pattern with the explicit relaxer (include/wrinkle/relax.h,
 * docs/theory.md Sec. 6) and write zeta, u_r, u_theta, radii (.npy), the
 * deformed sheet (.vts), the energy history (.csv) and a checkpoint. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli_options.h"
#include "si_options.h"

/* The relaxer's options are the library's (its table); this command's
 * grid is the automatic one (wr_relax_resolution) unless given. */
static void relax_defaults(wr_relax_options *o)
{
    wr_relax_options_default(o);
    o->nr = o->ntheta = 0;
}

static const cli_option_note relax_notes[] = {
    {"nr", "radial nodes", "automatic, see above"},
    {"ntheta", "azimuthal nodes", "automatic"}};

static void help(FILE *f)
{
    const wr_option_table *t = wr_relax_options_table();
    fputs(
"usage: wrinkle relax --tau T --bond BO (--eps E | --sqrt-bo-eps S)\n"
"                     [--stretch Y] [--poisson NU] [--rout R]\n"
"                     [--max-steps K] [--ftol F] [--etol F] [--max-seconds S]\n"
"                     [--converge either|both] [--out DIR]\n"
"                     [--checkpoint-every K] [--progress] [--json] [--force]\n"
"                     [--multilevel L] [--protocol NAME[:PARAMS] | help]\n", f);
    cli_option_usage(f, t, "                     ");
    fputs(
"       wrinkle relax --thickness M --young PA --gamma-out N/M --rho-g N/M3\n"
"                     --rin M [--rout-m M] [--poisson NU]\n"
"                     (--tau T | --gamma-in N/M) [grid and run options]\n"
"       wrinkle relax --resume FILE [run options] [--out DIR]\n"
"       wrinkle relax --start-from FILE [--nr N] [--ntheta M] [options]\n"
"\n"
"--protocol NAME[:PARAMS] (default seed): the path to the relaxed state\n"
"(protocol.h, docs/relax.md \"Protocols\"): seed, ramp[:N], anneal[:K],\n"
"multistart[:K], lowest[:K]; every stage is relaxed to the stopping rule,\n"
"the lowest converged state at the target is kept; --protocol help lists\n"
"them with their parameters.  Not with --multilevel or --start-from; a\n"
"protocol's checkpoint (checkpoint.wrc with checkpoint.wrc.protocol and\n"
"checkpoint.wrc.best) resumes it mid-way with --resume.\n"
"--bending kirchhoff: (B/2)(lap zeta)^2 - B (1 - nu) det(grad grad zeta),\n"
"the Kirchhoff plate (its free edge is an ABAQUS shell's); laplacian:\n"
"(B/2)(lap zeta)^2 alone (bending Poisson ratio 1).\n"
"\n"
"Explicit relaxation (--integrator auto: damped velocity Verlet with the\n"
"preconditioner, FIRE 2.0 with diagonal masses) of\n"
"the FvK energy of the annulus [1, R_out] pulled by gamma_in = 1 at r = 1\n"
"and gamma_out = 1/tau at R_out, on a Winkler substrate K = Bo, bending\n"
"B = eps, stretching Y (library units R_in = 1, gamma_in = 1).\n"
"Defaults: those of the library (wr_params_default, as for wrinkle tft and\n"
"wrinkle gl): --stretch 1e4, --poisson 0.3; the relaxer needs a finite\n"
"sheet: --rout 10 (tft and gl: inf); --max-steps 200000, --ftol 1e-4,\n"
"--etol 1e-6 (relative\n"
"energy change over the last 1000 steps; 0: no energy criterion),\n"
"--converge both (converged when force_inf <= ftol and the energy change\n"
"<= etol, so never before 1000 steps; either: when one of them holds, the\n"
"old default, which stops on the force while the pattern still moves),\n"
"--out relax-out; the relaxer's options below.  --precond linear uses the\n"
"linearised discrete operator as the mass matrix, refreshed from the\n"
"current state every --precond-every steps; none: diagonal masses; hoop:\n"
"linear plus the relaxed stiffness of the hoop strain, modes 0..2, that a\n"
"change of the wrinkle pattern forces, a Woodbury term rebuilt at each\n"
"refresh, docs/relax.md.  The automatic --dt-init and --dt-max are\n"
"0.25/0.25 in P-time with the preconditioner, 0.3/0.3 with hoop, 0.1/0.5\n"
"with diagonal masses.  --multilevel L (1..6) relaxes first\n"
"on grids coarser by 2, 4, .. 2^(L-1) in each direction and carries each\n"
"result to the next grid (spectral in theta, cubic in r); steps and seconds\n"
"then count all levels.  The default, --multilevel auto (or 0), relaxes\n"
"first on the automatic grid nr0 x nt0 when --nr - 1 >= 2 (nr0 - 1) and\n"
"--ntheta >= 2 nt0 (one jump, e.g. 251 x 729 to 1004 x 2916), else not at\n"
"all (JSON key levels: the grids relaxed); --max-seconds then covers both\n"
"grids and --max-steps applies to each, and a stop on the first grid still\n"
"writes the outputs on the second.  --nr and --ntheta\n"
"default to a resolution from the TFT extent L and lambda_bar: ntheta >=\n"
"4 m_bar(L) (at least 64), radial spacing <= min(lambda_bar/8, 0.02) over\n"
"[1, 1.25 L], geometric beyond.  --resume continues a checkpoint\n"
"bit-identically (parameters and grid come from the file; only run\n"
"options may be given) and writes its outputs in FILE's directory unless\n"
"--out is given (stderr names it).  --start-from carries a checkpoint's state to a new\n"
"grid (default twice the checkpoint's in each direction; spectral in theta,\n"
"cubic in r) and relaxes on it.  --max-steps counts all steps of a grid,\n"
"across resumes (each grid of --multilevel and each --protocol stage has\n"
"its own).\n"
"", f);
    fputs(
"Outputs in DIR: zeta.npy, u_r.npy, u_theta.npy ([nr][ntheta]),\n"
"radii.npy, sheet.vts, energy.csv, sheet.json (the parameters, read by\n"
"wrinkle analyze DIR and wrinkle plot DIR), run.json (the JSON report\n"
"below, also without --json), checkpoint.wrc (written at the end,\n"
"every K steps with --checkpoint-every, and on SIGINT).  Progress goes to\n"
"stderr at most once a second (if stderr is a terminal, or --progress).\n"
"DIR is checked before any work: a file that is not a directory is\n"
"refused, and so is a directory holding a run's outputs unless --force\n"
"(or unless --resume continues in place), and so is a missing parent or\n"
"an unreadable --resume / --start-from FILE.\n"
"Exit status 0 if converged, 1 otherwise (outputs are still written).\n"
"JSON keys: status (converged, max_steps, max_seconds, interrupted;\n"
"earlier versions wrote converged_force or converged_energy), stop (the\n"
"criteria that held: force, energy, force_and_energy; else steps, time,\n"
"monitor),\n"
"steps, seconds, energy, force_inf,\n"
"energy_change, the relaxer's options ", f);
    cli_option_keys(f, t);
    fputs(",\nprecond_refreshes, "
"precond_seconds, levels, L_measured, L_fit (wr_analysis_extent with the sheet's\n"
"flat floor; null: no wrinkles), L_tft, L_residual\n"
"(wr_tft_extent_residual), class (flat, defect-free, defect-rich), m_of_r\n"
"([r, dominant mode] of the wrinkled rings r <= L_measured), zeta_max,\n"
"warnings (plausibility, also on stderr), protocol (its spec),\n"
"stages ([{name, tau, energy, steps, seconds, converged, stop}], one per\n"
"stage; the seeded run is one stage).\n", f);
    cli_si_help(f);
    fputs(
"relax: without --rout-m, R_out = 10 R_in (as --rout 10).  The JSON's \"si\"\n"
"has R_in, R_out, L_measured, L_fit, L_tft, L_residual, lambda (lambda_bar),\n"
"zeta_max in m and energy {stretch, bend, substrate, boundary, total} in J;\n"
"sheet.json keeps the SI input, so that --resume, --start-from and\n"
"wrinkle analyze DIR report in SI too.\n"
"\n"
"Relaxer options (wr_relax_options, include/wrinkle/relax.h; not with\n"
"--resume):\n", f);
    wr_relax_options d;
    relax_defaults(&d);
    cli_option_help(f, t, &d, relax_notes,
                    sizeof relax_notes / sizeof *relax_notes);
}

struct opts {
    wr_params p;
    wr_relax_options o;
    wr_relax_run_options ro;
    int have_tau, have_bo, have_eps, json, progress, physics_given, physics_any;
    int bending_given; /* --bending: else --start-from keeps the file's */
    int force, have_sbe;
    double sqrt_bo_eps;
    long levels;
    const char *out, *resume, *start_from, *protocol;
    char *out_alloc; /* the checkpoint's directory: --resume without --out */
    int protocol_help;
    wr_protocol_options po;
    wr_warnings warn;
    cli_si si;       /* SI input (si_options.h), or the run's sheet.json */
    int exit_status; /* of a refused parse: CLI_EXIT_USAGE if 0 */
};

static volatile sig_atomic_t interrupted = 0;
static void on_sigint(int sig)
{
    (void)sig;
    interrupted = 1;
}

static int parse_u64(const char *a, const char *v, long min, uint64_t *out)
{
    long x;
    if (cli_parse_long(a, v, min, 4000000000000000000L, &x))
        return -1;
    *out = (uint64_t)x;
    return 0;
}

/* --protocol NAME[:PARAMS] (the library's specs, protocol.h) or help. */
static int parse_protocol(const char *a, const char *v, struct opts *o)
{
    if (!strcmp(v, "help")) {
        o->protocol_help = 1;
        return 0;
    }
    o->protocol = v;
    return cli_parse_name(a, wr_protocol_parse(v, &o->po));
}

static void protocol_help(void)
{
    printf("protocols (wrinkle relax --protocol NAME[:PARAMS]; PARAMS a bare "
           "number for the first parameter or key=value,...):\n");
    for (int k = 0; wr_protocol_name(k); k++)
        printf("  %-11s %s\n", wr_protocol_name(k), wr_protocol_doc(k));
}

/* Options that shape the physics or the grid (not allowed with --resume). */
static int parse_physics(const char *a, const char *v, struct opts *o, int *rc)
{
    *rc = 0;
    o->physics_given = 1;
    if (!strcmp(a, "--tau")) {
        *rc = cli_parse_double(a, v, &o->p.tau);
        o->have_tau = 1;
    } else if (!strcmp(a, "--bond")) {
        *rc = cli_parse_double(a, v, &o->p.bo);
        o->have_bo = 1;
    } else if (!strcmp(a, "--eps")) {
        *rc = cli_parse_double(a, v, &o->p.eps);
        o->have_eps = 1;
    } else if (!strcmp(a, "--sqrt-bo-eps")) {
        *rc = cli_parse_double(a, v, &o->sqrt_bo_eps);
        o->have_sbe = 1;
    } else if (!strcmp(a, "--stretch"))
        *rc = cli_parse_double(a, v, &o->p.stretch);
    else if (!strcmp(a, "--poisson"))
        *rc = cli_parse_double(a, v, &o->p.nu);
    else if (!strcmp(a, "--rout"))
        *rc = cli_parse_double(a, v, &o->p.r_out);
    else if (!strcmp(a, "--multilevel"))
        *rc = !strcmp(v, "auto") ? (o->levels = 0, 0)
                                 : cli_parse_long(a, v, 0, 6, &o->levels);
    else if (!strcmp(a, "--protocol"))
        *rc = parse_protocol(a, v, o);
    else { /* the relaxer's options (its table) */
        const wr_option_table *t = wr_relax_options_table();
        size_t which = 0;
        *rc = cli_option_value("relax", t, &o->o, a, v, &which);
        if (*rc == 1) {
            *rc = 0;
            o->physics_given = 0;
            return 0;
        }
        if (!strcmp(wr_option_at(t, which)->name, "bending"))
            o->bending_given = 1;
    }
    return 1;
}

static int parse_run(const char *a, const char *v, struct opts *o, int *rc)
{
    *rc = 0;
    if (!strcmp(a, "--max-steps"))
        *rc = parse_u64(a, v, 0, &o->ro.max_steps);
    else if (!strcmp(a, "--ftol"))
        *rc = cli_parse_double(a, v, &o->ro.ftol);
    else if (!strcmp(a, "--etol"))
        *rc = cli_parse_double(a, v, &o->ro.etol);
    else if (!strcmp(a, "--max-seconds"))
        *rc = cli_parse_double(a, v, &o->ro.max_seconds);
    else if (!strcmp(a, "--converge")) {
        if (!strcmp(v, "either"))
            o->ro.require_both = 0;
        else if (!strcmp(v, "both"))
            o->ro.require_both = 1;
        else {
            cli_error("relax: --converge must be either or both, not '%s'", v);
            *rc = -1;
        }
    } else if (!strcmp(a, "--checkpoint-every"))
        *rc = parse_u64(a, v, 0, &o->ro.checkpoint_every);
    else if (!strcmp(a, "--out"))
        o->out = v;
    else if (!strcmp(a, "--resume"))
        o->resume = v;
    else if (!strcmp(a, "--start-from"))
        o->start_from = v;
    else
        return 0;
    return 1;
}

static int flag(const char *a, void *user)
{
    struct opts *o = user;
    if (!strcmp(a, "--progress"))
        o->progress = 1;
    else if (!strcmp(a, "--force"))
        o->force = 1;
    else
        return 0;
    return 1;
}

static int value(const char *a, const char *v, void *user)
{
    struct opts *o = user;
    int rc = cli_si_value(&o->si, a, v);
    if (rc != 1) { /* an SI option: it shapes the physics */
        o->physics_any = 1;
        return rc;
    }
    if (parse_physics(a, v, o, &rc))
        o->physics_any = 1;
    else if (!parse_run(a, v, o, &rc))
        return 1;
    return rc ? -1 : 0;
}

static int parse(int argc, char **argv, struct opts *o)
{
    static const cli_command cmd = {"relax", help, flag, value, 0};
    wr_params_default(&o->p);
    o->p.r_out = 10.0;
    relax_defaults(&o->o);
    wr_relax_run_options_default(&o->ro);
    o->levels = 0; /* WR_CASE_LEVELS_AUTO */
    cli_si_init(&o->si);
    if (cli_parse_args(&cmd, argc, argv, o, &o->json, NULL) != 0)
        return -1;
    /* SI input (R_out = 10 R_in without --rout-m, as --rout 10) */
    int si = cli_si_resolve("relax", &o->si, o->p.tau, o->have_tau, o->p.nu,
                            10.0, 0, &o->p, &o->exit_status);
    if (si < 0)
        return -1;
    if (si)
        o->have_tau = o->have_bo = o->have_eps = 1;
    if (o->protocol_help)
        return 0;
    if (!o->out && o->resume) { /* in place: next to the checkpoint */
        if (!(o->out_alloc = cli_dirname(o->resume))) {
            cli_error("relax: out of memory");
            return -1;
        }
        o->out = o->out_alloc;
    } else if (!o->out)
        o->out = "relax-out";
    int physics = o->physics_any;
    if (cli_sqrt_bo_eps("relax", &o->p, o->sqrt_bo_eps, o->have_sbe, &o->have_eps))
        return -1;
    if (o->resume && physics) {
        cli_error("relax: --resume takes parameters and grid from the "
                  "checkpoint; give only run options with it");
        return -1;
    }
    if (o->start_from && (o->resume || o->have_tau || o->have_bo ||
                          o->have_eps)) {
        cli_error("relax: --start-from takes the sheet from the checkpoint; "
                  "give only the grid (--nr, --ntheta) and run options");
        return -1;
    }
    if (o->protocol && (o->start_from || o->levels > 1)) {
        cli_error("relax: --protocol starts from the seeded sheet; not with "
                  "--start-from or --multilevel");
        return -1;
    }
    if (!o->resume && !o->start_from &&
        (!o->have_tau || !o->have_bo || !o->have_eps)) {
        cli_error("relax: --tau, --bond and --eps (or --sqrt-bo-eps) are required");
        return -1;
    }
    return 0;
}

/* The case of this command's options (wr_case_run: automatic grid where
 * --nr/--ntheta are not given, --multilevel, --protocol, the stopping
 * rule), checked before any work; the parameters' warnings on stderr. */
static void fill_case(struct opts *o, wr_case *c)
{
    wr_case_default(c);
    c->params = o->p;
    c->relax = o->o;
    c->run = o->ro;
    c->protocol = o->protocol;
    c->levels = (unsigned)o->levels;
}

static int check_case(struct opts *o)
{
    wr_case c;
    fill_case(o, &c);
    wr_status s = wr_case_validate(&c);
    if (s == WR_OK)
        s = cli_si_warnings(&o->si, &o->p, &o->warn);
    if (s != WR_OK)
        return cli_lib_error("relax", s);
    cli_warnings("relax", &o->warn);
    return 0;
}

struct monitor_ctx {
    int show, tty;
    double last;
};

static int monitor(const wr_relax_info *in, void *user)
{
    struct monitor_ctx *m = user;
    if (interrupted)
        return 1;
    if (m->show) {
        double t = cli_now();
        if (t - m->last >= 1.0) {
            m->last = t;
            fprintf(stderr, "%srelax: step %llu  E %.10g  |F|inf %.3g  dE/E %.3g  "
                    "dt %.3g  %.0f s%s", m->tty ? "\r" : "",
                    (unsigned long long)in->step, in->energy, in->force_inf,
                    in->energy_change, in->dt, in->elapsed, m->tty ? "" : "\n");
            fflush(stderr);
        }
    }
    return 0;
}

static const char *const out_names[] = {"u_r.npy", "u_theta.npy", "zeta.npy",
                                        "radii.npy", "sheet.vts", "energy.csv",
                                        "checkpoint.wrc", "sheet.json",
                                        "run.json", "checkpoint.wrc.protocol",
                                        "checkpoint.wrc.best"};

/* Before any work: the --resume or --start-from file can be read (named
 * otherwise); --out DIR is, or can be created as, a writable directory
 * (cli_check_out_dir), not one with a run in it unless --force, --resume
 * DIR/checkpoint.wrc, or --resume without --out (in place). */
static int check_out(const struct opts *o)
{
    struct stat st;
    const char *in = o->resume ? o->resume : o->start_from;
    FILE *f = in ? fopen(in, "rb") : NULL;
    if (in && !f) {
        cli_error("relax: %s '%s': %s", o->resume ? "--resume" : "--start-from",
                  in, strerror(errno));
        return -1;
    }
    if (f)
        fclose(f);
    if (cli_check_out_dir("relax", "--out", o->out) != 0)
        return -1;
    if (o->force || o->out_alloc || stat(o->out, &st) != 0)
        return 0;
    if (o->resume) {
        char *ck = cli_join(o->out, "checkpoint.wrc");
        struct stat a, b;
        int same = ck && stat(ck, &a) == 0 && stat(o->resume, &b) == 0 &&
                   a.st_dev == b.st_dev && a.st_ino == b.st_ino;
        free(ck);
        if (same)
            return 0;
    }
    for (size_t k = 0; k < sizeof out_names / sizeof *out_names; k++) {
        char *p = cli_join(o->out, out_names[k]);
        int there = p && stat(p, &st) == 0;
        free(p);
        if (there) {
            cli_error("relax: --out '%s' holds the outputs of a run (%s); give "
                      "another directory, or --force to overwrite them",
                      o->out, out_names[k]);
            return -1;
        }
    }
    return 0;
}

static int make_dir(const char *d)
{
    if (mkdir(d, 0755) != 0 && errno != EEXIST) {
        cli_error("relax: cannot create directory '%s': %s", d, strerror(errno));
        return -1;
    }
    return 0;
}

static int write_outputs(wr_relax *rx, const char *dir, const cli_si *si)
{
    size_t nr, nt;
    wr_relax_shape(rx, &nr, &nt);
    double *a = malloc(3 * nr * nt * sizeof *a), *r = malloc(nr * sizeof *r);
    const char *const *names = out_names;
    int rc = 0;
    if (!a || !r) {
        cli_error("relax: out of memory");
        rc = -1;
    }
    if (!rc) {
        wr_relax_get_state(rx, a, a + nr * nt, a + 2 * nr * nt);
        wr_relax_radii(rx, r);
    }
    for (int k = 0; k < 6 && !rc; k++) {
        char *path = cli_join(dir, names[k]);
        size_t shape[2] = {nr, nt};
        wr_status s;
        if (!path) {
            rc = -1;
            break;
        }
        if (k < 3)
            s = wr_npy_write(path, WR_DTYPE_FLOAT64, 2, shape, a + k * nr * nt);
        else if (k == 3)
            s = wr_npy_write(path, WR_DTYPE_FLOAT64, 1, shape, r);
        else if (k == 4)
            s = wr_relax_write_vts(rx, path);
        else
            s = wr_relax_history_write_csv(rx, path);
        free(path);
        if (s != WR_OK)
            rc = cli_lib_error("relax: writing outputs", s);
    }
    if (!rc) {
        wr_params p;
        wr_relax_params(rx, &p, NULL);
        rc = cli_si_write_sheet(dir, &p, si);
    }
    free(a);
    free(r);
    return rc;
}

/* The run's status; which criteria held is the separate stop name. */
static const char *status_name(wr_status s)
{
    if (s == WR_OK)
        return "converged";
    if (s == WR_EMAXITER)
        return "max_steps";
    if (s == WR_EMAXTIME)
        return "max_seconds";
    if (s == WR_ESTOPPED)
        return "interrupted";
    return "failed";
}

/* --progress: one line per coarse level of --multilevel. */
static void level_line(const wr_relax_options *lo, const wr_relax_result *r,
                       void *user)
{
    (void)user;
    fprintf(stderr, "relax: level %zu x %zu: %llu steps, %.1f s, "
            "force_inf %.3g\n", lo->nr, lo->ntheta,
            (unsigned long long)r->steps, r->seconds, r->force_inf);
}

static void json_stages(FILE *f, const wr_case_result *cr)
{
    fputs(", \"protocol\": ", f);
    json_string(f, cr->protocol);
    fputs(", \"stages\": [", f);
    for (size_t k = 0; k < cr->n_stages; k++) {
        const wr_protocol_stage *t = &cr->stages[k];
        fputs(k ? ", {\"name\": " : "{\"name\": ", f);
        json_string(f, t->name);
        fputs(", \"tau\": ", f);
        json_number(f, t->tau);
        fputs(", \"energy\": ", f);
        json_number(f, t->energy);
        fprintf(f, ", \"steps\": %llu, \"seconds\": ",
                (unsigned long long)t->steps);
        json_number(f, t->seconds);
        fprintf(f, ", \"converged\": %s, \"stop\": ",
                t->converged ? "true" : "false");
        json_string(f, wr_relax_stop_name(t->stop));
        fputc('}', f);
    }
    fputc(']', f);
}

static void text_stages(const wr_case_result *cr)
{
    if (cr->n_stages < 2 && !strcmp(cr->protocol, "seed"))
        return;
    const wr_protocol_stage *st = cr->stages;
    printf("protocol %s: %zu stages\n", cr->protocol, cr->n_stages);
    for (size_t k = 0; k < cr->n_stages; k++)
        printf("  %-16s tau %-8.5g energy %.12g  %llu steps  %.2f s  %s\n",
               st[k].name, st[k].tau, st[k].energy,
               (unsigned long long)st[k].steps, st[k].seconds,
               st[k].converged ? "converged"
                               : wr_relax_stop_name(st[k].stop));
}

/* JSON "si": the lengths (units of R_in) in m, the energies in J. */
static void json_si(FILE *f, const cli_si *si, const wr_case_result *cr)
{
    double lb = NAN;
    const wr_params *p = &cr->params;
    const wr_relax_energy *e = &cr->relax.energy;
    if (!si->given)
        return;
    if (wr_lambda_bar(p, &lb) != WR_OK)
        lb = NAN;
    cli_si_json_begin(f, si);
    cli_si_json_length(f, si, "R_in", 1.0);
    cli_si_json_length(f, si, "R_out", p->r_out);
    cli_si_json_length(f, si, "L_measured", cr->L_measured);
    cli_si_json_length(f, si, "L_fit", cr->L_fit);
    cli_si_json_length(f, si, "L_tft", cr->L_tft);
    cli_si_json_length(f, si, "L_residual", cr->L_residual);
    cli_si_json_length(f, si, "lambda", lb);
    cli_si_json_length(f, si, "zeta_max", cr->zeta_max);
    const char *k[] = {"stretch", "bend", "substrate", "boundary", "total"};
    double v[] = {e->stretch, e->bend, e->substrate, e->boundary, e->total};
    cli_si_json_energies(f, si, "energy", k, v, 5);
    cli_si_json_end(f, si);
}

/* The JSON report (--json on stdout, and DIR/run.json), from the case's
 * result (case.h); the warnings are the command's (cli_si_warnings: with
 * SI input also the SI ones). */
static void print_json(FILE *f, const wr_case_result *cr,
                       const wr_warnings *warn, const cli_si *si)
{
    wr_status s = cr->status;
    const wr_relax_result *res = &cr->relax;
    size_t nr = cr->nr;
    double Lm = cr->L_measured, Lt = cr->L_tft, Lres = cr->L_residual;
    const char *cls = wr_pattern_class_name(cr->pattern);
    const double *rr = cr->r, *mm = cr->m;
    const unsigned char *wr = cr->wrinkled;
    const wr_relax_energy *e = &res->energy;
    fputs("{\"status\": ", f);
    json_string(f, status_name(s));
    fputs(", \"stop\": ", f);
    json_string(f, wr_relax_stop_name(res->stop));
    fprintf(f, ", \"steps\": %llu, \"seconds\": ", (unsigned long long)res->steps);
    json_number(f, res->seconds);
    const char *k[] = {"stretch", "bend", "substrate", "boundary", "total"};
    double v[] = {e->stretch, e->bend, e->substrate, e->boundary, e->total};
    fputs(", \"energy\": {", f);
    for (int i = 0; i < 5; i++) {
        fprintf(f, "%s\"%s\": ", i ? ", " : "", k[i]);
        json_number(f, v[i]);
    }
    fputs("}, \"force_inf\": ", f);
    json_number(f, res->force_inf);
    fputs(", \"energy_change\": ", f);
    json_number(f, res->energy_change);
    const wr_relax_options ro = cr->options;
    cli_option_json(f, wr_relax_options_table(), &ro);
    fprintf(f, ", \"precond_refreshes\": %llu, \"precond_seconds\": ",
            (unsigned long long)res->precond_refreshes);
    json_number(f, res->precond_seconds);
    fprintf(f, ", \"levels\": %u", cr->levels);
    fputs(", \"L_measured\": ", f);
    json_number(f, Lm);
    fputs(", \"L_fit\": ", f);
    json_number(f, cr->L_fit);
    fputs(", \"L_tft\": ", f);
    json_number(f, Lt);
    fputs(", \"L_residual\": ", f);
    json_number(f, Lres);
    fputs(", \"class\": ", f);
    json_string(f, cls);
    fputs(", \"m_of_r\": [", f);
    int first = 1;
    for (size_t i = 0; i < nr && isfinite(Lm); i++)
        if (wr[i] && rr[i] <= Lm) {
            fputs(first ? "[" : ", [", f);
            json_number(f, rr[i]);
            fputs(", ", f);
            json_number(f, mm[i]);
            fputc(']', f);
            first = 0;
        }
    fputs("], \"zeta_max\": ", f);
    json_number(f, cr->zeta_max);
    json_warnings(f, warn);
    json_stages(f, cr);
    json_si(f, si, cr);
    fputs("}\n", f);
}

/* Print the report (text, or JSON with --json) and write the JSON to
 * DIR/run.json; 0, or -1 after an error message. */
static int report(const wr_case_result *cr, const char *dir, int json,
                  const wr_warnings *warn, const cli_si *si)
{
    int rc = -1;
    char *path = cli_join(dir, "run.json"), *tmp = NULL;
    FILE *rf = path ? cli_tmp_open("relax", path, &tmp) : NULL;
    if (!path)
        cli_error("relax: out of memory");
    if (rf) {
        print_json(rf, cr, warn, si);
        rc = cli_tmp_commit("relax", rf, &tmp, path);
    }
    free(path);
    if (json) {
        print_json(stdout, cr, warn, si);
        return rc;
    }
    wr_status s = cr->status;
    const wr_relax_result *res = &cr->relax;
    size_t nr = cr->nr, nt = cr->ntheta;
    double Lm = cr->L_measured, Lt = cr->L_tft, Lres = cr->L_residual;
    const char *cls = wr_pattern_class_name(cr->pattern);
    const double *rr = cr->r, *mm = cr->m, *amp = cr->amp;
    const unsigned char *wr = cr->wrinkled;
    const wr_relax_energy *e = &res->energy;
    printf("relax: %s (stop: %s) after %llu steps (%llu this run) in "
           "%.2f s, grid %zu x %zu\n", status_name(s),
           wr_relax_stop_name(res->stop), (unsigned long long)res->steps,
           (unsigned long long)res->steps_run, res->seconds, nr, nt);
    char b[5][40];
    cli_si_text_units(stdout, si);
    printf("energy: total %.12g%s = stretch %.12g + bend %.12g + substrate %.12g "
           "+ boundary %.12g\n", e->total, cli_si_joule(si, e->total, b[0]),
           e->stretch, e->bend, e->substrate, e->boundary);
    printf("force_inf %.4g, relative energy change %.4g, dt %.4g\n",
           res->force_inf, res->energy_change, res->dt);
    text_stages(cr);
    if (cr->levels > 1)
        printf("coarse-to-fine: %u grids relaxed, this one the finest\n",
               cr->levels);
    if (res->precond_refreshes)
        printf("preconditioner: %llu refreshes, %.2f s\n",
               (unsigned long long)res->precond_refreshes,
               res->precond_seconds);
    if (isfinite(Lm))
        printf("L_measured %.5g%s, L_fit %.5g%s, L_tft %.5g%s, L_residual "
               "%.5g%s, zeta_max %.4g%s, class %s\n", Lm,
               cli_si_mm(si, Lm, b[0]), cr->L_fit,
               cli_si_mm(si, cr->L_fit, b[1]), Lt, cli_si_mm(si, Lt, b[2]),
               Lres, cli_si_mm(si, Lres, b[3]), cr->zeta_max,
               cli_si_mm(si, cr->zeta_max, b[4]), cls);
    else
        printf("no wrinkles (every ring flat against the sheet's scale): "
               "L_tft %.5g%s, L_residual %.5g%s, zeta_max %.4g%s, class %s\n",
               Lt, cli_si_mm(si, Lt, b[0]), Lres, cli_si_mm(si, Lres, b[1]),
               cr->zeta_max, cli_si_mm(si, cr->zeta_max, b[2]), cls);
    printf("%8s %8s %10s\n", "r", "m", "amplitude");
    size_t stride = nr > 40 ? nr / 40 : 1;
    for (size_t i = 0; i < nr && isfinite(Lm); i += stride)
        if (wr[i] && rr[i] <= Lm)
            printf("%8.4f %8.0f %10.4g\n", rr[i], mm[i], amp[i]);
    return rc;
}

/* --start-from FILE: the checkpoint's sheet and state carried to the grid
 * given by --nr/--ntheta (default: twice the checkpoint's in each
 * direction), with this command's integrator options. */
static wr_status start_from(struct opts *o, wr_relax **out)
{
    wr_relax *src = NULL;
    wr_status s = wr_relax_checkpoint_read(o->start_from, &src);
    if (s != WR_OK)
        return s;
    wr_relax_options so;
    wr_relax_params(src, &o->p, &so);
    wr_relax_options fo = o->o;
    fo.r_fine = so.r_fine;
    fo.fine_fraction = so.fine_fraction;
    fo.seed = so.seed;
    if (!o->bending_given) /* the sheet's functional, unless asked */
        fo.bending = so.bending;
    fo.nr = o->o.nr; /* 0: twice the checkpoint's (wr_relax_create_from) */
    fo.ntheta = o->o.ntheta;
    s = wr_relax_create_from(src, &fo, out);
    wr_relax_destroy(src);
    return s;
}

/* --resume / --start-from FILE: the SI input kept in sheet.json beside
 * FILE, if it describes this sheet (cli_si_read_sheet). */
static void sheet_si(struct opts *o, wr_relax *rx)
{
    const char *in = o->resume ? o->resume : o->start_from;
    wr_params p;
    char *dir;
    if (!in || !(dir = cli_dirname(in)))
        return;
    if (wr_relax_params(rx, &p, NULL) == WR_OK)
        cli_si_read_sheet(dir, &p, &o->si);
    free(dir);
}

int cmd_relax(int argc, char **argv)
{
    struct opts o;
    memset(&o, 0, sizeof o);
    if (parse(argc, argv, &o) != 0) {
        free(o.out_alloc);
        return o.exit_status ? o.exit_status : CLI_EXIT_USAGE;
    }
    if (o.protocol_help) {
        protocol_help();
        return CLI_EXIT_OK;
    }
    if (check_out(&o) != 0) {
        free(o.out_alloc);
        return CLI_EXIT_USAGE;
    }
    if (o.ro.require_both && o.ro.etol > 0 && o.ro.max_steps < o.ro.etol_window)
        cli_error("relax: note: --converge both needs %llu steps for the energy "
                  "criterion; --max-steps %llu cannot converge (--converge "
                  "either stops on the force alone)",
                  (unsigned long long)o.ro.etol_window,
                  (unsigned long long)o.ro.max_steps);
    wr_relax *rx = NULL;
    wr_protocol *pr = NULL;
    wr_status s;
    if (o.resume && wr_protocol_checkpoint_exists(o.resume)) {
        s = wr_protocol_checkpoint_read(o.resume, &pr);
        if (s != WR_OK)
            return cli_lib_error("relax: --resume", s);
    } else if (o.resume) {
        s = wr_relax_checkpoint_read(o.resume, &rx);
        if (s != WR_OK) {
            free(o.out_alloc);
            return cli_lib_error("relax: --resume", s);
        }
        cli_error("relax: resuming '%s'; outputs in '%s'", o.resume, o.out);
    } else if (o.start_from) {
        s = start_from(&o, &rx);
        if (s != WR_OK)
            return cli_lib_error("relax: --start-from", s);
    } else if (check_case(&o) != 0) {
        return CLI_EXIT_FAIL;
    }
    int rc = CLI_EXIT_FAIL;
    char *ck = NULL;
    wr_case_result cr;
    memset(&cr, 0, sizeof cr);
    if (make_dir(o.out) != 0 || !(ck = cli_join(o.out, "checkpoint.wrc")))
        goto done;
    struct monitor_ctx mc = {o.progress || isatty(STDERR_FILENO),
                             isatty(STDERR_FILENO), 0.0};
    mc.last = cli_now();
    o.ro.monitor = monitor;
    o.ro.user = &mc;
    o.ro.checkpoint_path = ck;
    wr_case c;
    fill_case(&o, &c);
    c.checkpoint = ck;
    c.level_done = o.progress ? level_line : NULL;
    struct sigaction sa, old;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old);
    if (rx || pr) /* a checkpoint's handle: the case goes on from it */
        s = wr_case_continue(&c, rx, pr, &cr, &rx);
    else
        s = wr_case_run(&c, &cr, &rx);
    pr = NULL;
    sigaction(SIGINT, &old, NULL);
    if (mc.show && mc.tty)
        fputc('\n', stderr);
    wr_status rs = cr.status; /* the relaxation's */
    if (!cr.relaxed || (rs != WR_OK && rs != WR_EMAXITER &&
                        rs != WR_EMAXTIME && rs != WR_ESTOPPED)) {
        cli_lib_error("relax", s);
        goto done;
    }
    if (s != rs) { /* the checkpoint or the measures */
        cli_lib_error("relax", s);
        goto done;
    }
    if (rs != WR_OK)
        cli_error("relax: %s", wr_last_error());
    if (rs == WR_ESTOPPED)
        cli_error("relax: interrupted at step %llu; checkpoint written to %s",
                  (unsigned long long)cr.relax.steps, ck);
    if (!rx)
        goto done;
    if (!o.si.given) /* --resume / --start-from: the run's SI input */
        sheet_si(&o, rx);
    if (write_outputs(rx, o.out, &o.si) != 0)
        goto done;
    if (report(&cr, o.out, o.json, &o.warn, &o.si) != 0)
        goto done;
    rc = (fflush(stdout) == 0 && rs == WR_OK) ? CLI_EXIT_OK : CLI_EXIT_FAIL;
done:
    wr_case_result_free(&cr);
    free(ck);
    free(o.out_alloc);
    cli_si_free(&o.si);
    wr_protocol_destroy(pr);
    wr_relax_destroy(rx);
    return rc;
}
