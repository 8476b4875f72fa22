/* The truth's faults (docs/sim.md, "Faults"): a pose outage (sensors.pose_outage_start_s, _duration_s) and a
 * saturated SAS leg (sas.leg_saturated, sas.leg_saturation_speed_mps), and lqg's graceful degradation under each.
 * The leg's rates against the full cabin kinematics (two formulations); the outage's poses counted against the
 * sampling times computed here; the limited leg's recorded rate against its limit; the other legs' accelerations
 * unchanged by the limit; the summary's counts against what the run recorded. Short runs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cabin/cabin_eval.h"
#include "control/lqg_internal.h"
#include "fss/design.h"
#include "fss/fss.h"
#include "fss/sim.h"
#include "math/rotation.h"
#include "sim/sim_internal.h"
#include "test.h"

#include "alloc_count.h"

/* ---- a probe: records the step of every pose it is given, commands a constant relative acceleration ---- */
typedef struct {
    long np, pose_n[4096];
    double dt, a[3], e[3];
} probe;

static void probe_init(void *ctx, const fss_model *m)
{
    probe *p = ctx;
    p->np = 0;
    p->dt = m->def.sim.dt_s;
}

static void probe_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd)
{
    (void)m;
    probe *p = ctx;
    if (meas->pose_new && p->np < 4096) p->pose_n[p->np++] = lround(meas->t_s / p->dt);
    memcpy(cmd->a_mps2, p->a, sizeof p->a);
    memcpy(cmd->e_radps2, p->e, sizeof p->e);
}

/* The leg's length, rate and acceleration map in {B} (cabin_sas_leg_rate) against the full cabin kinematics on a
 * moving, turning base (A.1-A.16 in the global frame): the leg's length does not see the base's motion. */
static void test_leg_rate_kinematics(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    fss_model *m = test_model(&d);
    fss_cabin_motion in;
    fss_cabin_motion_initial(m, &in);
    const double tC[3] = {0.3, -0.2, 0.1}, vC[3] = {0.05, -0.02, 0.03}, aC[3] = {0.4, 0.1, -0.2};
    const double wC[3] = {0.01, -0.02, 0.015}, eC[3] = {0.03, 0.02, -0.01};
    for (int i = 0; i < 3; i++) {
        in.tC_m[i] += tC[i], in.vC_mps[i] = vC[i], in.aC_mps2[i] = aC[i];
        in.wC_radps[i] = wC[i], in.eC_radps2[i] = eC[i];
    }
    in.thA_rad = 0.2, in.thA_radps = 0.01, in.thA_radps2 = -0.002;
    in.thB_rad = -0.1, in.thB_radps = -0.02, in.thB_radps2 = 0.003;
    const double tP[3] = {0.05, -0.08, 0.12}, vP[3] = {0.02, 0.03, -0.04}, aP[3] = {0.3, -0.5, 0.2};
    const double ang[3] = {0.03, -0.05, 0.08}, wP[3] = {0.04, -0.03, 0.05}, eP[3] = {-0.2, 0.1, 0.3};
    for (int i = 0; i < 3; i++) {
        in.tP_m[i] = m->def.sas.nominal_position_m[i] + tP[i], in.vP_mps[i] = vP[i], in.aP_mps2[i] = aP[i];
        in.angP_rad[i] = ang[i], in.wP_radps[i] = wP[i], in.eP_radps2[i] = eP[i];
    }
    fss_cabin_kin *k = malloc(sizeof *k);
    CHECK(fss_cabin_kinematics(m, &in, k) == FSS_OK);
    double BRP[3][3], acc[6] = {aP[0], aP[1], aP[2], eP[0], eP[1], eP[2]};
    m3_store(m3_mul(m3_transpose(m3_load(CM33(k->RB))), m3_load(CM33(k->RP))), BRP); /* B R_P = R_B^T G R_P */
    double worst[3] = {0, 0, 0};
    for (int i = 0; i < 6; i++) {
        double L, Ld, J[6], c;
        CHECK(cabin_sas_leg_rate(&m->def.sas, i, in.tP_m, CM33(BRP), vP, wP, &L, &Ld, J, &c) == FSS_OK);
        double Ldd = c;
        for (int j = 0; j < 6; j++) Ldd += J[j] * acc[j];
        NEAR(L, k->L_m[i], 1e-12);
        NEAR(Ld, k->Ldot_mps[i], 1e-12);
        NEAR(Ldd, k->Lddot_mps2[i], 1e-11);
        NEAR(J[0] * J[0] + J[1] * J[1] + J[2] * J[2], 1.0, 1e-14);
        worst[0] = fmax(worst[0], fabs(L - k->L_m[i]));
        worst[1] = fmax(worst[1], fabs(Ld - k->Ldot_mps[i]));
        worst[2] = fmax(worst[2], fabs(Ldd - k->Lddot_mps2[i]));
    }
    printf("leg rates in {B} against the full kinematics on a moving base: |dL| %.2g m, |dL'| %.2g m/s, |dL''| %.2g m/s^2\n",
           worst[0], worst[1], worst[2]);
    free(k);
    free(m);
}

