/* fss params: the resolved model, as a model file (--json) or a readable list. */
#include <stdlib.h>
#include <string.h>

#include "cli.h"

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
        char *s = fss_params_json(&m); /* with the "derived" and "provenance" blocks */
        if (!s) return 2;
        puts(s);
        free(s);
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
