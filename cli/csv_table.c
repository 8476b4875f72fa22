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

int cli_csv_read(const char *path, const char *opt, cli_csv *t)
{
    memset(t, 0, sizeof *t);
    FILE *fp = fopen(path, "r");
    if (!fp) {
        fprintf(stderr, "fss: %s %s: cannot open: %s\n", opt, path, strerror(errno));
        return 2;
    }
    char line[8192];
    int lineno = 0, cap = 0;
    while (fgets(line, sizeof line, fp)) {
        lineno++;
        line[strcspn(line, "\r\n")] = 0;
        char *p = trim(line);
        if (!*p || *p == '#') continue;
        char *save = NULL;
        if (!t->ncols) { /* header */
            for (char *tok = strtok_r(p, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
                if (t->ncols == CSV_MAX_COLS) {
                    fprintf(stderr, "fss: %s %s: line %d: more than %d columns\n", opt, path, lineno, CSV_MAX_COLS);
                    goto fail;
                }
                t->names[t->ncols++] = strdup(trim(tok));
            }
            continue;
        }
        if (t->nrows == cap) {
            cap = cap ? 2 * cap : 1024;
            double *d = realloc(t->data, (size_t)cap * (size_t)t->ncols * sizeof *d);
            int *l = realloc(t->line, (size_t)cap * sizeof *l);
            if (d) t->data = d;
            if (l) t->line = l;
            if (!d || !l) {
                fprintf(stderr, "fss: out of memory\n");
                goto fail;
            }
        }
        int c = 0;
        for (char *tok = strtok_r(p, ",", &save); tok; tok = strtok_r(NULL, ",", &save), c++) {
            char *end, *v = trim(tok);
            if (c >= t->ncols) break;
            errno = 0;
            double x = strtod(v, &end);
            if (end == v || *end || errno || !isfinite(x)) {
                fprintf(stderr, "fss: %s %s: line %d, column %d (%s): '%s' is not a finite number\n", opt, path, lineno,
                        c + 1, t->names[c], v);
                goto fail;
            }
            t->data[(long)t->nrows * t->ncols + c] = x;
        }
        if (c != t->ncols) {
            fprintf(stderr, "fss: %s %s: line %d: %d values, the header names %d columns\n", opt, path, lineno, c, t->ncols);
            goto fail;
        }
        t->line[t->nrows++] = lineno;
    }
    fclose(fp);
    if (!t->ncols || !t->nrows) {
        fprintf(stderr, "fss: %s %s: %s\n", opt, path, t->ncols ? "no data rows" : "no header row");
        cli_csv_free(t);
        return 2;
    }
    return 0;
fail:
    fclose(fp);
    cli_csv_free(t);
    return 2;
}

int cli_csv_col(const cli_csv *t, const char *name)
{
    for (int i = 0; i < t->ncols; i++)
        if (!strcmp(t->names[i], name)) return i;
    return -1;
}

void cli_csv_free(cli_csv *t)
{
    for (int i = 0; i < t->ncols; i++) free(t->names[i]);
    free(t->data);
    free(t->line);
    memset(t, 0, sizeof *t);
}
