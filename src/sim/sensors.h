/* The sensors (Sect. 8; docs/sim.md): the pose measurement with its latency (a history of the true
 * pose) and noise, the accelerometer and rate gyro with their sampling, anti-alias filter, bias random
 * walks and noise, the encoders of the SAS and the rotator, and the plan's feedforward. What they
 * sense is the truth: the simulation's model and state. Included by the step's translation unit
 * (step.c) only (its evaluate() for the instantaneous accelerometer). */
#ifndef FSS_SIM_SENSORS_H
#define FSS_SIM_SENSORS_H

#include <gsl/gsl_randist.h>
#include <math.h>
#include <string.h>

#include "sim/sim_internal.h"

static int evaluate(fss_sim *s, double t, const double y[PY_N], const fss_sas_command *cmd, double F, eval_out *o);

/* Deliver the pose taken age steps ago (before t = 0: the initial pose) to the controller at step n (time t):
 * the pose history's entry, the deviation from the plan when tracking, white noise (rng) and the truth's
 * Gauss-Markov error gm (NULL: none); it carries its measurement time t - age dt. */
static void pose_deliver(fss_sim *s, double t, int age, const double *gm)
{
    const fss_model *m = s->m;
    const fss_sensor_def *sd = &m->def.sensors;
    double dt = m->def.sim.dt_s;
    /* before step age, the initial pose (the slot hist_n - 1 is first overwritten at step hist_n - 1 >= age) */
    const double *q = s->hist[s->st.n >= age ? (s->st.n - age) % s->hist_n : s->hist_n - 1];
    double dev[6], rvphi[3] = {0, 0, 0};
    if (s->st.in.tracking) { /* the deviation from the planned pose at the measurement's time */
        double rv[FSS_TRK_NCOL];
        fss_track_at(&s->trk, t - age * dt, rv, NULL, NULL);
        for (int i = 0; i < 3; i++) dev[i] = q[i] - rv[FSS_TRK_T + i] + m->def.cable.nominal_position_m[i];
        v3_store(rot_log(m3_mul(rot_exp(v3_load(q + 3)), m3_transpose(rot_exp(v3_load(rv + FSS_TRK_PHI))))), dev + 3);
        memcpy(rvphi, rv + FSS_TRK_PHI, sizeof rvphi);
        q = dev;
    }
    for (int i = 0; i < 3; i++) {
        s->st.meas.pose_t_m[i] = q[i] - m->def.cable.nominal_position_m[i] +
                              (sd->pose_noise_m > 0 ? gsl_ran_gaussian(s->rng, sd->pose_noise_m) : 0.0);
        s->st.meas.pose_phi_rad[i] = q[3 + i] + (sd->pose_noise_rad > 0 ? gsl_ran_gaussian(s->rng, sd->pose_noise_rad) : 0.0);
    }
    if (gm)
        for (int i = 0; i < 3; i++) {
            s->st.meas.pose_t_m[i] += gm[i];
            s->st.meas.pose_phi_rad[i] += gm[3 + i];
        }
    s->st.meas.pose_time_s = t - age * dt;
    double R[3][3], phim[3];
    memcpy(phim, s->st.meas.pose_phi_rad, sizeof phim);
    if (s->st.in.tracking) /* the measured orientation: the deviation on the planned one */
        v3_store(rot_log(m3_mul(rot_exp(v3_load(phim)), rot_exp(v3_load(rvphi)))), phim);
    platform_rotation(&s->P, phim, R);
    m3_store(m3_mul(m3_load(CM33(R)), s->st.in.comp.RCB), s->st.meas.R_GB);
    s->st.meas.pose_new = 1;
    s->st.poses_delivered++;
}

/* The truth's correlated pose error at a pose sample (time t): first-order Gauss-Markov per axis, exact at
 * the samples, x <- rho x + sigma sqrt(1 - rho^2) w, rho = exp(-dt_sample / tau), w ~ N(0, 1) (rng_imp), started
 * from its stationary law N(0, sigma^2) at the first sample. Returns 1 when an axis has one (gm filled). */
