/* The report's "beyond the paper" sections: the spread over wind seeds, the
 * sensitivity to the modelling choices the paper leaves open, the physical
 * preset beside the paper preset, and the requirements check. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "report_figs.h"
#include "report_sim.h"

/* ---------------------------------------------------------------- spread over seeds */

int report_exp_seeds(report_ctx *ctx)
{
    if (ctx->nseedsets == 0) {
        snprintf(ctx->err, sizeof ctx->err, "no wind-driven numbers were recorded (the experiments before failed)");
        return 2;
    }
    report_block *t = report_table_begin(
        ctx, "seeds",
        "Every wind-driven number over the wind seeds: mean, standard deviation, extremes, coefficient of variation "
        "and the seeds needed for the mean to be within 5 % (95 % confidence, normal approximation)",
        "quantity\tunit\tsection\tseeds\tmean\tstd\tmin\tmax\tCV %\tseeds for +/-5 %");
    for (int i = 0; i < ctx->nseedsets; i++) {
        const report_seedset *s = &ctx->seedsets[i];
        report_stat st = report_stats(s->v, s->n);
        double cv = st.n > 1 && st.mean != 0 ? fabs(st.sd / st.mean) : NAN;
        double need = isfinite(cv) ? ceil(pow(1.96 * cv / 0.05, 2)) : NAN;
        char need_s[32];
        if (isfinite(need))
            snprintf(need_s, sizeof need_s, "%.0f", fmax(need, 1));
        else
            snprintf(need_s, sizeof need_s, "-");
        report_table_row(t, "%s\t%s\t%s\t%d of %d\t%.4g\t%.3g\t%.4g\t%.4g\t%.1f\t%s", s->label, s->unit, s->section,
                         st.n, s->n, st.mean, st.sd, st.min, st.max, 100 * cv, need_s);
    }
    report_text(ctx,
                "The paper shows one wind sample. The low-frequency part of the Davenport spectrum dominates a %g s "
                "record, so every number that depends on the gust varies from seed to seed; the table gives how much, "
                "and how many seeds a mean within 5 %% would need. Rows of the other sections show the mean with the "
                "standard deviation as +/-.",
                rs_duration(ctx, ctx->model));

    /* per-seed values divided by their mean, in two panels */
    rf_mem mem = {0};
    rp_figure f;
    rp_figure_init(&f, 1, 2);
    f.height_px = 900;
    int half = (ctx->nseedsets + 1) / 2;
    for (int panel = 0; panel < 2; panel++) {
        rp_panel *p = rp_add_panel(&f, panel ? "" : "Wind-driven numbers per seed, divided by their mean over the seeds",
                                   "wind seed (sim.seed + k)", "value / mean (1)");
        p->legend = RP_LEGEND_TOP_RIGHT;
        p->xmin = (double)ctx->model->def.sim.seed - 0.5;
        p->xmax = (double)ctx->model->def.sim.seed + ctx->seeds - 0.5;
        int i0 = panel ? half : 0, i1 = panel ? ctx->nseedsets : half;
        for (int i = i0; i < i1 && i - i0 < RP_MAX_SERIES; i++) {
            const report_seedset *s = &ctx->seedsets[i];
            report_stat st = report_stats(s->v, s->n);
            double *x = rf_alloc(&mem, s->n), *y = rf_alloc(&mem, s->n);
            if (!x || !y) break;
            for (int k = 0; k < s->n; k++) { /* dodged sideways a little per quantity */
                x[k] = (double)(ctx->model->def.sim.seed + (uint64_t)k) + 0.06 * (i - i0 - 0.5 * (i1 - i0 - 1));
                y[k] = st.mean != 0 ? s->v[k] / st.mean : NAN;
            }
            rp_series *sr = rp_add_series(p, x, y, s->n, s->label);
            if (sr) sr->draw = RP_POINTS;
        }
    }
    int st = report_figure(ctx, "seeds_spread",
                           "Every wind-driven number per wind seed, divided by its mean over the seeds (1 = the mean).",
                           &f);
    rf_mem_free(&mem);
    return st;
}

/* ---------------------------------------------------------------- sensitivity */

