/* `wrinkle sweep` driver (see sweep_main.h; sweep.h; paper Fig. 2I, Eq. 3):
 * a grid of (tau, Bo) cases, each relaxed and analysed (or, with
 * --synthetic, classified by a given power law: a testing aid that costs
 * nothing), results appended to DIR/results.csv as each case finishes, a
 * rerun skipping finished cases, then DIR/phase.json with Bo_c(tau) and the
 * fitted exponent beside the paper's -3.4 +- 0.3 and the theory's -4. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "sweep_case.h"
#include "sweep_main.h"

static void help(FILE *f)
{
    fputs(
"usage: wrinkle sweep --taus T1,T2,... --bonds B1,B2,...\n"
"                     (--sqrt-bo-eps S | --eps E) --out DIR\n"
"                     [relax options] [--synthetic A,B] [--max-cases K]\n"
"                     [--include-unconverged] [--refine F]\n"
"                     [--refine-extend X] [--refine-rounds K]\n"
"                     [--bonds-follow A,B] [--json]\n"
"       wrinkle sweep --taus T1,T2,... --rin R1,R2,... --out DIR\n"
"                     --thickness M --young PA --gamma-out N/M --rho-g N/M3\n"
"                     [--rout-m M] [--poisson NU] [relax options]\n"
"                     [--max-cases K] [--include-unconverged] [--json]\n"
"\n"
"Phase-diagram sweep over the grid taus x bonds (case id = itau * nbo + ibo),\n"
"with sqrt(Bo eps) = S fixed (eps = S^2 / Bo; the paper used S = 0.01) or a\n"
"fixed eps.  Each case is relaxed and its zeta analysed (defect-free or\n"
"defect-rich, wrinkle analysis of docs/analysis.md); DIR/results.csv gets one\n"
"row per finished case, sorted by id, rewritten crash-safely after every\n"
"case; a rerun with the same grid skips the finished cases.  At the end\n"
"DIR/phase.json holds Bo_c(tau) (geometric mean of the bracketing cases) and\n"
"the least-squares exponent of Bo_c ~ (tau - 2)^b with its standard error.\n"
"Only converged cases (status converged) enter the boundary; the others are\n"
"counted per tau (column unconverged) unless --include-unconverged is given.\n"
"The table names each case's status (converged, max_steps, numeric, ...);\n"
"a value that does not exist is written nan (Bo_c of an unbracketed tau: -).\n"
"--max-cases K: stop after K cases in this run (the rest on a rerun).\n"
"--synthetic A,B: do not relax; a case is defect-rich iff Bo > A (tau-2)^B\n"
"(tests the pipeline and MPI distribution at no cost).\n"
"Under MPI (bin/wrinkle-sweep-mpi, run by mpirun -n N) the pending cases are\n"
"dealt round-robin to the ranks and rank 0 writes the table; the table is\n"
"identical to a serial run's.\n"
"--bonds-follow A,B: the grid follows an expected boundary: case (tau, k)\n"
"has Bo = B_k A (tau - 2)^B (B_k from --bonds; every tau > 2).\n"
"--refine F: after the grid, bisect each tau's bracket in log Bo until\n"
"Bo_hi / Bo_lo <= F (wr_phase_refine); a tau whose cases are all of one\n"
"class is extended by the factor X (--refine-extend, 3) beyond its range;\n"
"a case that stays unconverged stops its tau.  Each round runs at most one\n"
"new case per tau (the j-th of tau i has the id G + j ntau + i, G the\n"
"grid's size), at most K\n"
"rounds (--refine-rounds, 8).  A rerun resumes: the rounds are recomputed\n"
"from the table.\n", f);
    sweep_case_help(f);
    fputs(
"SI input (all in SI units): the film and the bath fixed (--thickness t,\n"
"--young E, --poisson nu, --gamma-out, --rho-g K = rho g; water 9.8e3\n"
"N/m^3, not the density 1000), the grid taus x R_in (--rin R1,R2,...\n"
"in m, the drop radii, instead of --bonds): case (tau, R_in) has\n"
"gamma_in = tau gamma_out, Bo = K R_in^2/gamma_in, eps = B/(gamma_in\n"
"R_in^2) (so sqrt(Bo eps) = sqrt(K B)/gamma_in at each tau),\n"
"Y/gamma_in = E t/gamma_in and R_out/R_in = --rout-m/R_in (default 10);\n"
"case id = itau * nrin + irin.  --bonds, --eps, --sqrt-bo-eps, --stretch,\n"
"--rout, --bonds-follow, --gamma-in and --refine are refused with it.  The\n"
"table keeps tau, Bo, eps (lengths in units of each case's R_in); the\n"
"summary adds R_in_c, the drop radius at Bo_c (sqrt(Bo_c gamma_in/K),\n"
"in mm; JSON \"si\": input and boundary [{tau, R_in_c, R_in_lo, R_in_hi}]\n"
"in m).  Plausibility warnings of the cases go to stderr.\n", f);
}

typedef struct sweep_opts {
    double *taus, *bos;
    size_t ntau, nbo;
    double sqrt_bo_eps, eps;
    const char *out;
    long max_cases;
    int json, synthetic, include_unconverged;
    double syn_a, syn_b;
    double refine, refine_extend;
    int follow;
    double follow_a, follow_b;
    long refine_rounds;
    sweep_case_opts rc;
    cli_si si; /* SI input (si_options.h), --rin a list */
} sweep_opts;

