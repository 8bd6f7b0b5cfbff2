/* Helpers of the `wrinkle` tool (cli.h): the argument loop, parsing,
 * error lines, paths, clock, JSON output. */
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

/* ---- the argument loop, with getopt_long's conventions -------------------
 * A command's long options are the "--name" words of its help text: the
 * one place every option is listed, so the names are not written twice.
 * They serve for unambiguous prefixes ("--max-st" for "--max-steps") and
 * for the suggestion after a typo; an exact name is always passed on. */
typedef struct names {
    char **v;
    size_t n;
} names;

static void names_free(names *L)
{
    for (size_t k = 0; k < L->n; k++)
        free(L->v[k]);
    free(L->v);
    L->v = NULL;
    L->n = 0;
}

static int name_char(char ch)
{
    return (ch >= 'a' && ch <= 'z') || (ch >= '0' && ch <= '9') || ch == '-';
}

static void names_add(names *L, const char *s, size_t len)
{
    while (len > 2 && s[len - 1] == '-')
        len--;
    if (len <= 2)
        return;
    for (size_t k = 0; k < L->n; k++)
        if (strlen(L->v[k]) == len && !strncmp(L->v[k], s, len))
            return;
    char **v = realloc(L->v, (L->n + 1) * sizeof *v);
    if (!v)
        return;
    L->v = v;
    if ((v[L->n] = malloc(len + 1)) == NULL)
        return;
    memcpy(v[L->n], s, len);
    v[L->n++][len] = '\0';
}

static void names_collect(const cli_command *c, names *L)
{
    char *buf = NULL;
    size_t len = 0;
    L->v = NULL;
    L->n = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f)
        return;
    fputs("--help --json ", f);
    if (c->help)
        c->help(f);
    if (fclose(f) != 0 || !buf) {
        free(buf);
        return;
    }
    for (const char *p = buf; *p; p++)
        if (p[0] == '-' && p[1] == '-' && p[2] >= 'a' && p[2] <= 'z' &&
            (p == buf || !(name_char(p[-1]) || p[-1] == '_'))) {
            const char *q = p + 2;
            while (name_char(*q))
                q++;
            names_add(L, p, (size_t)(q - p));
            p = q - 1;
        }
    free(buf);
}

/* Optimal string alignment distance (edits, and swaps of neighbours). */
static size_t edit_distance(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b);
    if (la > 64 || lb > 64)
        return 99;
    size_t d[65][65];
    for (size_t i = 0; i <= la; i++)
        d[i][0] = i;
    for (size_t j = 0; j <= lb; j++)
        d[0][j] = j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            size_t x = d[i - 1][j] + 1, y = d[i][j - 1] + 1,
                   z = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            x = x < y ? x : y;
            x = x < z ? x : z;
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] &&
                d[i - 2][j - 2] + 1 < x)
                x = d[i - 2][j - 2] + 1;
            d[i][j] = x;
        }
    return d[la][lb];
}

/* "wrinkle: CMD: unknown option '--x'[; did you mean --y?] (see ...)": the
 * closest names within 1 + len/4 edits. */
static void unknown_option(const cli_command *c, const names *L, const char *a)
{
    char hint[256] = "";
    size_t best = 1 + strlen(a + 2) / 4, used = 0;
    for (int pass = 0; pass < 2; pass++)
        for (size_t k = 0; k < L->n; k++) {
            size_t d = edit_distance(a + 2, L->v[k] + 2);
            if (d == 0)
                continue;
            if (pass == 0 && d < best)
                best = d;
            else if (pass == 1 && d == best && used < sizeof hint)
                used += (size_t)snprintf(hint + used, sizeof hint - used,
                                         "%s%s", used ? " or " : "; did you mean ",
                                         L->v[k]);
        }
    cli_error("%s: unknown option '%s'%s%s (see wrinkle %s --help)", c->name, a,
              hint, *hint ? "?" : "", c->name);
}

enum { NAME_UNLISTED, NAME_EXACT, NAME_PREFIX, NAME_AMBIGUOUS };

/* a (without its "=value") among the names: exact, the unique name it
 * begins (*full), ambiguous (message printed unless quiet) or not listed
 * (*full = a then). */