/* A modelling choice: the first of vals that changes the report's model is the alternative. */
typedef struct {
    const char *choice; /* what the paper leaves open */
    const char *path;   /* model field */
    const char *vals[2];
    const char *why;    /* why the alternative, or what it reads */
} choice_def;

static const choice_def choices[] = {
    {"gust-noise convention", "wind.noise", {"psd", "unit-variance"},
     "white noise of one-sided PSD 1/Hz (Davenport-correct) vs unit variance per sample"},
    {"gust generator", "wind.generator", {"spectral", "filter"}, "Eq. (4) filter vs random-phase harmonics"},
    {"cable pretension and gravity", "cable.convention", {"pretensioned", "perturbation"},
     "Eq. (11) as a perturbation model vs cables carrying the weight"},
    {"rigid-body equation", "cable.platform_equation", {"printed", "complete"},
     "the force row as printed (m a only) vs the complete rigid body"},
    {"stack height 10.15 m", "cabin.sas_base_offset_m", {"0,0,-1.25", NULL}, "App. B's |t_B| = 1.25 m below the rotator"},
    {"stack height 7 m", "cabin.sas_base_offset_m", {"0,0,1.9", NULL}, "Sect. 7's \"7 m\" between platform and terminal"},
    {"wind application point", "wind.application_point_m", {"0,0,-5", NULL},
     "the cabin shield's centre of pressure, 5 m below the platform centre, instead of the centre (Sect. 7)"},
    {"mean wind switched on", "wind.mean_ramp_s", {"60", NULL}, "mean force ramped over 60 s instead of a step at t = 0"},
    {"initial state", "sim.start", {"equilibrium", "rest"}, "start at the mean-wind equilibrium instead of at rest"},
    {"rotation of the dynamic law", "control.frame", {"measured", "nominal"},
     "(G R_C C R_B)^T from the measured pose, as printed, vs the nominal one"},
    {"accelerometer sampling", "sensors.accel_sampling", {"instant", "average"},
     "the acceleration at the sample time vs the mean over the sample period"},
};
enum { NCHOICE = sizeof choices / sizeof choices[0] };

/* Per variant: runs without control, and with dynamic control at each of the gains. */
enum { SENS_GAINS = 3 };
static const double sens_gains[SENS_GAINS] = {2.6, 1.6, 3.6};

/* The minimum of the parabola through (x_i, y_i), x ascending, as text: "2.68", or "< 1.6" /
 * "> 3.6" when the minimum lies beyond the first / last point (or the parabola opens downwards). */
static const char *parabola_min(char *buf, size_t n, const double x[3], const double y[3])
{
    double d1 = (y[1] - y[0]) / (x[1] - x[0]), d2 = (y[2] - y[1]) / (x[2] - x[1]);
    double a = (d2 - d1) / (x[2] - x[0]);
    double b = d1 - a * (x[0] + x[1]);
    double xm = a > 0 ? -b / (2 * a) : NAN;
    if (!isfinite(y[0] + y[1] + y[2]))
        snprintf(buf, n, "-");
    else if (isfinite(xm) && xm >= x[0] && xm <= x[2])
        snprintf(buf, n, "%.2f", xm);
    else
        snprintf(buf, n, "%s %.1f", y[2] < y[0] ? ">" : "<", y[2] < y[0] ? x[2] : x[0]);
    return buf;
}

/* "12.3 (+4 %)" relative to the baseline value b. */
static const char *cell(char *buf, size_t n, double v, double b, int prec)
{
    if (!isfinite(v))
        snprintf(buf, n, "-");
    else if (!isfinite(b) || b == 0 || fabs(v - b) <= 5e-4 * fabs(b))
        snprintf(buf, n, "%.*f", prec, v);
    else
        snprintf(buf, n, "%.*f (%+.0f %%)", prec, v, 100 * (v - b) / fabs(b));
    return buf;
}

