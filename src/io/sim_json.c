/* The outputs of `fss simulate`: the summary JSON and the columns of the time-series CSV. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "io/outputs_json.h"

/* A statistic of the window: null if the window holds no record (a run that diverged before
 * sim.stats_from_s) or the value is not finite, never a silent 0. */
static json_t *stat_real(const fss_sim_summary *s, double x)
{
    return s->steps > 0 && isfinite(x) ? json_real(x) : json_null();
}

static json_t *stat_xyz(const fss_sim_summary *s, const double v[3])
{
    return s->steps > 0 && isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]) ? json_pack("[f,f,f]", v[0], v[1], v[2])
                                                                              : json_null();
}

json_t *fss_sim_stats_object(const fss_sim_summary *s)
{
    json_t *o = json_object();
    json_object_set_new(o, "terminal_error_rms_m", stat_real(s, s->terminal_error_rms_m));
    json_object_set_new(o, "terminal_error_max_m", stat_real(s, s->terminal_error_max_m));
    json_object_set_new(o, "terminal_error_rms_xyz_m", stat_xyz(s, s->terminal_error_rms_xyz_m));
    json_object_set_new(o, "pointing_error_rms_arcmin", stat_real(s, s->pointing_error_rms_arcmin));
    json_object_set_new(o, "pointing_error_max_arcmin", stat_real(s, s->pointing_error_max_arcmin));
    json_object_set_new(o, "platform_offset_max_m", stat_real(s, s->platform_offset_max_m));
    json_object_set_new(o, "platform_offset_max_xyz_m", stat_xyz(s, s->platform_offset_max_xyz_m));
    json_object_set_new(o, "sas_displacement_max_m", stat_real(s, s->sas_displacement_max_m));
    json_object_set_new(o, "leg_force_max_N", stat_real(s, s->leg_force_max_N));
    json_object_set_new(o, "leg_force_deviation_max_N", stat_real(s, s->leg_force_deviation_max_N));
    json_object_set_new(o, "cable_slack_steps", json_integer(s->cable_slack_steps));
    json_object_set_new(o, "workspace_violations", json_integer(s->workspace_violations));
    json_object_set_new(o, "tracking", json_boolean(s->tracking));
    json_object_set_new(o, "winch_speed_max_mps", stat_real(s, s->winch_speed_max_mps));
    json_object_set_new(o, "winch_accel_max_mps2", stat_real(s, s->winch_accel_max_mps2));
    json_object_set_new(o, "cable_tension_min_N", stat_real(s, s->cable_tension_min_N));
    json_object_set_new(o, "cable_tension_max_N", stat_real(s, s->cable_tension_max_N));
    json_object_set_new(o, "diverged", json_boolean(s->diverged));
    json_object_set_new(o, "diverged_reason", json_string(fss_diverged_reason_name(s->diverged_reason)));
    json_object_set_new(o, "diverged_at_s", s->diverged ? json_real(s->diverged_at_s) : json_null());
    json_t *lim = json_object();
    for (int k = 0; k < 3; k++) {
        json_t *e = json_object();
        json_object_set_new(e, "steps", json_integer(s->limit_steps[k]));
        json_object_set_new(e, "first_at_s", s->limit_steps[k] ? json_real(s->first_limit_at_s[k]) : json_null());
        json_object_set_new(lim, fss_limit_name(k), e);
    }
    json_object_set_new(o, "limits", lim);
    json_object_set_new(o, "steps", json_integer(s->steps));
    json_object_set_new(o, "t_end_s", json_real(s->t_end_s));
    json_object_set_new(o, "command_saturated_steps", json_integer(s->command_saturated_steps));
    /* the poses of the whole run: the sensor's, then the estimator's (null without one) */
    json_object_set_new(o, "poses_sampled", json_integer(s->poses_sampled));
    json_object_set_new(o, "poses_delivered", json_integer(s->poses_delivered));
    json_object_set_new(o, "poses_lost", json_integer(s->poses_lost));
    int e = s->pose_estimator;
    json_object_set_new(o, "poses_fused", e ? json_integer(s->poses_fused) : json_null());
    json_object_set_new(o, "poses_late", e ? json_integer(s->poses_late) : json_null());
    json_object_set_new(o, "poses_dropped", e ? json_integer(s->poses_dropped) : json_null());
    json_object_set_new(o, "poses_before_start", e ? json_integer(s->poses_before_start) : json_null());
    json_object_set_new(o, "pose_fusion_lost_s", e ? json_real(s->pose_fusion_lost_s) : json_null());
    json_object_set_new(o, "pose_fusion_gap_max_s", e ? json_real(s->pose_fusion_gap_max_s) : json_null());
    /* the initial alignment (docs/lqg.md): the time it took and the biases it found, null without one */
    int al = e && isfinite(s->alignment_s);
    json_object_set_new(o, "alignment_s", al ? json_real(s->alignment_s) : json_null());
    json_t *ba = al ? json_array() : json_null(), *bg = al ? json_array() : json_null();
    for (int k = 0; al && k < 3; k++) {
        json_array_append_new(ba, json_real(s->alignment_accel_bias_mps2[k]));
        json_array_append_new(bg, json_real(s->alignment_gyro_bias_radps[k]));
    }
    json_object_set_new(o, "alignment_accel_bias_mps2", ba);
    json_object_set_new(o, "alignment_gyro_bias_radps", bg);
    /* the truth's faults of the whole run */
    json_object_set_new(o, "pose_outage_events", json_integer(s->pose_outage_events));
    json_object_set_new(o, "poses_lost_outage", json_integer(s->poses_lost_outage));
    json_object_set_new(o, "leg_saturated_steps", json_integer(s->leg_saturated_steps));
    json_object_set_new(o, "leg_saturation_events", json_integer(s->leg_saturation_events));
    /* the controller's leg monitor (docs/lqg.md, "A stuck leg"): the leg it declared limited (0: none), null without
     * a monitor (off, or a controller without one) */
    int lm = e && isfinite(s->leg_shortfall_max_s), lf = lm && s->leg_fault_detected;
    json_object_set_new(o, "leg_fault_detected", lm ? json_integer(s->leg_fault_detected) : json_null());
    json_object_set_new(o, "leg_fault_detected_at_s", lf ? json_real(s->leg_fault_detected_at_s) : json_null());
    json_object_set_new(o, "leg_fault_limit_mps", lf ? json_real(s->leg_fault_limit_mps) : json_null());
    json_object_set_new(o, "leg_shortfall_max_s", lm ? json_real(s->leg_shortfall_max_s) : json_null());
    return o;
}

