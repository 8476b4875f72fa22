/* The truth's imperfections (docs/sim.md "Sensors", "Controllers"; docs/lqg.md "Late and lost poses"): each
 * against its own equation computed here independently (the pose's latency and jitter against the platform's
 * recorded state, the triads' transform by Rodrigues' formula, the Gauss-Markov error's variance and
 * correlation time, the dropout chain's loss fraction and burst length, the transport delay's interpolation,
 * the channels' gains), and the lqg estimator's handling of late and lost poses: fused at their measurement time
 * inside its history, counted outside it, never silently. Short runs. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fss/fss.h"
#include "fss/lqg.h"
#include "fss/sim.h"
#include "sim/sim_hooks.h"
#include "test.h"

#include "alloc_count.h"

/* ---- a probe: records every pose and inertial sample it is given, commands cmd(t) ---- */
enum { MAXP = 250000 };
typedef struct {
    long np, na;
    long *pose_n;        /* step of delivery */
    double *pose_time;   /* its measurement time */
    double (*pose)[6];   /* pose_t_m, pose_phi_rad */
    double (*acc)[6];    /* accel_mps2, gyro_radps */
    double dt;
    void (*cmd)(double t, fss_sas_command *c); /* NULL: zero */
    fss_sas_command *sent; /* the command of every step (NULL: not kept) */
    long nsent;
} probe;

static void probe_init(void *ctx, const fss_model *m)
{
    probe *p = ctx;
    p->np = p->na = p->nsent = 0;
    p->dt = m->def.sim.dt_s;
}

static void probe_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd)
{
    (void)m;
    probe *p = ctx;
    if (meas->pose_new && p->np < MAXP) {
        p->pose_n[p->np] = lround(meas->t_s / p->dt);
        p->pose_time[p->np] = meas->pose_time_s;
        memcpy(p->pose[p->np], meas->pose_t_m, 3 * sizeof(double));
        memcpy(p->pose[p->np] + 3, meas->pose_phi_rad, 3 * sizeof(double));
        p->np++;
    }
    if (meas->accel_new && p->na < MAXP) {
        memcpy(p->acc[p->na], meas->accel_mps2, 3 * sizeof(double));
        memcpy(p->acc[p->na] + 3, meas->gyro_radps, 3 * sizeof(double));
        p->na++;
    }
    memset(cmd, 0, sizeof *cmd);
    if (p->cmd) p->cmd(meas->t_s, cmd);
    if (p->sent && p->nsent < MAXP) p->sent[p->nsent++] = *cmd;
}

static probe *probe_new(void)
{
    probe *p = calloc(1, sizeof *p);
    p->pose_n = malloc(MAXP * sizeof *p->pose_n);
    p->pose_time = malloc(MAXP * sizeof *p->pose_time);
    p->pose = malloc(MAXP * sizeof *p->pose);
    p->acc = malloc(MAXP * sizeof *p->acc);
    p->sent = malloc(MAXP * sizeof *p->sent);
    return p;
}

static void probe_free(probe *p)
{
    free(p->pose_n), free(p->pose_time), free(p->pose), free(p->acc), free(p->sent), free(p);
}

/* the paper preset (wind, no noise), a user controller */
static fss_model_def quiet(double duration_s)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    d.control.kind = FSS_CONTROL_USER;
    d.sim.duration_s = duration_s;
    return d;
}

/* Run m with the probe, keeping the platform's pose at every step (x[n]: position, rotation vector). */
static fss_sim_summary run_probe(const fss_model *m, probe *p, double (*x)[6], long nx)
{
    fss_controller c = {.name = "probe", .init = probe_init, .update = probe_update, .ctx = p};
    fss_sim *s = test_sim_start(m, &c);
    long n = 0;
    for (;;) {
        fss_platform_state ps;
        fss_sim_platform(s, &ps);
        if (x && n < nx) {
            memcpy(x[n], ps.t_m, 3 * sizeof(double));
            memcpy(x[n] + 3, ps.phi_rad, 3 * sizeof(double));
        }
        if (!fss_sim_step(s)) break;
        n++;
    }
    fss_sim_summary sum;
    fss_sim_get_summary(s, &sum);
    fss_sim_free(s);
    return sum;
}

/* ---- the pose's latency: the pose delivered at t is the platform's at t - latency, to the step; with
 * jitter, at its stated measurement time, whose extra age is uniform on [0, jitter] ---- */