/* Poses sampled at k / sensors.pose_rate_hz, t in [0, duration), of which those in [start, start + duration) */
static long samples_in(double rate, double a, double b)
{
    long n = 0;
    for (long k = 0; (double)k / rate < b - 1e-9; k++) n += (double)k / rate >= a - 1e-9;
    return n;
}

/* The outage: no pose delivered in the window, every other one delivered; the counts of the summary. With latency
 * jitter too (poses queued before the window and due in it are lost to it). */
static void test_pose_outage(void)
{
    const double T = 6.0, t0 = 2.0, dur = 1.5;
    for (int jit = 0; jit < 2; jit++) {
        fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
        d.sim.duration_s = T;
        d.sensors.pose_outage_start_s = t0;
        d.sensors.pose_outage_duration_s = dur;
        if (jit) d.sensors.pose_latency_jitter_s = 0.05;
        fss_model *m = test_model(&d);
        probe *p = calloc(1, sizeof *p);
        fss_controller c = {.name = "probe", .init = probe_init, .update = probe_update, .ctx = p};
        fss_sim *s = NULL;
        char err[512];
        CHECK_MSG(fss_sim_create(m, &c, &s, err, sizeof err) == FSS_OK, "%s", err);
        while (fss_sim_step(s)) {
        }
        fss_sim_summary sum;
        fss_sim_get_summary(s, &sum);
        double rate = d.sensors.pose_rate_hz, dt = d.sim.dt_s;
        long in_window = 0;
        for (long k = 0; k < p->np; k++) {
            double t = (double)p->pose_n[k] * dt;
            in_window += t >= t0 - 1e-9 && t < t0 + dur - 1e-9;
        }
        long expect_sampled = samples_in(rate, 0, T), expect_lost = samples_in(rate, t0, t0 + dur);
        CHECK_MSG(in_window == 0, "%ld poses delivered in the outage (jitter %d)", in_window, jit);
        CHECK_MSG(sum.poses_sampled == expect_sampled, "%ld sampled, %ld expected", sum.poses_sampled, expect_sampled);
        CHECK(expect_lost == 15);
        CHECK_MSG(sum.poses_lost == sum.poses_lost_outage && sum.pose_outage_events == 1, "%ld lost, %ld to the outage, %ld events",
                  sum.poses_lost, sum.poses_lost_outage, sum.pose_outage_events);
        long pending = sum.poses_sampled - sum.poses_delivered - sum.poses_lost; /* (jitter: still on their way at the end) */
        CHECK_MSG(jit ? pending >= 0 && pending <= 2 : pending == 0, "%ld poses neither delivered nor lost", pending);
        if (!jit) { /* without jitter exactly the window's samples, every other one delivered at its step */
            CHECK_MSG(sum.poses_lost_outage == expect_lost, "%ld lost, %ld expected", sum.poses_lost_outage, expect_lost);
            CHECK(p->np == expect_sampled - expect_lost && sum.poses_delivered == p->np);
        } else { /* the samples of the window, and those taken before it and due in it */
            CHECK(sum.poses_lost_outage >= expect_lost && sum.poses_lost_outage <= expect_lost + 2);
            CHECK(p->np == sum.poses_delivered && p->np >= expect_sampled - expect_lost - 3);
        }
        printf("pose outage [%g, %g) s%s: %ld of %ld poses delivered, %ld lost to it (%ld samples in the window), %ld event\n",
               t0, t0 + dur, jit ? " with 0.05 s jitter" : "", sum.poses_delivered, sum.poses_sampled, sum.poses_lost_outage,
               expect_lost, sum.pose_outage_events);
        fss_sim_free(s);
        free(p);
        free(m);
    }
    /* an outage after the run's end: none happened */
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    d.sim.duration_s = 1;
    d.sensors.pose_outage_start_s = 5;
    d.sensors.pose_outage_duration_s = 10;
    fss_model *m = test_model(&d);
    fss_sim_summary sum;
    char err[512];
    CHECK(fss_model_sim_run(m, &sum, NULL, NULL, err, sizeof err) == FSS_OK);
    CHECK(sum.pose_outage_events == 0 && sum.poses_lost == 0 && sum.poses_delivered == sum.poses_sampled);
    free(m);
}