static int parse_synthetic(const char *v, sweep_opts *o)
{
    double *ab = NULL;
    size_t n = 0;
    if (cli_parse_list("--synthetic", v, &ab, &n))
        return -1;
    if (n != 2 || !(ab[0] > 0)) {
        cli_error("--synthetic: expected A,B with A > 0");
        free(ab);
        return -1;
    }
    o->synthetic = 1;
    o->syn_a = ab[0];
    o->syn_b = ab[1];
    free(ab);
    return 0;
}

static int parse_value(const char *a, const char *v, void *user)
{
    sweep_opts *o = user;
    int si = cli_si_value(&o->si, a, v);
    if (si != 1)
        return si;
    if (!strcmp(a, "--taus")) {
        free(o->taus);
        o->taus = NULL;
        return cli_parse_list(a, v, &o->taus, &o->ntau);
    }
    if (!strcmp(a, "--bonds")) {
        free(o->bos);
        o->bos = NULL;
        return cli_parse_list(a, v, &o->bos, &o->nbo);
    }
    if (!strcmp(a, "--sqrt-bo-eps"))
        return cli_parse_double(a, v, &o->sqrt_bo_eps);
    if (!strcmp(a, "--eps"))
        return cli_parse_double(a, v, &o->eps);
    if (!strcmp(a, "--out")) {
        o->out = v;
        return 0;
    }
    if (!strcmp(a, "--max-cases"))
        return cli_parse_long(a, v, 1, 1L << 30, &o->max_cases);
    if (!strcmp(a, "--synthetic"))
        return parse_synthetic(v, o);
    if (!strcmp(a, "--refine") || !strcmp(a, "--refine-extend")) {
        double *t = strcmp(a, "--refine") ? &o->refine_extend : &o->refine;
        if (cli_parse_double(a, v, t))
            return -1;
        if (!(*t > 1 && isfinite(*t))) {
            cli_error("sweep: %s must be a finite number > 1, not '%s'", a, v);
            return -1;
        }
        return 0;
    }
    if (!strcmp(a, "--bonds-follow")) {
        double *ab = NULL;
        size_t n = 0;
        if (cli_parse_list(a, v, &ab, &n))
            return -1;
        int ok = n == 2 && ab[0] > 0;
        if (ok) {
            o->follow = 1;
            o->follow_a = ab[0];
            o->follow_b = ab[1];
        }
        free(ab);
        if (!ok)
            cli_error("sweep: --bonds-follow: expected A,B with A > 0");
        return ok ? 0 : -1;
    }
    if (!strcmp(a, "--refine-rounds"))
        return cli_parse_long(a, v, 0, 1000, &o->refine_rounds);
    int k = sweep_case_parse(a, v, &o->rc);
    return k == 0 ? 1 : (k < 0 ? -1 : 0);
}

static int parse_flag(const char *a, void *user)
{
    sweep_opts *o = user;
    if (strcmp(a, "--include-unconverged"))
        return 0;
    o->include_unconverged = 1;
    return 1;
}

/* The SI form: --taus x --rin with the material fixed (sweep_case_params);
 * 0 or -1 (message printed). */
