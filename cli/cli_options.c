/* The options of a library options table as a command's options
 * (cli_options.h): parsing through wr_option_set, usage and help lines,
 * JSON keys; every name, bound, default and doc comes from the table. */
#include <string.h>

#include "cli_options.h"

void cli_option_flag(const wr_option_info *e, char *buf, size_t size)
{
    snprintf(buf, size, "--%s", e->alias ? e->alias : e->name);
    for (char *p = buf; *p; p++)
        if (*p == '_')
            *p = '-';
}

int cli_option_value(const char *cmd, const wr_option_table *t, void *opts,
                     const char *a, const char *v, size_t *which)
{
    for (size_t k = 0; k < wr_option_count(t); k++) {
        const wr_option_info *e = wr_option_at(t, k);
        char flag[80];
        cli_option_flag(e, flag, sizeof flag);
        if (strcmp(a, flag) != 0)
            continue;
        if (which)
            *which = k;
        if (wr_option_set(t, opts, e->name, v) == WR_OK)
            return 0;
        const char *msg = wr_last_error(), *pre = "wr_option_set: ";
        if (!strncmp(msg, pre, strlen(pre)))
            msg += strlen(pre);
        cli_error("%s: %s: %s", cmd, a, msg);
        return -1;
    }
    return 1;
}

/* "--name SYM": an enum's names joined by '|', an array's symbols by ','. */
static void flag_and_value(const wr_option_info *e, char *buf, size_t size)
{
    size_t u;
    cli_option_flag(e, buf, size);
    u = strlen(buf);
    for (int k = 0; e->type == WR_OPTION_ENUM && e->value_name(k); k++)
        u += (size_t)snprintf(buf + u, u < size ? size - u : 0, "%c%s",
                              k ? '|' : ' ', e->value_name(k));
    for (size_t k = 0; e->type != WR_OPTION_ENUM && k < e->count; k++)
        u += (size_t)snprintf(buf + u, u < size ? size - u : 0, "%c%s",
                              k ? ',' : ' ', e->symbol ? e->symbol : "X");
}

void cli_option_usage(FILE *f, const wr_option_table *t, const char *indent)
{
    size_t col = strlen(indent);
    fputs(indent, f);
    for (size_t k = 0; k < wr_option_count(t); k++) {
        char item[160];
        flag_and_value(wr_option_at(t, k), item, sizeof item);
        size_t w = strlen(item) + 3;
        if (col > strlen(indent) && col + w > 78) {
            fprintf(f, "\n%s", indent);
            col = strlen(indent);
        }
        fprintf(f, "%s[%s]", col > strlen(indent) ? " " : "", item);
        col += w;
    }
    fputc('\n', f);
}

/* text after a left column of width `left`, wrapped before 79 columns. */
static void wrapped(FILE *f, const char *text, size_t col, size_t left)
{
    const char *p = text;
    while (*p) {
        size_t w = strcspn(p, " ");
        if (p > text && col + 1 + w > 78) {
            fprintf(f, "\n%*s", (int)left, "");
            col = left;
        } else if (p > text) {
            fputc(' ', f);
            col++;
        }
        fwrite(p, 1, w, f);
        col += w;
        p += w;
        while (*p == ' ')
            p++;
    }
    fputc('\n', f);
}

/* The default of e in defaults as text: doubles %g, the rest exact. */
static void default_text(const wr_option_table *t, const wr_option_info *e,
                         const void *defaults, char *buf, size_t size)
{
    double x;
    if (e->type == WR_OPTION_DOUBLE && e->count == 1 &&
        wr_option_get_number(t, defaults, e->name, &x) == WR_OK)
        snprintf(buf, size, "%g", x);
    else if (wr_option_get(t, defaults, e->name, buf, size) != WR_OK)
        snprintf(buf, size, "?");
}

void cli_option_help(FILE *f, const wr_option_table *t, const void *defaults,
                     const cli_option_note *notes, size_t n)
{
    const size_t left = 24;
    for (size_t k = 0; k < wr_option_count(t); k++) {
        const wr_option_info *e = wr_option_at(t, k);
        const char *doc = e->doc, *def = NULL;
        char head[160], dv[96], line[512];
        for (size_t j = 0; j < n; j++)
            if (!strcmp(notes[j].name, e->name)) {
                doc = notes[j].doc ? notes[j].doc : doc;
                def = notes[j].def;
            }
        if (!def) {
            default_text(t, e, defaults, dv, sizeof dv);
            def = dv;
        }
        /* "... (0: never)" -> "... (0: never; default 0)" */
        size_t len = strlen(doc);
        if (len && doc[len - 1] == ')')
            snprintf(line, sizeof line, "%.*s; default %s)", (int)(len - 1),
                     doc, def);
        else
            snprintf(line, sizeof line, "%s (default %s)", doc, def);
        flag_and_value(e, head, sizeof head);
        fprintf(f, "  %s", head);
        if (2 + strlen(head) + 2 > left) /* the doc on a line of its own */
            fprintf(f, "\n%*s", (int)left, "");
        else
            fprintf(f, "%*s", (int)(left - 2 - strlen(head)), "");
        wrapped(f, line, left, left);
    }
}

void cli_option_keys(FILE *f, const wr_option_table *t)
{
    int first = 1;
    for (size_t k = 0; k < wr_option_count(t); k++)
        if (wr_option_at(t, k)->flags & WR_OPTION_REPORT) {
            fprintf(f, "%s%s", first ? "" : ", ", wr_option_at(t, k)->name);
            first = 0;
        }
}

void cli_option_json(FILE *f, const wr_option_table *t, const void *opts)
{
    for (size_t k = 0; k < wr_option_count(t); k++) {
        const wr_option_info *e = wr_option_at(t, k);
        char v[256];
        if (!(e->flags & WR_OPTION_REPORT) ||
            wr_option_get(t, opts, e->name, v, sizeof v) != WR_OK)
            continue;
        fprintf(f, ", \"%s\": ", e->name);
        if (e->type == WR_OPTION_ENUM)
            json_string(f, v);
        else if (e->count == 1)
            fputs(v, f);
        else
            fprintf(f, "[%s]", v);
    }
}