int report_exp_sensitivity(report_ctx *ctx)
{
    const fss_model *m = ctx->model;
    int K = ctx->quick ? 1 : (ctx->seeds < 2 ? ctx->seeds : 2);
    int ng = ctx->quick ? 1 : SENS_GAINS;
    fss_model_def base = m->def;
    base.sim.duration_s = report_pick(ctx, rs_duration(ctx, m), 20.0);
    uint64_t h0 = fss_model_def_hash(&base);

    /* the variants: baseline first */
    fss_model_def defs[NCHOICE + 1];
    int which[NCHOICE + 1], nv = 0;
    const char *used[NCHOICE + 1];
    defs[nv] = base;
    which[nv] = -1;
    used[nv++] = "";
    for (int c = 0; c < (int)NCHOICE; c++)
        for (int j = 0; j < 2 && choices[c].vals[j]; j++) {
            fss_model_def d = base;
            if (fss_model_def_set(&d, choices[c].path, choices[c].vals[j], NULL, 0) != FSS_OK) continue;
            if (fss_model_def_hash(&d) == h0) continue;
            defs[nv] = d;
            which[nv] = c;
            used[nv++] = choices[c].vals[j];
            break;
        }
    int per = K * (1 + ng), n = nv * per;
    rs_run *runs = calloc((size_t)n, sizeof *runs);
    double *v = malloc((size_t)(K > 0 ? K : 1) * sizeof *v);
    if (!runs || !v) {
        free(runs);
        free(v);
        snprintf(ctx->err, sizeof ctx->err, "out of memory");
        return 2;
    }
    for (int i = 0; i < nv; i++) {
        fss_model_def d = defs[i];
        d.control.kind = FSS_CONTROL_NONE;
        rs_seed_runs(runs + i * per, K, &d);
        for (int g = 0; g < ng; g++) {
            d.control.kind = FSS_CONTROL_DYNAMIC;
            d.control.gain = d.control.gain_rot = sens_gains[g];
            rs_seed_runs(runs + i * per + K * (1 + g), K, &d);
        }
    }
    int st = rs_run_all(ctx, runs, n);
    if (st) goto done;

    report_block *t = report_table_begin(
        ctx, "sensitivity",
        "How each headline number moves under each modelling choice (change from the first row in parentheses)",
        "choice\tsetting\tterminal RMS, no control (mm)\tterminal max, no control (mm)\tplatform max, no control "
        "(mm)\tpredicted best lambda (sway ratio)\tterminal RMS, dynamic lambda = 2.6 (mm)\tSAS max, dynamic (mm)\t"
        "pointing RMS, dynamic (arcmin)\tbest lambda (parabola through 1.6, 2.6, 3.6)\tdiverged runs");
    double b[7];
    for (int i = 0; i < nv; i++) {
        const rs_run *r0 = runs + i * per, *r1 = r0 + K;
        double val[7];
        val[0] = rs_stat(r0, K, rs_rms_mm, v).mean;
        val[1] = rs_stat(r0, K, rs_max_mm, v).mean;
        val[2] = rs_stat(r0, K, rs_platform_mm, v).mean;
        val[3] = rs_stat(r0, K, rs_ratio, v).mean;
        val[4] = rs_stat(r1, K, rs_rms_mm, v).mean;
        val[5] = rs_stat(r1, K, rs_sas_mm, v).mean;
        val[6] = rs_stat(r1, K, rs_point_arcmin, v).mean;
        int ndiv = rs_diverged(r1, K * ng), ndiv26 = rs_diverged(r1, K);
        char pmin[32] = "-";
        if (ng == SENS_GAINS) {
            double x[3] = {sens_gains[1], sens_gains[0], sens_gains[2]}, y[3];
            for (int g = 0; g < 3; g++) {
                int gi = g == 0 ? 1 : (g == 1 ? 0 : 2); /* ascending gains: 1.6, 2.6, 3.6 */
                report_stat s2 = rs_stat(r0 + K * (1 + gi), K, rs_rms_mm, v);
                y[g] = s2.n == K ? s2.mean * s2.mean : NAN;
            }
            parabola_min(pmin, sizeof pmin, x, y);
        }
        if (i == 0) memcpy(b, val, sizeof b);
        char c[7][64], dv[48];
        snprintf(dv, sizeof dv, "%d of %d", ndiv, K * ng);
        static const int prec[7] = {2, 1, 1, 2, 2, 1, 1};
        for (int k = 0; k < 7; k++) cell(c[k], sizeof c[k], val[k], b[k], prec[k]);
        if (ndiv26) /* the dynamic columns: when the runs diverged instead */
            snprintf(c[4], sizeof c[4], "diverged at %.0f s", rs_stat(r1, K, rs_diverge_s, v).mean);
        char setting[200];
        if (which[i] < 0)
            snprintf(setting, sizeof setting, "the %s preset as given", fss_preset_name(m->def.preset));
        else
            snprintf(setting, sizeof setting, "%s=%s: %s", choices[which[i]].path, used[i], choices[which[i]].why);
        int same = i > 0 && !ndiv26 && !memcmp(val, b, sizeof val);
        if (same) snprintf(setting + strlen(setting), sizeof setting - strlen(setting), " (no effect here)");
        report_table_row(t, "%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s",
                         which[i] < 0 ? "baseline" : choices[which[i]].choice, setting, c[0], c[1], c[2], c[3], c[4],
                         c[5], c[6], pmin, dv);
    }
    report_table_row(t, "linear vs nonlinear model\tnot offered: every run is the nonlinear model\t-\t-\t-\t-\t-\t-\t-"
                        "\t-\t-");
    report_text(ctx,
                "Each cell is the mean over the same %d wind seed(s) of %g s (common random numbers: the differences "
                "between rows are the choice's, not the wind's); the dynamic columns use lambda = gain_rot = 2.6. "
                "The predicted best lambda is -(terminal X)/(platform X) of the uncontrolled run (see Fig. 20); the "
                "parabola's best lambda is the minimum of the mean squared RMS through lambda = 1.6, 2.6, 3.6%s. "
                "A run diverges when the terminal error passes %g m: the measured-frame rotation of the law adds a "
                "rectified second-order term lambda phi x a, and instant accelerometer samples straddle the wind's "
                "switch-on at t = 0; both double-integrate a bias and walk the SAS out of its workspace, which the SAS "
                "displacement shows first. Switching the mean wind on at t = 0 rings the lightly damped rocking mode, "
                "which acceleration feedback started from rest does not remove: compare the row with the mean ramped "
                "over 60 s; starting at the mean-wind equilibrium instead leaves the static offset "
                "uncorrected (acceleration feedback sees no static offset). cable.platform_equation changes only the cable platform's own rigid-body "
                "terms in the coupled simulation (the cabin enters through its exact Newton-Euler reaction), and the "
                "platform's own mass centre is at its centre, so the printed form has no effect there; on the whole "
                "cabin as one rigid body it lowers the rocking modes by 12-15 %% (docs/cable.md). A linearised model "
                "is not offered: every run is the nonlinear model (Eqs. 6-11 at the actual pose, the cabin's "
                "Newton-Euler dynamics).",
                K, base.sim.duration_s, ng == SENS_GAINS ? "" : " (not run with --quick)", base.sim.divergence_bound_m);
    report_setting_add(ctx, "cells", "%d variant(s) x %d seed(s) x %d run(s) (no control; dynamic at %s), %g s each", nv,
                       K, 1 + ng, ng == SENS_GAINS ? "1.6, 2.6, 3.6" : "2.6", base.sim.duration_s);
done:
    rs_free(runs, n);
    free(runs);
    free(v);
    return st;
}