static int resolve(const cli_command *c, const names *L, const char *a,
                   const char **full, int quiet)
{
    size_t len = strlen(a), hits = 0;
    *full = a;
    for (size_t k = 0; k < L->n; k++)
        if (!strcmp(L->v[k], a))
            return NAME_EXACT;
    for (size_t k = 0; k < L->n; k++)
        if (!strncmp(L->v[k], a, len) && !hits++)
            *full = L->v[k];
    if (hits == 1)
        return NAME_PREFIX;
    *full = a;
    if (hits == 0)
        return NAME_UNLISTED;
    if (!quiet) {
        char list[512];
        size_t used = 0;
        for (size_t k = 0; k < L->n && used < sizeof list; k++)
            if (!strncmp(L->v[k], a, len))
                used += (size_t)snprintf(list + used, sizeof list - used,
                                         "%s%s", used ? ", " : "", L->v[k]);
        cli_error("%s: option '%s' is ambiguous: %s", c->name, a, list);
    }
    return NAME_AMBIGUOUS;
}

/* "--name" of "--name=value" in buf (truncated to its size). */
static void option_name(const char *a, char *buf, size_t size)
{
    size_t n = strcspn(a, "=");
    if (n >= size)
        n = size - 1;
    memcpy(buf, a, n);
    buf[n] = '\0';
}

int cli_has_option(const cli_command *c, int argc, char **argv,
                   const char *name)
{
    names L;
    int found = 0;
    names_collect(c, &L);
    for (int i = 1; i < argc && !found; i++) {
        if (!strcmp(argv[i], "--"))
            break;
        if (strncmp(argv[i], "--", 2) != 0 || !argv[i][2])
            continue;
        char buf[256];
        const char *full;
        option_name(argv[i], buf, sizeof buf);
        resolve(c, &L, buf, &full, 1);
        found = !strcmp(full, name);
    }
    names_free(&L);
    return found;
}

static int show_help(const cli_command *c)
{
    if (c->help && c->help_returns != 2)
        c->help(stdout);
    if (!c->help_returns)
        exit(CLI_EXIT_OK);
    return 1;
}

/* One option argument a (argv[*i]): "--name", "--name=value" or an
 * abbreviation of a listed name; the value is "=value" or the next
 * argument.  0 done, -1 error (message printed). */
static int one_option(const cli_command *c, const names *L, int argc,
                      char **argv, int *i, void *user, int *json)
{
    const char *a = argv[*i], *eq = strchr(a, '=');
    char name[256];
    if (strcspn(a, "=") >= sizeof name) {
        cli_error("%s: option '%.40s...' is too long", c->name, a);
        return -1;
    }
    option_name(a, name, sizeof name);
    const char *full;
    int how = resolve(c, L, name, &full, 0);
    if (how == NAME_AMBIGUOUS)
        return -1;
    if (!eq) {
        if (!strcmp(full, "--help"))
            return show_help(c);
        if (json && !strcmp(full, "--json")) {
            *json = 1;
            return 0;
        }
        if (c->flag && c->flag(full, user))
            return 0;
        if (*i + 1 >= argc) {
            if (how == NAME_UNLISTED)
                unknown_option(c, L, name);
            else
                cli_error("%s: option %s needs a value", c->name, full);
            return -1;
        }
    }
    const char *v = eq ? eq + 1 : argv[++*i];
    int rc = c->value(full, v, user);
    if (rc == 1 && eq && ((json && !strcmp(full, "--json")) ||
                          !strcmp(full, "--help") ||
                          (c->flag && c->flag(full, user)))) {
        cli_error("%s: option %s takes no value", c->name, full);
        return -1;
    }
    if (rc == 1)
        unknown_option(c, L, name);
    return rc != 0 ? -1 : 0;
}

int cli_parse_args(const cli_command *c, int argc, char **argv, void *user,
                   int *json, const char **path)
{
    names L;
    int rc = 0, positional = 0;
    names_collect(c, &L);
    for (int i = 1; i < argc && rc == 0; i++) {
        const char *a = argv[i];
        if (!positional && !strcmp(a, "--"))
            positional = 1;
        else if (!positional && !strcmp(a, "-h"))
            rc = show_help(c);
        else if (positional || strncmp(a, "--", 2) != 0) {
            if (!path || *path) {
                cli_error("%s: unexpected argument '%s'", c->name, a);
                rc = -1;
            } else
                *path = a;
        } else
            rc = one_option(c, &L, argc, argv, &i, user, json);
    }
    names_free(&L);
    return rc;
}