/* A run of m with its own controller: the summary; the terminal error's RMS and max over [a, b) (m) */
typedef struct {
    double a, b, sum2, max;
    long n;
} window;

static void on_step(const fss_sim_record *r, void *user)
{
    window *w = user;
    for (int k = 0; k < 3; k++, w++)
        if (r->t_s >= w->a && r->t_s < w->b) {
            w->sum2 += r->terminal_error_norm_m * r->terminal_error_norm_m;
            w->max = fmax(w->max, r->terminal_error_norm_m);
            w->n++;
        }
}

static double rms(const window *w) { return w->n ? sqrt(w->sum2 / (double)w->n) : NAN; }

/* lqg on the physical preset at v10 = 4 m/s through a 10 s pose outage: it holds on the inertial sensors (not
 * diverged, bounded in the window) and recovers (after it, the error of the run without the outage). */
static void test_outage_lqg(void)
{
    const double t0 = 60, dur = 10, T = 120;
    double rms_after[2], max_in[2], rms_before[2];
    fss_sim_summary sums[2];
    for (int q = 0; q < 2; q++) {
        fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
        d.control.kind = FSS_CONTROL_LQG;
        d.wind.v10_mps = 4;
        d.sim.duration_s = T;
        d.sensors.pose_outage_start_s = t0;
        d.sensors.pose_outage_duration_s = q ? dur : 0;
        fss_model *m = test_model(&d);
        window w[3] = {{30, t0, 0, 0, 0}, {t0, t0 + dur, 0, 0, 0}, {t0 + dur + 10, T, 0, 0, 0}};
        char err[512];
        CHECK_MSG(fss_model_sim_run(m, &sums[q], on_step, w, err, sizeof err) == FSS_OK, "%s", err);
        rms_before[q] = rms(&w[0]), max_in[q] = w[1].max, rms_after[q] = rms(&w[2]);
        free(m);
    }
    const fss_sim_summary *o = &sums[1];
    CHECK(!sums[0].diverged && !o->diverged);
    CHECK(o->pose_outage_events == 1 && o->poses_lost_outage == 100 && o->poses_lost == 100);
    CHECK(o->poses_delivered == o->poses_sampled - 100 && sums[0].poses_lost == 0);
    /* the estimator's view: ~10 s without an expected pose, its newest fused pose 10 s + latency + a period old */
    CHECK_MSG(o->pose_fusion_lost_s > dur - 0.5 && o->pose_fusion_lost_s <= dur, "%g s", o->pose_fusion_lost_s);
    CHECK_MSG(o->pose_fusion_gap_max_s > dur && o->pose_fusion_gap_max_s < dur + 0.5, "%g s", o->pose_fusion_gap_max_s);
    CHECK(sums[0].pose_fusion_lost_s == 0);
    CHECK(rms_before[1] == rms_before[0]); /* the same run until the outage */
    CHECK_MSG(max_in[1] > max_in[0], "the outage must show: %g vs %g m", max_in[1], max_in[0]);
    CHECK_MSG(max_in[1] < 10e-3, "held on the inertial sensors: max %g m in the window", max_in[1]);
    CHECK_MSG(rms_after[1] < 1.5 * rms_after[0] && rms_after[1] < 1e-3, "recovered: %g m RMS after, %g without the outage",
              rms_after[1], rms_after[0]);
    printf("lqg, physical, v10 = 4 m/s, poses lost over [%g, %g) s: terminal error max %.2f mm in the window (%.2f without), "
           "%.3f mm RMS over [%g, %g) s (%.3f without); fusion lost %.2f s, longest gap %.2f s\n", t0, t0 + dur,
           max_in[1] * 1e3, max_in[0] * 1e3, rms_after[1] * 1e3, t0 + dur + 10, T, rms_after[0] * 1e3,
           o->pose_fusion_lost_s, o->pose_fusion_gap_max_s);
}