static void test_pose_latency(void)
{
    for (int jit = 0; jit < 2; jit++) {
        fss_model_def d = quiet(60);
        d.sensors.pose_latency_s = 0.24;
        d.sensors.pose_latency_jitter_s = jit ? 0.15 : 0;
        fss_model *m = test_model(&d);
        probe *p = probe_new();
        long nx = m->timing.steps + 1;
        double(*x)[6] = malloc((size_t)nx * sizeof *x);
        fss_sim_summary sum = run_probe(m, p, x, nx);
        double dt = d.sim.dt_s, age_sum = 0;
        long bad_time = 0, bad_value = 0, out_of_range = 0, ages[64] = {0}, overtaken = 0;
        for (long k = 0; k < p->np; k++) {
            long n = p->pose_n[k], s = lround(p->pose_time[k] / dt), age = n - s;
            if (k > 0 && p->pose_time[k] < p->pose_time[k - 1]) overtaken++;
            if (fabs(p->pose_time[k] - (n * dt - age * dt)) > 0) bad_time++; /* a step time, exactly */
            if (age < 24 || age > 24 + 15 + 4) out_of_range++;                 /* latency, jitter, the queue's wait */
            if (age < 64) ages[age]++;
            age_sum += (double)(age - 24);
            const double *q = s >= 0 ? x[s] : x[0]; /* before t = 0: the initial pose */
            for (int i = 0; i < 3; i++)
                if (p->pose[k][i] != q[i] - d.cable.nominal_position_m[i] || p->pose[k][3 + i] != q[3 + i]) bad_value++;
        }
        CHECK(p->np > 500 && sum.poses_delivered == p->np && sum.poses_lost == 0);
        CHECK_MSG(bad_time == 0 && bad_value == 0 && out_of_range == 0, "jitter %d: %ld times, %ld values, %ld ages wrong",
                  jit, bad_time, bad_value, out_of_range);
        if (!jit) {
            CHECK(ages[24] == p->np);
            CHECK(sum.poses_sampled == p->np);
        } else {
            /* extra age round(U(0, 0.15) / dt): 0 and 15 half as likely as 1..14; mean 7.5 steps (the queue's wait
             * adds a little where two poses come due at one step: not with jitter below a pose period) */
            double mean = age_sum / (double)p->np;
            NEAR(mean, 7.5, 0.6);
            CHECK(ages[24] > 0 && ages[24 + 15] > 0 && ages[24 + 7] > ages[24]);
            CHECK(sum.poses_sampled - sum.poses_delivered <= 2); /* (on their way at the end) */
            CHECK(overtaken > 0); /* jitter beyond a pose period: later samples overtake earlier ones */
            printf("latency 0.24 s with 0.15 s jitter: %ld poses (%ld overtaken), mean extra age %.2f steps (7.5 expected)\n",
                   p->np, overtaken, mean);
        }
        free(x);
        probe_free(p);
        free(m);
    }
}

/* ---- dropouts: counted exactly (the sensor's count against the gaps the controller sees), and the chain's
 * loss fraction p L / (1 + p L) and mean burst length L ---- */
static void test_pose_dropouts(void)
{
    fss_model_def d = quiet(200);
    d.wind.area_m2 = 0;
    d.sensors.pose_rate_hz = 100; /* a sample every step */
    d.sensors.pose_dropout_probability = 0.3;
    d.sensors.pose_dropout_burst_samples = 4;
    fss_model *m = test_model(&d);
    probe *p = probe_new();
    fss_sim_summary sum = run_probe(m, p, NULL, 0);
    /* the gaps between the measurement times the controller was given */
    long lost = 0, bursts = 0, prev = -1, last = lround(p->pose_time[p->np - 1] / d.sim.dt_s);
    for (long k = 0; k < p->np; k++) {
        long s = lround(p->pose_time[k] / d.sim.dt_s), gap = s - prev - 1;
        if (gap > 0) lost += gap, bursts++;
        prev = s;
    }
    long tail = sum.poses_sampled - 1 - last; /* lost after the last delivered one */
    CHECK(sum.poses_delivered == p->np);
    CHECK_MSG(sum.poses_lost == lost + tail, "summary %ld lost, the controller saw %ld (+%ld at the end)", sum.poses_lost,
              lost, tail);
    CHECK(sum.poses_sampled == sum.poses_delivered + sum.poses_lost);
    double pL = 0.3 * 4, frac = (double)sum.poses_lost / (double)sum.poses_sampled, mean_burst = (double)lost / (double)bursts;
    NEAR(frac, pL / (1 + pL), 0.03);
    NEAR(mean_burst, 4.0, 0.35);
    printf("dropouts p = 0.3, burst 4: %ld of %ld lost (%.3f, %.3f expected), mean burst %.2f (4 expected)\n", sum.poses_lost,
           sum.poses_sampled, frac, pL / (1 + pL), mean_burst);
    probe_free(p);
    free(m);
}

