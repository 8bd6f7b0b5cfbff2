/* `wrinkle plot RUN_DIR [--out FILE.png] [--json]`: the paper-style figure
 * of a relaxation's output directory (`wrinkle relax --out DIR`,
 * Relaxer.save), drawn by the Python package (python/wrinkle/plot.py,
 * wrinkle.plot.run; the measures are the library's, through the binding).
 * This command checks its arguments, then executes the interpreter
 * ($WRINKLE_PYTHON, default /usr/bin/python3) on a short start-up script
 * that finds the package next to this binary (PREFIX/python in the source
 * tree, PREFIX/lib/python3.X/dist-packages when installed, PREFIX being
 * the parent of the binary's directory), says what is missing if numpy,
 * matplotlib or the package cannot be imported, and calls
 * wrinkle.plot.main. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"

#define PLOT_DEFAULT_NAME "plot.png" /* wrinkle.plot.DEFAULT_RUN_FIGURE */
#define PLOT_PYTHON "/usr/bin/python3"

static void help(FILE *f)
{
    fputs(
"usage: wrinkle plot RUN_DIR [--out FILE.png] [--json]\n"
"\n"
"The figure of an existing relaxation: RUN_DIR is an output directory of\n"
"wrinkle relax (--out DIR) or of Python's Relaxer.save (zeta.npy, radii.npy,\n"
"sheet.json, run.json, energy.csv, checkpoint.wrc, u_r.npy, u_theta.npy).\n"
"Six panels: the pattern seen from above, zoomed to the wrinkled zone\n"
"(r <= 1.2 L_measured) with L_measured, L_residual and the TFT L; m(r) by\n"
"autocorrelation against m_bar(r); ell_par/lambda (the buffer spacing, on\n"
"rings with >= 6 buffers) against Eq. 17 with the TFT L and L_residual;\n"
"|Psi| with the resolved defects; the energy history, titled converged or\n"
"NOT converged from run.json (\"convergence not known\" without one, or\n"
"when it is not of this zeta.npy); ring-averaged stresses against the TFT,\n"
"the residual tension-field state at the measured m(r) and the Lame state\n"
"(from checkpoint.wrc).  The measures are those of wrinkle relax: the\n"
"extent L_measured over every ring with the sheet's flat floor (from\n"
"sheet.json), the class, defects and m(r) over the rings r <= L_measured.\n"
"The numbers of the figure are printed (text, or JSON with --json).\n"
"\n"
"--out FILE.png   the figure (default RUN_DIR/" PLOT_DEFAULT_NAME "), written to a\n"
"                 temporary name and renamed\n"
"--json           print the numbers as one JSON object\n"
"\n"
"The figure is drawn by the Python package: the interpreter is\n"
"$WRINKLE_PYTHON (default " PLOT_PYTHON ", which needs numpy and\n"
"matplotlib: apt-get install python3-numpy python3-matplotlib); the\n"
"package is taken from PREFIX/python (the source tree) or\n"
"PREFIX/lib/python3.X/dist-packages (make install), PREFIX being the\n"
"parent of this program's directory, else from the interpreter's path\n"
"(PYTHONPATH); $WRINKLE_LIBRARY is set to PREFIX/lib/libwrinkle.so.MAJOR\n"
"if it exists and the variable is unset.\n"
"Exit status 0 when the figure was written, 1 on failure, 2 on bad usage.\n",
          f);
}

struct opts {
    const char *dir, *out;
};

static int value(const char *a, const char *v, void *user)
{
    struct opts *o = user;
    if (strcmp(a, "--out"))
        return 1;
    o->out = v;
    return 0;
}

/* RUN_DIR exists, is a directory and holds zeta.npy and radii.npy. */
static int check_run_dir(const char *dir)
{
    struct stat st;
    if (stat(dir, &st) != 0) {
        cli_error("plot: run directory '%s': %s", dir, strerror(errno));
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) {
        cli_error("plot: '%s' is not a directory (a run directory holds "
                  "zeta.npy, radii.npy, sheet.json)", dir);
        return -1;
    }
    static const char *const need[] = {"zeta.npy", "radii.npy"};
    for (size_t k = 0; k < 2; k++) {
        char *p = cli_join(dir, need[k]);
        int there = p && stat(p, &st) == 0 && S_ISREG(st.st_mode);
        free(p);
        if (!there) {
            cli_error("plot: '%s' holds no %s: not the output directory of a "
                      "run (wrinkle relax --out DIR, Relaxer.save)", dir,
                      need[k]);
            return -1;
        }
    }
    return 0;
}