static int parse_si(sweep_opts *o)
{
    cli_si *s = &o->si;
    int exit_status;
    wr_params p;
    if (!o->taus || !s->rin || !o->out) {
        cli_error("sweep: SI input needs --taus, --rin R1,R2,... and --out");
        return -1;
    }
    if (s->have & CLI_SI_HAVE_GAMMA_IN) {
        cli_error("sweep: give the inner tensions as --taus (gamma_in/gamma_out), "
                  "not --gamma-in");
        return -1;
    }
    if (o->refine > 0) {
        cli_error("sweep: --refine bisects in Bo at a fixed sqrt(Bo eps) or "
                  "eps; it does not take SI input");
        return -1;
    }
    if (cli_si_resolve("sweep", s, o->taus[0], 1, o->rc.nu, o->rc.r_out, 0, &p,
                       &exit_status) < 0)
        return -1;
    for (size_t i = 0; i < s->nrin; i++)
        for (size_t k = 0; k < i; k++)
            if (s->rin[i] == s->rin[k]) {
                cli_error("sweep: --rin lists %g twice", s->rin[i]);
                return -1;
            }
    free(o->bos);
    o->bos = NULL;
    o->nbo = s->nrin;
    o->rc.si = s;
    return 0;
}

/* Returns 0, 1 (help printed) or -1 (usage error). */
static int parse(int argc, char **argv, sweep_opts *o, int rank)
{
    /* every rank reads the option names from help; rank 0 prints it */
    cli_command cmd = {"sweep", help, parse_flag, parse_value,
                       rank == 0 ? 1 : 2};
    sweep_case_defaults(&o->rc);
    o->refine_extend = 3;
    o->refine_rounds = 8;
    cli_si_init(&o->si);
    o->si.list_rin = 1;
    int rc = cli_parse_args(&cmd, argc, argv, o, &o->json, NULL);
    if (rc)
        return rc;
    if (o->si.given ? parse_si(o) != 0 : (!o->taus || !o->bos || !o->out)) {
        if (!o->si.given)
            cli_error("sweep: --taus, --bonds and --out are required");
        return -1;
    }
    struct stat st;
    if (cli_check_out_dir("sweep", "--out", o->out) != 0 ||
        (o->rc.save_dir &&
         cli_check_out_dir("sweep", "--save-fields", o->rc.save_dir) != 0))
        return -1;
    if (o->rc.save_dir && stat(o->rc.save_dir, &st) != 0) {
        cli_error("sweep: --save-fields '%s' does not exist", o->rc.save_dir);
        return -1;
    }
    if (!o->si.given &&
        ((o->sqrt_bo_eps > 0) == (o->eps > 0) || o->sqrt_bo_eps < 0 || o->eps < 0)) {
        cli_error("sweep: give exactly one of --sqrt-bo-eps S > 0 and --eps E > 0");
        return -1;
    }
    for (size_t i = 0; o->follow && i < o->ntau; i++)
        if (!(o->taus[i] > 2)) {
            cli_error("sweep: --bonds-follow needs every tau > 2 (got %g)",
                      o->taus[i]);
            return -1;
        }
    return 0;
}

/* Rank 0: the plausibility warnings of the cases' sheets on stderr (of
 * the SI input with SI, cli_si_warnings), at most 12 lines. */
static void case_warnings(const sweep_opts *o, const wr_sweep_case *cases,
                          size_t n)
{
    size_t shown = 0, more = 0;
    for (size_t k = 0; k < n; k++) {
        wr_params p;
        cli_si cs;
        wr_warnings w;
        if (sweep_case_params(&o->rc, &cases[k], &p, &cs) != WR_OK ||
            cli_si_warnings(&cs, &p, &w) != WR_OK)
            continue; /* the case fails with its own status */
        for (size_t j = 0; j < w.count; j++) {
            if (shown++ >= 12) {
                more++;
                continue;
            }
            char rin[48] = "";
            if (cs.given)
                snprintf(rin, sizeof rin, ", R_in %.4g mm", 1e3 * cs.d.r_in);
            cli_error("sweep: warning: case %zu (tau %g, Bo %g%s): %s",
                      cases[k].id, cases[k].tau, cases[k].bo, rin,
                      w.message[j]);
        }
    }
    if (more)
        cli_error("sweep: warning: %zu more warning(s) for other cases", more);
}

