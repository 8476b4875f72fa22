/* Shared command-line machinery (see cli.h). */
#include "cli.h"

#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli_sim_opts.h"
#include "fss_version.h"
#include "model/model_fields.h"
#include "text/number_text.h"
#include "io/output_file.h"
#include "io/outputs_json.h"

const char *cli_choices(const char *path, const char *skip, char *buf, size_t n)
{
    const model_field *f = model_field_find(path);
    size_t k = 0;
    if (n) buf[0] = 0;
    if (!f || f->type != FT_ENUM) return buf;
    for (int i = 0; f->names[i]; i++) {
        if (!strcmp(path, "control.kind") && !strcmp(f->names[i], "user")) continue; /* the C API's */
        if (skip && !strcmp(f->names[i], skip)) continue;
        k += (size_t)snprintf(buf + (k < n ? k : n), k < n ? n - k : 0, "%s%s", k ? "|" : "", f->names[i]);
    }
    return buf;
}

int cli_check_choice(const char *cmd, const char *option, const char *path, const char *name)
{
    char list[256];
    cli_choices(path, NULL, list, sizeof list);
    size_t n = strlen(name);
    for (const char *p = list; *p;) {
        const char *e = strchr(p, '|');
        size_t len = e ? (size_t)(e - p) : strlen(p);
        if (len == n && !strncmp(p, name, n)) return 1;
        p += len + (e != NULL);
    }
    fprintf(stderr, "fss %s: %s '%s': must be one of %s (the model field %s)%s\n", cmd, option, name, list, path,
            !strcmp(path, "control.kind") && !strcmp(name, "user")
                ? " (user: a controller of your own is given through the C API, fss_sim_create; examples/user_controller.c)"
                : "");
    return 0;
}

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
        char choices[256] = "";
        if (o->kind == OPT_MODEL) {
            char val[80];
            if (fss_model_def_get_text(&d, o->model_path, val, sizeof val) == 0)
                snprintf(dflt, sizeof dflt, " [model %s; paper default %s]", o->model_path, val);
            cli_choices(o->model_path, NULL, choices, sizeof choices);
        }
        printf("  %-24s %s%s%s%s\n", left, o->help, choices[0] ? ": " : "", choices, dflt);
    }
    printf("  %-24s %s\n", "--preset NAME", "model preset: paper|physical|fast [paper, or the model file's \"preset\"]");
    printf("  %-24s %s\n", "--model FILE", "JSON model file overriding any subset of the preset (docs/model-file.md)");
    printf("  %-24s %s\n", "--set PATH=VALUE", "set any model field, e.g. --set wind.v10_mps=8 (repeatable)");
    printf("  %-24s %s\n", "--help", "show this help");
    printf("\nPrecedence: command-line options > model file > preset. Units are SI unless a name says otherwise.\n");
}

/* "did you mean": the nearest option of the command (a unique one that starts with the name, else at most
 * 3 edits away), else the model field the name spells (--cable-model -> --set cable.model=...). */
