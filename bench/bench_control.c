/* Cost of one control update as an embedded, real-time loop would call it at 100 Hz:
 * 1. the built-in dynamic controller (Sect. 8.2): a new accelerometer sample, then update();
 *    nanoseconds per update (wall clock, median of 7 batches);
 * 2. the lqg and the robust controller (fss/lqg.h, docs/lqg.md) in the physical preset, fed by the
 *    simulated sensors of a Davenport-wind run: each update() is timed inside a user controller that wraps
 *    the public controller (the run is that of control.kind = lqg, tests/test_control.c); median,
 *    99th percentile and maximum, over all updates and over those at which a (late) pose arrives
 *    and the estimator re-runs its latency window, and (robust) during its initial alignment; with a
 *    truth pose latency (third argument, s) other than the design's 0.24 s, the poses arrive late (0.34 s:
 *    the oldest still fused, the longest re-run). The design's cost (fss_lqg_create, as
 *    fss_model_controller makes it): CPU seconds of the process and wall seconds.
 *   build/bench_control [updates_per_batch [lqg_seconds [truth_pose_latency_s [controllers [MODEL [PRESET]]]]]]
 *   (controllers: lqg, robust or lqg,robust, the default; MODEL: a model file over the preset PRESET, physical by
 *   default, e.g. examples/robust-right-model.json fast: robust designed on fast with 12 cable modes; latency -1:
 *   the design's). Under callgrind the instructions per update are the inclusive count of the wrapped update
 *   (bench/control-insn).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fss/fss.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* CPU seconds of the process (every thread) */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* the lqg controller, each update timed */
typedef struct {
    fss_controller inner;
    double *ns;         /* per update */
    unsigned char *pose; /* 1: a pose arrived at that update */
    double *t_s;         /* the update's time */
    long n, cap;
} timed;

static void timed_init(void *ctx, const fss_model *m)
{
    timed *t = ctx;
    if (t->inner.init) t->inner.init(t->inner.ctx, m);
}

static void timed_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd)
{
    timed *t = ctx;
    double t0 = now();
    t->inner.update(t->inner.ctx, m, meas, cmd);
    double dt = now() - t0;
    if (t->n < t->cap) {
        t->ns[t->n] = 1e9 * dt;
        t->pose[t->n] = (unsigned char)meas->pose_new;
        t->t_s[t->n] = meas->t_s;
        t->n++;
    }
}

/* median, 99th percentile and maximum of v[0..n) (sorted in place) */
static void percentiles(double *v, long n, const char *what)
{
    if (n <= 0) return;
    qsort(v, (size_t)n, sizeof v[0], cmp);
    printf("  %-28s %8ld updates  median %7.0f ns  p99 %7.0f ns  max %8.0f ns\n", what, n, v[n / 2],
           v[(long)(0.99 * (double)(n - 1))], v[n - 1]);
}

/* the lqg controller of kind (lqg or robust), designed on the preset (physical) with the model file (NULL: none),
 * each update timed */