/* ---- correlated pose error: a first-order Gauss-Markov process per axis, its variance and correlation time
 * from a long series (the platform at rest: the pose reads the error alone) ---- */
static void test_pose_gauss_markov(void)
{
    fss_model_def d = quiet(800);
    d.wind.area_m2 = 0;
    d.sensors.pose_rate_hz = 100;
    const double sig[6] = {1e-3, 2e-3, 0.5e-3, 1e-4, 2e-4, 3e-4}, tau[6] = {0.5, 0.25, 1, 0.5, 0.25, 0.4};
    for (int i = 0; i < 3; i++) {
        d.sensors.pose_gm_sigma_m[i] = sig[i], d.sensors.pose_gm_tau_s[i] = tau[i];
        d.sensors.pose_gm_sigma_rad[i] = sig[3 + i], d.sensors.pose_gm_tau_rot_s[i] = tau[3 + i];
    }
    fss_model *m = test_model(&d);
    probe *p = probe_new();
    run_probe(m, p, NULL, 0);
    CHECK(p->np > 79000);
    for (int i = 0; i < 6; i++) {
        double mean = 0, var = 0, c = 0;
        long n = p->np, lag = lround(tau[i] / d.sim.dt_s);
        for (long k = 0; k < n; k++) mean += p->pose[k][i];
        mean /= (double)n;
        for (long k = 0; k < n; k++) var += (p->pose[k][i] - mean) * (p->pose[k][i] - mean);
        var /= (double)n;
        for (long k = 0; k + lag < n; k++) c += (p->pose[k][i] - mean) * (p->pose[k + lag][i] - mean);
        c /= (double)(n - lag) * var;
        double tau_est = -tau[i] / log(c);
        /* 800 s is 800..3200 correlation times: the std within ~5 standard errors (sqrt(tau / 2 T)) */
        NEAR_REL(sqrt(var), sig[i], 0.12);
        NEAR_REL(tau_est, tau[i], 0.15);
        printf("Gauss-Markov axis %d: std %.4g (%.4g), correlation time %.3g s (%.3g)\n", i, sqrt(var), sig[i], tau_est, tau[i]);
    }
    probe_free(p);
    free(m);
}

/* ---- the triads: reading = diag(scale) exp([theta]x)^T x_true (Rodrigues' formula here), against the ideal
 * triads' readings of the same motion ---- */
static void rodrigues(const double th[3], double R[3][3])
{
    double a = sqrt(th[0] * th[0] + th[1] * th[1] + th[2] * th[2]), k[3] = {0, 0, 0};
    if (a > 0)
        for (int i = 0; i < 3; i++) k[i] = th[i] / a;
    double K[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}}, K2[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            K2[i][j] = 0;
            for (int q = 0; q < 3; q++) K2[i][j] += K[i][q] * K[q][j];
        }
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R[i][j] = (i == j) + sin(a) * K[i][j] + (1 - cos(a)) * K2[i][j];
}