/* The limit itself, one step at a time: from the state of a run with a saturated leg, an executed acceleration
 * that would push that leg past its limit is changed so that the leg's acceleration brings its rate to the limit at
 * the step's end; nearest: by the smallest change (along J_i); legs: every other leg's acceleration as commanded. A
 * command that keeps the rate inside is left alone; the step does not allocate. */
static void test_leg_limit_step(void)
{
    for (int resp = 0; resp < 2; resp++) {
        fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
        d.sim.duration_s = 2;
        d.wind.v10_mps = 0;
        d.sas.leg_saturated = 3;
        d.sas.leg_saturation_speed_mps = 0.004;
        d.sas.leg_saturation_response = resp ? FSS_LEG_SATURATION_LEGS : FSS_LEG_SATURATION_NEAREST;
        fss_model *m = test_model(&d);
        probe *p = calloc(1, sizeof *p);
        p->a[0] = 0.02, p->a[1] = -0.01, p->e[2] = 0.004; /* moves every leg */
        fss_controller c = {.name = "probe", .init = probe_init, .update = probe_update, .ctx = p};
        fss_sim *s = NULL;
        char err[512];
        CHECK_MSG(fss_sim_create(m, &c, &s, err, sizeof err) == FSS_OK, "%s", err);
        for (int k = 0; k < 50; k++) fss_sim_step(s);
        /* the legs at the state of the next step */
        const double *y = s->st.y, h = d.sim.dt_s, v = 0.004;
        const int i = 2;
        double BRP[3][3], L, Ld[6], J[6][6], cc[6], dir[6] = {0.05, 0.03, -0.02, 0.01, -0.004, 0.006};
        m3_store(m3_mul(rot_exp(v3_load(y + PY_SAS_RHO)), s->st.in.comp.RP0), BRP);
        for (int j = 0; j < 6; j++)
            cabin_sas_leg_rate(&m->def.sas, j, y + PY_SAS_T, CM33(BRP), y + PY_SAS_V, y + PY_SAS_W, &L, &Ld[j], J[j], &cc[j]);
        double g = 0;
        for (int q = 0; q < 6; q++) g += J[i][q] * dir[q];
        /* alpha dir: leg 3's rate at the step's end would be 2 v (beyond), or 0 (inside) */
        for (int inside = 0; inside < 2; inside++) {
            double al = ((inside ? 0 : 2 * v) - Ld[i] - h * cc[i]) / (h * g), cmd[6], ex[6], Ldd0[6], Ldd1[6];
            for (int q = 0; q < 6; q++) cmd[q] = al * dir[q];
            long steps = s->st.leg_sat_steps;
            memcpy(s->st.exec.a_mps2, cmd, 3 * sizeof(double));
            memcpy(s->st.exec.e_radps2, cmd + 3, 3 * sizeof(double));
            sim_leg_saturate(s);
            memcpy(ex, s->st.exec.a_mps2, 3 * sizeof(double));
            memcpy(ex + 3, s->st.exec.e_radps2, 3 * sizeof(double));
            for (int j = 0; j < 6; j++) {
                Ldd0[j] = Ldd1[j] = cc[j];
                for (int q = 0; q < 6; q++) Ldd0[j] += J[j][q] * cmd[q], Ldd1[j] += J[j][q] * ex[q];
            }
            if (inside) {
                CHECK(memcmp(ex, cmd, sizeof ex) == 0 && s->st.leg_sat_steps == steps);
                continue;
            }
            NEAR(Ld[i] + h * Ldd0[i], 2 * v, 1e-12);
            NEAR(Ld[i] + h * Ldd1[i], v, 1e-12);
            CHECK(s->st.leg_sat_steps == steps + 1);
            double n2 = 0, dd = Ldd1[i] - Ldd0[i], worst = 0;
            for (int q = 0; q < 6; q++) n2 += J[i][q] * J[i][q];
            if (resp == 0) /* the change is J_i dd / |J_i|^2: along J_i, the smallest with J_i . change = dd */
                for (int q = 0; q < 6; q++) worst = fmax(worst, fabs(ex[q] - cmd[q] - J[i][q] * dd / n2));
            else /* every other leg as commanded */
                for (int j = 0; j < 6; j++)
                    if (j != i) worst = fmax(worst, fabs(Ldd1[j] - Ldd0[j]));
            CHECK_MSG(worst < 1e-12, "%s: %g", resp ? "legs" : "nearest", worst);
            double other = 0; /* how much the other legs' accelerations moved */
            for (int j = 0; j < 6; j++)
                if (j != i) other = fmax(other, fabs(Ldd1[j] - Ldd0[j]));
            printf("leg 3 limited to %g m/s (%s): its acceleration %+.4f -> %+.4f m/s^2, the others' moved by up to %.3g m/s^2\n",
                   v, resp ? "legs" : "nearest", Ldd0[i], Ldd1[i], other);
            if (resp == 0) CHECK(other > 1e-6); /* (nearest moves them; legs does not) */
        }
#ifdef HAVE_ALLOC_COUNT
        long a0 = alloc_count;
        for (int k = 0; k < 20; k++) fss_sim_step(s);
        CHECK_MSG(alloc_count == a0, "fss_sim_step allocated %ld times", alloc_count - a0);
#endif
        fss_sim_free(s);
        free(p);
        free(m);
    }
}

