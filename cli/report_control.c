/* The report's vibration-control experiments (Sect. 8): kinematic compensation
 * (Figs. 17-19), the gain sweep of dynamic suppression (Fig. 20) and dynamic
 * suppression at the best gain (Figs. 21-24). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fss/cable_analysis.h"
#include "fss/sweep.h"
#include "report_figs.h"
#include "report_sim.h"

static double *rs_buffer(report_ctx *ctx, int n)
{
    double *v = malloc((size_t)(n > 0 ? n : 1) * sizeof *v);
    if (!v) snprintf(ctx->err, sizeof ctx->err, "out of memory");
    return v;
}

/* RMS of channel ch over samples [from, to). */
static double trace_rms(const rs_trace *t, int ch, int from, int to)
{
    double s = 0;
    for (int i = from; i < to; i++) s += t->v[ch][i] * t->v[ch][i];
    return to > from ? sqrt(s / (to - from)) : NAN;
}

static double trace_maxabs(const rs_trace *t, int ch)
{
    double m = 0;
    for (int i = 0; i < t->n; i++) m = fmax(m, fabs(t->v[ch][i]));
    return m;
}

/* Two channels over [from, to), each divided by its RMS there, and a scatter of the whole
 * run (about 1500 samples): feedback force X against platform acceleration X. */
static void feedback_panels(rp_figure *f, rf_mem *mem, const rs_trace *t, int from, int to, double corr,
                            const char *title)
{
    int stride = t->n > 1500 ? t->n / 1500 : 1; /* about 1500 points in the scatter */
    rp_panel *p = rp_add_panel(f, title, "time t (s)", "signal / its RMS (1)");
    int n = to - from;
    double *tt = rf_col(mem, t, TR_T, 1, 1.0, from, to);
    double ra = trace_rms(t, TR_AX, from, to), rf = trace_rms(t, TR_FX, from, to);
    double *a = rf_col(mem, t, TR_AX, 1, ra > 0 ? 1.0 / ra : 1.0, from, to);
    double *fx = rf_col(mem, t, TR_FX, 1, rf > 0 ? 1.0 / rf : 1.0, from, to);
    rp_add_series(p, tt, a, n, rf_printf(mem, "platform acceleration a#dx#u / %.3g m/s#u2#d", ra));
    rp_add_series(p, tt, fx, n, rf_printf(mem, "SAS feedback force F#dx#u / %.3g kN", 1e-3 * rf));
    p->xmin = tt ? tt[0] : 0;
    p->xmax = tt && n > 0 ? tt[n - 1] : 1;
    int m = rf_count(stride, 0, t->n);
    rp_panel *q = rp_add_panel(f, "feedback force against acceleration, whole run", "platform acceleration a#dx#u (m/s#u2#d)",
                               "SAS feedback force F#dx#u (kN)");
    rp_series *s = rp_add_series(q, rf_col(mem, t, TR_AX, stride, 1.0, 0, t->n), rf_col(mem, t, TR_FX, stride, 1e-3, 0, t->n),
                                 m, rf_printf(mem, "%d samples, correlation %.3f", m, corr));
    if (s) s->draw = RP_POINTS;
}

/* ---------------------------------------------------------------- Sect. 8.1, Figs. 17-19 */

/* max |e_x| (mm) over the window (t - w, t] at every sample of t. */
static double *envelope(rf_mem *mem, const rs_trace *t, double w)
{
    double *e = rf_alloc(mem, t->n);
    if (!e) return NULL;
    int j0 = 0;
    for (int i = 0; i < t->n; i++) {
        while (t->v[TR_T][j0] <= t->v[TR_T][i] - w) j0++;
        double m = 0;
        for (int j = j0; j <= i; j++) m = fmax(m, fabs(t->v[TR_EX][j]));
        e[i] = 1e3 * m;
    }
    return e;
}

/* Doubling time (s) of an envelope env (mm, one per sample of t) over [t0, t1]: least squares of its log. */
static double doubling_time(const rs_trace *t, const double *env, double t0, double t1)
{
    double st = 0, sy = 0, stt = 0, sty = 0, n = 0;
    for (int i = 0; env && i < t->n; i++) {
        double ti = t->v[TR_T][i];
        if (ti < t0 || ti > t1 || !(env[i] > 0)) continue;
        double y = log(env[i]);
        st += ti;
        sy += y;
        stt += ti * ti;
        sty += ti * y;
        n++;
    }
    double den = n * stt - st * st, slope = den > 0 ? (n * sty - st * sy) / den : NAN;
    return slope > 0 ? log(2.0) / slope : NAN;
}