static void synthetic_case(const sweep_opts *o, const wr_sweep_case *c,
                           wr_sweep_row *w)
{
    w->status = WR_OK;
    if (!(c->tau > 2)) {
        w->pattern = WR_SWEEP_NONE;
        return;
    }
    double bc = o->syn_a * pow(c->tau - 2, o->syn_b);
    w->pattern = c->bo > bc ? WR_PATTERN_DEFECT_RICH : WR_PATTERN_DEFECT_FREE;
    w->L_measured = c->tau / 2;
}

static void run_case(const sweep_opts *o, const wr_sweep_case *c,
                     wr_sweep_row *w)
{
    memset(w, 0, sizeof *w);
    w->id = c->id;
    w->tau = c->tau;
    w->bo = c->bo;
    w->eps = c->eps;
    w->pattern = WR_SWEEP_NONE;
    w->stop = WR_SWEEP_NONE; /* no run (yet) */
    w->defects_per_wrinkle = w->m_inner = w->m_outer = w->m_mean = NAN;
    w->L_measured = w->L_fit = w->energy = w->force_inf = NAN;
    if (o->synthetic)
        synthetic_case(o, c, w);
    else
        sweep_case_run(&o->rc, c, w);
}

/* Rank 0: the pending case indices (into cases) of this run. */
/* The whole results table into *rows (malloc'd, *n rows).  A table that
 * grew between the count and the read (another writer) is an error, not
 * rows past the buffer. */
static int read_table(const char *table, wr_sweep_row **rows, size_t *n)
{
    size_t cap = 0;
    *rows = NULL;
    wr_status s = wr_sweep_table_read(table, NULL, 0, &cap);
    if (s)
        return cli_lib_error("sweep", s);
    *rows = malloc((cap ? cap : 1) * sizeof **rows);
    if (!*rows) {
        cli_error("sweep: out of memory for %zu table rows", cap);
        return CLI_EXIT_FAIL;
    }
    if ((s = wr_sweep_table_read(table, *rows, cap, n)) || *n > cap) {
        free(*rows);
        *rows = NULL;
        if (s)
            return cli_lib_error("sweep", s);
        cli_error("sweep: '%s' grew while it was read (%zu rows, then %zu)",
                  table, cap, *n);
        return CLI_EXIT_FAIL;
    }
    return CLI_EXIT_OK;
}

static int prepare(const sweep_opts *o, const wr_sweep_case *cases, size_t n,
                   const char *table, size_t *pending, size_t *np)
{
    if (mkdir(o->out, 0777) != 0 && errno != EEXIST) {
        cli_error("sweep: cannot create '%s': %s", o->out, strerror(errno));
        return CLI_EXIT_FAIL;
    }
    size_t nd = 0;
    wr_sweep_row *done;
    int rc = read_table(table, &done, &nd);
    if (rc)
        return rc;
    wr_status s = wr_sweep_pending(cases, n, done, nd, pending, np);
    free(done);
    if (s)
        return cli_lib_error("sweep", s);
    if (o->max_cases > 0 && *np > (size_t)o->max_cases)
        *np = (size_t)o->max_cases;
    return CLI_EXIT_OK;
}

static int add_row(const char *table, const wr_sweep_row *w)
{
    wr_status s = wr_sweep_table_add(table, w);
    if (s) {
        cli_lib_error("sweep: results table", s);
        return CLI_EXIT_FAIL;
    }
    return CLI_EXIT_OK;
}

/* Work through this rank's share; rank 0 also writes every row. */
static int work(const sweep_opts *o, const sweep_comm *cm,
                const wr_sweep_case *cases, const size_t *pending, size_t np,
                const char *table)
{
    int rc = CLI_EXIT_OK;
    size_t written = 0;
    wr_sweep_row w;
    for (size_t k = (size_t)cm->rank; k < np; k += (size_t)cm->size) {
        run_case(o, &cases[pending[k]], &w);
        if (cm->rank != 0) {
            if (cm->send_row(cm->ctx, &w))
                return CLI_EXIT_FAIL;
            continue;
        }
        if (add_row(table, &w))
            rc = CLI_EXIT_FAIL;
        written++;
        while (cm->size > 1 && cm->recv_row(cm->ctx, &w, 0) == 1) {
            if (add_row(table, &w))
                rc = CLI_EXIT_FAIL;
            written++;
        }
    }
    while (cm->rank == 0 && written < np) {
        int got = cm->recv_row(cm->ctx, &w, 1);
        if (got != 1)
            return CLI_EXIT_FAIL;
        if (add_row(table, &w))
            rc = CLI_EXIT_FAIL;
        written++;
    }
    return rc;
}

