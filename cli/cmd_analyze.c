/* `wrinkle analyze`: pattern analysis of a deflection field on a polar grid
 * (docs/theory.md Sec. 7; SI Sec. 7B, 7D) read from a float64 .npy of shape
 * (nr, ntheta) or from a relax output directory (zeta.npy + radii.npy). */
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "report.h"

static void help(FILE *f)
{
    fputs(
"usage: wrinkle analyze PATH [--rmin R0 --rmax R1 | --radii r.npy]\n"
"                       [--json | --csv] [--sheet BO,EPS,Y] [--kmin K]\n"
"                       [--threshold T] [--split K] [--amp-floor A] [--noise N]\n"
"\n"
"Measure the wrinkle pattern of a real field zeta[nr][ntheta] (theta\n"
"fastest, theta_j = 2 pi j / ntheta): m(r) by the paper's autocorrelation\n"
"method and by the dominant mode, the two-peak Fourier estimate of\n"
"ell_par/lambda, ell_par/lambda as the spacing of the amplitude-suppressed\n"
"buffers (SI: \"the size of a smectic region corresponds to a half-wavelength\n"
"of the modulation envelope\"; null on rings with fewer than 6 buffers,\n"
"n_buffers counts them), the zone width (edge to edge at half the ring's\n"
"largest envelope) and the half-height width of the smectic zones, wrinkle\n"
"dislocations where the amplitude is resolved and inside buffers crossing\n"
"the zone (from the phase slip across them),\n"
"the extent L_measured / L_fit and the flat / defect-free / defect-rich\n"
"class (docs/analysis.md).\n"
"PATH is a float64 .npy of shape (nr, ntheta), with radii uniform from\n"
"--rmin to --rmax inclusive or read from --radii (float64 .npy, nr values),\n"
"or a relax output directory holding zeta.npy and radii.npy; for a\n"
"directory, --rmin/--rmax restrict the analysis to the rings inside\n"
"[R0, R1].  Radii are in the units of the input (R_in for relax output).\n"
"Rings without wrinkles (rms below 5% of the largest or below the absolute\n"
"floor, or without a spectral peak above the noise) are flat and left out\n"
"of the JSON lists; a field without wrinkled rings is class \"flat\".\n"
"--sheet BO,EPS,Y gives the sheet (Bo, eps, Y/gamma_in) of a field of zeta\n"
"in units of R_in: the flat floor becomes 0.05 sqrt(2) (eps/Bo)^(1/4)/sqrt(Y)\n"
"(wr_analysis_params_for_sheet); a directory's sheet.json (written by\n"
"wrinkle relax and sweep --save-fields) does the same unless --sheet is given.  --csv prints one row per ring (nan where\n"
"there is no value); JSON prints null there.\n", f);
    report_help(f);
}

struct opts {
    const char *path, *radii_path;
    double rmin, rmax;
    int have_rmin, have_rmax, have_json, have_csv, format, have_sheet;
    wr_analysis_params p;
};

/* Analysis parameters for the sheet sp (its flat floor), keeping the
 * options given on the command line. */
static int set_sheet(wr_analysis_params *p, const wr_params *sp)
{
    wr_analysis_params q;
    wr_status st = wr_analysis_params_for_sheet(sp, &q);
    if (st) {
        cli_lib_error("analyze: sheet", st);
        return -1;
    }
    p->amp_floor = q.amp_floor;
    return 0;
}

/* --sheet BO,EPS,Y: the sheet of a field in units of R_in. */
static int parse_sheet(const char *v, struct opts *o)
{
    wr_params sp;
    wr_params_default(&sp);
    double x[3];
    char *end;
    const char *q = v;
    for (int c = 0; c < 3; c++) {
        x[c] = strtod(q, &end);
        if (end == q || (c < 2 && *end != ',') || (c == 2 && *end)) {
            cli_error("analyze: --sheet wants BO,EPS,Y (three numbers), "
                      "got '%s'", v);
            return -1;
        }
        q = end + 1;
    }
    sp.bo = x[0];
    sp.eps = x[1];
    sp.stretch = x[2];
    if (set_sheet(&o->p, &sp))
        return -1;
    o->have_sheet = 1;
    return 0;
}