int rs_do_kinematic(report_ctx *ctx, const fss_model *m, int main)
{
    report_headline *H = rs_head(ctx, m);
    int N = rs_seeds(ctx);
    fss_model_def d = m->def;
    d.control.kind = FSS_CONTROL_KINEMATIC;
    d.control.kinematic_mode = FSS_KIN_CYCLE;
    d.sim.duration_s = report_pick(ctx, m->def.sim.duration_s, fmin(100.0, m->def.sim.duration_s));
    /* the other reading of Sect. 8.1 (accelerate, then brake to rest within the cycle), when the
     * library offers it, and the ideal compensation (continuous exact measurement) */
    fss_model_def r = d, c = d;
    int have_rest = main && fss_model_def_set(&r, "control.kinematic_mode", "rest", NULL, 0) == FSS_OK;
    c.control.kinematic_mode = FSS_KIN_CONTINUOUS;
    c.sim.duration_s = report_pick(ctx, fmin(200.0, d.sim.duration_s), rs_duration(ctx, m)); /* it stays on target */
    int nr = have_rest ? (ctx->quick ? 1 : N) : 0, nc = main ? 1 : 0, n = N + nr + nc;
    rs_run *runs = calloc((size_t)n, sizeof *runs);
    double *v = rs_buffer(ctx, N);
    int st = 2;
    if (!runs || !v) goto done;
    rs_seed_runs(runs, N, &d);
    if (nr) rs_seed_runs(runs + N, nr, &r);
    if (nc) rs_seed_runs(runs + N + nr, 1, &c);
    for (int k = 0; k < n; k++) runs[k].detail = 1;
    if (main) {
        runs[0].trace_every = 1;
        if (nr) runs[N].trace_every = 1;
        runs[N + nr].trace_every = (int)report_pick(ctx, 5, 1);
    }
    st = rs_run_all(ctx, runs, n);
    if (st) goto done;

    H->kin_runs = N;
    H->kin_diverged = rs_diverged(runs, N);
    H->kin_diverge_s = rs_collect(ctx, runs, N, rs_diverge_s, v, main ? "kinematic compensation: divergence time" : NULL,
                                  "s");
    for (int k = 0; k < N; k++) v[k] = 1e3 * runs[k].sum.terminal_error_rms_m;
    H->kin_rms_mm = report_stats(v, N);
    for (int k = 0; k < N; k++) v[k] = runs[k].sum.pointing_error_rms_arcmin;
    H->kin_point_arcmin = report_stats(v, N);
    rs_keep_seeds(H, 1, runs, N);
    if (!main) goto done;

    /* rows */
    char note[600], a[64], b[64];
    report_stat corr = rs_stat(runs, N, rs_corr, v);
    report_set_bool(ctx, "kinematic_diverges", 2 * H->kin_diverged > N,
                    "the terminal error passed the %g m bound in %d of %d seed(s) (%g s runs); pose measured at %g Hz, "
                    "the motion to the compensating pose executed over the next cycle with constant acceleration",
                    d.sim.divergence_bound_m, H->kin_diverged, N, d.sim.duration_s, d.sensors.pose_rate_hz);
    report_row_add(ctx, "kinematic_diverge_time", "time at which kinematic compensation diverges (1 m bound)", "s",
                   NAN, CMP_NONE, 0);
    snprintf(note, sizeof note, "mean over the %d diverged seed(s) of %d; the paper shows the growth, not a time",
             H->kin_diverge_s.n, N);
    rs_set_stat(ctx, "kinematic_diverge_time", H->kin_diverge_s, note);
    report_row_add(ctx, "kinematic_feedback_corr",
                   "correlation of the SAS feedback force with the platform acceleration (X), kinematic", "1", 0,
                   CMP_AT_LEAST, 0);
    rs_set_stat(ctx, "kinematic_feedback_corr", corr,
                "Pearson coefficient over each run up to its divergence; the paper (Fig. 18): the feedback force is "
                "\"united in action\" with the acceleration, i.e. positive");
    if (nr) {
        report_stat rd = rs_stat(runs + N, nr, rs_diverge_s, v);
        report_row_add(ctx, "kinematic_rest_diverges",
                       "kinematic compensation, the other reading (reach the pose at rest: accelerate, then brake) "
                       "diverges",
                       "bool", 1, CMP_BOOL, 0);
        report_set_bool(ctx, "kinematic_rest_diverges", 2 * rs_diverged(runs + N, nr) > nr,
                        "control.kinematic_mode=rest: diverged in %d of %d seed(s), at %s s", rs_diverged(runs + N, nr),
                        nr, rs_fmt(a, sizeof a, rd, 1));
    }
    const rs_run *ideal = &runs[N + nr];
    report_row_add(ctx, "kinematic_ideal_rms", "terminal RMS error, ideal kinematic compensation (continuous, exact)",
                   "mm", NAN, CMP_NONE, 0);
    report_set_number(ctx, "kinematic_ideal_rms", 1e3 * ideal->sum.terminal_error_rms_m, NAN,
                      "control.kinematic_mode=continuous, seed %llu: the SAS pose follows the true platform pose "
                      "exactly; SAS displacement max %.1f mm. The compensation kinematics are right: the divergence "
                      "comes from measuring at %g Hz and executing over the next cycle",
                      (unsigned long long)ideal->def.sim.seed, 1e3 * ideal->sum.sas_displacement_max_m,
                      d.sensors.pose_rate_hz);
    report_text(ctx,
                "Why it diverges: the compensating motion is computed from a pose up to one cycle (%g s) old and "
                "executed over the next cycle, so the SAS acts about one cycle late. Its end effector weighs %.0f kg "
                "(with the legs, 1/%.0f of the cabin); accelerating it pushes the platform back (the feedback force), "
                "and with the delay that push is in phase with the platform's acceleration (correlation %s): it feeds "
                "the vibration instead of damping it, the motion grows, the compensating motion grows with it, and "
                "the terminal error passes 1 m after %s s (%d of %d seeds). The ideal compensation without the delay "
                "keeps the terminal on target (%.3g mm RMS).",
                1.0 / d.sensors.pose_rate_hz, m->def.sas.end_effector.mass_kg,
                m->cabin.mass_kg / (m->def.sas.end_effector.mass_kg + 6 * (m->def.sas.leg_base_side.mass_kg +
                                                                             m->def.sas.leg_platform_side.mass_kg)),
                rs_fmt(b, sizeof b, corr, 2), rs_fmt(a, sizeof a, H->kin_diverge_s, 1), H->kin_diverged, N,
                1e3 * ideal->sum.terminal_error_rms_m);
    report_setting_add(ctx, "runs", "%d seed(s), up to %g s (a run stops when the terminal error passes %g m)", N,
                       d.sim.duration_s, d.sim.divergence_bound_m);

    /* Fig. 17: terminal error along X, linear and its envelope on a log scale */
    const rs_trace *t0 = &runs[0].tr;
    rf_mem mem = {0};
    rp_figure f;
    rp_figure_init(&f, 1, 2);
    double tend = t0->n ? t0->v[TR_T][t0->n - 1] : d.sim.duration_s;
    double *env0 = envelope(&mem, t0, 5.0), doubling = doubling_time(t0, env0, 10.0, tend - 5.0);
    rp_panel *p = rp_add_panel(&f, "Terminal error along X with kinematic compensation (Fig. 17)", "time t (s)",
                               "terminal error e#dx#u (m)");
    rp_add_series(p, rf_col(&mem, t0, TR_T, 1, 1.0, 0, t0->n), rf_col(&mem, t0, TR_EX, 1, 1.0, 0, t0->n), t0->n,
                  rf_printf(&mem, "constant acceleration over the next %g s cycle, seed %llu",
                            1.0 / d.sensors.pose_rate_hz, (unsigned long long)d.sim.seed));
    p->xmin = 0;
    p->xmax = tend;
    p->legend = RP_LEGEND_TOP_LEFT;
    rp_panel *q = rp_add_panel(&f, "its envelope on a log scale: max |e#dx#u| over the last 5 s", "time t (s)",
                               "envelope of |e#dx#u| (mm)");
    q->logy = 1;
    q->xmin = 0;
    q->xmax = tend;
    q->ymin = 0.1;
    q->ymax = 3e3;
    q->legend = RP_LEGEND_BOTTOM_RIGHT;
    rp_add_series(q, rf_col(&mem, t0, TR_T, 1, 1.0, 0, t0->n), env0, t0->n,
                  rf_printf(&mem, "next-cycle constant acceleration (doubles every %.1f s)", doubling));
    if (nr) {
        const rs_trace *tr = &runs[N].tr;
        rp_add_series(q, rf_col(&mem, tr, TR_T, 1, 1.0, 0, tr->n), envelope(&mem, tr, 5.0), tr->n,
                      "reach the pose at rest (accelerate, then brake)");
    }
    rp_series *si = rp_add_series(q, NULL, NULL, 0,
                                  rf_printf(&mem, "ideal (continuous, exact): max |e#dx#u| %.1e mm, off scale",
                                            1e3 * ideal->sum.terminal_error_max_m));
    if (si) si->color = RP_GREY;
    report_row_add(ctx, "kinematic_doubling_time", "doubling time of the kinematic compensation's terminal error",
                   "s", NAN, CMP_NONE, 0);
    report_set_number(ctx, "kinematic_doubling_time", doubling, NAN,
                      "least squares of log(max |e_x| over 5 s) from 10 s to 5 s before the divergence, seed %llu",
                      (unsigned long long)d.sim.seed);
    st = report_figure(ctx, "fig17_kinematic_error",
                       "Fig. 17: terminal error along X under kinematic vibration compensation until it diverges (the "
                       "run stops when the error passes 1 m); bottom: |e_x| on a log scale, with the other reading of "
                       "the constant-acceleration strategy and the ideal compensation.",
                       &f);

    /* Fig. 18: feedback force and platform acceleration, the last 30 s before the divergence */
    if (!st) {
        rp_figure_init(&f, 1, 2);
        int to = t0->n, from = rf_index(t0, tend - 30.0);
        feedback_panels(&f, &mem, t0, from, to, runs[0].corr_fx_ax,
                        "SAS feedback force and platform acceleration along X, the last 30 s (Fig. 18)");
        st = report_figure(ctx, "fig18_kinematic_feedback",
                           "Fig. 18: the SAS feedback force and the cable-platform acceleration along X under kinematic "
                           "compensation, each divided by its RMS over the last 30 s before the divergence; bottom: the "
                           "force against the acceleration over the whole run (in phase: positive correlation).",
                           &f);
    }
    /* Fig. 19: driving force of leg 1 */
    if (!st) {
        rp_figure_init(&f, 1, 1);
        p = rp_add_panel(&f, "Driving force of SAS leg 1, kinematic compensation (Fig. 19)", "time t (s)",
                         "leg force F#d1#u (kN, extension positive, with gravity)");
        rp_add_series(p, rf_col(&mem, t0, TR_T, 1, 1.0, 0, t0->n), rf_col(&mem, t0, TR_F1, 1, 1e-3, 0, t0->n), t0->n,
                      rf_printf(&mem, "F#d1#u, max |F#d1#u| %.1f kN", 1e-3 * trace_maxabs(t0, TR_F1)));
        double xs[2] = {0, tend}, f0 = t0->n ? 1e-3 * t0->v[TR_F1][0] : 0, ys[2] = {f0, f0};
        double *xx = rf_alloc(&mem, 2), *yy = rf_alloc(&mem, 2);
        if (xx && yy) {
            memcpy(xx, xs, sizeof xs);
            memcpy(yy, ys, sizeof ys);
            rp_series *s0 = rp_add_series(p, xx, yy, 2, rf_printf(&mem, "static value %.2f kN", f0));
            if (s0) {
                s0->dashed = 1;
                s0->color = RP_GREY;
            }
        }
        p->xmin = 0;
        p->xmax = tend;
        p->legend = RP_LEGEND_TOP_LEFT;
        st = report_figure(ctx, "fig19_kinematic_leg1",
                           "Fig. 19: driving force of the first SAS limb under kinematic compensation (extension "
                           "positive; the paper's Eq. (31) is tension-positive).",
                           &f);
    }
    rf_mem_free(&mem);
done:
    if (st == 2 && !ctx->err[0]) snprintf(ctx->err, sizeof ctx->err, "out of memory");
    rs_free(runs, n);
    free(runs);
    free(v);
    return st;
}