static void test_triads(void)
{
    fss_model_def d = quiet(20);
    d.sensors.accel_specific_force = 1; /* the specific force in {C} (gravity through the tilt) */
    fss_model *m0 = test_model(&d);
    const double ka[3] = {1.02, 0.97, 1.005}, ta[3] = {0.01, -0.02, 0.03}, kg[3] = {0.95, 1.1, 1.0}, tg[3] = {-0.03, 0, 0.05};
    memcpy(d.sensors.accel_scale_factor, ka, sizeof ka), memcpy(d.sensors.accel_misalignment_rad, ta, sizeof ta);
    memcpy(d.sensors.gyro_scale_factor, kg, sizeof kg), memcpy(d.sensors.gyro_misalignment_rad, tg, sizeof tg);
    fss_model *m1 = test_model(&d);
    probe *p0 = probe_new(), *p1 = probe_new();
    run_probe(m0, p0, NULL, 0);
    run_probe(m1, p1, NULL, 0);
    double Ra[3][3], Rg[3][3], err = 0, scale = 0, moved = 0;
    rodrigues(ta, Ra);
    rodrigues(tg, Rg);
    CHECK(p0->na == p1->na && p0->na > 1000);
    for (long k = 0; k < p0->na; k++)
        for (int q = 0; q < 2; q++) {
            const double *kk = q ? kg : ka, *x = p0->acc[k] + 3 * q;
            double (*R)[3] = q ? Rg : Ra;
            for (int i = 0; i < 3; i++) {
                double y = 0;
                for (int j = 0; j < 3; j++) y += kk[i] * R[j][i] * x[j]; /* diag(k) R^T x */
                err = fmax(err, fabs(p1->acc[k][3 * q + i] - y));
                scale = fmax(scale, fabs(y));
                moved = fmax(moved, fabs(p1->acc[k][3 * q + i] - x[i]));
            }
        }
    CHECK_MSG(err <= 1e-14 * scale, "triads: reading - diag(k) R^T x = %.3g (of %.3g)", err, scale);
    CHECK(moved > 1e-3 * scale); /* (the imperfection acts) */
    /* the unmodelled bias: added to the reading, on top of the calibrated one */
    d = quiet(20);
    d.wind.area_m2 = 0;
    d.sensors.accel_bias_mps2[0] = 1e-4;
    d.sensors.accel_bias_unmodelled_mps2[0] = 9.80665e-3;
    d.sensors.gyro_bias_unmodelled_radps[2] = -2e-6;
    fss_model *m2 = test_model(&d);
    probe *p2 = probe_new();
    run_probe(m2, p2, NULL, 0);
    NEAR(p2->acc[p2->na - 1][0], 1e-4 + 9.80665e-3, 1e-12);
    NEAR(p2->acc[p2->na - 1][5], -2e-6, 1e-15);
    probe_free(p0), probe_free(p1), probe_free(p2);
    free(m0), free(m1), free(m2);
}

/* ---- the actuator: the executed command is the commanded one control.delay_s + sas.transport_delay_s late,
 * (1 - f) c_(n-k) + f c_(n-k-1) for k + f steps, times each channel's gain ---- */
static void cmd_wave(double t, fss_sas_command *c)
{
    c->a_mps2[0] = 0.01 * sin(3.0 * t) + 0.002 * t;
    c->a_mps2[1] = -0.02 * cos(1.7 * t);
    c->a_mps2[2] = 0.005;
    c->e_radps2[0] = 1e-4;
    c->e_radps2[1] = -2e-4;
    c->e_radps2[2] = 3e-4;
}

static void test_actuator(void)
{
    const double delays[3] = {0.03, 0.025, 0.0137};
    for (int q = 0; q < 3; q++) {
        fss_model_def d = quiet(3);
        d.control.delay_s = 0.01;
        d.sas.transport_delay_s = delays[q];
        const double g[6] = {0.4, 1.7, 1.0, 0.5, 2.0, 1.25};
        memcpy(d.sas.actuator_gain, g, sizeof g);
        fss_model *m = test_model(&d);
        probe *p = probe_new();
        p->cmd = cmd_wave;
        fss_controller c = {.name = "probe", .init = probe_init, .update = probe_update, .ctx = p};
        fss_sim *s = test_sim_start(m, &c);
        double td = delays[q] / d.sim.dt_s; /* in steps, after the computation delay's one */
        long k = 1 + (long)floor(td + 1e-9), n = 0;
        double f = td - floor(td + 1e-9), err = 0, tau = 1 + td;
        if (f < 1e-9) f = 0;
        while (fss_sim_step(s)) {
            const fss_sim_record *r = fss_sim_last(s);
            for (int i = 0; i < 3; i++) {
                double a = n - k >= 0 ? p->sent[n - k].a_mps2[i] : 0, b = n - k - 1 >= 0 ? p->sent[n - k - 1].a_mps2[i] : 0;
                err = fmax(err, fabs(r->sas_cmd_a_mps2[i] - g[i] * ((1 - f) * a + f * b)));
            }
            n++;
        }
        CHECK_MSG(err < 1e-16, "transport delay %g s: executed - delayed command = %.3g", delays[q], err);
        /* the angular channels: the SAS's angular velocity integrates g e over the steps it was executed */
        double tP[3], rho[3], vP[3], wP[3];
        fss_sim_sas(s, tP, rho, vP, wP);
        double tw = (n - tau) * d.sim.dt_s, e0[3] = {1e-4, -2e-4, 3e-4};
        for (int i = 0; i < 3; i++) NEAR_REL(wP[i], g[3 + i] * e0[i] * tw, 1e-9);
        fss_sim_free(s);
        probe_free(p);
        free(m);
    }
}

/* The same loop twice: the analysed loop of the truth's whole-step transport delay is that of the computation
 * delay (the dynamic law reads neither), and a channel gain g that of the law's gain g lambda. */
