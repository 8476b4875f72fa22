/* A small CSV reader for input files (--wind, --ab, --trajectory): a header row of column
 * names, then rows of finite numbers; lines starting with '#' are comments. */
#ifndef FSS_CLI_CSV_TABLE_H
#define FSS_CLI_CSV_TABLE_H

enum { CSV_MAX_COLS = 64 };

typedef struct {
    int ncols, nrows;
    char *names[CSV_MAX_COLS];
    double *data;   /* nrows x ncols, row-major */
    int *line;      /* file line of each row (for messages) */
} cli_csv;

/* Read path; opt names the option for messages ("--wind"). Prints the error and returns
 * non-zero on bad input (unreadable, no header, a non-finite value, a short row). */
int cli_csv_read(const char *path, const char *opt, cli_csv *t);
/* Index of a column, or -1. */
int cli_csv_col(const cli_csv *t, const char *name);
static inline double cli_csv_at(const cli_csv *t, int row, int col) { return t->data[(long)row * t->ncols + col]; }
void cli_csv_free(cli_csv *t);

#endif