/* ---------------------------------------------------------------- physical beside paper */

static const fss_model *other_preset(const report_ctx *ctx)
{
    return ctx->model->def.preset == FSS_PRESET_PHYSICAL ? ctx->paper : ctx->physical;
}

int report_exp_presets(report_ctx *ctx)
{
    const fss_model *o = other_preset(ctx);
    int st = rs_do_step(ctx, o, 0);
    if (!st) st = rs_do_offsets(ctx, o, 0);
    if (!st) st = rs_do_kinematic(ctx, o, 0);
    if (!st) st = rs_do_sweep(ctx, o, 0);
    if (!st) st = rs_do_best(ctx, o, 0);
    if (st) return st;
    const report_headline *P = &ctx->head[0], *Q = &ctx->head[1];
    report_block *t = report_table_begin(ctx, "presets",
                                         "The headline numbers with both presets (mean +/- standard deviation over the "
                                         "seeds; the physical preset's sweep is coarser)",
                                         "quantity\tunit\tpaper\tpreset paper\tpreset physical");
    static const char *const ax[6] = {"x", "y", "z", "a", "b", "c"};
    static const double pf[6] = {0.24, 0.30, 0.55, 0.30, 0.24, 0.84};
    for (int a = 0; a < 6; a++)
        report_table_row(t, "step-response frequency %s\tHz\t%.2f\t%.4f\t%.4f", ax[a], pf[a], P->freq_hz[a], Q->freq_hz[a]);
    char a1[64], a2[64];
#define ROW(name, unit, paper, field, prec)                                                                            \
    report_table_row(t, "%s\t%s\t%s\t%s\t%s", name, unit, paper, rs_fmt(a1, sizeof a1, P->field, prec),              \
                     rs_fmt(a2, sizeof a2, Q->field, prec))
    ROW("platform max offset, no control", "mm", "31.16", platform_max_mm, 1);
    ROW("terminal max offset, no control", "mm", "82.14", none_max_mm, 1);
    ROW("terminal RMS error, no control", "mm", "-", none_rms_mm, 2);
    ROW("pointing RMS error, no control", "arcmin", "-", none_point_arcmin, 1);
    ROW("sway ratio -(terminal X)/(platform X)", "1", "2.64 (82.14/31.16)", ratio, 2);
    report_table_row(t, "kinematic compensation diverges\tseeds\tyes\t%d of %d\t%d of %d", P->kin_diverged, P->kin_runs,
                     Q->kin_diverged, Q->kin_runs);
    ROW("kinematic: divergence time", "s", "-", kin_diverge_s, 1);
    report_table_row(t, "best gain (sweep)\t1\t2.6\t%.2f (%d seeds, %d gains)\t%.2f (%d seeds, %d gains)", P->best_gain,
                     P->sweep_seeds, P->sweep_ngains, Q->best_gain, Q->sweep_seeds, Q->sweep_ngains);
    ROW("terminal RMS at the best gain (sweep seeds)", "mm", "4.3", best_rms_mm, 2);
    ROW("terminal RMS at the best gain (all seeds)", "mm", "4.3", dyn_rms_mm, 2);
    ROW("SAS max displacement at the best gain", "mm", "about 50", dyn_sas_mm, 1);
    ROW("max |leg force| at the best gain", "N", "-", dyn_leg_N, 0);
    ROW("pointing RMS at the best gain", "arcmin", "- (requirement 8)", dyn_point_arcmin, 1);
    ROW("feedback force / acceleration correlation", "1", "opposite", dyn_corr, 3);
#undef ROW
    report_text(ctx,
                "The physical preset (pretensioned cables carrying the weight, gravity, gusts with the Davenport PSD "
                "from the spectral generator) differs from the paper preset in two ways that matter: the tension's "
                "geometric stiffness and the pendulum term lift the rocking (X-B) mode from %.3f to %.3f Hz, and "
                "the gust is the Davenport-correct one, %.1f times stronger in amplitude than unit-variance noise. "
                "The paper's offsets and its best gain are reproduced only by the paper preset.",
                P->freq_hz[4], Q->freq_hz[4], sqrt(1.0 / (2.0 * ctx->model->def.sim.dt_s)));

    /* both sweeps in one figure */
    rf_mem mem = {0};
    rp_figure f;
    rp_figure_init(&f, 1, 1);
    rp_panel *p = rp_add_panel(&f, "Terminal RMS error against #gl, both presets", "acceleration gain #gl (1)",
                               "terminal RMS error (mm)");
    for (int k = 0; k < 2; k++) {
        const report_headline *H = &ctx->head[k];
        rp_series *s = rp_add_series(p, H->sweep_gain, H->sweep_mean_mm, H->sweep_ngains,
                                     rf_printf(&mem, "preset %s, mean of %d seed(s)", fss_preset_name(k), H->sweep_seeds));
        if (s) s->draw = RP_LINE_POINTS;
    }
    rp_add_marker(p, RP_MARK_POINT, 2.6, 4.3, "paper: #gl = 2.6, 4.3 mm RMS");
    p->xmin = 0;
    p->xmax = 4;
    p->ymin = 0;
    st = report_figure(ctx, "presets_gain_sweep",
                       "Terminal RMS error against lambda for the paper and the physical preset; red: the paper's "
                       "optimum.",
                       &f);
    rf_mem_free(&mem);
    return st;
}