static void test_actuator_in_the_loop(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    d.control.kind = FSS_CONTROL_DYNAMIC;
    fss_model_def a = d, b = d, c = d, e = d;
    a.control.delay_s = 0.02;
    b.sas.transport_delay_s = 0.02;
    for (int k = 0; k < 6; k++) c.sas.actuator_gain[k] = 0.5;
    e.control.gain = e.control.gain_rot = 0.5 * d.control.gain;
    fss_model *ma = test_model(&a), *mb = test_model(&b), *mc = test_model(&c), *me = test_model(&e);
    fss_stability sa, sb, sc, se;
    char err[512];
    CHECK(fss_closed_loop_stability(ma, &sa, err, sizeof err) == FSS_OK);
    CHECK(fss_closed_loop_stability(mb, &sb, err, sizeof err) == FSS_OK);
    CHECK(fss_closed_loop_stability(mc, &sc, err, sizeof err) == FSS_OK);
    CHECK(fss_closed_loop_stability(me, &se, err, sizeof err) == FSS_OK);
    CHECK(sa.max_growth_rate_per_s == sb.max_growth_rate_per_s);
    NEAR(sc.max_growth_rate_per_s, se.max_growth_rate_per_s, 1e-9);
    printf("dynamic law: growth %.6g 1/s with 20 ms computation delay, %.6g with 20 ms transport delay; gain x0.5 %.6g, "
           "lambda x0.5 %.6g\n", sa.max_growth_rate_per_s, sb.max_growth_rate_per_s, sc.max_growth_rate_per_s,
           se.max_growth_rate_per_s);
    fss_stability_free(&sa), fss_stability_free(&sb), fss_stability_free(&sc), fss_stability_free(&se);
    free(ma), free(mb), free(mc), free(me);
}

/* ---- lqg designed on one model, run on another ---- */
static fss_sim_summary run_lqg(const fss_model *design, const fss_model *truth, double *est_rms_m)
{
    fss_controller c;
    char err[512];
    CHECK(fss_model_controller(design, &c, err, sizeof err) == FSS_OK);
    fss_sim *s = test_sim_start(truth, &c);
    double se = 0;
    long n = 0;
    for (;;) {
        fss_platform_state p;
        fss_sim_platform(s, &p);
        if (!fss_sim_step(s)) break;
        const double *xh = fss_lqg_estimate((const fss_lqg *)c.ctx); /* the estimate at the step's start */
        for (int i = 0; i < 3; i++) {
            double e = xh[i] - (p.t_m[i] - truth->def.cable.nominal_position_m[i]);
            se += e * e;
        }
        n++;
    }
    if (est_rms_m) *est_rms_m = sqrt(se / (double)(n > 0 ? n : 1));
    fss_sim_summary sum;
    fss_sim_get_summary(s, &sum);
    fss_sim_free(s);
    fss_controller_free(&c);
    return sum;
}

static fss_model_def physical_lqg(double duration_s)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    d.control.kind = FSS_CONTROL_LQG;
    d.sim.duration_s = duration_s;
    return d;
}

/* A late pose inside the history is fused at its measurement time (the estimate as good as on time); outside
 * it, or with the history cut to the latency, it is dropped and counted, and the run says so. */
static void test_late_poses(void)
{
    fss_model_def dd = physical_lqg(60), dt = dd, d0 = dd, dfar = dd;
    dt.sensors.pose_latency_s = 0.30; /* the truth's: 6 steps later than the design's 0.24 s */
    d0.control.lqg.latency_margin_s = 0; /* a design whose history is its latency alone (before: every design) */
    dfar.sensors.pose_latency_s = 0.40;  /* beyond the history of 0.34 s */
    fss_model *D = test_model(&dd), *T = test_model(&dt), *D0 = test_model(&d0), *F = test_model(&dfar);
    double e_on, e_fused, e_dropped, e_far;
    fss_sim_summary on = run_lqg(D, D, &e_on), fu = run_lqg(D, T, &e_fused), dr = run_lqg(D0, T, &e_dropped),
                    fa = run_lqg(D, F, &e_far);
    long received = fu.poses_delivered;
    CHECK(fu.pose_estimator && received > 500);
    CHECK(on.poses_late == 0 && on.poses_dropped == 0 && on.pose_fusion_lost_s == 0);
    CHECK(fu.poses_fused == received - fu.poses_before_start && fu.poses_late == fu.poses_fused && fu.poses_dropped == 0);
    CHECK(fu.pose_fusion_lost_s == 0);
    NEAR(fu.pose_fusion_gap_max_s, 0.30 + 0.09, 1e-9); /* the newest fused pose's age just before the next one */
    CHECK(dr.poses_fused == 0 && dr.poses_dropped == received - dr.poses_before_start);
    CHECK(fa.poses_fused == 0 && fa.poses_dropped == fa.poses_delivered - fa.poses_before_start);
    CHECK(fa.pose_fusion_lost_s > 50 && dr.pose_fusion_lost_s > 50);
    CHECK(e_fused < 1.5 * e_on && e_dropped > 5 * e_fused && e_far > 5 * e_fused);
    printf("lqg (design latency 0.24 s): estimate error %.3f mm on time, %.3f mm with 0.30 s fused late, %.3f mm dropped; "
           "0.40 s: %.3f mm, %ld of %ld dropped, fusion lost %.1f s\n", e_on * 1e3, e_fused * 1e3, e_dropped * 1e3,
           e_far * 1e3, fa.poses_dropped, fa.poses_delivered, fa.pose_fusion_lost_s);
    free(D), free(T), free(D0), free(F);
}

