/* Sect. 8.2, Figs. 21-24: dynamic vibration suppression at the best gain, and the same with the
 * end effector counter-rotating (gain_rot = -1, for the requirements check). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fss/cable_analysis.h"
#include "experiments/series.h"
#include "experiments/sim.h"
#include "figures/figure.h"

static const double paper_best_rms_mm = 4.3, paper_sas_mm = 50.0;


/* The gain of the preset's sweep, or the model's gain when there is none. */
static double best_gain(const report_headline *H, const fss_model *m)
{
    return isfinite(H->best_gain) && H->sweep_ngains > 0 ? H->best_gain : m->def.control.gain;
}

/* A full-run panel of channels ch0 .. ch0 + nch - 1 of t (every stride-th sample, times scale). */
static rp_panel *run_panel(rp_figure *f, rf_mem *mem, const rs_trace *t, const char *title, const char *ylabel,
                           int ch0, int nch, double scale, int stride, const char *const *labels)
{
    rp_panel *p = rp_add_panel(f, title, "time t (s)", ylabel);
    int n = rf_count(stride, 0, t->n);
    double *tt = rf_col(mem, t, TR_T, stride, 1.0, 0, t->n);
    for (int k = 0; k < nch; k++) rp_add_series(p, tt, rf_col(mem, t, ch0 + k, stride, scale, 0, t->n), n, labels[k]);
    p->xmin = 0;
    p->xmax = t->n ? t->v[TR_T][t->n - 1] : 1;
    return p;
}

