/* fss params: the resolved model, as a model file (--json) or a readable list. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

/* The output-only "derived" block: recomputed from the model, ignored on input. */
static json_t *derived_block(const fss_model *m)
{
    json_t *d = json_object();
    json_t *com = json_array(), *I = json_array(), *L0 = json_array(), *T0 = json_array(), *K = json_array(),
           *legs = json_array(), *term = json_array();
    for (int i = 0; i < 3; i++) {
        json_array_append_new(com, json_real(m->cabin.com_m[i]));
        json_array_append_new(term, json_real(m->cabin.terminal_m[i]));
        json_t *row = json_array();
        for (int j = 0; j < 3; j++) json_array_append_new(row, json_real(m->cabin.inertia_kgm2[i][j]));
        json_array_append_new(I, row);
    }
    for (int j = 0; j < 6; j++) {
        json_array_append_new(L0, json_real(m->cable.length0_m[j]));
        json_array_append_new(T0, json_real(m->cable.tension0_n[j]));
        json_array_append_new(K, json_real(m->cable.stiffness_npm[j]));
        json_array_append_new(legs, json_real(m->cabin.leg_length0_m[j]));
    }
    json_object_set_new(d, "cabin_mass_kg", json_real(m->cabin.mass_kg));
    json_object_set_new(d, "cabin_com_m", com);
    json_object_set_new(d, "cabin_inertia_kgm2", I);
    json_object_set_new(d, "terminal_m", term);
    json_object_set_new(d, "v_mean_mps", json_real(m->wind.v_mean_mps));
    json_object_set_new(d, "cable_length0_m", L0);
    json_object_set_new(d, "cable_stiffness_Npm", K);
    json_object_set_new(d, "cable_tension0_N", T0);
    json_object_set_new(d, "leg_length0_m", legs);
    return d;
}

int cmd_params(int argc, char **argv)
{
    int as_json = 0, as_markdown = 0;
    const cli_opt opts[] = {
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print the full resolved model as JSON (itself a valid model file)"},
        {"--markdown", OPT_FLAG, &as_markdown, NULL, NULL, "print the field table (path, value, unit, range, source) as Markdown"},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("params", "Print the resolved model: preset, then model file, then options.", opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    fss_model m;
    if (cli_resolve_model(&mo, &m)) return 2;
    if (as_json) {
        json_t *extra = json_object();
        json_object_set_new(extra, "derived", derived_block(&m));
        json_object_set_new(extra, "provenance", cli_provenance(&m));
        char *ex = json_dumps(extra, JSON_COMPACT | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
        char *s = fss_model_def_to_json(&m.def, ex);
        puts(s);
        free(s);
        free(ex);
        json_decref(extra);
        return 0;
    }
    /* one line per field: a Markdown table row, or a readable list */
    if (as_markdown)
        printf("| field | value (%s) | unit | accepted | source |\n|---|---|---|---|---|\n", fss_preset_name(m.def.preset));
    else
        printf("# resolved model (preset %s); fields, units and sources: docs/model-file.md\n", fss_preset_name(m.def.preset));
    for (int i = 0; i < fss_model_field_count(); i++) {
        fss_field_info fi;
        char val[1024];
        fss_model_field_info(i, &fi);
        fss_model_def_get_text(&m.def, fi.path, val, sizeof val);
        if (!as_markdown) {
            printf("%-34s %-40s %s\n", fi.path, val, fi.unit);
            continue;
        }
        if (strlen(val) > 60) snprintf(val, sizeof val, "(%s, see `fss params --json`)", fi.type);
        printf("| `%s` | %s | %s | ", fi.path, val, fi.unit);
        for (const char *q = fi.range; *q; q++) {
            if (*q == '|') putchar('\\');
            putchar(*q);
        }
        printf(" | %s |\n", fi.source);
    }
    if (as_markdown) return 0;
    printf("# derived: cabin mass %.3f kg, mass centre z %.4f m in {C}, terminal z %.4f m in {C}, v_mean %.4f m/s\n",
           m.cabin.mass_kg, m.cabin.com_m[2], m.cabin.terminal_m[2], m.wind.v_mean_mps);
    return 0;
}
