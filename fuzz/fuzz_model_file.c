/* libFuzzer harness: the model-file reader (fss_model_def_load_string) and --set
 * (fss_model_def_set), then fss_model_init. An input starting with '{' or '[' is a model file;
 * any other input is a list of PATH=VALUE lines. The model file's "preset" is read first, as the
 * command line does (fss_model_string_preset). Oracles (besides ASan/UBSan): a definition
 * that loads and validates prints as JSON that loads again to the same hash (round trip), and
 * a built model has finite derived quantities. */
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size);

int LLVMFuzzerTestOneInput(const unsigned char *data, size_t size)
{
    char *text = malloc(size + 1), err[1024];
    if (!text) return 0;
    memcpy(text, data, size);
    text[size] = 0;
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    int st;
    if (size && (text[0] == '{' || text[0] == '[')) {
        int preset = fss_model_string_preset(text, err, sizeof err); /* as fss --model does first */
        if (preset >= 0) d = fss_default_model_def((fss_preset)preset);
        st = fss_model_def_load_string(&d, text, err, sizeof err);
    } else {
        st = FSS_OK;
        for (char *line = text, *next; line && !st; line = next) {
            next = strchr(line, '\n');
            if (next) *next++ = 0;
            char *eq = strchr(line, '=');
            if (!eq) continue;
            *eq = 0;
            st = fss_model_def_set(&d, line, eq + 1, err, sizeof err);
        }
    }
    if (st == FSS_OK && fss_model_def_validate(&d, err, sizeof err) == FSS_OK) {
        char *json = fss_model_def_to_json(&d, NULL);
        fss_model_def back = fss_default_model_def(FSS_PRESET_PAPER);
        if (!json || fss_model_def_load_string(&back, json, err, sizeof err) != FSS_OK ||
            fss_model_def_hash(&back) != fss_model_def_hash(&d)) {
            fprintf(stderr, "fuzz: the model does not survive its JSON round trip: %s\n", err);
            abort();
        }
        free(json);
        fss_model *m = malloc(sizeof *m);
        if (m && fss_model_init(m, &d, err, sizeof err) == FSS_OK) {
            if (!isfinite(m->cabin.mass_kg) || !isfinite(m->wind.v_mean_mps) || !isfinite(m->cable.length0_m[0])) {
                fprintf(stderr, "fuzz: a built model with a non-finite derived quantity\n");
                abort();
            }
        }
        free(m);
    }
    free(text);
    return 0;
}
