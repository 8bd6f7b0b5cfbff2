/* The options of a library options table (include/wrinkle/options.h) as
 * options of a `wrinkle` command: one table gives the command its option
 * names, their parsing and bounds (wr_option_set), their usage and help
 * lines, and the JSON keys of the reported ones.  An entry is spelt "--"
 * and its alias, else its name, with '-' for '_' (maxeval, alias
 * max_evals: --max-evals; zeta_noise, alias noise: --noise).  Not
 * installed. */
#ifndef WRINKLE_CLI_OPTIONS_H
#define WRINKLE_CLI_OPTIONS_H

#include "cli.h"

/* The command-line spelling of e in buf. */
void cli_option_flag(const wr_option_info *e, char *buf, size_t size);

/* If a spells an entry of t: its value v set into opts (the struct of t's
 * type), *which = the entry's index (if which is not NULL); 0, or -1
 * after "wrinkle: <cmd>: --name: <message>".  1 if a is none of t's. */
int cli_option_value(const char *cmd, const wr_option_table *t, void *opts,
                     const char *a, const char *v, size_t *which);

/* "[--nr N] [--ntheta M] ...", wrapped before 79 columns, every line
 * starting with indent. */
void cli_option_usage(FILE *f, const wr_option_table *t, const char *indent);

/* A command's own wording of an entry in its help: doc replaces the
 * table's, def the default (else the value in the defaults struct). */
typedef struct cli_option_note {
    const char *name, *doc, *def;
} cli_option_note;

/* One line (wrapped) per entry: "  --name SYM  doc (default V)", the
 * defaults from the struct defaults of t's type; notes (n of them) may
 * reword entries. */
void cli_option_help(FILE *f, const wr_option_table *t, const void *defaults,
                     const cli_option_note *notes, size_t n);

/* "nr, ntheta, ...": the names of the WR_OPTION_REPORT entries of t (the
 * keys cli_option_json writes), for help texts. */
void cli_option_keys(FILE *f, const wr_option_table *t);

/* ", \"name\": value" for every WR_OPTION_REPORT entry of t (enums by
 * name, numbers as json_number, integers exact). */
void cli_option_json(FILE *f, const wr_option_table *t, const void *opts);

#endif