/* Dropouts and jitter in the truth: every pose counted once (fused, dropped, before the start), losses from the
 * sensor's count, and the update never allocates. */
static void test_lost_poses(void)
{
    fss_model_def dd = physical_lqg(60), dt = dd;
    dt.sensors.pose_dropout_probability = 0.2;
    dt.sensors.pose_dropout_burst_samples = 8; /* bursts of 0.8 s on average */
    dt.sensors.pose_latency_jitter_s = 0.2;
    fss_model *D = test_model(&dd), *T = test_model(&dt);
    fss_sim_summary r = run_lqg(D, T, NULL);
    CHECK(r.poses_lost > 50);
    long pending = r.poses_sampled - r.poses_delivered - r.poses_lost; /* still on their way at the end */
    CHECK(pending >= 0 && pending <= 3);
    CHECK(r.poses_fused + r.poses_dropped + r.poses_before_start == r.poses_delivered);
    CHECK(r.poses_late > 0 && r.poses_dropped > 0 && r.pose_fusion_lost_s > 0 && r.pose_fusion_gap_max_s > 1.0);
    printf("dropouts 0.2 (bursts of 8) and 0.2 s jitter: %ld sampled, %ld lost, %ld fused (%ld late), %ld dropped, fusion lost "
           "%.1f s (longest %.2f s), terminal %.3f mm RMS\n", r.poses_sampled, r.poses_lost, r.poses_fused, r.poses_late,
           r.poses_dropped, r.pose_fusion_lost_s, r.pose_fusion_gap_max_s, r.terminal_error_rms_m * 1e3);
#ifdef HAVE_ALLOC_COUNT
    fss_controller c;
    char err[512];
    CHECK(fss_model_controller(D, &c, err, sizeof err) == FSS_OK);
    fss_sim *s = test_sim_start(T, &c);
    long before = alloc_count;
    for (int k = 0; k < 2000; k++) fss_sim_step(s);
    CHECK_MSG(alloc_count == before, "fss_sim_step allocated %ld times", alloc_count - before);
    fss_sim_free(s);
    fss_controller_free(&c);
#endif
    /* jitter beyond a pose period (later samples overtake earlier ones) inside a history long enough: every
     * pose fused, out of order too */
    fss_model_def dj = physical_lqg(60), dm = dj;
    dj.sensors.pose_latency_jitter_s = 0.15;
    dm.control.lqg.latency_margin_s = 0.2;
    fss_model *J = test_model(&dj), *M = test_model(&dm);
    fss_sim_summary jt = run_lqg(M, J, NULL);
    CHECK(jt.poses_dropped == 0 && jt.poses_fused == jt.poses_delivered - jt.poses_before_start && jt.poses_late > 100);
    CHECK(jt.pose_fusion_lost_s == 0);
    free(D), free(T), free(J), free(M);
}

/* Two late poses in either order give the same estimate, bit for bit: the older one, coming second, is fused at
 * its time and the re-run from it fuses the newer one again (without that, the newer one would be lost). */
static void feed(fss_controller *k, const fss_model *m, long n, const double *pose, long s_pose, fss_sas_command *cmd)
{
    fss_measurement meas;
    memset(&meas, 0, sizeof meas);
    double dt = m->def.sim.dt_s;
    meas.t_s = (double)n * dt;
    meas.accel_new = 1;
    for (int i = 0; i < 3; i++) {
        meas.accel_mps2[i] = -m->def.gravity_mps2[i] + 1e-3 * sin(0.37 * (double)n + i); /* a specific force */
        meas.gyro_radps[i] = 1e-5 * cos(0.21 * (double)n + i);
        meas.sas_t_m[i] = m->def.sas.nominal_position_m[i];
        meas.R_GB[i][i] = meas.ref_R[i][i] = 1;
    }
    if (pose) {
        meas.pose_new = 1;
        meas.pose_time_s = meas.t_s - (double)(n - s_pose) * dt;
        memcpy(meas.pose_t_m, pose, 3 * sizeof(double));
        memcpy(meas.pose_phi_rad, pose + 3, 3 * sizeof(double));
    }
    k->update(k->ctx, m, &meas, cmd);
}