static void suggest_option(const char *cmd, const char *name, const cli_opt *opts)
{
    static const char *const builtin[] = {"--preset", "--model", "--set", "--help"};
    const char *best = NULL;
    int bestd = 4, prefix = 0;
    size_t n = strlen(name);
    for (int k = 0; k < 2; k++)
        for (int i = 0; k ? i < 4 : opts && opts[i].name != NULL; i++) {
            const char *o = k ? builtin[i] : opts[i].name;
            if (n > 3 && strncmp(o, name, n) == 0) { /* an abbreviation */
                best = prefix++ ? NULL : o;
                bestd = -1;
                continue;
            }
            if (bestd < 0) continue;
            int d = model_edit_distance(name, o);
            if (d < bestd) bestd = d, best = o;
        }
    if (best) {
        fprintf(stderr, "fss %s: unknown option '%s': did you mean %s? (see fss %s --help)\n", cmd, name, best, cmd);
        return;
    }
    char field[128];
    snprintf(field, sizeof field, "%s", name + (strncmp(name, "--", 2) ? 0 : 2));
    char *dash = strchr(field, '-');
    if (dash) *dash = '.';
    for (char *p = field; *p; p++)
        if (*p == '-') *p = '_';
    if (model_field_find(field)) {
        fprintf(stderr, "fss %s: unknown option '%s': the model field %s is set with --set %s=VALUE (see fss %s --help)\n",
                cmd, name, field, field, cmd);
        return;
    }
    fprintf(stderr, "fss %s: unknown option '%s' (see fss %s --help)\n", cmd, name, cmd);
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
    static char setbuf[CLI_MAX_OVERRIDES][256], dsetbuf[CLI_MAX_OVERRIDES][256];
    int nset = 0;
    memset(mo, 0, sizeof *mo);
    for (int i = 1; i < argc; i++) {
        char name[128];
        const char *arg = argv[i], *val = NULL;
        const char *eq = strchr(arg, '=');
        if (strcmp(arg, "-h") == 0) {
            print_help(cmd, summary, opts);
            return 1;
        }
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
            suggest_option(cmd, name, opts);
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
                fprintf(stderr, "fss %s: --preset '%s': must be paper|physical|fast\n", cmd, val);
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
            double x;
            int st = fss_number_parse_str(val, &x); /* the parser of --set, model files and CSV inputs */
            if (st) {
                fprintf(stderr, "fss %s: %s '%s': expected a finite number%s%s: %s\n", cmd, name, val,
                        o->argname ? " in " : "", o->argname ? o->argname : "", fss_number_error(st));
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
        case OPT_DESIGN_MODEL: mo->design_model = val; break;
        case OPT_DESIGN_SET: {
            const char *e = strchr(val, '=');
            if (!e || e == val || mo->design_n >= CLI_MAX_OVERRIDES) {
                fprintf(stderr, "fss %s: --design-set '%s': expected PATH=VALUE, e.g. --design-set sas.servo_bandwidth_hz=5\n",
                        cmd, val);
                return 2;
            }
            snprintf(dsetbuf[mo->design_n], sizeof dsetbuf[mo->design_n], "%.*s", (int)(e - val), val);
            mo->design_path[mo->design_n] = dsetbuf[mo->design_n];
            mo->design_value[mo->design_n++] = e + 1;
            break;
        }
        case OPT_MODEL: {
            char choices[8];
            if (cli_choices(o->model_path, NULL, choices, sizeof choices)[0] && !cli_check_choice(cmd, name, o->model_path, val))
                return 2;
            if (add_override(mo, o->name, o->model_path, val)) return 2;
            break;
        }
        }
    }
    return 0;
}

