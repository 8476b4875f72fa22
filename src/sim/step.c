/* One step of the coupled simulation (fss_sim_step; Sects. 7, 8; docs/sim.md): the inputs of the
 * step (inputs.h), the sensors (sensors.h), the controller, the actuator (actuator.h), the record of
 * the step's start (record.h), and classical RK4 over the plant (src/plant/) with the wind and the
 * executed command held over the step. All of them are in this one translation unit, so that the
 * step's calls stay inlinable (the plant's evaluation: plant/plant_eval.h). Never allocates. */
#include <math.h>
#include <string.h>

#include "plant/plant_eval.h"
#include "sim/actuator.h"
#include "sim/inputs.h"
#include "sim/record.h"
#include "sim/sensors.h"
#include "sim/sim_internal.h"

/* The plant's evaluation at time t, state y (the simulation's evaluations: the locked cabin's fast
 * path, or the rotator and plan at t and the full cabin). */
static int evaluate(fss_sim *s, double t, const double y[PY_N], const fss_sas_command *cmd, double F, eval_out *o)
{
    if (s->st.locked) return plant_eval_locked(&s->P, &s->st.in, t, y, F, 1, 0, o);
    rotator_at(s, t);
    return plant_eval(&s->P, &s->st.in, t, y, s->yc_stage, s->dyc_stage, cmd, F, o == &s->st.ev, o);
}

/* dy/dt from an evaluation. */
static void derivative(const fss_sim *s, const double y[PY_N], const eval_out *o, double dy[PY_N])
{
    plant_derivative(&s->P, &s->st.in, s->st.locked, y, o, dy);
}

/* lumped cables, RK4 stage k (0..3): the evaluation sees yc + c h kc[k-1] (k = 0: yc) and
 * writes its derivative to kc[k] */
static void lumped_stage(fss_sim *s, int k, double c, double h)
{
    if (!s->P.lumped) return;
    size_t n = s->P.nc;
    if (k == 0) {
        s->yc_stage = s->yc;
    } else {
        for (size_t i = 0; i < n; i++) s->yct[i] = s->yc[i] + c * h * s->kc[k - 1][i];
        s->yc_stage = s->yct;
    }
    s->dyc_stage = s->kc[k];
}

/* lumped cables: the RK4 update of the chains, and back to the state itself for evaluations
 * outside a step (records, linear analysis: the chains are then held, not part of the plant) */
static void lumped_update(fss_sim *s, double h)
{
    if (!s->P.lumped) return;
    size_t n = s->P.nc;
    double **k = s->kc;
    for (size_t i = 0; i < n; i++) s->yc[i] += h / 6.0 * (k[0][i] + 2.0 * k[1][i] + 2.0 * k[2][i] + k[3][i]);
    s->yc_stage = s->yc;
    s->dyc_stage = s->kc[0];
}

/* RK4 sub-steps of the step h: the chains' axial modes are stable while h omega_max <= 2.5 (RK4's limit is
 * 2.8; the check of plant_init at the model's lengths). A track shortens cables (omega_max ~ 1 / L):
 * then the step is cut into the fewest equal sub-steps that keep the bound at the present winch
 * lengths, the inputs held over all of them; 1 (the step itself) everywhere else. */
static int chain_substeps(fss_sim *s, double h)
{
    if (!s->P.lumped || !s->st.in.tracking) return 1;
    fss_lumped_set_lengths(s->P.lumped, s->st.y + PY_WINCH); /* (the first evaluation's: the same lengths) */
    double hw = 0.5 * h * fss_lumped_substeps(s->P.lumped, 1.0); /* h omega_max, as plant_init */
    return hw <= 2.5 ? 1 : (int)ceil(hw / 2.5);
}

/* The run ends here (a diverging simulation is a result: fss_sim_summary says why and when). */
static void stop_diverged(fss_sim *s, double t, int reason)
{
    s->st.diverged = 1;
    s->st.diverged_reason = reason;
    s->st.diverged_at = t;
    s->st.stopped = 1;
}