/* One leg's recorded rate and length over a run */
typedef struct {
    int leg;
    double max_rate, min_L, max_L, max_other;
    long steps_at;
    double v;
} leg_watch;

static void on_leg(const fss_sim_record *r, void *user)
{
    leg_watch *w = user;
    double x = fabs(r->leg_rate_mps[w->leg]);
    w->max_rate = fmax(w->max_rate, x);
    w->min_L = fmin(w->min_L, r->leg_length_m[w->leg]);
    w->max_L = fmax(w->max_L, r->leg_length_m[w->leg]);
    w->steps_at += x > 0.99 * w->v;
    for (int j = 0; j < 6; j++)
        if (j != w->leg) w->max_other = fmax(w->max_other, fabs(r->leg_rate_mps[j]));
}

/* lqg on the physical preset at v10 = 4 m/s with leg 1 limited to 2 mm/s and stuck, each response: the recorded
 * rate never beyond the limit (within the step's truncation), the run stable, the counts consistent. */
static fss_model_def leg_fault_def(int kind, int leg, double speed, int resp, double T)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    d.control.kind = kind;
    d.wind.v10_mps = 4;
    d.sim.duration_s = T;
    d.sas.leg_saturated = leg;
    d.sas.leg_saturation_speed_mps = speed;
    d.sas.leg_saturation_response = resp;
    return d;
}

static fss_sim_summary run_leg(double speed, int resp, leg_watch *w)
{
    fss_model_def d = leg_fault_def(FSS_CONTROL_LQG, speed >= 0, fmax(speed, 0), resp, 100);
    fss_model *m = test_model(&d);
    *w = (leg_watch){0, 0, INFINITY, -INFINITY, 0, 0, fmax(speed, 0)};
    fss_sim_summary sum;
    char err[512];
    CHECK_MSG(fss_model_sim_run(m, &sum, on_leg, w, err, sizeof err) == FSS_OK, "%s", err);
    CHECK(!sum.diverged && sum.t_end_s == d.sim.duration_s);
    free(m);
    return sum;
}