static int has_png_suffix(const char *path)
{
    size_t n = strlen(path);
    return n > 4 && !strcasecmp(path + n - 4, ".png");
}

/* The parent of the directory of this program ("" if unknown; malloc'd). */
static char *program_prefix(void)
{
    char buf[4096];
    ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0)
        return strdup("");
    buf[n] = '\0';
    for (int up = 0; up < 2; up++) {
        char *slash = strrchr(buf, '/');
        if (!slash)
            return strdup("");
        *slash = '\0';
    }
    return strdup(buf[0] ? buf : "/");
}

/* The start-up script: sys.argv = ['-c', PREFIX, RUN_DIR, args...]. */
static const char boot[] =
    "import os, sys\n"
    "pre = sys.argv.pop(1)\n"
    "for d in ('python', os.path.join('lib', 'python%d.%d' %\n"
    "          sys.version_info[:2], 'dist-packages'),\n"
    "          os.path.join('lib', 'python3', 'dist-packages')):\n"
    "    d = os.path.join(pre, d)\n"
    "    if pre and os.path.isfile(os.path.join(d, 'wrinkle', '__init__.py')):\n"
    "        sys.path.insert(0, d)\n"
    "        break\n"
    "try:\n"
    "    import numpy, matplotlib\n"
    "except ImportError as e:\n"
    "    sys.exit('wrinkle: plot: %s needs numpy and matplotlib (%s); on '\n"
    "             'Debian: apt-get install python3-numpy python3-matplotlib'\n"
    "             % (sys.executable, e))\n"
    "try:\n"
    "    import wrinkle.plot\n"
    "except ImportError as e:\n"
    "    sys.exit('wrinkle: plot: cannot import the wrinkle Python package '\n"
    "             '(%s); set PYTHONPATH to the directory that holds it'\n"
    "             % ' '.join(str(e).split()))\n"
    "sys.exit(wrinkle.plot.main(sys.argv[1:], prog='wrinkle plot'))\n";

/* $WRINKLE_LIBRARY = PREFIX/lib/libwrinkle.so.MAJOR if unset and present. */
static void set_library(const char *prefix)
{
    if (getenv("WRINKLE_LIBRARY") || !*prefix)
        return;
    char name[64];
    snprintf(name, sizeof name, "lib/libwrinkle.so.%d", WR_VERSION_MAJOR);
    char *p = cli_join(prefix, name);
    struct stat st;
    if (p && stat(p, &st) == 0)
        setenv("WRINKLE_LIBRARY", p, 0);
    free(p);
}

int cmd_plot(int argc, char **argv)
{
    static const cli_command cmd = {"plot", help, NULL, value, 0};
    struct opts o = {NULL, NULL};
    int json = 0;
    if (cli_parse_args(&cmd, argc, argv, &o, &json, &o.dir) != 0)
        return CLI_EXIT_USAGE;
    if (!o.dir) {
        cli_error("plot: RUN_DIR is required (see wrinkle plot --help)");
        return CLI_EXIT_USAGE;
    }
    if (check_run_dir(o.dir) != 0)
        return CLI_EXIT_FAIL;
    char *def = o.out ? NULL : cli_join(o.dir, PLOT_DEFAULT_NAME);
    const char *out = o.out ? o.out : def;
    int rc = CLI_EXIT_USAGE;
    if (!out) {
        cli_error("plot: out of memory");
        return CLI_EXIT_FAIL;
    }
    if (!has_png_suffix(out))
        cli_error("plot: --out '%s': the figure is a PNG; give a name ending "
                  "in .png", out);
    else if (cli_check_out_file("plot", "--out", out) == 0)
        rc = CLI_EXIT_OK;
    if (rc != CLI_EXIT_OK) {
        free(def);
        return rc;
    }
    const char *py = getenv("WRINKLE_PYTHON");
    py = py && *py ? py : PLOT_PYTHON;
    char *prefix = program_prefix();
    if (!prefix) {
        free(def);
        cli_error("plot: out of memory");
        return CLI_EXIT_FAIL;
    }
    set_library(prefix);
    char *args[] = {(char *)py, "-c", (char *)boot, prefix, (char *)o.dir,
                    "--out", (char *)out, json ? "--json" : NULL, NULL};
    fflush(stdout);
    execv(py, args);
    cli_error("plot: cannot run '%s': %s; the figure needs Python 3 with "
              "numpy and matplotlib (set WRINKLE_PYTHON to another "
              "interpreter)", py, strerror(errno));
    free(prefix);
    free(def);
    return CLI_EXIT_FAIL;
}
