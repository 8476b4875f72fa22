/* Shared command-line machinery (see cli.h). */
#include "cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli_sim_opts.h"
#include "fss_version.h"
#include "io/outputs_json.h"

static void print_help(const char *cmd, const char *summary, const cli_opt *opts)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    printf("usage: fss %s [options]\n\n%s\n\noptions:\n", cmd, summary);
    for (const cli_opt *o = opts; o && o->name; o++) {
        char left[64], dflt[200] = "";
        if (o->kind == OPT_FLAG)
            snprintf(left, sizeof left, "%s", o->name);
        else
            snprintf(left, sizeof left, "%s %s", o->name, o->argname ? o->argname : "X");
        if (o->kind == OPT_MODEL) {
            char val[80];
            if (fss_model_def_get_text(&d, o->model_path, val, sizeof val) == 0)
                snprintf(dflt, sizeof dflt, " [model %s; paper default %s]", o->model_path, val);
        }
        printf("  %-24s %s%s\n", left, o->help, dflt);
    }
    printf("  %-24s %s\n", "--preset NAME", "model preset: paper|physical [paper, or the model file's \"preset\"]");
    printf("  %-24s %s\n", "--model FILE", "JSON model file overriding any subset of the preset (docs/model-file.md)");
    printf("  %-24s %s\n", "--set PATH=VALUE", "set any model field, e.g. --set wind.v10_mps=8 (repeatable)");
    printf("  %-24s %s\n", "--help", "show this help");
    printf("\nPrecedence: command-line options > model file > preset. Units are SI unless a name says otherwise.\n");
}

static int add_override(cli_model_opts *mo, const char *option, const char *path, const char *value)
{
    if (mo->n >= CLI_MAX_OVERRIDES) {
        fprintf(stderr, "fss: too many model options (at most %d)\n", CLI_MAX_OVERRIDES);
        return 2;
    }
    mo->option[mo->n] = option;
    mo->path[mo->n] = path;
    mo->value[mo->n] = value;
    mo->n++;
    return 0;
}

int cli_parse(const char *cmd, const char *summary, const cli_opt *opts, int argc, char **argv, cli_model_opts *mo)
{
    static char setbuf[CLI_MAX_OVERRIDES][256];
    int nset = 0;
    memset(mo, 0, sizeof *mo);
    for (int i = 1; i < argc; i++) {
        char name[128];
        const char *arg = argv[i], *val = NULL;
        const char *eq = strchr(arg, '=');
        if (strncmp(arg, "--", 2) != 0) {
            fprintf(stderr, "fss %s: unexpected argument '%s' (options start with --; see fss %s --help)\n", cmd, arg, cmd);
            return 2;
        }
        if (eq) {
            snprintf(name, sizeof name, "%.*s", (int)(eq - arg), arg);
            val = eq + 1;
        } else {
            snprintf(name, sizeof name, "%s", arg);
        }
        if (strcmp(name, "--help") == 0 || strcmp(name, "-h") == 0) {
            print_help(cmd, summary, opts);
            return 1;
        }
        const cli_opt *o = NULL;
        for (const cli_opt *p = opts; p && p->name; p++)
            if (strcmp(p->name, name) == 0) o = p;
        int builtin = !strcmp(name, "--preset") || !strcmp(name, "--model") || !strcmp(name, "--set");
        if (!o && !builtin) {
            fprintf(stderr, "fss %s: unknown option '%s' (see fss %s --help)\n", cmd, name, cmd);
            return 2;
        }
        int needs_arg = builtin || o->kind != OPT_FLAG;
        if (needs_arg && !val) {
            if (i + 1 >= argc) {
                fprintf(stderr, "fss %s: option %s needs a value\n", cmd, name);
                return 2;
            }
            val = argv[++i];
        }
        if (!needs_arg && val) {
            fprintf(stderr, "fss %s: option %s takes no value\n", cmd, name);
            return 2;
        }
        if (!strcmp(name, "--preset")) {
            if (fss_preset_from_name(val) < 0) {
                fprintf(stderr, "fss %s: --preset '%s': must be paper|physical\n", cmd, val);
                return 2;
            }
            mo->preset = val;
            continue;
        }
        if (!strcmp(name, "--model")) {
            mo->model = val;
            continue;
        }
        if (!strcmp(name, "--set")) {
            const char *e = strchr(val, '=');
            if (!e || e == val || nset >= CLI_MAX_OVERRIDES) {
                fprintf(stderr, "fss %s: --set '%s': expected PATH=VALUE, e.g. --set wind.v10_mps=8\n", cmd, val);
                return 2;
            }
            snprintf(setbuf[nset], sizeof setbuf[nset], "%.*s", (int)(e - val), val);
            if (add_override(mo, "--set", setbuf[nset], e + 1)) return 2;
            nset++;
            continue;
        }
        switch (o->kind) {
        case OPT_FLAG: *(int *)o->target = 1; break;
        case OPT_STRING: *(const char **)o->target = val; break;
        case OPT_DOUBLE: {
            char *end;
            errno = 0;
            double x = strtod(val, &end);
            if (end == val || *end || errno || !isfinite(x)) {
                fprintf(stderr, "fss %s: %s '%s': expected a finite number%s%s\n", cmd, name, val,
                        o->argname ? " in " : "", o->argname ? o->argname : "");
                return 2;
            }
            *(double *)o->target = x;
            break;
        }
        case OPT_INT: {
            char *end;
            errno = 0;
            long x = strtol(val, &end, 10);
            if (end == val || *end || errno || x < -2147483647L || x > 2147483647L) {
                fprintf(stderr, "fss %s: %s '%s': expected an integer\n", cmd, name, val);
                return 2;
            }
            *(int *)o->target = (int)x;
            break;
        }
        case OPT_MODEL:
            if (add_override(mo, o->name, o->model_path, val)) return 2;
            break;
        }
    }
    return 0;
}

