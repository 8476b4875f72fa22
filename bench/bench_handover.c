/* The gain-schedule hand-over's own transient (docs/tracking.md, "On the truth plant fast"): twin runs.
 * A tracking run of the 35 deg source (one hour, declination = latitude - 35 deg, as the report's) on the
 * truth preset fast, the controller (lqg or robust) designed on the physical preset about planned poses as
 * the schedule designs them (src/design/schedule.c: the pose at the middle of each 600-s interval of the
 * plan). For each hand-over at plan time s = 600 k (k = 1..5) two runs start at rest at the plan's pose of
 * s - 600 with the same seed: twin X runs design k - 1, then at s hands its state to design k
 * (fss_lqg_transfer) as the schedule does; twin Y keeps design k - 1. Up to s they are the same run bit for
 * bit; after it their difference is what the hand-over did: the largest |e_X - e_Y| of the terminal error
 * within the window after s, beside the largest |e_X| there and twin X's RMS over the 300 s before s.
 *   build/bench_handover [lqg|robust [v10_mps [window_s [seed]]]]
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fss/fss.h"
#include "fss/lqg.h"
#include "fss/plan.h"
#include "fss/sim.h"
#include "math/rotation.h"
#include "sim/track.h"

enum { NDES = 6, PERIOD = 600 };

/* design k - 1 until t_switch (run time), then design k with the running state; never when t_switch < 0 */
typedef struct {
    fss_lqg *a, *b;
    const fss_model *ma;
    double t_switch;
    int switched;
} twin_ctl;

static void twin_init(void *ctx, const fss_model *m)
{
    (void)m;
    twin_ctl *w = ctx;
    fss_controller c = fss_lqg_controller(w->a);
    if (c.init) c.init(c.ctx, w->ma);
    w->switched = 0;
}

static void twin_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd)
{
    twin_ctl *w = ctx;
    if (!w->switched && w->t_switch >= 0 && meas->t_s >= w->t_switch - 1e-9) {
        if (fss_lqg_transfer(w->b, w->a)) {
            fprintf(stderr, "bench_handover: the designs' layouts differ\n");
            exit(1);
        }
        w->switched = 1;
    }
    fss_controller c = fss_lqg_controller(w->switched ? w->b : w->a);
    c.update(c.ctx, m, meas, cmd);
}

static void die(const char *what, const char *err)
{
    fprintf(stderr, "bench_handover: %s: %s\n", what, err);
    exit(1);
}

/* the design model about the planned pose at plan time t (schedule.c's construction) */
static fss_model *design_at(const fss_model_def *base, const fss_series *trk, double t)
{
    double q[FSS_TRK_NCOL];
    fss_track_at(trk, t, q, NULL, NULL);
    fss_model_def d = *base;
    memcpy(d.cable.nominal_position_m, q + FSS_TRK_T, sizeof d.cable.nominal_position_m);
    v3_store(rot_log(m3_mul(rot_exp(v3_load(q + FSS_TRK_PHI)), rot_exp(v3_load(base->cable.nominal_rotation_rad)))),
             d.cable.nominal_rotation_rad);
    d.cabin.theta_a_rad = q[FSS_TRK_THA];
    d.cabin.theta_b_rad = q[FSS_TRK_THB];
    fss_model *m = malloc(sizeof *m);
    char err[512];
    if (!m || fss_model_init(m, &d, err, sizeof err)) die("design model", m ? err : "out of memory");
    return m;
}

/* one twin: terminal errors from t_from on into e (3 per step) */
static long twin_run(const fss_model *truth, twin_ctl *w, int n, const fss_track_point *p, double t_from, double *e,
                     double *rms_before, double t_switch)
{
    fss_controller c = {.name = "twin", .init = twin_init, .update = twin_update, .ctx = w};
    fss_sim *s = NULL;
    char err[512];
    if (fss_sim_create(truth, &c, &s, err, sizeof err) || fss_sim_set_track(s, n, p, err, sizeof err)) die("sim", err);
    long k = 0, nb = 0;
    double e2 = 0;
    while (fss_sim_step(s)) {
        const fss_sim_record *r = fss_sim_last(s);
        if (r->t_s >= t_switch - 300.0 && r->t_s < t_switch) e2 += r->terminal_error_norm_m * r->terminal_error_norm_m, nb++;
        if (r->t_s >= t_from - 1e-9) memcpy(e + 3 * k++, r->terminal_error_m, 3 * sizeof(double));
    }
    fss_sim_summary sum;
    fss_sim_get_summary(s, &sum);
    if (sum.diverged) fprintf(stderr, "bench_handover: note: a twin diverged at %g s\n", sum.diverged_at_s);
    fss_sim_free(s);
    if (rms_before) *rms_before = nb ? sqrt(e2 / (double)nb) : NAN;
    return k;
}