/* ---------------------------------------------------------------- requirements */

static const double req_rms_mm = 10.0, req_point_arcmin = 8.0;

int report_exp_require(report_ctx *ctx)
{
    int st = rs_do_counter_rotation(ctx, ctx->model);
    const fss_model *o = other_preset(ctx);
    if (!st && ctx->head[o->def.preset == FSS_PRESET_PHYSICAL].filled) st = rs_do_counter_rotation(ctx, o);
    if (st) return st;
    report_headline *M = rs_head(ctx, ctx->model);
    report_block *t = report_table_begin(
        ctx, "require",
        "Terminal position error against 10 mm RMS and pointing against 8 arcmin RMS, each controller, both presets",
        "preset\tcontroller\tv10 (m/s)\tterminal RMS (mm)\t<= 10 mm\tpointing RMS (arcmin)\t<= 8 arcmin\tnote");
    static const char *const ctl[4] = {"none", "kinematic (Sect. 8.1)", "dynamic, gain_rot = lambda (Sect. 8.2)",
                                       "dynamic, gain_rot = -1 (counter-rotation)"};
    for (int k = 0; k < 2; k++) {
        const report_headline *H = &ctx->head[k];
        if (!H->filled) continue;
        const report_stat *rms[4] = {&H->none_rms_mm, &H->kin_rms_mm, &H->dyn_rms_mm, &H->rot_rms_mm};
        const report_stat *pt[4] = {&H->none_point_arcmin, &H->kin_point_arcmin, &H->dyn_point_arcmin,
                                    &H->rot_point_arcmin};
        for (int c = 0; c < 4; c++) {
            char a[64], b[64], note[160] = "";
            int diverged = c == 1 && H->kin_diverged > 0;
            if (diverged)
                snprintf(note, sizeof note, "diverged in %d of %d seed(s) (RMS up to then)", H->kin_diverged, H->kin_runs);
            else if (c >= 2)
                snprintf(note, sizeof note, "lambda = %.2f", H->best_gain);
            int pos_ok = !diverged && rms[c]->n && rms[c]->mean <= req_rms_mm;
            int pt_ok = !diverged && pt[c]->n && pt[c]->mean <= req_point_arcmin;
            report_table_row(t, "%s\t%s\t%g\t%s\t%s\t%s\t%s\t%s", fss_preset_name(k), ctl[c], H->v10_mps,
                             rs_fmt(a, sizeof a, *rms[c], 2), pos_ok ? "yes" : "no", rs_fmt(b, sizeof b, *pt[c], 1),
                             pt_ok ? "yes" : "no", note);
        }
    }
    char note[600], a[64];
    report_row_add(ctx, "requirement_position_dynamic", "dynamic suppression meets 10 mm RMS at v10 = 4 m/s", "bool", 1,
                   CMP_BOOL, 0);
    report_set_bool(ctx, "requirement_position_dynamic", M->dyn_rms_mm.n && M->dyn_rms_mm.mean <= req_rms_mm,
                    "%s mm RMS at lambda = %.2f, v10 = %g m/s, %d seed(s)", rs_fmt(a, sizeof a, M->dyn_rms_mm, 2),
                    M->best_gain, M->v10_mps, M->dyn_rms_mm.n);
    report_row_add(ctx, "pointing_rms_counter", "RMS pointing error, dynamic with gain_rot = -1 (counter-rotation)",
                   "arcmin", NAN, CMP_AT_MOST, req_point_arcmin);
    snprintf(note, sizeof note,
             "lambda = %.2f for translation, -1 for rotation: the end effector turns back against the platform's "
             "rotation; terminal RMS %s mm, SAS max %.1f mm",
             M->best_gain, rs_fmt(a, sizeof a, M->rot_rms_mm, 2), M->rot_sas_mm.mean);
    rs_set_stat(ctx, "pointing_rms_counter", M->rot_point_arcmin, note);
    report_row_add(ctx, "terminal_rms_counter", "terminal RMS error, dynamic with gain_rot = -1", "mm", NAN, CMP_AT_MOST,
                   req_rms_mm);
    rs_set_stat(ctx, "terminal_rms_counter", M->rot_rms_mm, "the same runs; requirement 10 mm RMS");
    if (fabs(M->v10_mps - 4.0) > 1e-9)
        report_text(ctx, "Note: this report ran at v10 = %g m/s; the requirement is stated at v10 = 4 m/s (run fss "
                         "report without changing wind.v10_mps).",
                    M->v10_mps);
    int dyn_pos = M->dyn_rms_mm.n && M->dyn_rms_mm.mean <= req_rms_mm;
    int rot_pos = M->rot_rms_mm.n && M->rot_rms_mm.mean <= req_rms_mm;
    int rot_pt = M->rot_point_arcmin.n && M->rot_point_arcmin.mean <= req_point_arcmin;
    report_text(ctx,
                "Without control the terminal error is %.1f mm RMS, %.1f times the 10 mm requirement. The paper's "
                "dynamic suppression at its best lambda %s the position requirement here (%.1f mm RMS; the paper: "
                "4.3 mm), and the rotational part of its law (gain_rot = lambda) tilts the end effector by about "
                "(1 + lambda) times the platform's rotation: the pointing error, which the paper does not report, "
                "grows from %.1f to %.1f arcmin RMS, far beyond 8 arcmin. Counter-rotating the end effector "
                "(gain_rot = -1) brings the pointing to %.2f arcmin but changes the feedback moment and with it the "
                "platform's rocking: the position error becomes %.1f mm RMS. %s",
                M->none_rms_mm.mean, M->none_rms_mm.mean / req_rms_mm, dyn_pos ? "meets" : "misses",
                M->dyn_rms_mm.mean, M->none_point_arcmin.mean, M->dyn_point_arcmin.mean, M->rot_point_arcmin.mean,
                M->rot_rms_mm.mean,
                rot_pos && rot_pt ? "With the paper preset and counter-rotation both requirements are met."
                                  : "With the paper preset no controller meets both requirements (the table below "
                                    "has the physical preset too); a gain_rot between the two trades one error for "
                                    "the other.");

    /* per seed: position error against pointing error, per controller and preset */
    rf_mem mem = {0};
    rp_figure f;
    rp_figure_init(&f, 1, 1);
    rp_panel *p = rp_add_panel(&f, "Requirements check at v#d10#u = 4 m/s: each wind seed",
                               "terminal RMS error (mm)", "pointing RMS error (arcmin)");
    p->logx = p->logy = 1;
    static const char *const short_ctl[4] = {"none", "kinematic", "dynamic", "dynamic, gain_rot = -1"};
    for (int k = 0; k < 2; k++) {
        const report_headline *H = &ctx->head[k];
        if (!H->filled) continue;
        for (int c = 0; c < 4; c++) {
            if (H->seed_n[c] == 0) continue;
            rp_series *s = rp_add_series(p, H->seed_rms_mm[c], H->seed_point_arcmin[c], H->seed_n[c],
                                         rf_printf(&mem, "%s, %s", fss_preset_name(k), short_ctl[c]));
            if (s) {
                s->draw = RP_POINTS;
                s->color = 1 + c + 4 * k;
            }
        }
    }
    rp_add_marker(p, RP_MARK_VLINE, req_rms_mm, 0, "requirement: 10 mm RMS");
    rp_add_marker(p, RP_MARK_HLINE, 0, req_point_arcmin, "requirement: 8 arcmin");
    p->legend = RP_LEGEND_BOTTOM_RIGHT;
    st = report_figure(ctx, "require_check",
                       "Terminal RMS error against pointing RMS error for every wind seed and controller (kinematic: up "
                       "to its divergence); red: the requirements (Sect. 1, 8.2); the lower left box meets both.",
                       &f);
    rf_mem_free(&mem);
    return st;
}
