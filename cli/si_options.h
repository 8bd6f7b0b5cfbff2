/* SI input and output of the commands that take the sheet's parameters
 * (`wrinkle tft`, `relax`, `gl`, `sweep`): one parser for
 *     --thickness M --young PA --gamma-out N/M --rho-g N/M3 --rin M
 *     [--rout-m M] [--poisson NU] (--tau T | --gamma-in N/M)
 * (--tau and --poisson are the commands' own options, shared by both
 * modes), the refusal of SI input mixed with the dimensionless-only options
 * (--bond, --eps, --sqrt-bo-eps, --stretch, --rout, and sweep's --bonds,
 * --bonds-follow), the conversion (wr_params_from_dimensional, params.h:
 * Y = E t, B = E t^3/(12 (1 - nu^2)), K = rho g, eps = B/(gamma_in R_in^2),
 * Bo = K R_in^2/gamma_in, stretch = Y/gamma_in, r_out = R_out/R_in) and the
 * way back (wr_units_from_dimensional): a length of the library (units of
 * R_in) times R_in is metres, an energy (units of gamma_in R_in^2, gamma_in
 * = tau gamma_out) times gamma_in R_in^2 is joules.
 *
 * JSON: when the input was SI the command's object gains
 *     "si": {"input": {thickness, young, poisson, gamma_out, gamma_in,
 *                      rho_g, r_in, r_out},
 *            "units": {length [m], tension [N/m], energy [J]},
 *            <the command's lengths in m and energies in J, under the
 *             names of its dimensionless keys>}
 * and its text shows mm (or J) beside the values in library units.  With
 * no SI option nothing changes. */
#ifndef WRINKLE_CLI_SI_OPTIONS_H
#define WRINKLE_CLI_SI_OPTIONS_H

#include "cli.h"

/* Bit of cli_si.have for --gamma-in. */
#define CLI_SI_HAVE_GAMMA_IN (1u << 6)

typedef struct cli_si {
    wr_dimensional d;   /* the SI input (tau, poisson: cli_si_resolve)   */
    wr_units u;         /* its scales (after cli_si_resolve)             */
    int given;          /* an SI option was given                        */
    int have_rout;      /* --rout-m given                                */
    unsigned have;      /* bit k: the k-th SI option given               */
    const char *dimensionless; /* last dimensionless-only option, or NULL */
    int list_rin;       /* sweep: --rin takes a list R1,R2,...           */
    double *rin;        /* that list (malloc'd; cli_si_free)             */
    size_t nrin;
} cli_si;

void cli_si_init(cli_si *s);
void cli_si_free(cli_si *s);

/* The value option a of a command: 0 an SI option parsed, -1 a bad value
 * (message printed), 1 not an SI option (the command parses it; a
 * dimensionless-only name is recorded for the mixing check).  Call it
 * first in the command's value callback. */
int cli_si_value(cli_si *s, const char *a, const char *v);

/* Usage lines of the SI options (indent: the command's continuation
 * indentation), and the paragraph that explains them. */
void cli_si_usage(FILE *f, const char *indent, int with_tau);
void cli_si_help(FILE *f);

/* After parsing: nothing (0) if no SI option was given; else check that
 * no dimensionless-only option came with them and that the SI set is
 * complete (--thickness --young --gamma-out --rho-g --rin; exactly one of
 * --tau and --gamma-in unless tau_optional), fill s->d.tau / poisson from
 * the command's --tau (have_tau) / --poisson (nu), R_out = rout_ratio R_in
 * if --rout-m was not given (INFINITY: unbounded), convert into *p and the
 * scales s->u.  1: SI applied; -1: refused, with the message "wrinkle:
 * CMD: ..." printed and *exit_status set (CLI_EXIT_USAGE for a usage
 * error or a value the library calls invalid, CLI_EXIT_FAIL for a sheet
 * outside the model, e.g. thicker than R_in). */
int cli_si_resolve(const char *cmd, cli_si *s, double tau, int have_tau,
                   double nu, double rout_ratio, int tau_optional,
                   wr_params *p, int *exit_status);

/* The plausibility warnings of the input: of the SI values (with those of
 * the parameters they give) when given, else of the parameters. */
wr_status cli_si_warnings(const cli_si *s, const wr_params *p,
                          wr_warnings *w);

/* JSON: cli_si_json_begin writes ', "si": {"input": ..., "units": ...';
 * the keys follow with cli_si_json_length (x R_in, metres) and
 * cli_si_json_energy (x gamma_in R_in^2, joules), numbers or null; then
 * cli_si_json_end writes '}'.  All do nothing unless s->given. */
void cli_si_json_begin(FILE *f, const cli_si *s);
void cli_si_json_length(FILE *f, const cli_si *s, const char *key, double x);
void cli_si_json_energy(FILE *f, const cli_si *s, const char *key, double e);
void cli_si_json_end(FILE *f, const cli_si *s);
/* ', "key": {"k[0]": v[0] gamma_in R_in^2, ...}' (n energies, joules). */
void cli_si_json_energies(FILE *f, const cli_si *s, const char *key,
                          const char *const *k, const double *v, int n);

/* Text: " (4.996 mm)" for the length x (units of R_in), " (-1.97e-08 J)"
 * for the energy e, in buf (size >= 40); "" without SI input or for a
 * value that is not finite.  Returns buf. */
const char *cli_si_mm(const cli_si *s, double x, char *buf);
const char *cli_si_joule(const cli_si *s, double e, char *buf);
/* "4.996 mm" alone ("-" for a value that is not finite). */
const char *cli_si_mm_value(const cli_si *s, double x, char *buf);
/* One text line "SI: R_in = 2 mm, gamma_in = 0.432 N/m, lengths x R_in,
 * energies x gamma_in R_in^2 = 1.728e-06 J" (nothing without SI). */
void cli_si_text_units(FILE *f, const cli_si *s);

/* sheet.json: write DIR/sheet.json with the parameters p and, when s
 * gives SI input, an "si" object of it; 0 or -1 (message printed).  Read
 * the "si" object of DIR/sheet.json back into s when it converts to p
 * (the same sheet to 1e-12): 1 read, 0 none or another sheet, -1 on a
 * malformed file (message printed). */
int cli_si_write_sheet(const char *dir, const wr_params *p, const cli_si *s);
int cli_si_read_sheet(const char *dir, const wr_params *p, cli_si *s);

#endif