int fss_sim_step(fss_sim *s)
{
    if (s->st.stopped || s->st.n >= s->m->timing.steps) {
        s->st.stopped = 1;
        return 0;
    }
    const fss_model *m = s->m;
    double h = m->def.sim.dt_s, t = (double)s->st.n * h;
    s->st.wind_force = wind_at(s, t); /* held over the step */
    rotator_at(s, t);
    if (s->st.in.tracking) winch_servo(s, h);
    if (s->st.locked) /* the rotation at the step's start, for the sensors and the first RK4 stage */
        platform_R(&s->P, s->st.y + PY_PHI, &s->st.ev);
    if (sense(s, t)) {
        stop_diverged(s, t, FSS_DIVERGED_SINGULAR);
        return 0;
    }
    if (s->ctrl.update) /* (a locked cabin's 'none': zero) */
        s->ctrl.update(s->ctrl.ctx, m, &s->st.meas, &s->st.cmd);
    actuate(s);

    /* classical RK4 (Eq. 12 recurrence), wind and command held over the step */
    double k1[PY_N], k2[PY_N], k3[PY_N], k4[PY_N], yt[PY_N];
    lumped_stage(s, 0, 0.0, h);
    if ((s->st.locked ? plant_eval_locked(&s->P, &s->st.in, t, s->st.y, s->st.wind_force, 1, 1, &s->st.ev) : evaluate(s, t, s->st.y, &s->st.exec, s->st.wind_force, &s->st.ev)) ||
        record(s, t, &s->st.ev)) {
        stop_diverged(s, t, values_finite(s->st.y, PY_N) ? FSS_DIVERGED_SINGULAR : FSS_DIVERGED_NON_FINITE);
        return 0;
    }
    count_limits(s);
    int why = divergence_of(s);
    if (why) {
        stop_diverged(s, t, why);
        return 0;
    }
    accumulate(s);
    /* a locked SAS's rows have zero derivative: they stay (the same values, not recomputed); so do
     * the winches' rows without a track (a track unlocks the cabin: fss_sim_set_track) */
    const int locked = s->st.locked, mid = locked ? PY_WORK : PY_SAS_T, end = s->st.in.tracking && !locked ? PY_N : PY_WINCH;
#define RK_ROWS(stmt)                                   \
    do {                                                \
        for (int i = 0; i < PY_PLATFORM_N; i++) stmt;   \
        for (int i = mid; i < end; i++) stmt;           \
    } while (0)
    int st = 0;
    if (locked) { /* no lumped cables, no track: the platform's and the work's rows */
        plant_derivative_platform(s->st.y, &s->st.ev, k1);
        RK_ROWS(yt[i] = s->st.y[i] + 0.5 * h * k1[i]);
        plant_eval_locked(&s->P, &s->st.in, t + 0.5 * h, yt, s->st.wind_force, 0, 0, &s->st.ev2);
        plant_derivative_platform(yt, &s->st.ev2, k2);
        RK_ROWS(yt[i] = s->st.y[i] + 0.5 * h * k2[i]);
        plant_eval_locked(&s->P, &s->st.in, t + 0.5 * h, yt, s->st.wind_force, 0, 0, &s->st.ev2);
        plant_derivative_platform(yt, &s->st.ev2, k3);
        RK_ROWS(yt[i] = s->st.y[i] + h * k3[i]);
        plant_eval_locked(&s->P, &s->st.in, t + h, yt, s->st.wind_force, 0, 0, &s->st.ev2);
        plant_derivative_platform(yt, &s->st.ev2, k4);
        RK_ROWS(s->st.y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
    } else { /* ns sub-steps of h / ns with the inputs held (ns = 1 but for short tracked chains) */
        const int ns = chain_substeps(s, h);
        const double hs = h / ns;
        for (int q = 0; q < ns; q++) {
            const double tq = t + q * hs;
            if (q == 0) {
                derivative(s, s->st.y, &s->st.ev, k1);
            } else {
                lumped_stage(s, 0, 0.0, hs);
                st = st ? st : evaluate(s, tq, s->st.y, &s->st.exec, s->st.wind_force, &s->st.ev2);
                derivative(s, s->st.y, &s->st.ev2, k1);
            }
            memcpy(yt + PY_SAS_T, s->st.y + PY_SAS_T, 12 * sizeof(double));
            RK_ROWS(yt[i] = s->st.y[i] + 0.5 * hs * k1[i]);
            lumped_stage(s, 1, 0.5, hs);
            st = st ? st : evaluate(s, tq + 0.5 * hs, yt, &s->st.exec, s->st.wind_force, &s->st.ev2);
            derivative(s, yt, &s->st.ev2, k2);
            RK_ROWS(yt[i] = s->st.y[i] + 0.5 * hs * k2[i]);
            lumped_stage(s, 2, 0.5, hs);
            st = st ? st : evaluate(s, tq + 0.5 * hs, yt, &s->st.exec, s->st.wind_force, &s->st.ev2);
            derivative(s, yt, &s->st.ev2, k3);
            RK_ROWS(yt[i] = s->st.y[i] + hs * k3[i]);
            lumped_stage(s, 3, 1.0, hs);
            st = st ? st : evaluate(s, tq + hs, yt, &s->st.exec, s->st.wind_force, &s->st.ev2);
            derivative(s, yt, &s->st.ev2, k4);
            RK_ROWS(s->st.y[i] += hs / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]));
            lumped_update(s, hs);
        }
    }
#undef RK_ROWS
    s->st.n++;
    if (s->P.continuous) { /* the SAS pose follows the platform exactly */
        fss_platform_state p;
        double zero6[6] = {0}, ap[3], ep[3];
        platform_of(s->st.y, &p);
        double *y = s->st.y;
        fss_compensation_motion(&s->st.in.comp, m, &p, zero6, y + PY_SAS_T, y + PY_SAS_V, ap, y + PY_SAS_RHO, y + PY_SAS_W, ep);
    }
    if (st || !values_finite(s->st.y, PY_N)) {
        stop_diverged(s, (double)s->st.n * h, values_finite(s->st.y, PY_N) ? FSS_DIVERGED_SINGULAR : FSS_DIVERGED_NON_FINITE);
        return 0;
    }
    if (s->st.n >= s->m->timing.steps) s->st.stopped = 1;
    return 1;
}