static int pose_gm_advance(fss_sim *s, double t, double gm[6])
{
    const fss_sensor_def *sd = &s->m->def.sensors;
    double T = t - s->st.t_pose_prev;
    int on = 0;
    for (int i = 0; i < 6; i++) {
        double sig = i < 3 ? sd->pose_gm_sigma_m[i] : sd->pose_gm_sigma_rad[i - 3];
        double tau = i < 3 ? sd->pose_gm_tau_s[i] : sd->pose_gm_tau_rot_s[i - 3];
        if (!(sig > 0)) {
            gm[i] = 0;
            continue;
        }
        on = 1;
        double *x = &s->st.pose_gm[i];
        if (!s->st.pose_gm_started) {
            *x = sig * gsl_ran_ugaussian(s->rng_imp);
        } else {
            double rho = exp(-T / tau);
            *x = rho * *x + sig * sqrt(1.0 - rho * rho) * gsl_ran_ugaussian(s->rng_imp);
        }
        gm[i] = *x;
    }
    s->st.pose_gm_started = 1;
    s->st.t_pose_prev = t;
    return on;
}

/* The truth's pose dropouts: a two-state Markov chain over the samples (rng_imp). After a delivered sample
 * the next is lost with sensors.pose_dropout_probability; after a lost one it is lost too with
 * 1 - 1 / sensors.pose_dropout_burst_samples (bursts of geometric length with that mean). Returns 1: lost. */
static int pose_dropout(fss_sim *s)
{
    const fss_sensor_def *sd = &s->m->def.sensors;
    if (!(sd->pose_dropout_probability > 0)) return 0;
    double u = gsl_rng_uniform(s->rng_imp);
    int lost = s->st.pose_in_burst ? u < 1.0 - 1.0 / sd->pose_dropout_burst_samples : u < sd->pose_dropout_probability;
    s->st.pose_in_burst = lost;
    return lost;
}

/* The truth's pose outage (sensors.pose_outage_start_s, _duration_s; docs/sim.md, "Faults"): 1 while t is in
 * [start, start + duration) (t within the samples' tolerance, so that a sample at the window's start is in it). */
static int pose_outage_at(const fss_sim *s, double t)
{
    const fss_sensor_def *sd = &s->m->def.sensors;
    if (!(sd->pose_outage_duration_s > 0)) return 0;
    double tt = t + 1e-9 * s->m->def.sim.dt_s;
    return tt >= sd->pose_outage_start_s && tt < sd->pose_outage_start_s + sd->pose_outage_duration_s;
}

/* A pose lost to the outage at time t: counted (with its window, the first time). */
static void pose_outage_lose(fss_sim *s)
{
    s->st.poses_lost++;
    s->st.poses_lost_outage++;
    if (!s->st.pose_outage_seen) s->st.pose_outage_events++;
    s->st.pose_outage_seen = 1;
}

/* A pose sample at step n (time t): its Gauss-Markov error, lost (a dropout, the outage) or not, then delivered
 * now (taken pose_latency_s ago) or, with latency jitter, queued to be delivered an extra U(0, jitter) later. The
 * dropout chain advances in the outage too (its draws the same with or without one). */
static void pose_sample(fss_sim *s, double t)
{
    const fss_model *m = s->m;
    double gm[6];
    s->st.poses_sampled++;
    int has_gm = pose_gm_advance(s, t, gm);
    int dropped = pose_dropout(s);
    if (pose_outage_at(s, t)) {
        pose_outage_lose(s);
        return;
    }
    if (dropped) {
        s->st.poses_lost++;
        return;
    }
    int lat = m->timing.pose_latency_steps, extra = 0;
    if (m->timing.pose_jitter_steps > 0)
        extra = (int)floor(m->def.sensors.pose_latency_jitter_s * gsl_rng_uniform(s->rng_imp) / m->def.sim.dt_s + 0.5);
    if (extra == 0 && s->st.pose_pending == 0) {
        pose_deliver(s, t, lat, has_gm ? gm : NULL);
        return;
    }
    if (s->st.pose_pending >= s->pose_queue_n) { /* (cannot happen: the queue holds every pose on its way) */
        s->st.poses_lost++;
        return;
    }
    double *e = s->pose_queue[s->st.pose_pending++];
    e[0] = (double)(s->st.n - lat); /* taken at this step */
    e[1] = (double)(s->st.n + extra); /* delivered at this step */
    memcpy(e + 2, gm, sizeof gm);
}

/* The queued pose due first (its delivery step, then its measurement step, the earliest), delivered now when
 * it is due: one pose a step (a later one waits a step, its age growing). */