static void test_out_of_order_exact(void)
{
    fss_model_def d = physical_lqg(10);
    fss_model *m = test_model(&d);
    fss_lqg *c[3];
    char err[512];
    for (int q = 0; q < 3; q++) CHECK(fss_lqg_create(m, &c[q], err, sizeof err) == FSS_OK);
    fss_controller k[3];
    for (int q = 0; q < 3; q++) {
        k[q] = fss_lqg_controller(c[q]);
        k[q].init(k[q].ctx, m);
    }
    const double P1[6] = {2e-3, -1e-3, 5e-4, 1e-4, -2e-4, 5e-5}, P2[6] = {-1e-3, 3e-3, -2e-4, -1e-4, 1e-4, 2e-5};
    fss_sas_command cmd[3];
    long n = 0;
    for (; n < 200; n++) /* on time: every 10 steps, 24 steps old */
        for (int q = 0; q < 3; q++) {
            double p0[6] = {1e-3 * sin(0.01 * (double)n), 0, 0, 0, 0, 0};
            feed(&k[q], m, n, n % 10 == 0 ? p0 : NULL, n - 24, &cmd[q]);
        }
    long s1 = n - 31, s2 = n - 27; /* two late poses between the on-time ones' steps (n - 24 - 10 k) */
    feed(&k[0], m, n, P1, s1, &cmd[0]), feed(&k[1], m, n, P2, s2, &cmd[1]), feed(&k[2], m, n, P1, s1, &cmd[2]);
    n++;
    feed(&k[0], m, n, P2, s2, &cmd[0]), feed(&k[1], m, n, P1, s1, &cmd[1]), feed(&k[2], m, n, NULL, 0, &cmd[2]);
    const double *x0 = fss_lqg_estimate(c[0]), *x1 = fss_lqg_estimate(c[1]), *x2 = fss_lqg_estimate(c[2]);
    double dmax = 0;
    for (int i = 0; i < FSS_LQG_NE; i++) dmax = fmax(dmax, fabs(x0[i] - x1[i]));
    CHECK_MSG(!memcmp(x0, x1, FSS_LQG_NE * sizeof(double)), "the estimates differ by %.3g", dmax);
    CHECK(memcmp(x0, x2, FSS_LQG_NE * sizeof(double)) != 0); /* (the second pose matters) */
    fss_lqg_pose_stats st;
    fss_lqg_pose_stats_get(c[1], &st);
    CHECK(st.fused == st.received - st.before_start && st.late == 2 && st.dropped == 0);
    for (int q = 0; q < 3; q++) fss_lqg_free(c[q]);
    free(m);
}

/* The truth-only fields are the truth's only: a design on a model with all of them set is the nominal design
 * (the same run, bit for bit, on any truth). Same seed, same bits; a copied simulation continues identically. */
static void set_all_imperfections(fss_model_def *d)
{
    fss_sensor_def *s = &d->sensors;
    s->accel_scale_factor[0] = 1.01, s->accel_misalignment_rad[1] = 1e-3;
    s->gyro_scale_factor[2] = 0.99, s->gyro_misalignment_rad[0] = -2e-3;
    s->accel_bias_unmodelled_mps2[0] = 1e-3, s->gyro_bias_unmodelled_radps[1] = 1e-6;
    s->pose_gm_sigma_m[0] = 1e-3, s->pose_gm_sigma_rad[2] = 1e-4;
    s->pose_dropout_probability = 0.1, s->pose_dropout_burst_samples = 3;
    s->pose_latency_jitter_s = 0.05;
    for (int k = 0; k < 6; k++) d->sas.actuator_gain[k] = 0.9;
    d->sas.transport_delay_s = 0.015;
}

