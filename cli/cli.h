/* Shared helpers of the `wrinkle` command-line tool: the argument loop of
 * every subcommand, strict number parsing, enum names (from the library's
 * tables, names.h), error reporting, paths, a monotonic clock and a small
 * JSON writer.
 * Exit codes: 0 success, 1 failure, 2 bad usage. */
#ifndef WRINKLE_CLI_H
#define WRINKLE_CLI_H

#include <stdio.h>

#include "wrinkle.h"

#define CLI_EXIT_OK 0
#define CLI_EXIT_FAIL 1
#define CLI_EXIT_USAGE 2

/* Subcommands; each parses its own arguments (argv[0] is the subcommand). */
int cmd_tft(int argc, char **argv);
int cmd_gl(int argc, char **argv);
/* `wrinkle gl --from RELAX_DIR` (cmd_gl_from.c), dispatched by cmd_gl. */
int cmd_gl_from(int argc, char **argv);
/* GL option helpers shared by both `wrinkle gl` forms (cmd_gl.c): pick
 * the index of v in names (error message listing them, -1 if none); parse
 * one energy option (--hoop, --hoop-strain, --um, --msq, --shear,
 * --um-pref, --psi-pref, --prefactors) into o: 0 done, -1 bad value, 1
 * not one; print their usage lines (names from names.h). */
int cli_gl_pick(const char *opt, const char *v, const char *const *names,
                int n, int *out);