static void pose_deliver_queued(fss_sim *s, double t)
{
    int best = -1;
    for (int k = 0; k < s->st.pose_pending; k++) {
        const double *e = s->pose_queue[k];
        if (e[1] > (double)s->st.n) continue;
        if (best < 0 || e[1] < s->pose_queue[best][1] || (e[1] == s->pose_queue[best][1] && e[0] < s->pose_queue[best][0]))
            best = k;
    }
    if (best < 0) return;
    double e[8];
    memcpy(e, s->pose_queue[best], sizeof e);
    memcpy(s->pose_queue[best], s->pose_queue[--s->st.pose_pending], sizeof e);
    long age = s->st.n - (long)e[0];
    if (pose_outage_at(s, t)) { /* taken before the outage, due in it: lost to it too */
        pose_outage_lose(s);
        return;
    }
    if (age >= s->hist_n) { /* (cannot happen: the history covers the latency, the jitter and the queue's wait) */
        s->st.poses_lost++;
        return;
    }
    pose_deliver(s, t, (int)age, e + 2); /* (zeros without a Gauss-Markov error) */
}

/* Sensors at step n (Sect. 8): pose at pose_rate_hz with latency and noise (and the truth's correlated
 * error, dropouts and jitter); accelerometer and rate gyro at accel_rate_hz, sample and hold, reading the
 * platform's acceleration at t_n under the command held until then: a (global, gravity excluded) or the
 * specific force R^T (a - g) in {C} (sensors.accel_specific_force); then the triads' scale factors and
 * misalignments, a first-order anti-alias filter, bias (random walk) and noise. */