static int flag(const char *a, void *user)
{
    struct opts *o = user;
    if (strcmp(a, "--json") && strcmp(a, "--csv"))
        return 0;
    if (a[2] == 'j')
        o->have_json = 1;
    else
        o->have_csv = 1;
    return 1;
}

static int value(const char *a, const char *v, void *user)
{
    struct opts *o = user;
    int k = report_parse_value(a, v, &o->p);
    if (k != 1)
        return k;
    if (!strcmp(a, "--rmin")) {
        o->have_rmin = 1;
        return cli_parse_double(a, v, &o->rmin);
    }
    if (!strcmp(a, "--rmax")) {
        o->have_rmax = 1;
        return cli_parse_double(a, v, &o->rmax);
    }
    if (!strcmp(a, "--radii")) {
        o->radii_path = v;
        return 0;
    }
    if (!strcmp(a, "--sheet"))
        return parse_sheet(v, o);
    return 1;
}

static int parse(int argc, char **argv, struct opts *o)
{
    static const cli_command cmd = {"analyze", help, flag, value, 0};
    wr_analysis_params_default(&o->p);
    if (cli_parse_args(&cmd, argc, argv, o, NULL, &o->path) != 0)
        return -1;
    if (o->have_json && o->have_csv) {
        cli_error("analyze: give --json or --csv, not both");
        return -1;
    }
    o->format = o->have_json ? REPORT_JSON : o->have_csv ? REPORT_CSV
                                                        : REPORT_TABLE;
    if (!o->path) {
        cli_error("analyze: PATH is required (see wrinkle analyze --help)");
        return -1;
    }
    if (o->have_rmin != o->have_rmax) {
        cli_error("analyze: give both --rmin and --rmax");
        return -1;
    }
    if (o->have_rmin && o->radii_path) {
        cli_error("analyze: give either --rmin/--rmax or --radii, not both");
        return -1;
    }
    if (o->have_rmin && !(o->rmax > o->rmin && o->rmin > 0)) {
        cli_error("analyze: need 0 < --rmin < --rmax (got %g, %g)", o->rmin, o->rmax);
        return -1;
    }
    return 0;
}

/* Read a float64 .npy into a malloc'd array; shape in nr, nt (nt = 1 for
 * 1-D). */
static int read_npy(const char *path, double **data, size_t *nr, size_t *nt,
                    int *ndim)
{
    wr_dtype dt;
    size_t shape[2];
    wr_status s = wr_npy_info(path, &dt, ndim, shape);
    if (s)
        return cli_lib_error("analyze", s);
    if (dt != WR_DTYPE_FLOAT64) {
        cli_error("analyze: '%s' holds complex128; a real float64 array is needed",
                  path);
        return CLI_EXIT_FAIL;
    }
    size_t n = shape[0] * shape[1];
    double *d = malloc((n ? n : 1) * sizeof *d);
    if (!d) {
        cli_error("analyze: out of memory for '%s'", path);
        return CLI_EXIT_FAIL;
    }
    s = wr_npy_read(path, WR_DTYPE_FLOAT64, ndim, shape, d, n);
    if (s) {
        free(d);
        return cli_lib_error("analyze", s);
    }
    *data = d;
    *nr = shape[0];
    *nt = shape[1];
    return CLI_EXIT_OK;
}

struct field {
    double *f, *r;
    size_t nr, nt;
};

static int load_radii(const char *path, size_t nr, double **r)
{
    size_t n, one;
    int nd;
    int rc = read_npy(path, r, &n, &one, &nd);
    if (rc)
        return rc;
    if (nd != 1) {
        cli_error("analyze: radii file '%s' must be 1-D", path);
        return CLI_EXIT_FAIL;
    }
    if (n != nr) {
        cli_error("analyze: '%s' has %zu radii but the field has %zu rings",
                  path, n, nr);
        return CLI_EXIT_FAIL;
    }
    return CLI_EXIT_OK;
}

