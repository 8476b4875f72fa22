/* CSV input tables (see csv_table.h). */
#include "csv_table.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t') s++;
    char *e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t')) *--e = 0;
    return s;
}

int cli_csv_split(char *p, char **f, int max)
{
    int n = 0;
    for (;;) {
        char *q = strchr(p, ',');
        if (q) *q = 0;
        if (n == max) return -1;
        f[n++] = trim(p);
        if (!q) return n;
        p = q + 1;
    }
}

int cli_csv_next_line(FILE *fp, char **line, size_t *cap, int *lineno, const char *path, const char *opt, char **text)
{
    ssize_t len;
    while ((len = getline(line, cap, fp)) >= 0) {
        ++*lineno;
        if (len > CSV_MAX_LINE) {
            fprintf(stderr, "fss: %s %s: line %d: %zd bytes, longer than the %d accepted\n", opt, path, *lineno, len, CSV_MAX_LINE);
            return -1;
        }
        if (memchr(*line, 0, (size_t)len)) {
            fprintf(stderr, "fss: %s %s: line %d: a NUL byte (not a text file)\n", opt, path, *lineno);
            return -1;
        }
        (*line)[strcspn(*line, "\r\n")] = 0;
        char *p = trim(*line);
        if (!*p || *p == '#') continue;
        *text = p;
        return 1;
    }
    if (ferror(fp)) {
        fprintf(stderr, "fss: %s %s: read error: %s\n", opt, path, strerror(errno));
        return -1;
    }
    return 0;
}

int cli_csv_header(char **fld, int nf, const char *path, const char *opt, int lineno)
{
    for (int c = 0; c < nf; c++) {
        if (!fld[c][0]) {
            fprintf(stderr, "fss: %s %s: line %d: column %d of the header has no name\n", opt, path, lineno, c + 1);
            return -1;
        }
        for (int k = 0; k < c; k++)
            if (!strcmp(fld[k], fld[c])) {
                fprintf(stderr, "fss: %s %s: line %d: duplicate column '%s' (columns %d and %d)\n", opt, path, lineno, fld[c],
                        k + 1, c + 1);
                return -1;
            }
    }
    return 0;
}

int cli_csv_number(const char *v, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(v, &end);
    return !(end == v || *end || (errno == ERANGE && fabs(*x) > 1) || !isfinite(*x));
}

int cli_csv_read_fp(FILE *fp, const char *path, const char *opt, cli_csv *t)
{
    memset(t, 0, sizeof *t);
    char *line = NULL, *fld[CSV_MAX_COLS], *p;
    size_t linecap = 0;
    int lineno = 0, cap = 0, got;
    while ((got = cli_csv_next_line(fp, &line, &linecap, &lineno, path, opt, &p)) > 0) {
        int nf = cli_csv_split(p, fld, CSV_MAX_COLS);
        if (nf < 0) {
            fprintf(stderr, "fss: %s %s: line %d: more than %d columns\n", opt, path, lineno, CSV_MAX_COLS);
            goto fail;
        }
        if (!t->ncols) { /* header */
            if (cli_csv_header(fld, nf, path, opt, lineno)) goto fail;
            for (int c = 0; c < nf; c++) {
                if (!(t->names[c] = strdup(fld[c]))) {
                    fprintf(stderr, "fss: out of memory\n");
                    goto fail;
                }
                t->ncols = c + 1;
            }
            continue;
        }
        if (nf != t->ncols) {
            fprintf(stderr, "fss: %s %s: line %d: %d values, the header names %d columns\n", opt, path, lineno, nf, t->ncols);
            goto fail;
        }
        if (t->nrows == CSV_MAX_ROWS) {
            fprintf(stderr, "fss: %s %s: line %d: more than %d data rows\n", opt, path, lineno, CSV_MAX_ROWS);
            goto fail;
        }
        if (t->nrows == cap) {
            cap = cap ? 2 * cap : 1024;
            if (cap > CSV_MAX_ROWS) cap = CSV_MAX_ROWS;
            double *d = realloc(t->data, (size_t)cap * (size_t)t->ncols * sizeof *d);
            if (d) t->data = d;
            int *l = d ? realloc(t->line, (size_t)cap * sizeof *l) : NULL;
            if (l) t->line = l;
            if (!d || !l) {
                fprintf(stderr, "fss: out of memory\n");
                goto fail;
            }
        }
        for (int c = 0; c < nf; c++)
            if (!cli_csv_number(fld[c], &t->data[(long)t->nrows * t->ncols + c])) {
                fprintf(stderr, "fss: %s %s: line %d, column %d (%s): '%.40s' is not a finite number\n", opt, path, lineno,
                        c + 1, t->names[c], fld[c]);
                goto fail;
            }
        t->line[t->nrows++] = lineno;
    }
    if (got < 0) goto fail;
    free(line);
    if (!t->ncols || !t->nrows) {
        fprintf(stderr, "fss: %s %s: %s\n", opt, path, t->ncols ? "no data rows" : "no header row");
        cli_csv_free(t);
        return 2;
    }
    return 0;
fail:
    free(line);
    cli_csv_free(t);
    return 2;
}

int cli_csv_read(const char *path, const char *opt, cli_csv *t)
{
    memset(t, 0, sizeof *t);
    FILE *fp = fopen(path, "r");
    if (!fp) {
        fprintf(stderr, "fss: %s %s: cannot open: %s\n", opt, path, strerror(errno));
        return 2;
    }
    int st = cli_csv_read_fp(fp, path, opt, t);
    fclose(fp);
    return st;
}

int cli_csv_col(const cli_csv *t, const char *name)
{
    for (int i = 0; i < t->ncols; i++)
        if (!strcmp(t->names[i], name)) return i;
    return -1;
}

int cli_csv_check_columns(const cli_csv *t, const char *path, const char *opt, const char *const *known)
{
    for (int i = 0; i < t->ncols; i++) {
        int found = 0;
        for (int k = 0; known[k]; k++)
            if (!strcmp(t->names[i], known[k])) found = 1;
        if (!found) {
            char list[1024] = "";
            size_t n = 0;
            for (int k = 0; known[k] && n < sizeof list; k++)
                n += (size_t)snprintf(list + n, sizeof list - n, "%s%s", k ? ", " : "", known[k]);
            fprintf(stderr, "fss: %s %s: unknown column '%s' (accepted: %s)\n", opt, path, t->names[i], list);
            return 2;
        }
    }
    return 0;
}

void cli_csv_free(cli_csv *t)
{
    for (int i = 0; i < t->ncols; i++) free(t->names[i]);
    free(t->data);
    free(t->line);
    memset(t, 0, sizeof *t);
}