json_t *fss_sim_summary_object(const fss_model *m, const fss_sim_summary *s, const fss_stability *stab)
{
    json_t *o = fss_sim_stats_object(s);
    /* the statistics window and the initial state: every summary states them */
    json_object_set_new(o, "stats_from_s", json_real(m->def.sim.stats_from_s));
    json_object_set_new(o, "start", json_string(m->def.sim.start == FSS_START_EQUILIBRIUM ? "equilibrium" : "rest"));
    json_object_set_new(o, "control", json_string(fss_control_name(m->def.control.kind)));
    json_object_set_new(o, "gain", json_real(m->def.control.gain));
    json_object_set_new(o, "gain_rot", json_real(m->def.control.gain_rot));
    /* "not computed": the caller did not analyse the loop (fss simulate --control lqg without --stability) */
    json_object_set_new(o, "closed_loop_stability", json_string(stab ? "computed" : "not computed"));
    json_object_set_new(o, "closed_loop_stable", stab ? json_boolean(stab->stable) : json_null());
    json_object_set_new(o, "closed_loop_growth_rate_per_s",
                        stab && isfinite(stab->max_growth_rate_per_s) ? json_real(stab->max_growth_rate_per_s) : json_null());
    json_object_set_new(o, "closed_loop_frequency_hz", stab ? json_real(stab->critical_frequency_hz) : json_null());
    json_object_set_new(o, "provenance", fss_provenance_object(m));
    return o;
}

char *fss_sim_summary_json(const fss_model *m, const fss_sim_summary *s, const fss_stability *stab)
{
    return fss_json_print_text(fss_sim_summary_object(m, s, stab));
}

/* ---- the CSV columns: one table for the header, the rows and the bindings ---- */

enum { COL_REAL, COL_TIME, COL_ARCMIN, COL_INT };

typedef struct {
    const char *name;
    size_t offset; /* into fss_sim_record */
    int kind;
} sim_column;

#define REC(field, i) (offsetof(fss_sim_record, field) + (i) * sizeof(double))
#define V3(n0, n1, n2, field) {n0, REC(field, 0), COL_REAL}, {n1, REC(field, 1), COL_REAL}, {n2, REC(field, 2), COL_REAL}
#define V6(p, s, field)                                                                                              \
    {p "1" s, REC(field, 0), COL_REAL}, {p "2" s, REC(field, 1), COL_REAL}, {p "3" s, REC(field, 2), COL_REAL},      \
    {p "4" s, REC(field, 3), COL_REAL}, {p "5" s, REC(field, 4), COL_REAL}, {p "6" s, REC(field, 5), COL_REAL}

