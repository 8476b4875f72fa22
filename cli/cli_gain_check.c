/* --gain / --gain-rot with a controller that does not use them is an error (see cli_sim_opts.h). */
#include <string.h>

#include "cli.h"
#include "cli_sim_opts.h"

int cli_check_gain_use(const char *cmd, const cli_model_opts *mo, const fss_model *m)
{
    if (m->def.control.kind == FSS_CONTROL_DYNAMIC || m->def.control.kind == FSS_CONTROL_USER) return 0;
    const char *kind = fss_control_name(m->def.control.kind);
    for (int i = 0; i < mo->n; i++)
        if (strcmp(mo->path[i], "control.gain") == 0 || strcmp(mo->path[i], "control.gain_rot") == 0) {
            fprintf(stderr,
                    "fss %s: %s %s=%s: control.kind=%s does not use the dynamic-control gains; give --control dynamic "
                    "(or drop the gain)\n",
                    cmd, mo->option[i], mo->path[i], mo->value[i], kind);
            return 2;
        }
    if (!mo->model) return 0;
    /* a model file that changes a gain from the preset's value: the full resolved model printed by
     * fss params --json holds the preset's gains and is accepted */
    json_error_t je;
    json_t *root = json_load_file(mo->model, 0, &je), *c = root ? json_object_get(root, "control") : NULL;
    fss_model_def d = fss_default_model_def((fss_preset)m->def.preset);
    const char *keys[2] = {"gain", "gain_rot"};
    double dflt[2] = {d.control.gain, d.control.gain_rot};
    int rc = 0;
    for (int k = 0; k < 2 && json_is_object(c) && !rc; k++) {
        json_t *v = json_object_get(c, keys[k]);
        if (json_is_number(v) && json_number_value(v) != dflt[k]) {
            fprintf(stderr,
                    "fss %s: --model %s: control.%s=%g: control.kind=%s does not use the dynamic-control gains; set "
                    "control.kind to dynamic (or drop the gain)\n",
                    cmd, mo->model, keys[k], json_number_value(v), kind);
            rc = 2;
        }
    }
    json_decref(root);
    return rc;
}
