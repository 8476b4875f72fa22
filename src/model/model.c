/* Building the immutable model: validate, then derive each subsystem. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fss/model.h"
#include "fss/modelfile.h"
#include "math/vec3.h"

/* A symmetric, positive-definite inertia tensor. */
static int check_inertia(const char *name, const double I[3][3], char *err, size_t errlen)
{
    for (int i = 0; i < 3; i++)
        for (int j = i + 1; j < 3; j++)
            if (fabs(I[i][j] - I[j][i]) > 1e-9 * (fabs(I[i][j]) + fabs(I[j][i]) + 1e-300)) {
                if (err) snprintf(err, errlen, "%s.inertia_kgm2: must be symmetric ([%d][%d]=%g, [%d][%d]=%g)", name, i, j, I[i][j], j, i, I[j][i]);
                return FSS_ERR_INVALID;
            }
    /* positive definite: leading principal minors */
    double d1 = I[0][0], d2 = I[0][0] * I[1][1] - I[0][1] * I[1][0];
    double d3 = m3_det(m3_load(I));
    if (!(d1 > 0 && d2 > 0 && d3 > 0)) {
        if (err) snprintf(err, errlen, "%s.inertia_kgm2: must be positive definite (kg m^2)", name);
        return FSS_ERR_INVALID;
    }
    /* Not enforced: the triangle inequality of a physical body. App. B's leg inertia
     * diag(1830, 670, 670) violates it (see docs/assumptions.md); it is kept as given. */
    return FSS_OK;
}

static int cross_checks(const fss_model_def *d, char *err, size_t errlen)
{
    struct { const char *name; const fss_body_def *b; } bodies[] = {
        {"cabin.platform", &d->cabin.platform},           {"cabin.framework", &d->cabin.framework},
        {"cabin.sas_base", &d->cabin.sas_base},           {"sas.leg_base_side", &d->sas.leg_base_side},
        {"sas.leg_platform_side", &d->sas.leg_platform_side}, {"sas.end_effector", &d->sas.end_effector}};
    for (size_t i = 0; i < sizeof bodies / sizeof bodies[0]; i++) {
        int st = check_inertia(bodies[i].name, bodies[i].b->inertia_kgm2, err, errlen);
        if (st) return st;
    }
    if (!(v3_norm(v3_load(d->wind.direction)) > 0)) {
        if (err) snprintf(err, errlen, "wind.direction=[0,0,0]: must be a non-zero vector");
        return FSS_ERR_INVALID;
    }
    if (!(d->wind.spectral_fmax_hz > d->wind.spectral_fmin_hz)) {
        if (err) snprintf(err, errlen, "wind.spectral_fmax_hz=%g: must be > wind.spectral_fmin_hz=%g (Hz)", d->wind.spectral_fmax_hz, d->wind.spectral_fmin_hz);
        return FSS_ERR_INVALID;
    }
    if (!(d->wind.filter_den[0] != 0)) {
        if (err) snprintf(err, errlen, "wind.filter_den[0]=0: the leading denominator coefficient must be non-zero");
        return FSS_ERR_INVALID;
    }
    if (d->sim.duration_s < d->sim.dt_s) {
        if (err) snprintf(err, errlen, "sim.duration_s=%g: must be >= sim.dt_s=%g (s)", d->sim.duration_s, d->sim.dt_s);
        return FSS_ERR_INVALID;
    }
    /* bound the work and memory of a run before it starts */
    if (d->sim.duration_s / d->sim.dt_s > FSS_MAX_STEPS) {
        if (err)
            snprintf(err, errlen, "sim.duration_s=%g with sim.dt_s=%g: %.3g steps, more than the %.0e accepted for one run",
                     d->sim.duration_s, d->sim.dt_s, d->sim.duration_s / d->sim.dt_s, (double)FSS_MAX_STEPS);
        return FSS_ERR_INVALID;
    }
    if (d->sensors.pose_latency_s / d->sim.dt_s > FSS_MAX_HISTORY) {
        if (err)
            snprintf(err, errlen, "sensors.pose_latency_s=%g with sim.dt_s=%g: a history of %.3g steps, more than the %.0e accepted",
                     d->sensors.pose_latency_s, d->sim.dt_s, d->sensors.pose_latency_s / d->sim.dt_s, (double)FSS_MAX_HISTORY);
        return FSS_ERR_INVALID;
    }
    /* the histories beyond the latency: the jitter's (the simulation's pose history) and the estimator's margin */
    const struct {
        const char *name;
        double s;
    } extra[3] = {{"sensors.pose_latency_jitter_s", d->sensors.pose_latency_jitter_s},
                  {"control.lqg.latency_margin_s", d->control.lqg.latency_margin_s},
                  {"control.robust.latency_margin_s", d->control.robust.latency_margin_s}};
    for (int k = 0; k < 3; k++)
        if ((d->sensors.pose_latency_s + extra[k].s) / d->sim.dt_s > FSS_MAX_HISTORY) {
            if (err)
                snprintf(err, errlen, "%s=%g with sensors.pose_latency_s=%g and sim.dt_s=%g: a history of %.3g steps, more than "
                         "the %.0e accepted", extra[k].name, extra[k].s, d->sensors.pose_latency_s, d->sim.dt_s,
                         (d->sensors.pose_latency_s + extra[k].s) / d->sim.dt_s, (double)FSS_MAX_HISTORY);
            return FSS_ERR_INVALID;
        }
    if (d->sas.transport_delay_s / d->sim.dt_s > FSS_MAX_HISTORY) {
        if (err)
            snprintf(err, errlen, "sas.transport_delay_s=%g with sim.dt_s=%g: %.3g steps of commands, more than the %.0e accepted",
                     d->sas.transport_delay_s, d->sim.dt_s, d->sas.transport_delay_s / d->sim.dt_s, (double)FSS_MAX_HISTORY);
        return FSS_ERR_INVALID;
    }
    if (!(d->sim.stats_from_s < d->sim.duration_s)) {
        if (err)
            snprintf(err, errlen, "sim.stats_from_s=%g: must be < sim.duration_s=%g (s): the statistics window would be empty "
                     "(a shorter run: lower it too, e.g. --set sim.stats_from_s=0)", d->sim.stats_from_s, d->sim.duration_s);
        return FSS_ERR_INVALID;
    }
    if (!(d->site.focal_radius_m < d->site.reflector_radius_m)) {
        if (err)
            snprintf(err, errlen, "site.focal_radius_m=%g: must be < site.reflector_radius_m=%g (m): the focal sphere lies "
                     "inside the reflector's sphere", d->site.focal_radius_m, d->site.reflector_radius_m);
        return FSS_ERR_INVALID;
    }
    for (int j = 0; j < 6; j++)
        if (d->cable.drive_length_m[j] > 0 && d->cable.model == FSS_CABLE_CATENARY) {
            if (err)
                snprintf(err, errlen, "cable.drive_length_m[%d]=%g with cable.model=catenary: the drive side is modelled for "
                         "straight (elastic, massless) and lumped (elastic, with mass) cables only", j, d->cable.drive_length_m[j]);
            return FSS_ERR_INVALID;
        }
    if (!(d->site.tension_min_N < d->site.tension_max_N)) {
        if (err)
            snprintf(err, errlen, "site.tension_min_N=%g: must be < site.tension_max_N=%g (N)", d->site.tension_min_N,
                     d->site.tension_max_N);
        return FSS_ERR_INVALID;
    }
    return FSS_OK;
}