/* SI: the drop radius of Bo at tau, sqrt(Bo gamma_in / K), gamma_in =
 * tau gamma_out (Bo = K R_in^2 / gamma_in, Eq. 1). */
static double rin_of_bo(const sweep_opts *o, double tau, double bo)
{
    return sqrt(bo * tau * o->si.d.gamma_out / o->si.d.rho_g);
}

/* JSON "si" of the sweep: the material, the R_in list and the boundary
 * as drop radii (m). */
static void json_phase_si(const sweep_opts *o, const wr_phase_point *p,
                          size_t n)
{
    const wr_dimensional *d = &o->si.d;
    FILE *f = stdout;
    const char *k[] = {"thickness", "young", "poisson", "gamma_out", "rho_g"};
    double v[] = {d->thickness, d->young, o->rc.nu, d->gamma_out, d->rho_g};
    fputs(", \"si\": {\"input\": {", f);
    for (int i = 0; i < 5; i++) {
        fprintf(f, "%s\"%s\": ", i ? ", " : "", k[i]);
        json_number(f, v[i]);
    }
    fputs(", \"r_in\": [", f);
    for (size_t i = 0; i < o->si.nrin; i++) {
        fputs(i ? ", " : "", f);
        json_number(f, o->si.rin[i]);
    }
    fputs("], \"r_out\": ", f);
    json_number(f, o->si.have_rout ? d->r_out : NAN);
    fputs(", \"r_out_over_r_in\": ", f);
    json_number(f, o->si.have_rout ? NAN : o->rc.r_out);
    fputs("}, \"boundary\": [", f);
    for (size_t i = 0; i < n; i++) {
        fputs(i ? ", {\"tau\": " : "{\"tau\": ", f);
        json_number(f, p[i].tau);
        const char *bk[] = {"R_in_c", "R_in_lo", "R_in_hi"};
        double bv[] = {p[i].bo_c, p[i].bo_lo, p[i].bo_hi};
        for (int j = 0; j < 3; j++) {
            fprintf(f, ", \"%s\": ", bk[j]);
            json_number(f, rin_of_bo(o, p[i].tau, bv[j]));
        }
        fputc('}', f);
    }
    fputs("]}", f);
}

static void print_phase(const sweep_opts *o, const wr_phase_point *p, size_t n,
                        const wr_phase_fit *fit, int have_fit, size_t nrows,
                        size_t ncases)
{
    if (o->json) {
        printf("{\"cases\": %zu, \"finished\": %zu, \"exponent\": ", ncases, nrows);
        json_number(stdout, have_fit ? fit->exponent : NAN);
        fputs(", \"exponent_stderr\": ", stdout);
        json_number(stdout, have_fit ? fit->exponent_stderr : NAN);
        printf(", \"npoints\": %zu, \"paper_exponent\": -3.4, "
               "\"paper_exponent_err\": 0.3, \"theory_exponent\": -4",
               have_fit ? fit->npoints : 0);
        if (o->si.given)
            json_phase_si(o, p, n);
        fputs("}\n", stdout);
        return;
    }
    if (nrows > ncases)
        printf("cases: %zu finished (%zu on the grid, %zu by refinement)\n",
               nrows, ncases, nrows - ncases);
    else
        printf("cases: %zu finished of %zu\n", nrows, ncases);
    printf("# %8s %12s %12s %12s %6s %6s %11s%s\n", "tau", "Bo_c", "Bo_lo",
           "Bo_hi", "cases", "wrong", "unconverged",
           o->si.given ? "  R_in_c [mm]" : "");
    for (size_t i = 0; i < n; i++) {
        printf("  %8.4g", p[i].tau);
        const double v[3] = {p[i].bo_c, p[i].bo_lo, p[i].bo_hi};
        for (int k = 0; k < 3; k++) {
            if (isfinite(v[k]))
                printf(" %12.6g", v[k]);
            else
                printf(" %12s", "-");
        }
        printf(" %6zu %6zu %11zu", p[i].n_cases, p[i].n_misclassified,
               p[i].n_unconverged);
        if (o->si.given && isfinite(p[i].bo_c))
            printf("  %11.5g", 1e3 * rin_of_bo(o, p[i].tau, p[i].bo_c));
        else if (o->si.given)
            printf("  %11s", "-");
        printf("%s\n", p[i].bracketed ? "" : "  (not bracketed)");
    }
    if (have_fit)
        printf("Bo_c ~ (tau - 2)^b: b = %.4f +- %.4f (%zu points); paper "
               "-3.4 +- 0.3, theory -4\n", fit->exponent, fit->exponent_stderr,
               fit->npoints);
    else
        printf("Bo_c ~ (tau - 2)^b: not enough bracketed tau > 2 for a fit "
               "(paper -3.4 +- 0.3, theory -4)\n");
}