static const sim_column columns[] = {
    {"t_s", REC(t_s, 0), COL_TIME},
    V3("xC_m", "yC_m", "zC_m", platform_offset_m),
    V3("aC_rad", "bC_rad", "cC_rad", platform_phi_rad),
    V3("axC_mps2", "ayC_mps2", "azC_mps2", platform_a_mps2),
    V3("exC_radps2", "eyC_radps2", "ezC_radps2", platform_e_radps2),
    V3("ex_m", "ey_m", "ez_m", terminal_error_m),
    {"err_m", REC(terminal_error_norm_m, 0), COL_REAL},
    {"point_arcmin", REC(pointing_error_rad, 0), COL_ARCMIN},
    V3("ux_m", "uy_m", "uz_m", sas_disp_m),
    V3("uax_mps2", "uay_mps2", "uaz_mps2", sas_cmd_a_mps2),
    V6("F", "_N", leg_force_N),
    V6("L", "_m", leg_length_m),
    V6("T", "_N", cable_tension_N),
    V3("sasfx_N", "sasfy_N", "sasfz_N", feedback_force_N),
    V3("sasmx_Nm", "sasmy_Nm", "sasmz_Nm", feedback_moment_Nm),
    {"TA_Nm", REC(TA_Nm, 0), COL_REAL},
    {"TB_Nm", REC(TB_Nm, 0), COL_REAL},
    {"wind_N", REC(wind_force_N, 0), COL_REAL},
    {"slack_count", offsetof(fss_sim_record, slack_count), COL_INT}, /* units in every name: a count */
    {"limit_flags", offsetof(fss_sim_record, limits), COL_INT},      /* bit flags (docs/sim.md) */
    /* tracking (docs/tracking.md): the moving target, the rotator, the winches */
    V3("targetx_m", "targety_m", "targetz_m", target_m),
    {"thetaA_rad", REC(theta_a_rad, 0), COL_REAL},
    {"thetaB_rad", REC(theta_b_rad, 0), COL_REAL},
    V6("Lu", "_m", cable_unstretched_m),
    V6("Lu", "_mps", winch_rate_mps),
};
enum { NCOLUMNS = (int)(sizeof columns / sizeof columns[0]) };

int fss_sim_column_count(void) { return NCOLUMNS; }

const char *fss_sim_column_name(int i) { return i >= 0 && i < NCOLUMNS ? columns[i].name : NULL; }

const char *fss_sim_column_format(int i)
{
    if (i < 0 || i >= NCOLUMNS) return NULL;
    return columns[i].kind == COL_TIME ? "%.4f" : columns[i].kind == COL_INT ? "%d" : "%.9g";
}

static double column_value(const fss_sim_record *r, const sim_column *c)
{
    const char *p = (const char *)r + c->offset;
    if (c->kind == COL_INT) return *(const int *)(const void *)p;
    double v = *(const double *)(const void *)p;
    return c->kind == COL_ARCMIN ? v * 180.0 * 60.0 / M_PI : v;
}

void fss_sim_record_values(const fss_sim_record *r, double *values)
{
    for (int i = 0; i < NCOLUMNS; i++) values[i] = column_value(r, &columns[i]);
}

int fss_sim_record_csv(const fss_sim_record *r, char *buf, size_t n)
{
    size_t k = 0;
    for (int i = 0; i < NCOLUMNS; i++) {
        const sim_column *c = &columns[i];
        double v = column_value(r, c);
        const char *sep = i ? "," : "";
        int w;
        if (c->kind == COL_TIME)
            w = snprintf(buf + (k < n ? k : n), k < n ? n - k : 0, "%s%.4f", sep, v);
        else if (c->kind == COL_INT)
            w = snprintf(buf + (k < n ? k : n), k < n ? n - k : 0, "%s%d", sep, (int)v);
        else
            w = snprintf(buf + (k < n ? k : n), k < n ? n - k : 0, "%s%.9g", sep, v);
        if (w < 0) return w;
        k += (size_t)w;
    }
    return (int)k;
}

int fss_sim_record_set_column(fss_sim_record *r, const char *name, double value)
{
    for (int i = 0; i < NCOLUMNS; i++) {
        const sim_column *c = &columns[i];
        if (strcmp(c->name, name) != 0) continue;
        char *p = (char *)r + c->offset;
        if (c->kind == COL_INT) {
            int v = isfinite(value) && fabs(value) < 2147483647.0 ? (int)value : 0;
            memcpy(p, &v, sizeof v);
        } else {
            double v = c->kind == COL_ARCMIN ? value * M_PI / (180.0 * 60.0) : value;
            memcpy(p, &v, sizeof v);
        }
        return 1;
    }
    return 0;
}