static int load(struct opts *o, struct field *fl)
{
    struct stat st;
    int isdir = stat(o->path, &st) == 0 && S_ISDIR(st.st_mode);
    char *zp = isdir ? cli_join(o->path, "zeta.npy") : NULL;
    char *rp = isdir && !o->radii_path ? cli_join(o->path, "radii.npy") : NULL;
    const char *zpath = isdir ? zp : o->path;
    const char *rpath = o->radii_path ? o->radii_path : rp;
    int nd, rc = CLI_EXIT_FAIL;
    if (isdir && (!zp || (!o->radii_path && !rp))) {
        cli_error("analyze: out of memory");
        goto out;
    }
    if ((rc = read_npy(zpath, &fl->f, &fl->nr, &fl->nt, &nd)))
        goto out;
    if (nd != 2) {
        cli_error("analyze: '%s' must be 2-D (nr, ntheta)", zpath);
        rc = CLI_EXIT_FAIL;
        goto out;
    }
    if (rpath) {
        rc = load_radii(rpath, fl->nr, &fl->r);
    } else if (o->have_rmin) {
        fl->r = malloc(fl->nr * sizeof *fl->r);
        if (!fl->r) {
            cli_error("analyze: out of memory");
            rc = CLI_EXIT_FAIL;
            goto out;
        }
        for (size_t i = 0; i < fl->nr; i++)
            fl->r[i] = fl->nr == 1 ? o->rmin
                       : o->rmin + (o->rmax - o->rmin) * (double)i / (double)(fl->nr - 1);
        rc = CLI_EXIT_OK;
    } else {
        cli_error("analyze: radii are needed for a .npy field: give --rmin and "
                  "--rmax, or --radii");
        rc = CLI_EXIT_USAGE;
    }
out:
    free(zp);
    free(rp);
    return rc;
}

int cmd_analyze(int argc, char **argv)
{
    struct opts o;
    memset(&o, 0, sizeof o);
    if (parse(argc, argv, &o))
        return CLI_EXIT_USAGE;
    struct field fl = {NULL, NULL, 0, 0};
    struct stat st;
    cli_si si; /* the run's SI input, if its sheet.json has one */
    cli_si_init(&si);
    int isdir = stat(o.path, &st) == 0 && S_ISDIR(st.st_mode);
    int have_window = isdir && o.have_rmin;
    if (isdir && !o.have_sheet && o.p.amp_floor == 0) { /* --amp-floor wins */
        wr_params sp;
        int k = cli_read_sheet_json(o.path, &sp);
        if (k < 0 || (k > 0 && set_sheet(&o.p, &sp)))
            return CLI_EXIT_FAIL;
        if (k > 0 && cli_si_read_sheet(o.path, &sp, &si) < 0)
            return CLI_EXIT_FAIL;
    }
    if (have_window)
        o.have_rmin = 0; /* radii come from the directory */
    int rc = load(&o, &fl);
    if (rc == CLI_EXIT_OK) {
        size_t i0 = 0, n = fl.nr;
        if (have_window) {
            while (i0 < fl.nr && fl.r[i0] < o.rmin)
                i0++;
            n = 0;
            while (i0 + n < fl.nr && fl.r[i0 + n] <= o.rmax)
                n++;
            if (n == 0) {
                cli_error("analyze: no ring of '%s' lies in [%g, %g]", o.path,
                          o.rmin, o.rmax);
                rc = CLI_EXIT_FAIL;
            }
        }
        if (rc == CLI_EXIT_OK)
            rc = report_analysis_si("analyze", fl.f + i0 * fl.nt, fl.r + i0,
                                    n, fl.nt, &o.p, o.format, &si);
    }
    free(fl.f);
    free(fl.r);
    return rc;
}