/* Rank 0 at the end: phase boundary, fit, phase.json, summary. */
static int finish(const sweep_opts *o, const char *table, size_t ncases)
{
    size_t n = 0, np = 0;
    wr_sweep_row *rows;
    int rc = read_table(table, &rows, &n);
    if (rc)
        return rc;
    wr_status s;
    wr_phase_point *p = malloc((n ? n : 1) * sizeof *p);
    char *json = cli_join(o->out, "phase.json");
    rc = CLI_EXIT_FAIL;
    if (!p || !json) {
        cli_error("sweep: out of memory");
        goto out;
    }
    if ((s = wr_phase_boundary(rows, n,
                               o->include_unconverged
                                   ? WR_PHASE_INCLUDE_UNCONVERGED : 0u,
                               p, n, &np))) {
        rc = cli_lib_error("sweep", s);
        goto out;
    }
    wr_phase_fit fit;
    int have_fit = wr_phase_fit_power_law(p, np, &fit) == WR_OK;
    if ((s = wr_phase_write_json(json, p, np, have_fit ? &fit : NULL))) {
        rc = cli_lib_error("sweep: phase.json", s);
        goto out;
    }
    print_phase(o, p, np, &fit, have_fit, n, ncases);
    rc = CLI_EXIT_OK;
out:
    free(rows);
    free(p);
    free(json);
    return rc;
}

/* Rank 0: the next refinement round's cases (at most ntau) into c. */
static int next_round(const sweep_opts *o, const char *table, size_t ngrid,
                      wr_sweep_case *c, size_t *nc)
{
    size_t n = 0;
    *nc = 0;
    wr_sweep_row *rows;
    int rc = read_table(table, &rows, &n);
    if (rc)
        return rc;
    wr_status s = wr_phase_refine(
        rows, n, o->include_unconverged ? WR_PHASE_INCLUDE_UNCONVERGED : 0u,
        o->taus, o->ntau, o->refine, o->refine_extend, o->sqrt_bo_eps, o->eps,
        ngrid, c, o->ntau, nc);
    free(rows);
    return s ? cli_lib_error("sweep: refine", s) : CLI_EXIT_OK;
}

static int bcast_int(const sweep_comm *cm, int v);

/* The refinement rounds after the grid (--refine); done cases of this run
 * count against --max-cases. */
static int refine(const sweep_opts *o, const sweep_comm *cm, const char *table,
                  size_t ngrid, size_t ndone)
{
    wr_sweep_case *c = malloc(o->ntau * sizeof *c);
    size_t *idx = malloc(o->ntau * sizeof *idx);
    int rc = CLI_EXIT_OK;
    if (!c || !idx) {
        /* the ranks cannot agree on a failure without a broadcast from each:
         * stop this process (mpirun then ends the job) */
        cli_error("sweep: out of memory (refinement, rank %d)", cm->rank);
        exit(CLI_EXIT_FAIL);
    }
    for (long round = 0; round < o->refine_rounds; round++) {
        size_t nc = 0;
        if (cm->rank == 0 && rc == CLI_EXIT_OK)
            rc = next_round(o, table, ngrid, c, &nc);
        if ((rc = bcast_int(cm, rc)) != CLI_EXIT_OK)
            break;
        if (o->max_cases > 0) {
            size_t left = ndone < (size_t)o->max_cases
                              ? (size_t)o->max_cases - ndone : 0;
            if (nc > left)
                nc = left;
        }
        unsigned long long nc64 = nc;
        cm->bcast(cm->ctx, &nc64, sizeof nc64);
        nc = (size_t)nc64;
        if (nc == 0)
            break;
        cm->bcast(cm->ctx, c, nc * sizeof *c);
        for (size_t i = 0; i < nc; i++)
            idx[i] = i;
        rc = work(o, cm, c, idx, nc, table);
        ndone += nc;
        if ((rc = bcast_int(cm, rc)) != CLI_EXIT_OK)
            break;
    }
    free(c);
    free(idx);
    return rc;
}

