/* Shared command-line machinery: option tables, model resolution (preset ->
 * model file -> command-line options), provenance and atomic output files.
 * The CLI is the only code that prints to the user or exits. */
#ifndef FSS_CLI_H
#define FSS_CLI_H

#include <jansson.h>
#include <stdio.h>

#include "fss/fss.h"

typedef enum {
    OPT_FLAG,   /* no argument; target: int*, set to 1 */
    OPT_STRING, /* target: const char ** */
    OPT_DOUBLE, /* target: double *, finite */
    OPT_INT,    /* target: int * */
    OPT_MODEL   /* sets the model field model_path (validated by the field table) */
} opt_kind;

typedef struct {
    const char *name;       /* "--v10" */
    opt_kind kind;
    void *target;
    const char *model_path; /* OPT_MODEL: dotted field path, e.g. "wind.v10_mps" */
    const char *argname;    /* shown in help, e.g. "M/S" */
    const char *help;       /* one line; units and defaults (model defaults are added automatically) */
} cli_opt;

enum { CLI_MAX_OVERRIDES = 128 };

typedef struct {
    const char *preset;    /* --preset NAME, NULL if not given */
    const char *model;     /* --model FILE, NULL if not given */
    int n;                 /* model overrides, in command-line order */
    const char *path[CLI_MAX_OVERRIDES];
    const char *value[CLI_MAX_OVERRIDES];
    const char *option[CLI_MAX_OVERRIDES]; /* the option that gave it: "--v10", "--set" (named in errors) */
} cli_model_opts;

/* Parse argv (argv[0] = subcommand name). Every command also takes --preset,
 * --model, --set PATH=VALUE and --help. Returns 0 to go on, 1 when help was
 * printed (exit 0), 2 on a usage error (message printed; exit 2). */
int cli_parse(const char *cmd, const char *summary, const cli_opt *opts, int argc, char **argv, cli_model_opts *mo);

/* Build the model: preset (default paper, or the model file's "preset") -> model
 * file -> overrides. Prints the error and returns non-zero on bad input. */
int cli_resolve_def(const cli_model_opts *mo, fss_model_def *def);
int cli_resolve_model(const cli_model_opts *mo, fss_model *m);

/* Provenance of an output: {"fss_version", "git_revision", "preset", "seed", "model_hash"}. */
json_t *cli_provenance(const fss_model *m);
/* The same as one CSV comment line "# fss ... \n". */
void cli_provenance_comment(FILE *fp, const fss_model *m);
/* Print a JSON value to stdout (indented, full precision) and a newline. */
void cli_print_json(json_t *v);

/* Atomic output: write to "<path>.tmp.<pid>", rename on cli_output_commit(). */
typedef struct {
    FILE *fp;
    char path[1024];
    char tmp[1100];
} cli_output;
int cli_output_open(cli_output *o, const char *path);
int cli_output_commit(cli_output *o); /* closes and renames; returns non-zero on failure */
void cli_output_abort(cli_output *o); /* closes and removes the temporary file */

/* Subcommands */
int cmd_params(int argc, char **argv);
int cmd_wind(int argc, char **argv);
int cmd_spectrum(int argc, char **argv);
int cmd_modes(int argc, char **argv);
int cmd_step(int argc, char **argv);
int cmd_id(int argc, char **argv);
int cmd_simulate(int argc, char **argv);
int cmd_sweep(int argc, char **argv);
int cmd_linearize(int argc, char **argv);
int cmd_stability(int argc, char **argv);
int cmd_report(int argc, char **argv);
int cmd_cables(int argc, char **argv);
int cmd_map(int argc, char **argv);

#endif