const char *cli_renamed(const char *cmd, const char *a, const cli_rename *t,
                        size_t n)
{
    for (size_t k = 0; k < n; k++)
        if (!strcmp(a, t[k].old_name)) {
            cli_error("%s: warning: %s is deprecated; use %s", cmd, a,
                      t[k].new_name);
            return t[k].new_name;
        }
    return a;
}

int cli_sqrt_bo_eps(const char *cmd, wr_params *p, double s, int have_s,
                    int *have_eps)
{
    if (!have_s)
        return 0;
    if (*have_eps) {
        cli_error("%s: give either --eps or --sqrt-bo-eps, not both", cmd);
        return -1;
    }
    if (!(s > 0)) {
        cli_error("%s: --sqrt-bo-eps %g must be > 0", cmd, s);
        return -1;
    }
    p->eps = s * s / p->bo;
    *have_eps = 1;
    return 0;
}

char *cli_dirname(const char *path)
{
    size_t n = strlen(path);
    while (n > 1 && path[n - 1] == '/')
        n--;
    while (n > 0 && path[n - 1] != '/')
        n--;
    while (n > 1 && path[n - 1] == '/')
        n--;
    if (n == 0)
        return strdup(".");
    char *d = malloc(n + 1);
    if (d) {
        memcpy(d, path, n);
        d[n] = '\0';
    }
    return d;
}

/* dir is an existing directory we may create files in: 0, or -1 with
 * the reason in *why. */
static int writable_dir(const char *dir, const char **why)
{
    struct stat st;
    if (stat(dir, &st) != 0) {
        *why = strerror(errno);
        return -1;
    }
    if (!S_ISDIR(st.st_mode)) {
        *why = "not a directory";
        return -1;
    }
    if (access(dir, W_OK | X_OK) != 0) {
        *why = strerror(errno);
        return -1;
    }
    return 0;
}

/* The parent of path exists and is writable (message otherwise). */
static int parent_ok(const char *cmd, const char *opt, const char *path)
{
    char *d = cli_dirname(path);
    const char *why = "out of memory";
    int rc = d ? writable_dir(d, &why) : -1;
    if (rc)
        cli_error("%s: %s '%s': cannot write in directory '%s': %s", cmd, opt,
                  path, d ? d : "", why);
    free(d);
    return rc;
}

int cli_check_out_file(const char *cmd, const char *opt, const char *path)
{
    struct stat st;
    if (!*path) {
        cli_error("%s: %s needs a file name", cmd, opt);
        return -1;
    }
    if (stat(path, &st) == 0) {
        if (S_ISDIR(st.st_mode)) {
            cli_error("%s: %s '%s' is a directory; give a file name", cmd, opt,
                      path);
            return -1;
        }
        if (access(path, W_OK) != 0) {
            cli_error("%s: %s '%s' is not writable: %s", cmd, opt, path,
                      strerror(errno));
            return -1;
        }
    }
    return parent_ok(cmd, opt, path);
}

int cli_check_out_dir(const char *cmd, const char *opt, const char *dir)
{
    struct stat st;
    const char *why;
    if (!*dir) {
        cli_error("%s: %s needs a directory", cmd, opt);
        return -1;
    }
    if (stat(dir, &st) != 0)
        return parent_ok(cmd, opt, dir); /* created later */
    if (!S_ISDIR(st.st_mode)) {
        cli_error("%s: %s '%s' exists and is not a directory", cmd, opt, dir);
        return -1;
    }
    if (writable_dir(dir, &why) != 0) {
        cli_error("%s: %s '%s' is not writable: %s", cmd, opt, dir, why);
        return -1;
    }
    return 0;
}

char *cli_join(const char *dir, const char *name)
{
    size_t n = strlen(dir) + strlen(name) + 2;
    char *s = malloc(n);
    if (s)
        snprintf(s, n, "%s/%s", dir, name);
    return s;
}

FILE *cli_tmp_open(const char *cmd, const char *path, char **tmp)
{
    size_t n = strlen(path) + 32;
    FILE *f = NULL;
    *tmp = malloc(n);
    if (*tmp) {
        snprintf(*tmp, n, "%s.tmp%ld", path, (long)getpid());
        f = fopen(*tmp, "w");
    }
    if (!f) {
        cli_error("%s: cannot write '%s': %s", cmd, path,
                  *tmp ? strerror(errno) : "out of memory");
        free(*tmp);
        *tmp = NULL;
    }
    return f;
}