static void test_saturated_leg_lqg(void)
{
    leg_watch w;
    fss_sim_summary free_run = run_leg(-1, 0, &w);
    CHECK(free_run.leg_saturated_steps == 0 && free_run.leg_saturation_events == 0);
    CHECK_MSG(w.max_rate > 5 * 0.002, "the leg's own speed must exceed the limit tested: %g m/s", w.max_rate);
    printf("lqg, physical, v10 = 4 m/s, leg 1 free: max |L1'| %.3g mm/s, length range %.3g mm; terminal %.3f mm RMS "
           "(max %.2f), pointing %.3f arcmin RMS\n", w.max_rate * 1e3, (w.max_L - w.min_L) * 1e3,
           free_run.terminal_error_rms_m * 1e3, free_run.terminal_error_max_m * 1e3, free_run.pointing_error_rms_arcmin);
    const double speeds[2] = {0.002, 0};
    for (int resp = 0; resp < 2; resp++)
        for (int q = 0; q < 2; q++) {
            double v = speeds[q];
            fss_sim_summary sum = run_leg(v, resp, &w);
            /* m/s: the rate after an RK4 step with the acceleration held, O(h^2) of the leg's jerk (legs: the other
             * legs' fast motion makes it larger) */
            double tol = resp ? 5e-5 : 2e-6;
            CHECK_MSG(w.max_rate <= v + tol, "leg 1 at %g m/s, limit %g (%s)", w.max_rate, v, resp ? "legs" : "nearest");
            CHECK(sum.leg_saturated_steps > 0 && sum.leg_saturation_events > 0);
            CHECK(sum.leg_saturation_events <= sum.leg_saturated_steps && sum.leg_saturated_steps <= sum.steps);
            CHECK(w.max_other > 2 * v + tol); /* the other legs are not limited */
            if (v > 0) /* the leg at its limit in (about) the steps counted */
                CHECK_MSG(labs(w.steps_at - sum.leg_saturated_steps) < sum.leg_saturated_steps / 5 + 10, "%ld at the limit, %ld counted",
                          w.steps_at, sum.leg_saturated_steps);
            else /* stuck: its length stays, one entry for the whole run */
                CHECK_MSG(w.max_L - w.min_L < (resp ? 2e-5 : 1e-6) && sum.leg_saturation_events == 1, "a stuck leg moved %g m, %ld entries",
                          w.max_L - w.min_L, sum.leg_saturation_events);
            if (resp == 0) /* nearest: the other five legs keep the terminal where the requirement wants it */
                CHECK_MSG(sum.terminal_error_rms_m < 2 * free_run.terminal_error_rms_m && sum.pointing_error_rms_arcmin < 1,
                          "%g m, %g arcmin", sum.terminal_error_rms_m, sum.pointing_error_rms_arcmin);
            printf("lqg, physical, v10 = 4 m/s, leg 1 %s (%s): max |L1'| %.4g mm/s (others %.3g mm/s), length range %.3g mm, "
                   "%ld steps limited, %ld entries; terminal %.3f mm RMS (max %.2f), pointing %.3f arcmin RMS, %s\n",
                   v > 0 ? "limited to 2 mm/s" : "stuck", resp ? "legs" : "nearest", w.max_rate * 1e3, w.max_other * 1e3,
                   (w.max_L - w.min_L) * 1e3, sum.leg_saturated_steps, sum.leg_saturation_events, sum.terminal_error_rms_m * 1e3,
                   sum.terminal_error_max_m * 1e3, sum.pointing_error_rms_arcmin, sum.diverged ? "DIVERGED" : "stable");
        }
}

/* The leg monitor's reconfiguration (lqg_leg_project) in closed form: the command changed along J alone, by the
 * multiple that gives J . u = want; a J along one axis changes that axis only; J = 0 leaves u. */
static void test_leg_project(void)
{
    double u[6] = {1, 2, 3, 4, 5, 6}, J1[6] = {0, 0, 2, 0, 0, 0};
    lqg_leg_project(J1, 10, u);
    const double want1[6] = {1, 2, 5, 4, 5, 6}; /* 2 u_z = 10 */
    for (int k = 0; k < 6; k++) NEAR(u[k], want1[k], 1e-15);
    const double J[6] = {0.31, -0.52, 0.8, 0.21, -0.13, 0.44}, u0[6] = {0.02, -0.01, 0.005, 0.003, 0.001, -0.002};
    const double want = -0.0123;
    double n2 = 0, ju0 = 0, ju = 0;
    memcpy(u, u0, sizeof u);
    lqg_leg_project(J, want, u);
    for (int k = 0; k < 6; k++) n2 += J[k] * J[k], ju0 += J[k] * u0[k], ju += J[k] * u[k];
    NEAR(ju, want, 1e-17);
    for (int k = 0; k < 6; k++) NEAR(u[k] - u0[k], (want - ju0) / n2 * J[k], 1e-17);
    const double zero[6] = {0};
    memcpy(u, u0, sizeof u);
    lqg_leg_project(zero, 1, u);
    CHECK(!memcmp(u, u0, sizeof u));
}

