/* The JSON of `fss stability --json`: the sampled closed loop's one-period map (fss/linear.h). */
#include <math.h>

#include "io/outputs_json.h"

static json_t *num_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }

json_t *fss_stability_object(const fss_stability *s, int with_modes)
{
    json_t *o = json_object();
    json_object_set_new(o, "stable", json_boolean(s->stable));
    json_object_set_new(o, "max_growth_rate_per_s", num_or_null(s->max_growth_rate_per_s));
    json_object_set_new(o, "critical_frequency_hz", json_real(s->critical_frequency_hz));
    json_object_set_new(o, "critical_damping_ratio", json_real(s->critical_damping_ratio));
    json_object_set_new(o, "efold_s", num_or_null(s->efold_s));
    json_object_set_new(o, "period_s", json_real(s->period_s));
    json_object_set_new(o, "steps_per_period", json_integer(s->steps_per_period));
    json_object_set_new(o, "states", json_integer(s->n));
    json_object_set_new(o, "excited_modes", json_integer(s->n_excited));
    json_object_set_new(o, "excited_integrators", json_integer(s->excited_integrators));
    json_object_set_new(o, "integrator_excitation", json_real(s->integrator_excitation));
    if (with_modes) {
        json_t *a = json_array();
        for (int i = 0; i < s->n; i++) {
            const fss_loop_mode *md = &s->modes[i];
            json_t *e = json_object();
            json_object_set_new(e, "growth_rate_per_s", num_or_null(md->growth_rate_per_s));
            json_object_set_new(e, "frequency_hz", json_real(md->frequency_hz));
            json_object_set_new(e, "damping_ratio", json_real(md->damping_ratio));
            json_object_set_new(e, "z", json_pack("[f,f]", md->z_re, md->z_im));
            json_object_set_new(e, "excited", json_boolean(md->excited));
            json_object_set_new(e, "integrator", json_boolean(md->integrator));
            json_array_append_new(a, e);
        }
        json_object_set_new(o, "eigenvalues", a);
    }
    return o;
}

json_t *fss_stability_doc_object(const fss_model *m, const fss_stability *s)
{
    json_t *o = fss_stability_object(s, 1);
    json_object_set_new(o, "control", json_string(fss_control_name(m->def.control.kind)));
    json_object_set_new(o, "gain", json_real(m->def.control.gain));
    json_object_set_new(o, "gain_rot", json_real(m->def.control.gain_rot));
    json_object_set_new(o, "provenance", fss_provenance_object(m));
    return o;
}

char *fss_stability_json(const fss_model *m, char *err, size_t errlen)
{
    fss_stability s;
    if (fss_closed_loop_stability(m, &s, err, errlen)) return NULL;
    char *t = fss_json_print_text(fss_stability_doc_object(m, &s));
    fss_stability_free(&s);
    return t;
}
