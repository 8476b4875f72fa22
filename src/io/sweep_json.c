/* The JSON of `fss sweep --json`: terminal RMS error against the dynamic gain over seeds (Fig. 20). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "fss/handles.h"
#include "io/outputs_json.h"

json_t *fss_sweep_object(const fss_model *m, const double *gains, int ngains, int nseeds, double fixed_gain_rot,
                         const fss_sweep_run *runs, int jobs, int ranks, double wall_s)
{
    json_t *jg = json_array(), *jmean = json_array(), *jstd = json_array(), *jdiv = json_array(), *jsas = json_array();
    double best_rms = INFINITY, best_gain = NAN;
    int total_div = 0;
    for (int i = 0; i < ngains; i++) {
        double s1 = 0, s2 = 0, sas = 0;
        int nd = 0;
        for (int k = 0; k < nseeds; k++) {
            const fss_sweep_run *u = &runs[i * nseeds + k];
            if (u->status || u->summary.diverged) {
                nd++;
                continue;
            }
            s1 += u->summary.terminal_error_rms_m;
            s2 += u->summary.terminal_error_rms_m * u->summary.terminal_error_rms_m;
            sas = fmax(sas, u->summary.sas_displacement_max_m);
        }
        int ok = nseeds - nd;
        double mean = ok ? s1 / ok : NAN, sd = ok > 1 ? sqrt(fmax(0, (s2 - s1 * s1 / ok) / (ok - 1))) : (ok ? 0 : NAN);
        json_array_append_new(jg, json_real(gains[i]));
        json_array_append_new(jmean, ok ? json_real(mean) : json_null());
        json_array_append_new(jstd, ok ? json_real(sd) : json_null());
        json_array_append_new(jdiv, json_integer(nd));
        json_array_append_new(jsas, ok ? json_real(sas) : json_null());
        total_div += nd;
        if (nd == 0 && mean < best_rms) {
            best_rms = mean;
            best_gain = gains[i];
        }
    }
    json_t *o = json_object();
    json_object_set_new(o, "control", json_string(fss_control_name(FSS_CONTROL_DYNAMIC)));
    json_object_set_new(o, "seeds", json_integer(nseeds));
    json_object_set_new(o, "first_seed", json_integer((json_int_t)m->def.sim.seed));
    json_object_set_new(o, "gain_rot", isfinite(fixed_gain_rot) ? json_real(fixed_gain_rot) : json_string("equal to gain"));
    json_object_set_new(o, "gains", jg);
    json_object_set_new(o, "terminal_error_rms_m_mean", jmean);
    json_object_set_new(o, "terminal_error_rms_m_std", jstd);
    json_object_set_new(o, "diverged_count", jdiv);
    json_object_set_new(o, "sas_displacement_max_m", jsas);
    json_object_set_new(o, "diverged_total", json_integer(total_div));
    json_object_set_new(o, "best_gain", isfinite(best_gain) ? json_real(best_gain) : json_null());
    json_object_set_new(o, "best_rms_m", isfinite(best_gain) ? json_real(best_rms) : json_null());
    json_object_set_new(o, "provenance", fss_provenance_object(m));
    json_object_set_new(o, "jobs", json_integer(jobs));
    json_object_set_new(o, "ranks", json_integer(ranks));
    json_object_set_new(o, "wall_s", json_real(wall_s));
    return o;
}

char *fss_sweep_json(const fss_model *m, const double *gains, int ngains, int nseeds, double fixed_gain_rot,
                     const fss_sweep_run *runs, int jobs, int ranks, double wall_s)
{
    return fss_json_print_text(fss_sweep_object(m, gains, ngains, nseeds, fixed_gain_rot, runs, jobs, ranks, wall_s));
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

char *fss_sweep_gains_json(const fss_model_def *base, const double *gains, int ngains, int nseeds,
                           double fixed_gain_rot, int jobs, char *err, size_t errlen)
{
    if (ngains < 1 || nseeds < 1 || jobs < 1) {
        if (err) snprintf(err, errlen, "sweep: gains=%d, seeds=%d, jobs=%d: each must be >= 1", ngains, nseeds, jobs);
        return NULL;
    }
    fss_model_def def = *base;
    def.control.kind = FSS_CONTROL_DYNAMIC; /* the gain sweep is of the dynamic controller (Sect. 8.2) */
    fss_model *m = fss_model_new(&def, err, errlen);
    fss_sweep_run *runs = malloc((size_t)ngains * (size_t)nseeds * sizeof *runs);
    char *s = NULL;
    double t0 = wall_now();
    if (m && runs && fss_sweep_gains(&def, gains, ngains, nseeds, fixed_gain_rot, jobs, runs, NULL, NULL) == FSS_OK)
        s = fss_sweep_json(m, gains, ngains, nseeds, fixed_gain_rot, runs, jobs, 1, wall_now() - t0);
    if (m && !s && err) snprintf(err, errlen, "sweep: out of memory");
    free(runs);
    fss_model_free(m);
    return s;
}