int main(int argc, char **argv)
{
    const char *kind_s = argc > 1 ? argv[1] : "robust";
    double v10 = argc > 2 ? atof(argv[2]) : 4.0, window = argc > 3 ? atof(argv[3]) : 30.0;
    unsigned long seed = argc > 4 ? strtoul(argv[4], NULL, 10) : 1;
    int kind = strcmp(kind_s, "lqg") == 0 ? FSS_CONTROL_LQG : FSS_CONTROL_ROBUST;
    char err[512];
    /* the truth: fast as it is, from rest on the plan */
    fss_model_def td = fss_default_model_def(FSS_PRESET_FAST);
    td.control.kind = kind;
    td.wind.v10_mps = v10;
    td.sim.start = FSS_START_REST;
    td.sim.stats_from_s = 0.0;
    td.sim.seed = seed;
    td.sim.duration_s = PERIOD + window;
    fss_model *truth = malloc(sizeof *truth);
    if (!truth || fss_model_init(truth, &td, err, sizeof err)) die("truth", truth ? err : "out of memory");
    fss_model_def dd = fss_default_model_def(FSS_PRESET_PHYSICAL);
    dd.control.kind = kind;
    /* the plan on the truth (fss plan --model fast.json --dec-deg lat-35 --ha-from-h -0.5 --ha-to-h 0.51 --dt 10) */
    double dec = td.site.latitude_rad - 35.0 * M_PI / 180.0;
    size_t nrow = fss_plan_count(-0.5, 0.51, 10.0);
    fss_plan_row *rows = calloc(nrow, sizeof *rows);
    fss_track_point *pts = calloc(nrow, sizeof *pts);
    if (!rows || !pts) die("plan", "out of memory");
    if (fss_plan_compute(truth, dec, -0.5, 0.51, 10.0, rows, nrow, err, sizeof err)) die("plan", err);
    for (size_t i = 0; i < nrow; i++) {
        pts[i].t_s = rows[i].t_s;
        memcpy(pts[i].platform_m, rows[i].platform_m, sizeof pts[i].platform_m);
        memcpy(pts[i].platform_phi_rad, rows[i].platform_phi_rad, sizeof pts[i].platform_phi_rad);
        pts[i].theta_a_rad = rows[i].theta_a_rad;
        pts[i].theta_b_rad = rows[i].theta_b_rad;
        if (fss_track_point_lengths(truth, &pts[i], NULL, err, sizeof err)) die("lengths", err);
    }
    static const double dL0[6] = {0};
    fss_series trk = {0};
    if (fss_track_from_points((int)nrow, pts, dL0, &trk, err, sizeof err)) die("track", err);
    fss_lqg *des[NDES];
    fss_model *dm[NDES];
    for (int k = 0; k < NDES; k++) {
        dm[k] = design_at(&dd, &trk, (k + 0.5) * PERIOD);
        if (fss_lqg_create(dm[k], &des[k], err, sizeof err)) die("design", err);
    }
    long cap = (long)(window / td.sim.dt_s) + 4;
    double *ex = malloc((size_t)cap * 3 * sizeof *ex), *ey = malloc((size_t)cap * 3 * sizeof *ey);
    if (!ex || !ey) die("memory", "out of memory");
    printf("hand-over transients, %s designed on physical about the planned poses, truth fast, 35 deg source, "
           "v10 = %g m/s, seed %lu; window %g s after each hand-over:\n", kind_s, v10, seed, window);
    printf("  %-10s %-22s %-22s %-22s\n", "hand-over", "max |e_X - e_Y| (mm)", "max |e_X| (mm)", "RMS 300 s before (mm)");
    for (int k = 1; k < NDES; k++) {
        double s = (double)k * PERIOD;
        size_t i0 = (size_t)lround((s - PERIOD) / 10.0);
        twin_ctl wx = {des[k - 1], des[k], dm[k - 1], PERIOD, 0}, wy = {des[k - 1], des[k], dm[k - 1], -1.0, 0};
        double rb;
        long nx = twin_run(truth, &wx, (int)(nrow - i0), pts + i0, PERIOD, ex, &rb, PERIOD);
        long ny = twin_run(truth, &wy, (int)(nrow - i0), pts + i0, PERIOD, ey, NULL, PERIOD);
        double dmax = 0, xmax = 0;
        for (long i = 0; i < nx && i < ny; i++) {
            double d2 = 0, x2 = 0;
            for (int q = 0; q < 3; q++) {
                double d = ex[3 * i + q] - ey[3 * i + q];
                d2 += d * d;
                x2 += ex[3 * i + q] * ex[3 * i + q];
            }
            dmax = fmax(dmax, sqrt(d2));
            xmax = fmax(xmax, sqrt(x2));
        }
        printf("  %6.0f s   %-22.4f %-22.3f %-22.3f\n", s, 1e3 * dmax, 1e3 * xmax, 1e3 * rb);
        fflush(stdout);
    }
    for (int k = 0; k < NDES; k++) {
        fss_lqg_free(des[k]);
        free(dm[k]);
    }
    fss_series_free(&trk);
    free(ex);
    free(ey);
    free(rows);
    free(pts);
    free(truth);
    return 0;
}