/* The step counts of the sampled loop (fss_timing_model). */
static void derive_timing(const fss_model_def *d, fss_timing_model *t)
{
    double dt = d->sim.dt_s, fc = d->sas.servo_bandwidth_hz;
    t->steps = (long)floor(d->sim.duration_s / dt + 0.5);
    t->pose_latency_steps = (int)floor(d->sensors.pose_latency_s / dt + 0.5);
    t->delay_steps = (int)floor(d->control.delay_s / dt + 0.5);
    t->pose_period_steps = (int)floor(1.0 / (d->sensors.pose_rate_hz * dt) + 0.5);
    if (t->pose_period_steps < 1) t->pose_period_steps = 1;
    t->servo_alpha = fc > 0 ? 1.0 - exp(-2.0 * M_PI * fc * dt) : 1.0;
    double td = d->sas.transport_delay_s / dt;
    t->transport_steps = (int)floor(td + 1e-9);
    t->transport_frac = td - t->transport_steps;
    if (t->transport_frac < 1e-9) t->transport_frac = 0.0;
    t->pose_jitter_steps = (int)floor(d->sensors.pose_latency_jitter_s / dt + 0.5);
}

int fss_model_init(fss_model *m, const fss_model_def *def, char *err, size_t errlen)
{
    if (err && errlen) err[0] = 0;
    memset(m, 0, sizeof *m);
    int st = fss_model_def_validate(def, err, errlen);
    if (!st) st = cross_checks(def, err, errlen);
    if (st) return st;
    m->def = *def;
    derive_timing(def, &m->timing);
    if ((st = fss_wind_init(m, err, errlen))) return st;
    if ((st = fss_cabin_init(m, err, errlen))) return st;
    if ((st = fss_cable_init(m, err, errlen))) return st;
    m->hash = fss_model_def_hash(def);
    return FSS_OK;
}