static int bcast_int(const sweep_comm *cm, int v)
{
    cm->bcast(cm->ctx, &v, sizeof v);
    return v;
}

/* The grid: taus x bonds, or with --bonds-follow A,B the Bo of (tau, k)
 * bonds[k] A (tau - 2)^B (ids itau * nbo + k either way; parse() checked
 * tau > 2).  b: nbo doubles of scratch. */
static wr_status make_grid(const sweep_opts *o, double *b, wr_sweep_case *cases)
{
    if (o->si.given) { /* case (tau_i, R_in_k): sweep_case_params */
        for (size_t i = 0; i < o->ntau; i++)
            for (size_t k = 0; k < o->nbo; k++) {
                wr_sweep_case *c = &cases[i * o->nbo + k];
                wr_params p;
                *c = (wr_sweep_case){.id = i * o->nbo + k, .tau = o->taus[i]};
                wr_status s = sweep_case_params(&o->rc, c, &p, NULL);
                if (s != WR_OK)
                    return s;
                c->bo = p.bo;
                c->eps = p.eps;
            }
        return WR_OK;
    }
    if (!o->follow)
        return wr_sweep_grid(o->taus, o->ntau, o->bos, o->nbo, o->sqrt_bo_eps,
                             o->eps, cases);
    wr_status s = WR_OK;
    for (size_t i = 0; i < o->ntau && s == WR_OK; i++) {
        double f = o->follow_a * pow(o->taus[i] - 2, o->follow_b);
        for (size_t k = 0; k < o->nbo; k++)
            b[k] = o->bos[k] * f;
        s = wr_sweep_grid(&o->taus[i], 1, b, o->nbo, o->sqrt_bo_eps, o->eps,
                          &cases[i * o->nbo]);
        for (size_t k = 0; k < o->nbo && s == WR_OK; k++)
            cases[i * o->nbo + k].id = i * o->nbo + k;
    }
    return s;
}

int sweep_main(int argc, char **argv, const sweep_comm *cm)
{
    sweep_opts o;
    memset(&o, 0, sizeof o);
    int pr = parse(argc, argv, &o, cm->rank);
    int rc = pr < 0 ? CLI_EXIT_USAGE : CLI_EXIT_OK;
    size_t n = o.ntau * o.nbo, np = 0;
    wr_sweep_case *cases = NULL;
    size_t *pending = NULL;
    double *scratch = NULL;
    char *table = NULL;
    if (pr != 0)
        goto out;
    cases = malloc((n ? n : 1) * sizeof *cases);
    pending = malloc((n ? n : 1) * sizeof *pending);
    scratch = malloc((o.nbo ? o.nbo : 1) * sizeof *scratch);
    table = cli_join(o.out, "results.csv");
    if (!cases || !pending || !scratch || !table) {
        cli_error("sweep: out of memory");
        rc = CLI_EXIT_FAIL;
        goto out;
    }
    wr_status s = make_grid(&o, scratch, cases);
    if (s) {
        rc = cli_lib_error("sweep", s); /* same on every rank */
        goto out;
    }
    if (cm->rank == 0)
        case_warnings(&o, cases, n);
    if (cm->rank == 0)
        rc = prepare(&o, cases, n, table, pending, &np);
    if ((rc = bcast_int(cm, rc)) != CLI_EXIT_OK)
        goto out;
    unsigned long long np64 = np;
    cm->bcast(cm->ctx, &np64, sizeof np64);
    np = (size_t)np64;
    cm->bcast(cm->ctx, pending, np * sizeof *pending);
    rc = work(&o, cm, cases, pending, np, table);
    rc = bcast_int(cm, rc); /* every rank takes the same branch below */
    if (o.refine > 0 && rc == CLI_EXIT_OK)
        rc = refine(&o, cm, table, n, np);
    if (cm->rank == 0 && rc == CLI_EXIT_OK)
        rc = finish(&o, table, n);
    rc = bcast_int(cm, rc);
out:
    cli_si_free(&o.si);
    free(o.taus);
    free(o.bos);
    free(cases);
    free(pending);
    free(scratch);
    free(table);
    return rc;
}