int report_exp_kinematic(report_ctx *ctx) { return rs_do_kinematic(ctx, ctx->model, 1); }

/* ---------------------------------------------------------------- Sect. 8.2, Fig. 20 */

static const double paper_best_gain = 2.6, paper_best_rms_mm = 4.3, paper_sas_mm = 50.0;

int rs_do_sweep(report_ctx *ctx, const fss_model *m, int main)
{
    report_headline *H = rs_head(ctx, m);
    double step = ctx->quick ? (main ? 1.0 : 2.0) : (main ? 0.1 : 0.25), g0 = 0.0, g1 = 4.0;
    int ng = (int)lround((g1 - g0) / step) + 1;
    int S = ctx->quick ? (ctx->seeds < 2 ? ctx->seeds : 2) : (ctx->seeds < (main ? 5 : 3) ? ctx->seeds : (main ? 5 : 3));
    if (ng > 64) ng = 64;
    fss_model_def d = m->def;
    d.control.kind = FSS_CONTROL_DYNAMIC;
    d.sim.duration_s = rs_duration(ctx, m);
    double gains[64];
    for (int i = 0; i < ng; i++) gains[i] = g0 + i * step;
    fss_sweep_run *runs = calloc((size_t)(ng * S), sizeof *runs);
    double *v = rs_buffer(ctx, ng * S);
    if (!runs || !v) {
        free(runs);
        free(v);
        return 2;
    }
    fss_sweep_gains(&d, gains, ng, S, NAN, ctx->jobs, runs, report_progress, ctx);
    int st = 0;
    for (int i = 0; i < ng * S && !st; i++)
        if (runs[i].status) {
            snprintf(ctx->err, sizeof ctx->err, "sweep run gain %g seed %llu: %s", runs[i].gain,
                     (unsigned long long)runs[i].seed, fss_status_string(runs[i].status));
            st = 2;
        }
    if (st) goto done;

    /* mean and spread per gain; a gain with a diverged run is not eligible */
    int best = -1, ndiv_total = 0;
    double rms_x[64];
    for (int i = 0; i < ng; i++) {
        int nd = 0;
        double vx[64];
        for (int k = 0; k < S; k++) {
            const fss_sim_summary *u = &runs[i * S + k].summary;
            nd += u->diverged != 0;
            v[k] = u->diverged ? NAN : 1e3 * u->terminal_error_rms_m;
            vx[k] = u->diverged ? NAN : 1e3 * u->terminal_error_rms_xyz_m[0];
        }
        report_stat s = report_stats(v, S);
        H->sweep_gain[i] = gains[i];
        H->sweep_mean_mm[i] = nd ? NAN : s.mean;
        H->sweep_sd_mm[i] = nd ? NAN : s.sd;
        rms_x[i] = nd ? NAN : report_stats(vx, S).mean;
        ndiv_total += nd;
        if (!nd && (best < 0 || s.mean < H->sweep_mean_mm[best])) best = i;
    }
    H->sweep_ngains = ng;
    H->sweep_seeds = S;
    H->best_gain = best >= 0 ? gains[best] : NAN;
    for (int k = 0; k < S; k++)
        v[k] = best >= 0 ? 1e3 * runs[best * S + k].summary.terminal_error_rms_m : NAN;
    H->best_rms_mm = report_stats(v, S);
    /* the best gain of each seed alone */
    double bs[1000];
    for (int k = 0; k < S && k < 1000; k++) {
        int b = -1;
        for (int i = 0; i < ng; i++) {
            const fss_sim_summary *u = &runs[i * S + k].summary;
            if (!u->diverged && (b < 0 || u->terminal_error_rms_m < runs[b * S + k].summary.terminal_error_rms_m))
                b = i;
        }
        bs[k] = b >= 0 ? gains[b] : NAN;
    }
    report_stat per_seed = report_stats(bs, S < 1000 ? S : 1000);
    if (!main) goto done;

    char note[600], a[64], b[64], c[64];
    report_set_number(ctx, "best_gain", H->best_gain, NAN,
                      "least mean terminal RMS over %d seed(s) on the grid %g..%g step %g (%g s runs); a gain with a "
                      "diverged run is not eligible (%d diverged runs in all); per-seed best gains %s",
                      S, g0, g1, step, d.sim.duration_s, ndiv_total, rs_fmt(a, sizeof a, per_seed, 2));
    snprintf(note, sizeof note, "mean terminal RMS error at lambda = %g over %d seed(s); RMS over time of the 3-D error "
             "norm (the paper's Fig. 20 plots the error along X: %.2f mm)", H->best_gain, S,
             best >= 0 ? rms_x[best] : NAN);
    rs_set_stat(ctx, "best_rms", H->best_rms_mm, note);
    report_seed_values(ctx, "best gain of each seed alone (sweep)", "1", bs, S < 1000 ? S : 1000);
    report_row_add(ctx, "best_gain_predicted", "predicted best gain: -(terminal X)/(platform X) without control", "1",
                   paper_best_gain, CMP_REL, 0.10);
    snprintf(note, sizeof note,
             "least-squares slope of the terminal X error on the platform X offset over the uncontrolled runs "
             "(Sect. 7), %d seed(s); static X load: %.2f, lowest X-B mode: %.2f",
             H->ratio.n, H->ratio_static, H->ratio_mode);
    rs_set_stat(ctx, "best_gain_predicted", H->ratio, note);

    report_block *t = report_table_begin(
        ctx, "best_gain_why",
        "Why the best lambda sits where it does: -(terminal X displacement)/(platform-centre X displacement), the gain at "
        "which the SAS motion u = lambda x cancels the terminal's sway",
        "source\tratio = best lambda predicted\thow");
    report_table_row(t, "static load at the platform centre\t%.3f\tstep response x, b means: h b / x - 1, h = %.2f m",
                     H->ratio_static, H->stack_m);
    report_table_row(t, "lowest X-B mode\t%.3f\tmode shape (x, b): h b / x - 1", H->ratio_mode);
    report_table_row(t, "uncontrolled wind response\t%s\tregression of e_x on x over %d seed(s) of %g s",
                     rs_fmt(a, sizeof a, H->ratio, 3), H->ratio.n, d.sim.duration_s);
    report_table_row(t, "gain sweep (fss)\t%.2f\tleast mean RMS, %d seed(s); per seed %s", H->best_gain, S,
                     rs_fmt(b, sizeof b, per_seed, 2));
    report_table_row(t, "paper\t%.1f\tFig. 20", paper_best_gain);
    report_text(ctx,
                "Why lambda is about 2.6: the controller double-integrates the measured platform acceleration from "
                "rest, so the SAS end effector moves by u = lambda x relative to its base (x the platform-centre "
                "displacement, in {B} = global at the nominal pose). Without control the terminal moves opposite "
                "to the platform centre: the platform rocks about Y as it translates, and the terminal hangs "
                "%.2f m below the centre, so e_x = x - h b = -r x. With control e_x = (lambda - r) x: the terminal "
                "error vanishes at lambda = r. The ratio r is %.2f for a static load and %.2f in the lowest X-B "
                "mode; the wind response lies between (mostly quasi-static: the gusts' power is far below 0.2 Hz), "
                "%s by regression, beside the swept best lambda %.2f (per seed %s) and the paper's 2.6.",
                H->stack_m, H->ratio_static, H->ratio_mode, rs_fmt(a, sizeof a, H->ratio, 2), H->best_gain,
                rs_fmt(c, sizeof c, per_seed, 2));
    report_text(ctx,
                "The curve is bumpy although every gain sees the same wind seeds: once the quasi-static sway is "
                "cancelled, what remains is the lowest rocking mode (about 0.22 Hz with the controller) ringing up. "
                "The cables' damping is so light (damping ratio 0.0003, a decay time of about 40 minutes) that the "
                "resonant response grows through the whole run, and its size depends on the wind's content in a "
                "band about 1e-4 Hz wide around the mode's frequency, which moves with lambda: neighbouring gains pick "
                "up different gust amplitudes. Only more seeds (or longer runs) smooth the curve; the seeds disagree "
                "on the best gain by a few tenths (per seed %s).",
                rs_fmt(a, sizeof a, per_seed, 2));
    report_setting_add(ctx, "grid", "lambda %g..%g step %g (%d gains), gain_rot = lambda, %d seed(s), %g s runs", g0, g1,
                       step, ng, S, d.sim.duration_s);

    /* Fig. 20 */
    rf_mem mem = {0};
    rp_figure f;
    rp_figure_init(&f, 1, 1);
    rp_panel *p = rp_add_panel(&f, "Terminal RMS error against the acceleration gain #gl (Fig. 20)",
                               "acceleration gain #gl (1)", "terminal RMS error (mm)");
    double *lo = rf_alloc(&mem, ng), *hi = rf_alloc(&mem, ng), *gx = rf_alloc(&mem, ng), *mx = rf_alloc(&mem, ng),
           *rx = rf_alloc(&mem, ng);
    if (lo && hi && gx && mx && rx) {
        for (int i = 0; i < ng; i++) {
            gx[i] = gains[i];
            mx[i] = H->sweep_mean_mm[i];
            rx[i] = rms_x[i];
            double sd = isfinite(H->sweep_sd_mm[i]) ? H->sweep_sd_mm[i] : 0;
            lo[i] = mx[i] - sd;
            hi[i] = mx[i] + sd;
        }
        rp_series *s = rp_add_series(p, gx, mx, ng, rf_printf(&mem, "3-D error norm, mean of %d seed(s)", S));
        if (s) s->draw = RP_LINE_POINTS;
        s = rp_add_series(p, gx, hi, ng, "mean \xc2\xb1 one standard deviation");
        if (s) s->dashed = 1, s->color = 1;
        s = rp_add_series(p, gx, lo, ng, NULL);
        if (s) s->dashed = 1, s->color = 1;
        s = rp_add_series(p, gx, rx, ng, "error along X only, mean");
        if (s) s->color = 3;
    }
    if (isfinite(H->ratio.mean)) {
        double *xx = rf_alloc(&mem, 2), *yy = rf_alloc(&mem, 2);
        if (xx && yy) {
            xx[0] = xx[1] = H->ratio.mean;
            yy[0] = 0;
            yy[1] = H->none_rms_mm.n ? H->none_rms_mm.mean : 10;
            rp_series *s = rp_add_series(p, xx, yy, 2, rf_printf(&mem, "predicted #gl = -e#dx#u/x = %.2f", H->ratio.mean));
            if (s) s->dashed = 1, s->color = RP_GREY;
        }
    }
    rp_add_marker(p, RP_MARK_POINT, paper_best_gain, paper_best_rms_mm, "paper: #gl = 2.6, 4.3 mm RMS");
    p->xmin = g0;
    p->xmax = g1;
    p->ymin = 0;
    double ymax = 0;
    for (int i = 0; i < ng; i++)
        if (isfinite(hi[i])) ymax = fmax(ymax, hi[i]);
    p->ymax = ymax > 0 ? 1.1 * ymax : 50;
    p->legend = RP_LEGEND_TOP_RIGHT;
    st = report_figure(ctx, "fig20_gain_sweep",
                       "Fig. 20: terminal RMS error against the acceleration gain lambda of dynamic vibration "
                       "suppression (gain_rot = lambda); dashed: one standard deviation over the seeds; grey: the gain "
                       "predicted by the uncontrolled sway ratio; red: the paper's optimum.",
                       &f);
    rf_mem_free(&mem);
done:
    free(runs);
    free(v);
    return st;
}

int report_exp_sweep(report_ctx *ctx) { return rs_do_sweep(ctx, ctx->model, 1); }

/* ---------------------------------------------------------------- Sect. 8.2, Figs. 21-24 */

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
    double mu[3] = {trace_maxabs(t0, TR_UX), trace_maxabs(t0, TR_UY), trace_maxabs(t0, TR_UZ)};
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
    double e_first = 1e3 * trace_rms(t0, TR_EX, 0, q1), e_last = 1e3 * trace_rms(t0, TR_EX, q2, t0->n);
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
    feedback_panels(&f, &mem, t0, rf_index(t0, w0), rf_index(t0, w1), runs[0].corr_fx_ax,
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

int report_exp_best(report_ctx *ctx) { return rs_do_best(ctx, ctx->model, 1); }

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