/* robust on the physical preset at v10 = 4 m/s, T s, a leg (1..6; 0: none) limited to speed with the response legs
 * (each leg servoed on its own, unaware of the limit), the leg monitor on or off */
static fss_sim_summary run_monitor(int leg, double speed, int monitor, double T)
{
    fss_model_def d = leg_fault_def(FSS_CONTROL_ROBUST, leg, speed, FSS_LEG_SATURATION_LEGS, T);
    d.control.robust.leg_fault_detection = monitor;
    fss_model *m = test_model(&d);
    fss_sim_summary sum;
    char err[512];
    CHECK_MSG(fss_model_sim_run(m, &sum, NULL, NULL, err, sizeof err) == FSS_OK, "%s", err);
    free(m);
    return sum;
}

/* The leg monitor (docs/lqg.md, "A stuck leg"): a stuck leg (1 and 4) and one limited to 2 mm/s are declared
 * limited, the right one, within a second; the run then stays within the legs' stroke and meets the requirement with
 * a margin (without the monitor the same stuck leg takes a leg to its stroke: the run stops); no detection in the
 * nominal run. */
static void test_leg_monitor(void)
{
    const fss_model_def d0 = fss_default_model_def(FSS_PRESET_PHYSICAL);
    const double tp = d0.control.robust.leg_fault_persistence_s, T = 120;
    CHECK(d0.control.robust.leg_fault_detection && !d0.control.lqg.leg_fault_detection);
    fss_sim_summary nom = run_monitor(0, 0, 1, T);
    CHECK(!nom.diverged && nom.leg_fault_detected == 0 && isnan(nom.leg_fault_detected_at_s));
    printf("robust, physical, v10 = 4 m/s, %g s, no fault: terminal %.3f mm RMS, pointing %.3f arcmin, no leg declared\n", T,
           nom.terminal_error_rms_m * 1e3, nom.pointing_error_rms_arcmin);
    const struct {
        int leg;
        double v;
    } cases[3] = {{1, 0}, {4, 0}, {1, 0.002}};
    for (int q = 0; q < 3; q++) {
        fss_sim_summary sum = run_monitor(cases[q].leg, cases[q].v, 1, T);
        double v = cases[q].v;
        CHECK_MSG(sum.leg_fault_detected == cases[q].leg, "leg %d declared, %d limited", sum.leg_fault_detected, cases[q].leg);
        CHECK_MSG(sum.leg_fault_detected_at_s >= tp && sum.leg_fault_detected_at_s < tp + (v > 0 ? 1.5 : 0.5), "at %g s",
                  sum.leg_fault_detected_at_s);
        /* its limit as measured: the leg's own rate while it fell short (stuck: the step's truncation, test above) */
        CHECK_MSG(sum.leg_fault_limit_mps >= 0.9 * v && sum.leg_fault_limit_mps <= v + 1e-4, "limit %g m/s, truth %g",
                  sum.leg_fault_limit_mps, v);
        CHECK(!sum.diverged && sum.t_end_s == T && sum.limit_steps[1] == 0 && sum.workspace_violations == 0);
        CHECK_MSG(sum.pointing_error_rms_arcmin < 1 && sum.terminal_error_rms_m < 1.5 * nom.terminal_error_rms_m,
                  "%g arcmin, %g m", sum.pointing_error_rms_arcmin, sum.terminal_error_rms_m);
        printf("robust, leg %d %s (legs): declared at %.2f s (limit %.3g mm/s); terminal %.3f mm RMS, pointing %.3f arcmin, "
               "SAS max %.1f mm\n", cases[q].leg, v > 0 ? "limited to 2 mm/s" : "stuck", sum.leg_fault_detected_at_s,
               sum.leg_fault_limit_mps * 1e3, sum.terminal_error_rms_m * 1e3, sum.pointing_error_rms_arcmin,
               sum.sas_displacement_max_m * 1e3);
    }
    fss_sim_summary off = run_monitor(1, 0, 0, T);
    CHECK_MSG(off.diverged && off.diverged_reason == FSS_DIVERGED_LEG_STROKE && off.leg_fault_detected == 0,
              "without the monitor: diverged %d (%s)", off.diverged, fss_diverged_reason_name(off.diverged_reason));
    printf("robust, leg 1 stuck (legs), no monitor: %s at %.1f s\n", fss_diverged_reason_name(off.diverged_reason),
           off.diverged_at_s);
}