static int sense(fss_sim *s, double t)
{
    const fss_model *m = s->m;
    const fss_sensor_def *sd = &m->def.sensors;
    double dt = m->def.sim.dt_s;
    int h = (int)(s->st.n % s->hist_n);
    memcpy(s->hist[h], s->st.y + PY_T, 3 * sizeof(double));
    memcpy(s->hist[h] + 3, s->st.y + PY_PHI, 3 * sizeof(double));
    s->st.meas.t_s = t;
    s->st.meas.pose_new = s->st.meas.accel_new = 0;
    if (t + 1e-9 * dt >= (double)s->st.next_pose_k / sd->pose_rate_hz) {
        s->st.next_pose_k++;
        pose_sample(s, t);
    }
    if (s->st.pose_pending && !s->st.meas.pose_new) pose_deliver_queued(s, t);
    if (t + 1e-9 * dt >= (double)s->st.next_accel_k / sd->accel_rate_hz) {
        s->st.next_accel_k++;
        double acc[6];
        double T = t - s->st.t_prev; /* time since the last sample (0 at the first) */
        if (sd->accel_sampling == FSS_ACCEL_INSTANT) {
            /* the acceleration at t_n under the command held until then */
            int st = evaluate(s, t, s->st.y, &s->st.exec, s->st.wind_force, &s->st.ev2);
            if (st) return st;
            memcpy(acc, s->st.ev2.acc, sizeof acc);
        } else {
            /* the mean acceleration over the last sample period: (v(t_n) - v(t_n - T)) / T; the
             * system was at rest before t = 0 */
            for (int i = 0; i < 6; i++) {
                double v = s->st.y[PY_V + i];
                acc[i] = T > 0 ? (v - s->st.v_prev[i]) / T : 0.0;
                s->st.v_prev[i] = v;
            }
        }
        s->st.t_prev = t;
        /* what the instruments sense: 0..2 accelerometer, 3..5 angular accelerometer, 6..8 gyro */
        double R[3][3], u[9];
        if (s->st.locked) /* the step's rotation, already there (fss_sim_step): the same bits */
            memcpy(R, s->st.ev.R, sizeof R);
        else
            platform_rotation(&s->P, s->st.y + PY_PHI, R);
        m3 Rm = m3_load(CM33(R));
        v3 a = v3_load(acc);
        if (sd->accel_specific_force) a = m3_tmulv(Rm, v3_sub(a, v3_load(m->def.gravity_mps2)));
        v3_store(a, u);
        memcpy(u + 3, acc + 3, 3 * sizeof(double));
        v3_store(m3_tmulv(Rm, v3_load(s->st.y + PY_W)), u + 6);
        /* the truth's triads: diag(scale) exp([theta]x)^T (sensors.*_scale_factor, *_misalignment_rad) */
        if (s->triad_a) v3_store(m3_mulv(m3_load(CM33(s->Ma)), v3_load(u)), u);
        if (s->triad_g) v3_store(m3_mulv(m3_load(CM33(s->Mg)), v3_load(u + 6)), u + 6);
        if (sd->accel_bandwidth_hz > 0) {
            /* first-order low-pass, discretised at the sample period (started at the first sample) */
            double al = s->st.sens_filt_started ? 1.0 - exp(-2.0 * M_PI * sd->accel_bandwidth_hz * T) : 1.0;
            for (int i = 0; i < 9; i++) s->st.sens_filt[i] += al * (u[i] - s->st.sens_filt[i]);
            s->st.sens_filt_started = 1;
            memcpy(u, s->st.sens_filt, sizeof u);
        }
        if (T > 0) /* bias random walks */
            for (int i = 0; i < 3; i++) {
                if (sd->accel_bias_walk_mps2_per_rts > 0)
                    s->st.acc_bias[i] += gsl_ran_gaussian(s->rng, sd->accel_bias_walk_mps2_per_rts * sqrt(T));
                if (sd->gyro_bias_walk_radps_per_rts > 0)
                    s->st.acc_bias[3 + i] += gsl_ran_gaussian(s->rng, sd->gyro_bias_walk_radps_per_rts * sqrt(T));
            }
        for (int i = 0; i < 3; i++) {
            s->st.meas.accel_mps2[i] = u[i] + s->st.acc_bias[i] +
                                    (sd->accel_noise_mps2 > 0 ? gsl_ran_gaussian(s->rng, sd->accel_noise_mps2) : 0.0);
            s->st.meas.accel_radps2[i] = u[3 + i] + (sd->accel_noise_radps2 > 0 ? gsl_ran_gaussian(s->rng, sd->accel_noise_radps2) : 0.0);
        }
        for (int i = 0; i < 3; i++)
            s->st.meas.gyro_radps[i] = u[6 + i] + s->st.acc_bias[3 + i] +
                                    (sd->gyro_noise_radps > 0 ? gsl_ran_gaussian(s->rng, sd->gyro_noise_radps) : 0.0);
        s->st.meas.accel_new = 1;
    }
    s->st.meas.thA_rad = s->st.in.ab[0];
    s->st.meas.thB_rad = s->st.in.ab[3];
    if (s->st.in.tracking) { /* the planned motion now (feedforward); w ~ J_l(phi) phi', eps ~ J_l(phi) phi'' */
        s->st.meas.ref_active = 1;
        m3 Jl = rot_left_jacobian(v3_load(s->st.ref + FSS_TRK_PHI));
        for (int i = 0; i < 3; i++) {
            s->st.meas.ref_offset_m[i] = s->st.ref[FSS_TRK_T + i] - m->def.cable.nominal_position_m[i];
            s->st.meas.ref_phi_rad[i] = s->st.ref[FSS_TRK_PHI + i];
            s->st.meas.ref_v_mps[i] = s->st.ref_d[FSS_TRK_T + i];
            s->st.meas.ref_a_mps2[i] = s->st.ref_dd[FSS_TRK_T + i];
        }
        v3_store(m3_mulv(Jl, v3_load(s->st.ref_d + FSS_TRK_PHI)), s->st.meas.ref_w_radps);
        v3_store(m3_mulv(Jl, v3_load(s->st.ref_dd + FSS_TRK_PHI)), s->st.meas.ref_e_radps2);
        double Rr[3][3];
        fss_platform_rotation(m, s->st.ref + FSS_TRK_PHI, Rr);
        memcpy(s->st.meas.ref_R, Rr, sizeof Rr);
    }
    memcpy(s->st.meas.sas_t_m, s->st.y + PY_SAS_T, 3 * sizeof(double));
    memcpy(s->st.meas.sas_rho_rad, s->st.y + PY_SAS_RHO, 3 * sizeof(double));
    memcpy(s->st.meas.sas_v_mps, s->st.y + PY_SAS_V, 3 * sizeof(double));
    memcpy(s->st.meas.sas_w_radps, s->st.y + PY_SAS_W, 3 * sizeof(double));
    return FSS_OK;
}

#endif