int cli_resolve_def(const cli_model_opts *mo, fss_model_def *def)
{
    char err[1024];
    int preset = FSS_PRESET_PAPER;
    if (mo->model) {
        int fp = fss_model_file_preset(mo->model, err, sizeof err);
        if (fp == -2) {
            fprintf(stderr, "fss: %s\n", err);
            return 2;
        }
        if (fp >= 0) preset = fp;
    }
    if (mo->preset) {
        int cli_preset = fss_preset_from_name(mo->preset);
        if (mo->model && cli_preset != preset && fss_model_file_preset(mo->model, NULL, 0) >= 0)
            fprintf(stderr, "fss: warning: --preset %s, but %s says \"preset\": \"%s\"; the file's values override "
                            "the %s preset wherever it sets them\n", mo->preset, mo->model, fss_preset_name(preset), mo->preset);
        preset = cli_preset;
    }
    *def = fss_default_model_def((fss_preset)preset);
    if (mo->model) {
        int st = fss_model_def_load_file(def, mo->model, err, sizeof err);
        if (st) {
            fprintf(stderr, "fss: %s\n", err);
            return 2;
        }
        def->preset = preset;
    }
    for (int i = 0; i < mo->n; i++) {
        int st = fss_model_def_set(def, mo->path[i], mo->value[i], err, sizeof err);
        if (st) {
            if (strcmp(mo->option[i], "--set") == 0)
                fprintf(stderr, "fss: --set %s=%s: %s\n", mo->path[i], mo->value[i], err);
            else
                fprintf(stderr, "fss: %s %s: %s\n", mo->option[i], mo->value[i], err);
            return 2;
        }
    }
    return 0;
}

int cli_resolve_model(const cli_model_opts *mo, fss_model *m)
{
    fss_model_def def;
    char err[1024];
    if (cli_resolve_def(mo, &def)) return 2;
    int st = fss_model_init(m, &def, err, sizeof err);
    if (st) {
        /* name the command-line options behind the fields the message mentions */
        char by[512] = "";
        size_t k = 0;
        for (int i = 0; i < mo->n; i++)
            if (strstr(err, mo->path[i]) && strcmp(mo->option[i], "--set") != 0 && k < sizeof by)
                k += (size_t)snprintf(by + k, sizeof by - k, "%s%s %s", k ? ", " : " (set by ", mo->option[i], mo->value[i]);
        if (k && k < sizeof by) snprintf(by + k, sizeof by - k, ")");
        fprintf(stderr, "fss: invalid model: %s%s\n", err, by);
        return 2;
    }
    return 0;
}

json_t *cli_provenance(const fss_model *m) { return fss_provenance_object(m); }

void cli_provenance_comment(FILE *fp, const fss_model *m)
{
    fprintf(fp, "# fss %s (git %s) preset=%s seed=%llu model_hash=%016llx\n", FSS_VERSION, FSS_GIT_REV,
            fss_preset_name(m->def.preset), (unsigned long long)m->def.sim.seed, (unsigned long long)m->hash);
}

void cli_print_json(json_t *v)
{
    char *s = json_dumps(v, FSS_JSON_PRINT_FLAGS);
    if (s) {
        fputs(s, stdout);
        fputc('\n', stdout);
        free(s);
    }
}

int cli_output_open(cli_output *o, const char *path)
{
    snprintf(o->path, sizeof o->path, "%s", path);
    snprintf(o->tmp, sizeof o->tmp, "%s.tmp.%ld", path, (long)getpid());
    o->fp = fopen(o->tmp, "w");
    if (!o->fp) {
        fprintf(stderr, "fss: cannot write %s: %s\n", path, strerror(errno));
        return 2;
    }
    return 0;
}

int cli_output_commit(cli_output *o)
{
    int bad = ferror(o->fp);
    if (fclose(o->fp)) bad = 1;
    o->fp = NULL;
    if (bad || rename(o->tmp, o->path)) {
        fprintf(stderr, "fss: cannot write %s: %s\n", o->path, strerror(errno));
        remove(o->tmp);
        return 2;
    }
    return 0;
}

void cli_output_abort(cli_output *o)
{
    if (o->fp) fclose(o->fp);
    o->fp = NULL;
    remove(o->tmp);
}

int cli_add_gain_overrides(cli_model_opts *mo, const char *gain, const char *gain_rot)
{
    const char *paths[3] = {gain ? "control.gain" : NULL, gain ? "control.gain_rot" : NULL,
                            gain_rot ? "control.gain_rot" : NULL};
    const char *vals[3] = {gain, gain, gain_rot};
    const char *names[3] = {"--gain", "--gain", "--gain-rot"};
    for (int i = 0; i < 3; i++) {
        if (!paths[i]) continue;
        if (add_override(mo, names[i], paths[i], vals[i])) return 2;
    }
    return 0;
}