static void test_truth_only(void)
{
    fss_model_def dd = physical_lqg(30), di = dd;
    set_all_imperfections(&di);
    fss_model *D = test_model(&dd), *DI = test_model(&di);
    fss_sim_summary a = run_lqg(D, DI, NULL), b = run_lqg(DI, DI, NULL), c = run_lqg(D, D, NULL);
    CHECK(a.steps > 0 && !memcmp(&a, &b, sizeof a));
    CHECK(a.terminal_error_rms_m != c.terminal_error_rms_m && a.poses_lost > 0);
    /* determinism and copies with every imperfection on (the queue, the chain and their stream) */
    fss_controller k1, k2;
    char err[512];
    CHECK(fss_model_controller(D, &k1, err, sizeof err) == FSS_OK && fss_model_controller(D, &k2, err, sizeof err) == FSS_OK);
    fss_sim *s1 = test_sim_start(DI, &k1), *s2 = test_sim_start(DI, &k2);
    for (int k = 0; k < 1234; k++) fss_sim_step(s1);
    CHECK(fss_sim_copy(s2, s1) == FSS_OK);
    while (fss_sim_step(s1)) fss_sim_step(s2);
    fss_sim_summary x, y;
    fss_sim_get_summary(s1, &x), fss_sim_get_summary(s2, &y);
    CHECK(!memcmp(&x, &y, sizeof x) && !memcmp(&x, &a, sizeof x));
    fss_sim_free(s1), fss_sim_free(s2);
    fss_controller_free(&k1), fss_controller_free(&k2);
    free(D), free(DI);
}

/* The truth's servo differs from the design's: the actuator lags by the truth's corner, the controller models
 * the design's (a different run from the design fitted to the truth). */
static void test_servo_design_truth(void)
{
    fss_model_def d = quiet(0.5);
    d.wind.area_m2 = 0;
    d.sas.servo_bandwidth_hz = 2;
    fss_model *m = test_model(&d);
    probe *p = probe_new();
    p->cmd = cmd_wave;
    fss_controller c = {.name = "probe", .init = probe_init, .update = probe_update, .ctx = p};
    fss_sim *s = test_sim_start(m, &c);
    double al = 1 - exp(-2 * M_PI * 2 * d.sim.dt_s), e = 0;
    long n = 0;
    while (fss_sim_step(s)) {
        e += al * (0.005 - e); /* the z channel's constant command */
        NEAR(fss_sim_last(s)->sas_cmd_a_mps2[2], e, 1e-15);
        n++;
    }
    fss_sim_free(s);
    probe_free(p);
    free(m);
    fss_model_def dd = physical_lqg(30), dt = dd;
    dt.sas.servo_bandwidth_hz = 2;
    fss_model *D = test_model(&dd), *T = test_model(&dt);
    fss_sim_summary a = run_lqg(D, T, NULL), b = run_lqg(T, T, NULL);
    CHECK(a.terminal_error_rms_m != b.terminal_error_rms_m);
    printf("SAS servo 2 Hz in the truth: lqg designed for 5 Hz %s at %.1f s (%.3f mm RMS); designed for 2 Hz %.3f mm RMS\n",
           a.diverged ? "diverged" : "ran to", a.diverged ? a.diverged_at_s : a.t_end_s, a.terminal_error_rms_m * 1e3,
           b.terminal_error_rms_m * 1e3);
    free(D), free(T);
}

/* Bad input names the field and the range. */
static void test_ranges(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    char err[512];
    static fss_model m;
    const char *bad[4][2] = {{"sensors.accel_scale_factor", "1,1,2"},
                             {"sensors.pose_dropout_burst_samples", "0.5"},
                             {"sas.transport_delay_s", "2"},
                             {"control.lqg.latency_margin_s", "-0.1"}};
    for (int k = 0; k < 4; k++) {
        d = fss_default_model_def(FSS_PRESET_PHYSICAL);
        int st = fss_model_def_set(&d, bad[k][0], bad[k][1], err, sizeof err);
        if (!st) st = fss_model_init(&m, &d, err, sizeof err);
        CHECK_MSG(st != FSS_OK && strstr(err, bad[k][0]), "%s=%s: %s", bad[k][0], bad[k][1], err);
    }
    d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    CHECK(fss_model_def_set(&d, "sas.actuator_gain", "1,1,1", err, sizeof err) != FSS_OK && strstr(err, "6 comma"));
}

int main(void)
{
    test_pose_latency();
    test_pose_dropouts();
    test_pose_gauss_markov();
    test_triads();
    test_actuator();
    test_actuator_in_the_loop();
    test_late_poses();
    test_out_of_order_exact();
    test_lost_poses();
    test_truth_only();
    test_servo_design_truth();
    test_ranges();
    printf("%d passed, %d failed\n", test_passed_, test_failed_);
    return test_failed_ ? 1 : 0;
}