int rs_do_best(report_ctx *ctx, const fss_model *m, int main)
{
    report_headline *H = rs_head(ctx, m);
    int N = rs_seeds(ctx);
    fss_model_def d = m->def;
    d.control.kind = FSS_CONTROL_DYNAMIC;
    d.control.gain = d.control.gain_rot = best_gain(H, m);
    d.sim.duration_s = rs_duration(ctx, m);
    rs_run *runs = calloc((size_t)N, sizeof *runs);
    double *v = rs_buffer(ctx, N);
    int st = 2;
    if (!runs || !v) goto done;
    rs_seed_runs(runs, N, &d);
    for (int k = 0; k < N; k++) runs[k].detail = 1;
    if (main) runs[0].trace_every = 1;
    st = rs_run_all(ctx, runs, N);
    if (st) goto done;
    H->dyn_diverged = rs_diverged(runs, N);
#define L(text) (main ? text : NULL)
    H->dyn_rms_mm = rs_collect(ctx, runs, N, rs_rms_mm, v, L("terminal RMS error, dynamic at the best gain"), "mm");
    H->dyn_point_arcmin =
        rs_collect(ctx, runs, N, rs_point_arcmin, v, L("pointing RMS error, dynamic at the best gain"), "arcmin");
    H->dyn_sas_mm = rs_collect(ctx, runs, N, rs_sas_mm, v, L("SAS max displacement, dynamic at the best gain"), "mm");
    H->dyn_leg_N = rs_collect(ctx, runs, N, rs_leg_N, v, L("max |leg force|, dynamic at the best gain"), "N");
    H->dyn_corr = rs_collect(ctx, runs, N, rs_corr, v, L("feedback force / acceleration correlation, dynamic"), "1");
#undef L
    rs_keep_seeds(H, 2, runs, N);
    if (!main) goto done;

    char note[600], a[64], b[64], c[64], e[64];
    report_stat legdev = rs_stat(runs, N, rs_leg_dev_N, v), rmsx = rs_stat(runs, N, rs_rms_x_mm, v);
    snprintf(note, sizeof note, "max over the run of |B t_P - nominal| at lambda = %g, %d seed(s); diverged %d; "
             "workspace: %g mm sphere", d.control.gain, N, H->dyn_diverged, 1e3 * d.sas.workspace_radius_m);
    rs_set_stat(ctx, "sas_displacement_max", H->dyn_sas_mm, note);
    snprintf(note, sizeof note, "max over the run and the six legs of |F_i| (with gravity), lambda = %g; largest "
             "deviation from the initial value %s N", d.control.gain, rs_fmt(a, sizeof a, legdev, 0));
    rs_set_stat(ctx, "leg_force_max", H->dyn_leg_N, note);
    report_row_add(ctx, "terminal_rms_best", "terminal RMS error at the best gain, all seeds", "mm", paper_best_rms_mm,
                   CMP_REL, 0.10);
    snprintf(note, sizeof note, "lambda = %g, %d seed(s) (the sweep used the first %d); along X alone %s mm", d.control.gain,
             N, H->sweep_seeds, rs_fmt(b, sizeof b, rmsx, 2));
    rs_set_stat(ctx, "terminal_rms_best", H->dyn_rms_mm, note);
    report_row_add(ctx, "feedback_accel_corr",
                   "correlation of the SAS feedback force with the platform acceleration (X), dynamic", "1", NAN,
                   CMP_AT_MOST, 0);
    rs_set_stat(ctx, "feedback_accel_corr", H->dyn_corr,
                "Pearson coefficient over each run; the paper (Fig. 21): the force is opposite to the acceleration "
                "at all times, i.e. close to -1");
    const rs_trace *t0 = &runs[0].tr;
    double mu[3] = {rf_trace_maxabs(t0, TR_UX), rf_trace_maxabs(t0, TR_UY), rf_trace_maxabs(t0, TR_UZ)};
    report_row_add(ctx, "sas_max_along_x", "the SAS's largest displacement is along x' (in {B})", "bool", 1, CMP_BOOL,
                   0);
    report_set_bool(ctx, "sas_max_along_x", mu[0] > mu[1] && mu[0] > mu[2],
                    "seed %llu: max |x'| %.1f, |y'| %.1f, |z'| %.2f mm", (unsigned long long)d.sim.seed, 1e3 * mu[0],
                    1e3 * mu[1], 1e3 * mu[2]);
    report_row_add(ctx, "terminal_error_mostly_x", "the terminal error is largest along X", "bool", 1, CMP_BOOL, 0);
    report_set_bool(ctx, "terminal_error_mostly_x",
                    runs[0].sum.terminal_error_rms_xyz_m[0] > runs[0].sum.terminal_error_rms_xyz_m[1] &&
                        runs[0].sum.terminal_error_rms_xyz_m[0] > runs[0].sum.terminal_error_rms_xyz_m[2],
                    "seed %llu: RMS x %.2f, y %.2f, z %.3f mm", (unsigned long long)d.sim.seed,
                    1e3 * runs[0].sum.terminal_error_rms_xyz_m[0], 1e3 * runs[0].sum.terminal_error_rms_xyz_m[1],
                    1e3 * runs[0].sum.terminal_error_rms_xyz_m[2]);
    /* what the remaining error is: its dominant frequency, and how it builds up over the run */
    double fres = NAN;
    fss_dominant_frequency(t0->v[TR_EX], (size_t)t0->n, 1, d.sim.dt_s, 2.0, &fres, NULL);
    double t_end = t0->n ? t0->v[TR_T][t0->n - 1] : 0, win = fmin(100.0, t_end / 3.0);
    int q1 = rf_index(t0, win), q2 = rf_index(t0, t_end - win);
    double e_first = 1e3 * rf_trace_rms(t0, TR_EX, 0, q1), e_last = 1e3 * rf_trace_rms(t0, TR_EX, q2, t0->n);
    report_row_add(ctx, "residual_error_frequency", "dominant frequency of the terminal X error at the best gain", "Hz",
                   NAN, CMP_NONE, 0);
    report_set_number(ctx, "residual_error_frequency", fres, NAN,
                      "seed %llu (peak of the Hann-windowed spectrum); the lowest mode without control is %.4f Hz; "
                      "RMS of e_x over the first %.0f s %.2f mm, over the last %.0f s %.2f mm",
                      (unsigned long long)d.sim.seed, H->freq_hz[4], win, e_first, win, e_last);
    snprintf(note, sizeof note,
             "dynamic suppression at the best gain lambda = %g (gain_rot = lambda), %d seed(s): the rotational gain "
             "turns the end effector by about (1 + lambda) times the platform's rotation (no control: %s arcmin)",
             d.control.gain, N, rs_fmt(a, sizeof a, H->none_point_arcmin, 1));
    rs_set_stat(ctx, "pointing_rms", H->dyn_point_arcmin, note);
    report_text(ctx,
                "At lambda = %g the feedback force is opposite to the platform acceleration (correlation %s): the SAS "
                "end effector accelerates with lambda times the platform's acceleration, and its reaction, about "
                "-lambda m_P a, pushes against the motion. The terminal error drops to %s mm RMS (no control: %s). "
                "The rotational part of the law (gain_rot = lambda) turns the end effector further in the direction "
                "the platform rocks, so the pointing error grows to %s arcmin RMS (no control %s) — the paper gives "
                "no pointing number; see the requirements section for gain_rot = -1.",
                d.control.gain, rs_fmt(a, sizeof a, H->dyn_corr, 3), rs_fmt(b, sizeof b, H->dyn_rms_mm, 2),
                rs_fmt(note, sizeof note, H->none_rms_mm, 1), rs_fmt(c, sizeof c, H->dyn_point_arcmin, 1),
                rs_fmt(e, sizeof e, H->none_point_arcmin, 1));
    report_setting_add(ctx, "runs", "%d seed(s), %g s, lambda = gain_rot = %g (the sweep's best), figures: seed %llu", N,
                       d.sim.duration_s, d.control.gain, (unsigned long long)d.sim.seed);

    rf_mem mem = {0};
    rp_figure f;
    int stride = (int)report_pick(ctx, 5, 1);
    double T = t0->n ? t0->v[TR_T][t0->n - 1] : d.sim.duration_s;
    double w0 = report_pick(ctx, 300.0, 0.5 * T - 10.0), w1 = w0 + 20.0;
    rp_figure_init(&f, 1, 2);
    rf_feedback_panels(&f, &mem, t0, rf_index(t0, w0), rf_index(t0, w1), runs[0].corr_fx_ax,
                    rf_printf(&mem, "SAS feedback force and platform acceleration along X, #gl = %g (Fig. 21)",
                              d.control.gain));
    st = report_figure(ctx, "fig21_feedback_force",
                       "Fig. 21: acceleration of the cable platform and the SAS feedback force along X at the best "
                       "lambda, each divided by its RMS over a 20 s window; bottom: the force against the "
                       "acceleration over the whole run (opposite: negative correlation).",
                       &f);
    static const char *const exyz[3] = {"e#dx#u", "e#dy#u", "e#dz#u"};
    static const char *const legs[6] = {"F#d1#u", "F#d2#u", "F#d3#u", "F#d4#u", "F#d5#u", "F#d6#u"};
    static const char *const uxyz[3] = {"x'", "y'", "z'"};
    if (!st) {
        rp_figure_init(&f, 1, 1);
        rp_panel *p = run_panel(&f, &mem, t0, rf_printf(&mem, "Terminal errors, #gl = %g (Fig. 22)", d.control.gain),
                                "terminal error (mm)", TR_EX, 3, 1e3, stride, exyz);
        rp_add_marker(p, RP_MARK_HLINE, 0, paper_best_rms_mm, "paper: 4.3 mm RMS (\xc2\xb1 shown)");
        rp_add_marker(p, RP_MARK_HLINE, 0, -paper_best_rms_mm, NULL);
        st = report_figure(ctx, "fig22_terminal_errors",
                           "Fig. 22: terminal errors along global X, Y, Z under dynamic vibration suppression at the "
                           "best lambda; red: +/- the paper's RMS error.",
                           &f);
    }
    if (!st) {
        rp_figure_init(&f, 1, 1);
        rp_panel *p = run_panel(&f, &mem, t0, rf_printf(&mem, "SAS leg driving forces, #gl = %g (Fig. 23)", d.control.gain),
                                "leg force (kN, extension positive, with gravity)", TR_F1, 6, 1e-3, stride, legs);
        p->legend = RP_LEGEND_BOTTOM_RIGHT;
        st = report_figure(ctx, "fig23_leg_forces",
                           "Fig. 23: driving forces of the six SAS limbs under dynamic vibration suppression at the "
                           "best lambda (extension positive; the paper's Eq. (31) is tension-positive).",
                           &f);
    }
    if (!st) {
        rp_figure_init(&f, 1, 1);
        rp_panel *p = run_panel(&f, &mem, t0, rf_printf(&mem, "SAS motion in its base frame {B}, #gl = %g (Fig. 24)",
                                                        d.control.gain),
                                "SAS displacement (mm)", TR_UX, 3, 1e3, stride, uxyz);
        rp_add_marker(p, RP_MARK_HLINE, 0, paper_sas_mm, "paper: max about 50 mm, along x'");
        rp_add_marker(p, RP_MARK_HLINE, 0, -paper_sas_mm, NULL);
        st = report_figure(ctx, "fig24_sas_motion",
                           "Fig. 24: compensation motion of the SAS end effector relative to its base (x', y', z' in "
                           "{B}) at the best lambda; the workspace is a 250 mm sphere; red: the paper's maximum.",
                           &f);
    }
    rf_mem_free(&mem);
done:
    rs_free(runs, N);
    free(runs);
    free(v);
    return st;
}