static int bench_lqg(int kind, double seconds, double truth_latency_s, int preset, const char *file)
{
    fss_model_def d = fss_default_model_def((fss_preset)preset);
    char err[512];
    if (file && fss_model_def_load_file(&d, file, err, sizeof err)) {
        fprintf(stderr, "bench_control: %s\n", err);
        return 1;
    }
    d.control.kind = kind;
    if (d.sim.stats_from_s >= seconds) d.sim.stats_from_s = 0; /* (fast's 300 s start-up: a shorter run) */
    d.sim.duration_s = seconds;
    fss_model_def dt = d;
    if (truth_latency_s >= 0) dt.sensors.pose_latency_s = truth_latency_s;
    fss_model *m = malloc(sizeof *m), *mt = malloc(sizeof *mt);
    if (!m || !mt || fss_model_init(m, &d, err, sizeof err) || fss_model_init(mt, &dt, err, sizeof err)) {
        fprintf(stderr, "bench_control: %s\n", m && mt ? err : "out of memory");
        return 1;
    }
    fss_lqg *c = NULL;
    double t0 = now(), c0 = cpu_now();
    if (fss_lqg_create(m, &c, err, sizeof err)) {
        fprintf(stderr, "bench_control: %s\n", err);
        return 1;
    }
    double design_cpu_s = cpu_now() - c0, design_s = now() - t0;
    long cap = (long)(seconds / d.sim.dt_s) + 2;
    timed t = {fss_lqg_controller(c), NULL, NULL, NULL, 0, cap};
    t.ns = malloc((size_t)t.cap * sizeof *t.ns);
    t.pose = malloc((size_t)t.cap);
    t.t_s = malloc((size_t)t.cap * sizeof *t.t_s);
    double *sub = malloc((size_t)t.cap * sizeof *sub);
    if (!t.ns || !t.pose || !t.t_s || !sub) return 1;
    fss_controller k = {.name = "lqg (timed)", .init = timed_init, .update = timed_update, .ctx = &t};
    fss_sim_summary sum;
    if (fss_sim_run(mt, &k, &sum, NULL, NULL, err, sizeof err)) {
        fprintf(stderr, "bench_control: %s\n", err);
        return 1;
    }
    fss_lqg_pose_stats ps;
    fss_lqg_pose_stats_get(c, &ps);
    const char *name = fss_control_name(kind);
    printf("%s controller (%s preset%s%s, %.0f s of wind at %.0f Hz, poses %.3g s late (design %.3g s, "
           "%ld fused, %ld of them late); design %.3f CPU-s, %.3f s wall; terminal error %.3f mm RMS):\n", name,
           fss_preset_name(preset), file ? " with " : "", file ? file : "", seconds,
           1.0 / d.sim.dt_s, dt.sensors.pose_latency_s, d.sensors.pose_latency_s, ps.fused, ps.late, design_cpu_s, design_s,
           1e3 * sum.terminal_error_rms_m);
    /* the initial alignment (robust): its time-varying filter propagates covariances at every update */
    double align_s = isfinite(ps.alignment_s) ? ps.alignment_s : 0.0;
    if (align_s > 0) printf("  (initial alignment for the first %.2f s)\n", align_s);
    long np = 0, nq = 0, na = 0, nb = 0;
    for (long i = 0; i < t.n; i++)
        if (t.pose[i] && t.t_s[i] >= align_s) sub[np++] = t.ns[i];
    percentiles(sub, np, "with a pose arriving");
    for (long i = 0; i < t.n; i++)
        if (!t.pose[i] && t.t_s[i] >= align_s) sub[nq++] = t.ns[i];
    percentiles(sub, nq, "accelerometer and gyro only");
    if (align_s > 0) {
        for (long i = 0; i < t.n; i++)
            if (t.t_s[i] < align_s) sub[na++] = t.ns[i];
        percentiles(sub, na, "during the alignment");
        for (long i = 0; i < t.n; i++)
            if (t.t_s[i] >= align_s) sub[nb++] = t.ns[i];
        percentiles(sub, nb, "after the alignment");
    }
    percentiles(t.ns, t.n, "all");
    free(sub);
    free(t.ns);
    free(t.pose);
    free(t.t_s);
    fss_lqg_free(c);
    free(m);
    free(mt);
    return 0;
}

int main(int argc, char **argv)
{
    long n = argc > 1 ? atol(argv[1]) : 1000000;
    double lqg_s = argc > 2 ? atof(argv[2]) : 600.0, lat = argc > 3 ? atof(argv[3]) : -1.0;
    const char *which = argc > 4 ? argv[4] : "lqg,robust";
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    d.control.kind = FSS_CONTROL_DYNAMIC;
    fss_model *m = malloc(sizeof *m);
    char err[256];
    if (!m || fss_model_init(m, &d, err, sizeof err)) {
        fprintf(stderr, "bench_control: %s\n", m ? err : "out of memory");
        return 1;
    }
    fss_builtin_ctx ctx;
    fss_controller c = fss_builtin_controller(m, &ctx);
    if (c.init) c.init(c.ctx, m);
    fss_measurement meas;
    memset(&meas, 0, sizeof meas);
    for (int i = 0; i < 3; i++) meas.R_GB[i][i] = 1.0;
    fss_sas_command cmd;
    double t[7], sink = 0;
    for (int b = 0; b < 7; b++) {
        double t0 = now();
        for (long k = 0; k < n; k++) {
            meas.t_s = k * 0.01;
            meas.accel_new = 1;
            meas.accel_mps2[0] = 1e-3 * (double)(k & 15);
            meas.accel_radps2[1] = 1e-5 * (double)(k & 7);
            c.update(c.ctx, m, &meas, &cmd);
            sink += cmd.a_mps2[0];
        }
        t[b] = (now() - t0) / (double)n;
    }
    qsort(t, 7, sizeof t[0], cmp);
    printf("dynamic controller update: %.1f ns per call (median of 7 x %ld; checksum %g)\n", t[3] * 1e9, n, sink);
    free(m);
    int st = 0;
    const char *file = argc > 5 ? argv[5] : NULL;
    int preset = argc > 6 ? fss_preset_from_name(argv[6]) : FSS_PRESET_PHYSICAL;
    if (preset < 0) {
        fprintf(stderr, "bench_control: preset '%s': paper, physical or fast\n", argv[6]);
        return 2;
    }
    if (lqg_s > 0 && strstr(which, "lqg")) st = bench_lqg(FSS_CONTROL_LQG, lqg_s, lat, preset, file);
    if (!st && lqg_s > 0 && strstr(which, "robust")) st = bench_lqg(FSS_CONTROL_ROBUST, lqg_s, lat, preset, file);
    return st;
}