/* A run copied after the declaration continues bit for bit as the original (the monitor's state is the controller's
 * run state), and its steps do not allocate. */
static void test_leg_monitor_copy(void)
{
    fss_model_def d = leg_fault_def(FSS_CONTROL_ROBUST, 2, 0, FSS_LEG_SATURATION_LEGS, 10);
    fss_model *m = test_model(&d);
    fss_sim *a = NULL, *b = NULL;
    char err[512];
    CHECK_MSG(fss_model_sim_create(m, &a, err, sizeof err) == FSS_OK && fss_model_sim_create(m, &b, err, sizeof err) == FSS_OK,
              "%s", err);
    for (int k = 0; k < 200; k++) fss_sim_step(a);
    CHECK(fss_sim_copy(b, a) == FSS_OK);
#ifdef HAVE_ALLOC_COUNT
    long a0 = alloc_count;
#endif
    int same = 1;
    for (int k = 0; k < 300; k++) {
        fss_sim_step(a);
        fss_sim_step(b);
        same &= !memcmp(fss_sim_last(a)->terminal_error_m, fss_sim_last(b)->terminal_error_m, 3 * sizeof(double));
    }
#ifdef HAVE_ALLOC_COUNT
    CHECK_MSG(alloc_count == a0, "fss_sim_step allocated %ld times", alloc_count - a0);
#endif
    fss_sim_summary sa, sb;
    fss_sim_get_summary(a, &sa);
    fss_sim_get_summary(b, &sb);
    CHECK(same && sa.leg_fault_detected == 2 && sb.leg_fault_detected == 2);
    CHECK(sa.leg_fault_detected_at_s == sb.leg_fault_detected_at_s && sa.leg_fault_detected_at_s < 2);
    fss_sim_free(a);
    fss_sim_free(b);
    free(m);
}

/* Bad values name the field; a fault the run cannot apply is refused. */
static void test_fault_ranges(void)
{
    static const char *const bad[][2] = {{"sensors.pose_outage_start_s", "-1"}, {"sensors.pose_outage_duration_s", "-0.5"},
                                         {"sas.leg_saturated", "7"},            {"sas.leg_saturated", "-1"},
                                         {"sas.leg_saturated", "1.5"},          {"sas.leg_saturation_speed_mps", "-0.001"},
                                         {"control.robust.leg_fault_accel_mps2", "0"}, {"control.lqg.leg_fault_persistence_s", "-1"}};
    char err[512];
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
        int st = fss_model_def_set(&d, bad[k][0], bad[k][1], err, sizeof err);
        CHECK_MSG(st != FSS_OK && strstr(err, bad[k][0]), "%s=%s: %s", bad[k][0], bad[k][1], err);
    }
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    d.control.kind = FSS_CONTROL_KINEMATIC;
    d.control.kinematic_mode = FSS_KIN_CONTINUOUS;
    d.sas.leg_saturated = 2;
    fss_model *m = test_model(&d);
    fss_sim *s = NULL;
    CHECK(fss_sim_create(m, NULL, &s, err, sizeof err) == FSS_ERR_INVALID && strstr(err, "sas.leg_saturated") && !s);
    free(m);
}

int main(void)
{
    test_leg_rate_kinematics();
    test_pose_outage();
    test_outage_lqg();
    test_leg_limit_step();
    test_saturated_leg_lqg();
    test_leg_project();
    test_leg_monitor();
    test_leg_monitor_copy();
    test_fault_ranges();
    printf("%d passed, %d failed\n", test_passed_, test_failed_);
    return test_failed_ ? 1 : 0;
}