int cli_gl_energy_option(const char *a, const char *v, wr_gl_options *o);
void cli_gl_energy_usage(FILE *f);
int cmd_relax(int argc, char **argv);
int cmd_analyze(int argc, char **argv);
int cmd_analyze_image(int argc, char **argv);
int cmd_render(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
/* `wrinkle plot` (cmd_plot.c): hands over to the Python package. */
int cmd_plot(int argc, char **argv);

/* The argument loop of every subcommand (argv[0] is the subcommand), with
 * getopt_long's conventions: "--opt VALUE" or "--opt=VALUE"; an
 * unambiguous prefix of a long option stands for it ("--max-st" for
 * "--max-steps"; an exact name always wins); "--" ends the options.  The
 * long options are the "--name" words of help's text (the one list of
 * them): for prefixes, for "is ambiguous: --a, --b" and for the "did you
 * mean --bond?" after a typo (the nearest names by edit distance).
 *   --help / -h          help(stdout), then exit(0); or, if help_returns
 *                        (the MPI driver), return 1 (after printing help
 *                        only if help_returns is 1: 2 on ranks > 0);
 *   --json               *json = 1 (if json != NULL);
 *   another flag         flag(a, user) returns 1 if a is one (handled;
 *                        flag may be NULL; "--flag=x" is an error);
 *   --opt VALUE          value(a, v, user): 0 done, -1 bad value (message
 *                        printed), 1 not an option of this command;
 *   anything else        the one positional argument, stored in *path (an
 *                        error if path is NULL or *path is already set).
 * The callbacks see the full name.  Returns 0 when all arguments were
 * taken, -1 after printing a usage error ("wrinkle: <name>: ..."). */
typedef struct cli_command {
    const char *name;
    void (*help)(FILE *f);
    int (*flag)(const char *a, void *user);
    int (*value)(const char *a, const char *v, void *user);
    int help_returns;
} cli_command;
int cli_parse_args(const cli_command *c, int argc, char **argv, void *user,
                   int *json, const char **path);
/* 1 if an argument of argv (before "--") is the long option name of c, in
 * any of the forms cli_parse_args accepts ("--from", "--from=X", "--fr"). */
int cli_has_option(const cli_command *c, int argc, char **argv,
                   const char *name);

/* Output paths, checked before any work (exit 2 on failure, message
 * "wrinkle: <cmd>: <opt> '<path>': ...").  cli_check_out_file: PATH will
 * be written as a file: not a directory, in an existing writable
 * directory.  cli_check_out_dir: DIR is a writable directory, or does not
 * exist and its parent is one (DIR is created then).  0 or -1. */
int cli_check_out_file(const char *cmd, const char *opt, const char *path);
int cli_check_out_dir(const char *cmd, const char *opt, const char *dir);
/* The directory part of path ("." if none; malloc'd, NULL if out of
 * memory). */
char *cli_dirname(const char *path);

/* Print "wrinkle: <msg>" on stderr (one line). */
void cli_error(const char *fmt, ...) __attribute__((format(printf, 1, 2)));

/* Report a library failure: "wrinkle: <what>: <strerror>: <detail>". */
int cli_lib_error(const char *what, wr_status s);

/* Strict parsers: the whole string must be a finite number / integer. */
int cli_parse_double(const char *opt, const char *s, double *out);
/* Like cli_parse_double but also accepts "inf"/"infinity". */
int cli_parse_double_inf(const char *opt, const char *s, double *out);
int cli_parse_long(const char *opt, const char *s, long min, long max,
                   long *out);
/* Comma-separated list of finite doubles; *out malloc'd (caller frees). */
int cli_parse_list(const char *opt, const char *s, double **out, size_t *n);
/* Exactly two numbers "A,B" (what names them in the error, e.g. "X,Y"). */
int cli_parse_pair(const char *opt, const char *s, const char *what,
                   double *a, double *b);

/* buf = "a|b|c", the names of a library enum table (names.h), e.g.
 * CLI_NAMES(buf, gl_shear, wr_gl_shear) for --help texts. */
#define CLI_NAMES(buf, name, type)                                           \
    do {                                                                     \
        size_t u_ = 0;                                                       \
        (buf)[0] = '\0';                                                     \
        for (int k_ = 0; wr_##name##_name((type)k_) && u_ < sizeof(buf); k_++) \
            u_ += (size_t)snprintf((buf) + u_, sizeof(buf) - u_, "%s%s",    \
                                   k_ ? "|" : "", wr_##name##_name((type)k_)); \
    } while (0)

/* Result of a wr_*_from_name() look-up for option opt: 0, or -1 after
 * printing "wrinkle: <opt>: <message listing the names>". */
int cli_parse_name(const char *opt, wr_status s);

/* Renamed options: the value callback calls a = cli_renamed(cmd, a, table,
 * n) first; an old spelling is accepted, with "wrinkle: <cmd>: warning:
 * --old is deprecated; use --new" on stderr, and the new name returned. */
typedef struct cli_rename {
    const char *old_name, *new_name;
} cli_rename;
const char *cli_renamed(const char *cmd, const char *a, const cli_rename *t,
                        size_t n);

/* --sqrt-bo-eps S (every command that takes --eps): eps = S^2 / Bo, the
 * paper's way of fixing the bending scale (sqrt(Bo eps) = 0.01 at large
 * Bo).  After parsing: exactly one of --eps and --sqrt-bo-eps (when
 * *have_eps or have_s); sets p->eps and *have_eps; 0 or -1 (message). */
int cli_sqrt_bo_eps(const char *cmd, wr_params *p, double s, int have_s,
                    int *have_eps);

/* "dir/name" (malloc'd; NULL if out of memory). */
char *cli_join(const char *dir, const char *name);

/* A file written through a temporary name in its directory:
 * cli_tmp_open opens "PATH.tmpPID" for writing (NULL after printing
 * "wrinkle: <cmd>: cannot write ..."; *tmp is the malloc'd name);
 * cli_tmp_commit flushes, syncs and closes f and renames *tmp over PATH
 * (0), or removes it after printing the error (-1); it frees *tmp. */
FILE *cli_tmp_open(const char *cmd, const char *path, char **tmp);
int cli_tmp_commit(const char *cmd, FILE *f, char **tmp, const char *path);

/* Monotonic wall-clock seconds (CLOCK_MONOTONIC). */
double cli_now(void);

/* JSON: numbers (non-finite written as null), strings escaped. */
void json_number(FILE *f, double x);
void json_string(FILE *f, const char *s);
/* Print each plausibility warning on stderr: "wrinkle: <cmd>: warning: ...". */
void cli_warnings(const char *cmd, const wr_warnings *w);
/* , "warnings": ["...", ...] (always present; [] when there are none). */
void json_warnings(FILE *f, const wr_warnings *w);
/* "tau": .., "Bo": .., "eps": .., "stretch": .. (no braces, no comma). */
void json_params(FILE *f, const wr_params *p);

/* DIR/sheet.json: the sheet's dimensionless parameters (tau, Bo, eps,
 * stretch, r_out, nu) next to a saved zeta, so that `wrinkle analyze DIR`
 * measures "no wrinkles" against the sheet's own amplitude scale.  write:
 * 0 or -1 (message printed); read: 1 if read into *p, 0 if DIR has none,
 * -1 if it is malformed (message printed). */
int cli_write_sheet_json(const char *dir, const wr_params *p);
/* The same with extra(f, ctx) writing more keys (", \"key\": ...") before
 * the closing brace (extra may be NULL); written to a temporary name and
 * renamed. */
/* The sheet.json form of numbers: '"k[0]": v[0], ...' (%.17g, INFINITY as
 * "inf").  cli_sheet_text: DIR/sheet.json into buf (its path into path):
 * 1, or 0 if there is none.  cli_sheet_read_numbers: v[i] = the number after
 * the first "k[i]": in text ("inf" is INFINITY): 0, or -1 with "'PATH' is
 * malformed (no number for PREFIX KEY)" printed. */
void cli_sheet_write_numbers(FILE *f, const char *const *k, const double *v,
                             int n);
int cli_sheet_text(const char *dir, char *path, size_t psize, char *buf,
                   size_t size);
int cli_sheet_read_numbers(const char *path, const char *text,
                           const char *prefix, const char *const *k, int n,
                           double *v);
int cli_write_sheet_json_extra(const char *dir, const wr_params *p,
                               void (*extra)(FILE *f, const void *ctx),
                               const void *ctx);
int cli_read_sheet_json(const char *dir, wr_params *p);

#endif