int cli_tmp_commit(const char *cmd, FILE *f, char **tmp, const char *path)
{
    int err = 0;
    errno = 0;
    if (fflush(f) != 0 || ferror(f) || fsync(fileno(f)) != 0)
        err = errno ? errno : EIO;
    if (fclose(f) != 0 && !err)
        err = errno ? errno : EIO;
    if (!err && rename(*tmp, path) != 0)
        err = errno;
    if (err) {
        cli_error("%s: cannot write '%s': %s", cmd, path, strerror(err));
        remove(*tmp);
    }
    free(*tmp);
    *tmp = NULL;
    return err ? -1 : 0;
}

double cli_now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void cli_error(const char *fmt, ...)
{
    va_list ap;
    fputs("wrinkle: ", stderr);
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fputc('\n', stderr);
}

int cli_lib_error(const char *what, wr_status s)
{
    const char *d = wr_last_error();
    if (d && *d)
        cli_error("%s: %s: %s", what, wr_strerror(s), d);
    else
        cli_error("%s: %s", what, wr_strerror(s));
    return s == WR_EINVAL ? CLI_EXIT_USAGE : CLI_EXIT_FAIL;
}

static int parse_double(const char *opt, const char *s, double *out,
                        int allow_inf)
{
    char *end;
    if (!s || !*s) {
        cli_error("%s: missing number", opt);
        return -1;
    }
    errno = 0;
    double x = strtod(s, &end);
    if (end == s || *end != '\0') {
        cli_error("%s: '%s' is not a number", opt, s);
        return -1;
    }
    if (isnan(x) || (isinf(x) && !allow_inf) || (isinf(x) && x < 0)) {
        cli_error("%s: '%s' is not a finite number", opt, s);
        return -1;
    }
    if (errno == ERANGE && !isinf(x) && x != 0) {
        cli_error("%s: '%s' is out of range", opt, s);
        return -1;
    }
    if (errno == ERANGE && isinf(x) && !(strcasecmp(s, "inf") == 0 ||
                                         strcasecmp(s, "infinity") == 0 ||
                                         strcasecmp(s, "+inf") == 0)) {
        cli_error("%s: '%s' overflows", opt, s);
        return -1;
    }
    *out = x;
    return 0;
}

int cli_parse_double(const char *opt, const char *s, double *out)
{
    return parse_double(opt, s, out, 0);
}

int cli_parse_double_inf(const char *opt, const char *s, double *out)
{
    return parse_double(opt, s, out, 1);
}

int cli_parse_long(const char *opt, const char *s, long min, long max,
                   long *out)
{
    char *end;
    if (!s || !*s) {
        cli_error("%s: missing integer", opt);
        return -1;
    }
    errno = 0;
    long v = strtol(s, &end, 10);
    if (end == s || *end != '\0') {
        cli_error("%s: '%s' is not an integer", opt, s);
        return -1;
    }
    if (errno == ERANGE || v < min || v > max) {
        cli_error("%s: %s is outside [%ld, %ld]", opt, s, min, max);
        return -1;
    }
    *out = v;
    return 0;
}

int cli_parse_list(const char *opt, const char *s, double **out, size_t *n)
{
    size_t cap = 1, k = 0;
    if (!s || !*s) {
        cli_error("%s: empty list", opt);
        return -1;
    }
    for (const char *c = s; *c; c++)
        if (*c == ',')
            cap++;
    double *v = malloc(cap * sizeof *v);
    char *copy = strdup(s);
    if (!v || !copy) {
        free(v);
        free(copy);
        cli_error("%s: out of memory", opt);
        return -1;
    }
    char *save = copy;
    for (;;) {
        char *comma = strchr(save, ',');
        if (comma)
            *comma = '\0';
        if (parse_double(opt, save, &v[k], 0) != 0) {
            free(v);
            free(copy);
            return -1;
        }
        k++;
        if (!comma)
            break;
        save = comma + 1;
    }
    free(copy);
    *out = v;
    *n = k;
    return 0;
}

int cli_parse_pair(const char *opt, const char *s, const char *what,
                   double *a, double *b)
{
    double *v = NULL;
    size_t n = 0;
    if (cli_parse_list(opt, s, &v, &n))
        return -1;
    int ok = n == 2;
    if (ok) {
        *a = v[0];
        *b = v[1];
    } else {
        cli_error("%s: expected %s, got %zu numbers", opt, what, n);
    }
    free(v);
    return ok ? 0 : -1;
}