int cli_resolve_def(const cli_model_opts *mo, fss_model_def *def)
{
    char err[1024];
    int preset = FSS_PRESET_PAPER, file_preset = -1;
    char *text = NULL; /* the model file, read once (so --model <(...) works) */
    if (mo->model) {
        if (!(text = fss_model_file_read(mo->model, err, sizeof err, NULL))) {
            fprintf(stderr, "fss: --model %s\n", err);
            return 2;
        }
        file_preset = fss_model_string_preset(text, err, sizeof err);
        if (file_preset == -2) {
            fprintf(stderr, "fss: --model %s: %s\n", mo->model, err);
            free(text);
            return 2;
        }
        if (file_preset >= 0) preset = file_preset;
    }
    if (mo->preset) {
        int cli_preset = fss_preset_from_name(mo->preset);
        if (file_preset >= 0 && cli_preset != file_preset)
            fprintf(stderr, "fss: warning: --preset %s, but %s says \"preset\": \"%s\"; the file's values override "
                            "the %s preset wherever it sets them\n", mo->preset, mo->model, fss_preset_name(file_preset), mo->preset);
        preset = cli_preset;
    }
    *def = fss_default_model_def((fss_preset)preset);
    if (text) {
        int st = fss_model_def_load_string(def, text, err, sizeof err);
        free(text);
        if (st) {
            fprintf(stderr, "fss: --model %s: %s\n", mo->model, err);
            return 2;
        }
        def->preset = preset;
    }
    for (int i = 0; i < mo->n; i++) {
        const char *renamed = fss_model_field_renamed(mo->path[i]);
        if (renamed)
            fprintf(stderr, "fss: note: the model field %s is now called %s (the old name is deprecated)\n", mo->path[i], renamed);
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

int cli_design_given(const cli_model_opts *mo) { return mo->design_model != NULL || mo->design_n > 0; }

/* A model-based controller designed on lumped cables is designed on them condensed: say so (the cable modes are not in
 * its model; docs/lqg.md, "Design model"). */
static void note_condensed_design(const fss_model *design)
{
    int k = design->def.control.kind;
    if ((k != FSS_CONTROL_LQG && k != FSS_CONTROL_ROBUST) || design->def.cable.model != FSS_CABLE_LUMPED) return;
    int nm = fss_lqg_weights(&design->def)->design_cable_modes;
    if (nm > 0)
        fprintf(stderr, "fss: note: control.kind=%s is designed on the design model's lumped cables condensed with %d of "
                        "their modes kept (design_cable_modes; the other modes' statics and mass; docs/lqg.md, \"Design "
                        "model\")\n", fss_control_name(k), nm);
    else
        fprintf(stderr, "fss: note: control.kind=%s is designed on the design model's lumped cables condensed (their "
                        "statics and mass, no cable modes: design_cable_modes 0; docs/lqg.md, \"Design model\")\n",
                fss_control_name(k));
}

static int resolve_design(const cli_model_opts *mo, const fss_model *truth, fss_model **design)
{
    *design = (fss_model *)truth;
    if (!cli_design_given(mo)) return 0;
    cli_model_opts d = *mo;
    if (mo->design_model) d.model = mo->design_model;
    for (int i = 0; i < mo->design_n; i++) {
        if (d.n >= CLI_MAX_OVERRIDES) {
            fprintf(stderr, "fss: too many model options (at most %d with the --design-set ones)\n", CLI_MAX_OVERRIDES);
            return 2;
        }
        d.option[d.n] = "--design-set";
        d.path[d.n] = mo->design_path[i];
        d.value[d.n++] = mo->design_value[i];
    }
    fss_model_def def;
    char err[1024];
    if (cli_resolve_def(&d, &def)) {
        fprintf(stderr, "fss: (in the design model: %s%s%s)\n", mo->design_model ? "--design-model " : "",
                mo->design_model ? mo->design_model : "", mo->design_n ? (mo->design_model ? " and --design-set" : "--design-set") : "");
        return 2;
    }
    fss_model *m = malloc(sizeof *m);
    if (!m) {
        fprintf(stderr, "fss: out of memory\n");
        return 2;
    }
    int st = fss_model_init(m, &def, err, sizeof err);
    if (st) {
        fprintf(stderr, "fss: invalid design model (%s%s%s): %s\n", mo->design_model ? "--design-model " : "--design-set",
                mo->design_model ? mo->design_model : "", mo->design_model && mo->design_n ? " and --design-set" : "", err);
        free(m);
        return 2;
    }
    if (m->hash == truth->hash) { /* the same model: the truth itself (the same bits as without the options) */
        free(m);
        return 0;
    }
    *design = m;
    return 0;
}

int cli_resolve_design(const cli_model_opts *mo, const fss_model *truth, fss_model **design)
{
    int rc = resolve_design(mo, truth, design);
    if (!rc) note_condensed_design(*design);
    return rc;
}

int cli_resolve_models(const char *cmd, cli_model_opts *mo, const char *gain, const char *gain_rot, fss_model **truth,
                       fss_model **design)
{
    *truth = *design = NULL;
    if (cli_add_gain_overrides(mo, gain, gain_rot)) return 2;
    fss_model *m = malloc(sizeof *m);
    if (!m || cli_resolve_model(mo, m) || cli_check_gain_use(cmd, mo, m) || cli_resolve_design(mo, m, design)) {
        if (!m) fprintf(stderr, "fss %s: out of memory\n", cmd);
        free(m);
        *design = NULL;
        return 2;
    }
    *truth = m;
    return 0;
}

void cli_design_free(fss_model *design, const fss_model *truth)
{
    if (design != truth) free(design);
}

void cli_add_design_hash(json_t *doc, const fss_model *design)
{
    json_t *p = json_object_get(doc, "provenance");
    if (!json_is_object(p)) return;
    char hash[32];
    snprintf(hash, sizeof hash, "%016llx", (unsigned long long)design->hash);
    json_object_set_new(p, "design_model_hash", json_string(hash));
}

void cli_add_design_controller(json_t *doc, const fss_model *design)
{
    cli_add_design_hash(doc, design);
    json_object_set_new(doc, "control", json_string(fss_control_name(design->def.control.kind)));
    json_object_set_new(doc, "gain", json_real(design->def.control.gain));
    json_object_set_new(doc, "gain_rot", json_real(design->def.control.gain_rot));
}

json_t *cli_provenance(const fss_model *m) { return fss_provenance_object(m); }

void cli_provenance_comment(FILE *fp, const fss_model *m)
{
    fprintf(fp, "# fss %s (git %s) preset=%s seed=%llu model_hash=%016llx\n", FSS_VERSION, FSS_GIT_REV,
            fss_preset_name(m->def.preset), (unsigned long long)m->def.sim.seed, (unsigned long long)m->hash);
}

void cli_model_comment(FILE *fp, const fss_model *m)
{
    char *txt = fss_params_json(m);
    json_error_t je;
    json_t *o = txt ? json_loads(txt, 0, &je) : NULL;
    free(txt);
    if (o) {
        json_object_del(o, "derived");
        json_object_del(o, "provenance");
    }
    char *line = o ? fss_json_dumps(o, JSON_COMPACT | JSON_PRESERVE_ORDER) : NULL;
    if (line) fprintf(fp, "# model %s\n", line);
    free(line);
    json_decref(o);
}

void cli_sim_csv_header(FILE *fp, int nodes)
{
    for (int i = 0; i < fss_sim_column_count(); i++) fprintf(fp, "%s%s", i ? "," : "", fss_sim_column_name(i));
    fputs(",pxC_m,pyC_m,pzC_m,paC_rad,pbC_rad,pcC_rad", fp);
    for (int j = 0; j < 6; j++)
        for (int i = 0; i < nodes; i++) fprintf(fp, ",c%dn%dx_m,c%dn%dy_m,c%dn%dz_m", j + 1, i + 1, j + 1, i + 1, j + 1, i + 1);
    fputc('\n', fp);
}

void cli_sim_csv_row(FILE *fp, const fss_sim_record *r, const fss_platform_state *p, const double *xyz, int nodes)
{
    char row[4096];
    fss_sim_record_csv(r, row, sizeof row);
    fputs(row, fp);
    fprintf(fp, ",%.12g,%.12g,%.12g,%.9g,%.9g,%.9g", p->t_m[0], p->t_m[1], p->t_m[2], p->phi_rad[0], p->phi_rad[1], p->phi_rad[2]);
    for (int k = 0; k < 18 * nodes; k++) fprintf(fp, ",%.9g", xyz[k]);
    fputc('\n', fp);
}

unsigned long long cli_model_blocks_hash(const fss_model_def *def, const char *const *blocks)
{
    char *text = fss_model_def_to_json(def, NULL);
    json_t *root = text ? json_loads(text, 0, NULL) : NULL;
    free(text);
    unsigned long long h = 1469598103934665603ULL;
    for (int b = 0; root && blocks[b]; b++) {
        char *s = json_dumps(json_object_get(root, blocks[b]), JSON_COMPACT | JSON_ENCODE_ANY | JSON_REAL_PRECISION(17));
        for (const char *q = s ? s : ""; *q; q++) h = (h ^ (unsigned char)*q) * 1099511628211ULL;
        h = (h ^ '|') * 1099511628211ULL;
        free(s);
    }
    json_decref(root);
    return h;
}

const char *cli_comment_text(const char *s, char *buf, size_t n)
{
    size_t k = 0;
    for (const unsigned char *p = (const unsigned char *)s; *p && k + 5 < n; p++) {
        if (*p == '\\' || *p < 0x20 || *p == 0x7f) { /* never a raw newline in a '#' line: it would end it */
            const char *e = *p == '\n' ? "\\n" : *p == '\r' ? "\\r" : *p == '\t' ? "\\t" : *p == '\\' ? "\\\\" : NULL;
            k += e ? (size_t)snprintf(buf + k, n - k, "%s", e) : (size_t)snprintf(buf + k, n - k, "\\x%02x", *p);
        } else {
            buf[k++] = (char)*p;
        }
    }
    buf[k < n ? k : n - 1] = 0;
    return buf;
}

void cli_print_json(json_t *v)
{
    char *s = fss_json_dumps(v, FSS_JSON_PRINT_FLAGS);
    if (s) {
        fputs(s, stdout);
        fputc('\n', stdout);
        free(s);
    }
}

int cli_check_wind_length(const fss_model *m, const char *cmd)
{
    const fss_wind_def *w = &m->def.wind;
    double dt = m->def.sim.dt_s, T = m->def.sim.duration_s;
    if (w->generator == FSS_GEN_SPECTRAL && fss_wind_spectral_length(m, dt, T) == 0) {
        fprintf(stderr,
                "fss %s: the spectral generator would need more than 2^26 samples for dt=%g s, duration=%g s and "
                "wind.spectral_fmin_hz=%g (period >= 1/fmin): raise --dt or wind.spectral_fmin_hz, or use --generator filter\n",
                cmd, dt, T, w->spectral_fmin_hz);
        return CLI_EXIT_INPUT;
    }
    return 0;
}

int cli_exit_status(int st)
{
    switch (st) {
    case FSS_OK: return CLI_EXIT_OK;
    case FSS_ERR_INVALID:
    case FSS_ERR_PARSE:
    case FSS_ERR_WORKSPACE: return CLI_EXIT_INPUT;
    case FSS_ERR_SINGULAR:
    case FSS_ERR_NOCONV: return CLI_EXIT_NUMERIC;
    case FSS_ERR_IO: return CLI_EXIT_IO;
    default: return CLI_EXIT_INTERNAL;
    }
}

/* ---- temporary files removed on a fatal signal ---- */
enum { MAX_PENDING = 64 };
static char pending_path[MAX_PENDING][CLI_PATH_MAX + 32];
static volatile sig_atomic_t pending_used[MAX_PENDING];

void cli_pending_add(const char *path)
{
    for (int i = 0; i < MAX_PENDING; i++)
        if (!pending_used[i]) {
            snprintf(pending_path[i], sizeof pending_path[i], "%s", path);
            pending_used[i] = 1;
            return;
        }
}

void cli_pending_remove(const char *path)
{
    for (int i = 0; i < MAX_PENDING; i++)
        if (pending_used[i] && strcmp(pending_path[i], path) == 0) pending_used[i] = 0;
}

static void on_fatal_signal(int sig)
{
    for (int i = 0; i < MAX_PENDING; i++)
        if (pending_used[i]) unlink(pending_path[i]); /* async-signal-safe */
    signal(sig, SIG_DFL);
    raise(sig);
}

void cli_install_signal_handlers(void)
{
    static const int sigs[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGPIPE};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++) {
        struct sigaction sa, old;
        memset(&sa, 0, sizeof sa);
        sa.sa_handler = on_fatal_signal;
        sigemptyset(&sa.sa_mask);
        if (sigaction(sigs[i], NULL, &old) == 0 && old.sa_handler == SIG_IGN) continue; /* keep an inherited ignore */
        sigaction(sigs[i], &sa, NULL);
    }
    /* a file beyond the size limit (ulimit -f): the write fails with EFBIG instead of killing the
     * process, and the failure is reported as every failed write is (exit 4, temporaries removed) */
    signal(SIGXFSZ, SIG_IGN);
}

/* ---- output files (src/io/output_file.h: written whole, verified, then renamed) ---- */
static int stale_remove_note(const char *path)
{
    char dir[CLI_PATH_MAX];
    const char *slash = strrchr(path, '/');
    snprintf(dir, sizeof dir, "%.*s", slash ? (int)(slash - path) + (slash == path) : 1, slash ? path : ".");
    long pid = 0;
    int n = fss_file_remove_stale(dir, slash ? slash + 1 : path, NULL, &pid);
    if (n) fprintf(stderr, "fss: note: removed %d temporary file%s of %s left by a process that no longer runs (pid %ld)\n", n,
                   n == 1 ? "" : "s", path, pid);
    return n;
}

int cli_output_open(cli_output *o, const char *path)
{
    memset(o, 0, sizeof *o);
    size_t len = strlen(path);
    if (len == 0 || len >= sizeof o->path) {
        fprintf(stderr, "fss: output path of %zu bytes: must have 1 to %zu\n", len, sizeof o->path - 1);
        return CLI_EXIT_INPUT;
    }
    memcpy(o->path, path, len + 1);
    struct stat st;
    if (lstat(path, &st) == 0 && !S_ISREG(st.st_mode)) {
        if (S_ISDIR(st.st_mode)) {
            fprintf(stderr, "fss: cannot write %s: is a directory\n", path);
            return CLI_EXIT_INPUT;
        }
        /* a device, FIFO, socket or symbolic link: write through it, never replace it */
        o->direct = 1;
        o->fp = fopen(path, "w");
        if (!o->fp) {
            fprintf(stderr, "fss: cannot write %s: %s\n", path, strerror(errno));
            return CLI_EXIT_IO;
        }
        struct stat a, b;
        o->is_stdout = fstat(fileno(o->fp), &a) == 0 && fstat(STDOUT_FILENO, &b) == 0 && a.st_dev == b.st_dev && a.st_ino == b.st_ino;
        return CLI_EXIT_OK;
    }
    stale_remove_note(path);
    fss_file_tmp_name(o->tmp, sizeof o->tmp, path);
    cli_pending_add(o->tmp);
    int fd = open(o->tmp, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    o->fp = fd >= 0 ? fdopen(fd, "w") : NULL;
    if (!o->fp) {
        fprintf(stderr, "fss: cannot write %s: %s\n", path, strerror(errno));
        if (fd >= 0) close(fd);
        unlink(o->tmp);
        cli_pending_remove(o->tmp);
        return CLI_EXIT_IO;
    }
    return CLI_EXIT_OK;
}

int cli_output_commit(cli_output *o)
{
    char why[600] = "";
    int bad = o->fp == NULL;
    if (bad) {
        snprintf(why, sizeof why, "not open");
    } else if (o->direct) { /* a device or FIFO: what can be checked is that every write went through */
        int err = 0;
        if (fflush(o->fp) || ferror(o->fp)) bad = 1, err = errno;
        if (fclose(o->fp) && !bad) bad = 1, err = errno;
        if (bad) snprintf(why, sizeof why, "%s", err ? strerror(err) : "write error");
    } else { /* the command's outputs are text (CSV): complete, verified, then renamed */
        bad = fss_file_finish(o->fp, o->tmp, FSS_FILE_TEXT, why, sizeof why) != 0;
        if (!bad && rename(o->tmp, o->path)) bad = 1, snprintf(why, sizeof why, "rename: %s", strerror(errno));
        if (!bad) fss_file_sync_dir(o->path);
    }
    o->fp = NULL;
    if (bad) {
        fprintf(stderr, "fss: cannot write %s: %s\n", o->path, why);
        if (!o->direct) unlink(o->tmp);
    }
    if (!o->direct) cli_pending_remove(o->tmp);
    return bad ? CLI_EXIT_IO : CLI_EXIT_OK;
}

void cli_output_abort(cli_output *o)
{
    if (o->fp) fclose(o->fp);
    o->fp = NULL;
    if (!o->direct && o->tmp[0]) {
        unlink(o->tmp);
        cli_pending_remove(o->tmp);
    }
}

int cli_close_stdout(void)
{
    int bad = 0, err = 0;
    if (fflush(stdout) || ferror(stdout)) bad = 1, err = errno;
    if (fclose(stdout) && !bad) bad = 1, err = errno;
    if (bad) {
        fprintf(stderr, "fss: cannot write the standard output: %s\n", err ? strerror(err) : "write error");
        return CLI_EXIT_IO;
    }
    return CLI_EXIT_OK;
}

/* ---- progress ---- */
static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_begin(cli_progress *p, const char *name)
{
    p->name = name;
    p->tty = isatty(STDERR_FILENO);
    p->start = p->last = now_s();
}

void cli_progress_update(cli_progress *p, double done, double total, const char *unit)
{
    double t = now_s();
    if (t - p->last < (p->tty ? 0.2 : 10.0)) return;
    p->last = t;
    double frac = total > 0 ? done / total : 0, el = t - p->start;
    char eta[48] = "";
    if (frac > 0.01) snprintf(eta, sizeof eta, ", about %.0f s left", el * (1 - frac) / frac);
    fprintf(stderr, "%s%s: %.0f / %.0f %s (%.0f %%), %.0f s elapsed%s%s", p->tty ? "\r" : "", p->name, done, total, unit,
            100 * frac, el, eta, p->tty ? "   " : "\n");
}

void cli_progress_end(cli_progress *p)
{
    if (p->tty && p->last > p->start) fprintf(stderr, "\r%78s\r", "");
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