/* Dynamic suppression at the preset's best gain with the end effector counter-rotating
 * (gain_rot = -1): the pointing error against the position error. */
int rs_do_counter_rotation(report_ctx *ctx, const fss_model *m)
{
    report_headline *H = rs_head(ctx, m);
    int N = rs_seeds(ctx);
    fss_model_def d = m->def;
    d.control.kind = FSS_CONTROL_DYNAMIC;
    d.control.gain = best_gain(H, m);
    d.control.gain_rot = -1.0;
    d.sim.duration_s = rs_duration(ctx, m);
    rs_run *runs = calloc((size_t)N, sizeof *runs);
    double *v = rs_buffer(ctx, N);
    int st = 2;
    if (runs && v) {
        rs_seed_runs(runs, N, &d);
        st = rs_run_all(ctx, runs, N);
    }
    if (!st) {
        H->rot_diverged = rs_diverged(runs, N);
        H->rot_rms_mm = rs_stat(runs, N, rs_rms_mm, v);
        H->rot_point_arcmin = rs_stat(runs, N, rs_point_arcmin, v);
        H->rot_sas_mm = rs_stat(runs, N, rs_sas_mm, v);
        rs_keep_seeds(H, 3, runs, N);
    }
    rs_free(runs, N);
    free(runs);
    free(v);
    return st;
}

static int run(report_ctx *ctx) { return rs_do_best(ctx, ctx->model, 1); }

REPORT_EXPERIMENT("fig21", "Dynamic vibration suppression at the best gain", "Sect. 8.2, Figs. 21-24", run);