int cli_parse_name(const char *opt, wr_status s)
{
    if (s == WR_OK)
        return 0;
    cli_error("%s: %s", opt, wr_last_error());
    return -1;
}

void json_number(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, "%.17g", x);
    else
        fputs("null", f);
}

void json_string(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

void json_params(FILE *f, const wr_params *p)
{
    fputs("\"tau\": ", f);
    json_number(f, p->tau);
    fputs(", \"Bo\": ", f);
    json_number(f, p->bo);
    fputs(", \"eps\": ", f);
    json_number(f, p->eps);
    fputs(", \"stretch\": ", f);
    json_number(f, p->stretch);
}

void cli_warnings(const char *cmd, const wr_warnings *w)
{
    for (size_t k = 0; k < w->count; k++)
        cli_error("%s: warning: %s", cmd, w->message[k]);
}

void json_warnings(FILE *f, const wr_warnings *w)
{
    fputs(", \"warnings\": [", f);
    for (size_t k = 0; k < w->count; k++) {
        if (k)
            fputs(", ", f);
        json_string(f, w->message[k]);
    }
    fputc(']', f);
}

static const char *const sheet_keys[6] = {"tau", "Bo", "eps", "stretch",
                                          "r_out", "nu"};

void cli_sheet_write_numbers(FILE *f, const char *const *k, const double *v,
                             int n)
{
    for (int i = 0; i < n; i++) {
        fprintf(f, "%s\"%s\": ", i ? ", " : "", k[i]);
        if (isinf(v[i]))
            fputs("\"inf\"", f);
        else
            fprintf(f, "%.17g", v[i]);
    }
}

int cli_sheet_text(const char *dir, char *path, size_t psize, char *buf,
                   size_t size)
{
    snprintf(path, psize, "%s/sheet.json", dir);
    FILE *f = fopen(path, "r");
    if (!f)
        return 0;
    size_t n = fread(buf, 1, size - 1, f);
    fclose(f);
    buf[n] = '\0';
    return 1;
}

int cli_sheet_read_numbers(const char *path, const char *text,
                           const char *prefix, const char *const *k, int n,
                           double *v)
{
    for (int i = 0; i < n; i++) {
        char key[64];
        snprintf(key, sizeof key, "\"%s\": ", k[i]);
        const char *q = strstr(text, key);
        char *end = NULL;
        if (q && !strncmp(q + strlen(key), "\"inf\"", 5)) {
            v[i] = INFINITY;
            continue;
        }
        v[i] = q ? strtod(q + strlen(key), &end) : NAN;
        if (!q || end == q + strlen(key)) {
            cli_error("'%s' is malformed (no number for %s%s)", path, prefix,
                      k[i]);
            return -1;
        }
    }
    return 0;
}

int cli_write_sheet_json_extra(const char *dir, const wr_params *p,
                               void (*extra)(FILE *f, const void *ctx),
                               const void *ctx)
{
    char path[4096], tmp[4200];
    snprintf(path, sizeof path, "%s/sheet.json", dir);
    snprintf(tmp, sizeof tmp, "%s.tmp%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f) {
        cli_error("cannot write '%s': %s", path, strerror(errno));
        return -1;
    }
    const double v[6] = {p->tau, p->bo, p->eps, p->stretch, p->r_out, p->nu};
    fputc('{', f);
    cli_sheet_write_numbers(f, sheet_keys, v, 6);
    if (extra)
        extra(f, ctx);
    fputs("}\n", f);
    if (fclose(f) != 0 || rename(tmp, path) != 0) {
        cli_error("cannot write '%s': %s", path, strerror(errno));
        remove(tmp);
        return -1;
    }
    return 0;
}

int cli_write_sheet_json(const char *dir, const wr_params *p)
{
    return cli_write_sheet_json_extra(dir, p, NULL, NULL);
}

int cli_read_sheet_json(const char *dir, wr_params *p)
{
    char path[4096], buf[1024];
    double v[6];
    if (!cli_sheet_text(dir, path, sizeof path, buf, sizeof buf))
        return 0;
    if (cli_sheet_read_numbers(path, buf, "", sheet_keys, 6, v))
        return -1;
    wr_params_default(p);
    p->tau = v[0];
    p->bo = v[1];
    p->eps = v[2];
    p->stretch = v[3];
    p->r_out = v[4];
    p->nu = v[5];
    wr_status s = wr_params_validate(p);
    if (s) {
        cli_lib_error(path, s);
        return -1;
    }
    return 1;
}
