/* Beyond the paper: a controller on plants it was not designed on (docs/margins.md). The margins of the
 * controllers' sampled loops in both presets (fss margins: the loop cut at the SAS command and at the
 * measurements), and lqg designed on the nominal physical preset run on truth models drawn from the
 * default uncertainty set (fss robustness): the distribution of the terminal error against FAST's
 * 10 mm, the requirements met, the fields that drive the failures. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "experiments/loops.h"
#include "experiments/runs.h"
#include "experiments/series.h"
#include "figures/figure.h"
#include "fss/design.h"
#include "fss/margins.h"
#include "fss/robustness.h"
#include "io/outputs_json.h"

enum { NCTL = 5, LQG = 3, CHUNK = 8, NDRV = 8 };
static const char *const ctl_name[NCTL] = {"kinematic", "dynamic, lambda = 2.6", "dynamic, lambda = 2.6, delay compensation",
                                           "lqg", "robust"};

static void set_controller(fss_model_def *d, int c)
{
    d->control.kind = c == 0 ? FSS_CONTROL_KINEMATIC : c == 3 ? FSS_CONTROL_LQG : c == 4 ? FSS_CONTROL_ROBUST : FSS_CONTROL_DYNAMIC;
    d->control.gain = d->control.gain_rot = 2.6;
    d->control.delay_compensation = c == 2 ? FSS_DELAY_EXTRAPOLATE : FSS_DELAY_NONE;
}

/* the Monte Carlo in chunks of CHUNK samples (one seed each): a unit designs the controller once */
typedef struct {
    const fss_model_def *nominal, *design;
    const fss_uncertainty *u;
    int samples;
    fss_sweep_run *runs;
    int *rc;
} mc_batch;

static int mc_unit(int k, void *user)
{
    const mc_batch *b = user;
    b->rc[k] = rs_robustness_part(b->nominal, b->design, b->u, b->samples, k * CHUNK, CHUNK, b->runs, NULL, 0);
    return 0;
}

/* a margin as text: "inf" when none is lost */
static const char *mtext(char *buf, size_t n, double v, const char *fmt, double scale)
{
    if (!isfinite(v)) return snprintf(buf, n, "%s", v > 0 ? "inf" : "-"), buf;
    snprintf(buf, n, fmt, v * scale);
    return buf;
}

static int run(report_ctx *ctx)
{
    const fss_model *pm[2] = {ctx->paper, ctx->physical};
    int st = 0;
    /* ---- the margins ---- */
    fss_model_def defs[2 * NCTL];
    rs_margin_result *res = calloc(2 * NCTL, sizeof *res);
    if (!res) {
        snprintf(ctx->err, sizeof ctx->err, "out of memory");
        return 2;
    }
    for (int k = 0; k < 2; k++)
        for (int c = 0; c < NCTL; c++) {
            defs[k * NCTL + c] = pm[k]->def;
            set_controller(&defs[k * NCTL + c], c);
        }
    st = rs_margins_all(ctx, defs, 2 * NCTL, res);
    for (int i = 0; i < 2 * NCTL && !st; i++)
        if (res[i].rc) {
            snprintf(ctx->err, sizeof ctx->err, "margins (%s, %s): %s", fss_preset_name(i / NCTL), ctl_name[i % NCTL], res[i].err);
            st = 2;
        }
    if (st) {
        free(res);
        return st;
    }
    report_block *t = report_table_begin(
        ctx, "margins",
        "Stability margins of the sampled loops (fss margins --preset P --control C): the loop cut at the SAS command "
        "(input) and at the measurements (output); disk margins with every channel perturbed at once (the gain range and "
        "phase guaranteed by mu's upper bound), the smallest loop-at-a-time delay margin of each cut and the channel with "
        "the smallest gain margin up; an unstable loop has none",
        "preset\tcontroller\tloop\tinput disk: gain\tinput disk: phase (deg)\toutput disk: gain\toutput disk: phase "
        "(deg)\tdelay margin, input (ms)\tdelay margin, output (ms)\tsmallest gain margin up (channel)");
    for (int i = 0; i < 2 * NCTL; i++) {
        const fss_margins *g = &res[i].mg;
        char a[8][48];
        if (!g->stable) {
            report_table_row(t, "%s\t%s\tunstable (growth %+.2e 1/s)\t-\t-\t-\t-\t-\t-\t-", fss_preset_name(i / NCTL),
                             ctl_name[i % NCTL], g->max_growth_rate_per_s);
            continue;
        }
        int kmin = -1;
        for (int q = 0; q < g->nchannels; q++)
            if (g->channels[q].used && (kmin < 0 || g->channels[q].gain_margin_high < g->channels[kmin].gain_margin_high)) kmin = q;
        report_table_row(t, "%s\t%s\tstable (%+.2e 1/s)\t%.3g .. %s\t%s\t%.3g .. %s\t%s\t%s\t%s\t%s (%s)", fss_preset_name(i / NCTL),
                         ctl_name[i % NCTL], g->max_growth_rate_per_s, g->input.gain_low,
                         mtext(a[0], 48, g->input.gain_high, "%.3g", 1), mtext(a[1], 48, g->input.phase_deg, "%.3g", 1),
                         g->output.gain_low, mtext(a[2], 48, g->output.gain_high, "%.3g", 1),
                         mtext(a[3], 48, g->output.phase_deg, "%.3g", 1), mtext(a[4], 48, g->input_delay_margin_s, "%.3g", 1e3),
                         mtext(a[5], 48, g->output_delay_margin_s, "%.3g", 1e3),
                         kmin >= 0 ? mtext(a[6], 48, g->channels[kmin].gain_margin_high, "%.3g", 1) : "-",
                         kmin >= 0 ? g->channels[kmin].name : "-");
    }
    const fss_margins *lq[2] = {&res[LQG].mg, &res[NCTL + LQG].mg};
    for (int k = 0; k < 2; k++) {
        char id[48], q[160];
        snprintf(id, sizeof id, "lqg_input_disk_margin_%s", fss_preset_name(k));
        snprintf(q, sizeof q, "lqg: input disk margin alpha (SAS command, all channels at once), %s preset", fss_preset_name(k));
        report_row_add(ctx, id, q, "1", NAN, CMP_NONE, 0);
        report_set_number(ctx, id, lq[k]->input.alpha, NAN,
                          "fss margins --preset %s --control lqg: gain %.3g .. %.3g, phase +-%.3g deg (mu upper bound; no disk "
                          "beyond alpha %.3g)", fss_preset_name(k), lq[k]->input.gain_low, lq[k]->input.gain_high,
                          lq[k]->input.phase_deg, lq[k]->input.alpha_upper);
        snprintf(id, sizeof id, "lqg_delay_margin_%s", fss_preset_name(k));
        snprintf(q, sizeof q, "lqg: smallest extra delay that destabilises one channel, %s preset", fss_preset_name(k));
        report_row_add(ctx, id, q, "ms", NAN, CMP_NONE, 0);
        report_set_number(ctx, id, lq[k]->delay_margin_s * 1e3, NAN,
                          "fss margins --preset %s --control lqg: input (SAS command) %.3g ms, output (measurements) %.3g ms",
                          fss_preset_name(k), lq[k]->input_delay_margin_s * 1e3, lq[k]->output_delay_margin_s * 1e3);
    }
    free(res);

    /* ---- the Monte Carlo: lqg designed on the nominal physical preset ---- */
    int samples = (int)report_pick(ctx, 48, 8), nchunk = (samples + CHUNK - 1) / CHUNK;
    double dur = report_pick(ctx, 120, 20);
    fss_model_def nom = ctx->physical->def, des;
    set_controller(&nom, LQG);
    nom.sim.duration_s = dur;
    if (!rs_design_def(ctx, &nom, &des)) des = nom;
    char err[400] = "";
    fss_uncertainty *u = NULL;
    if ((st = fss_uncertainty_parse(fss_uncertainty_default(), "default", &nom, &u, err, sizeof err))) {
        snprintf(ctx->err, sizeof ctx->err, "the default uncertainty set: %s", err);
        return 2;
    }
    fss_sweep_run *runs = calloc((size_t)samples, sizeof *runs);
    int *rc = calloc((size_t)nchunk, sizeof *rc);
    if (!runs || !rc) {
        free(runs), free(rc);
        fss_uncertainty_free(u);
        snprintf(ctx->err, sizeof ctx->err, "out of memory");
        return 2;
    }
    mc_batch b = {&nom, &des, u, samples, runs, rc};
    report_slots sl[2] = {{runs, CHUNK * sizeof *runs, CHUNK * sizeof *runs, samples / CHUNK},
                          {rc, sizeof *rc, sizeof *rc, nchunk}};
    if (samples % CHUNK) { /* (the last chunk shorter: its runs as one slot of their own) */
        snprintf(ctx->err, sizeof ctx->err, "samples %d: a multiple of %d", samples, CHUNK);
        st = 2;
    }
    if (!st) st = report_parallel(ctx, nchunk, mc_unit, &b, sl, 2);
    for (int k = 0; k < nchunk && !st; k++)
        if (rc[k]) {
            snprintf(ctx->err, sizeof ctx->err, "robustness: %s", fss_status_string(rc[k]));
            st = 2;
        }
    fss_model *mn = malloc(sizeof *mn), *md = malloc(sizeof *md);
    json_t *o = NULL;
    if (!st && mn && md && !fss_model_init(mn, &nom, err, sizeof err) && !fss_model_init(md, &des, err, sizeof err))
        o = fss_robustness_object(mn, md, u, "default", 1, samples, 1, runs, ctx->jobs, ctx->nranks, 0);
    free(mn);
    free(md);
    if (!st && !o) {
        snprintf(ctx->err, sizeof ctx->err, "out of memory");
        st = 2;
    }
    if (st) {
        free(runs), free(rc);
        fss_uncertainty_free(u);
        return st;
    }
    long long met = json_integer_value(json_object_get(o, "met")), ndiv = json_integer_value(json_object_get(o, "diverged"));
    json_t *te = json_object_get(o, "terminal_error_rms_m"), *pe = json_object_get(o, "pointing_error_rms_arcmin");
#define JN(obj, key) (json_is_number(json_object_get(obj, key)) ? json_number_value(json_object_get(obj, key)) : NAN)
    report_row_add(ctx, "robustness_met_fraction",
                   "lqg designed on the nominal physical preset: share of truth models from the default uncertainty set that meet "
                   "10 mm and 8 arcmin RMS inside the limits", "1", NAN, CMP_NONE, 0);
    report_set_number(ctx, "robustness_met_fraction", (double)met / samples, NAN,
                      "fss robustness --preset physical --control lqg --uncertainty default --samples %d --duration %g: %lld of %d "
                      "met, %lld diverged; terminal RMS median %.3g mm, 95th percentile %.3g mm", samples, dur, met, samples, ndiv,
                      JN(te, "median") * 1e3, JN(te, "p95") * 1e3);
    t = report_table_begin(ctx, "robustness",
                           "lqg designed on the nominal physical preset, run on truth models drawn from the default "
                           "uncertainty set (fss robustness --uncertainty default; a diverged run counts as infinite error)",
                           "samples\tduration (s)\trequirements met\tdiverged\tterminal RMS median (mm)\t95th percentile "
                           "(mm)\tworst (mm)\tpointing RMS median (arcmin)\tworst (arcmin)");
    char a[3][48];
    report_table_row(t, "%d\t%g\t%lld (%.0f %%)\t%lld\t%.3g\t%s\t%s\t%.3g\t%s", samples, dur, met, 100.0 * met / samples, ndiv,
                     JN(te, "median") * 1e3, mtext(a[0], 48, JN(te, "p95"), "%.3g", 1e3), mtext(a[1], 48, JN(te, "worst"), "%.3g", 1e3),
                     JN(pe, "median"), mtext(a[2], 48, JN(pe, "worst"), "%.3g", 1));
    t = report_table_begin(ctx, "robustness_drivers",
                           "Which fields drive the failures: Spearman's rank correlation of each draw with the terminal "
                           "RMS error (a diverged run ranks last), and the mean draw of the runs that fail and of those "
                           "that meet the requirements (a factor on the nominal where the draw is relative)",
                           "field\tSpearman rho (terminal RMS)\tmean draw, failing\tmean draw, meeting");
    json_t *dv = json_object_get(o, "drivers");
    rf_mem mem = {0};
    const char *cat[NDRV];
    double *xr = rf_alloc(&mem, NDRV), *yr = rf_alloc(&mem, NDRV);
    int nd = 0;
    for (size_t k = 0; k < json_array_size(dv); k++) {
        json_t *e = json_array_get(dv, k);
        double rho = JN(e, "spearman_terminal_rms"), mf = JN(e, "mean_draw_failing"), mm = JN(e, "mean_draw_meeting");
        char b1[48], b2[48], b3[48];
        report_table_row(t, "%s\t%s\t%s\t%s", json_string_value(json_object_get(e, "field")), mtext(b1, 48, rho, "%+.3f", 1),
                         isfinite(mf) ? (snprintf(b2, 48, "%.4g", mf), b2) : "-", isfinite(mm) ? (snprintf(b3, 48, "%.4g", mm), b3) : "-");
        if (nd < NDRV && xr && yr) {
            cat[nd] = rf_printf(&mem, "%s", json_string_value(json_object_get(e, "field")));
            xr[nd] = rho;
            nd++;
        }
    }
    for (int k = 0; k < nd; k++) yr[k] = nd - k;
    /* the figure: the terminal error's distribution with FAST's 10 mm, and the drivers */
    double *xs = rf_alloc(&mem, samples), *ys = rf_alloc(&mem, samples);
    int nfin = 0;
    for (int i = 0; i < samples && xs && ys; i++)
        if (!runs[i].status && !runs[i].summary.diverged && runs[i].summary.steps > 0) xs[nfin++] = runs[i].summary.terminal_error_rms_m * 1e3;
    for (int i = 1; i < nfin; i++) { /* sorted */
        double v = xs[i];
        int j = i - 1;
        while (j >= 0 && xs[j] > v) xs[j + 1] = xs[j], j--;
        xs[j + 1] = v;
    }
    for (int i = 0; i < nfin; i++) ys[i] = (i + 1.0) / samples; /* the diverged runs are the missing top */
    rp_figure f;
    rp_figure_init(&f, 1, 1);
    char foot[256];
    f.footer = report_footer_models(ctx, ctx->physical, NULL, foot, sizeof foot);
    rp_panel *p = rp_add_panel(&f, "Terminal error over the uncertain truth models (lqg, physical)", "terminal error RMS (mm)",
                               "fraction of the runs at or below (1)");
    p->subtitle = rf_printf(&mem, "%d samples of %g s, %lld met the requirements, %lld diverged (not drawn)", samples, dur, met, ndiv);
    rp_series *s = rp_add_series(p, xs, ys, nfin, "runs");
    if (s) s->draw = RP_LINE_POINTS;
    rp_add_marker(p, RP_MARK_VLINE, 10.0, 0, "FAST requirement: 10 mm");
    p->logx = 1;
    p->ymin = 0;
    p->ymax = 1;
    p->xmin = 0.1;
    p->xmax = 100;
    p->legend = RP_LEGEND_OUTSIDE_RIGHT;
    f.width_px = 1200;
    st = report_figure(ctx, "robustness_cdf",
                       "lqg designed on the nominal physical preset, run on truth models drawn from the default uncertainty "
                       "set (examples/uncertainty/default.json): the distribution of the terminal RMS error, with FAST's 10 mm "
                       "(runs that diverged are the missing top of the curve).",
                       &f);
    if (!st) {
        rp_figure_init(&f, 1, 1);
        f.width_px = 1200;
        f.footer = foot;
        rp_panel *q = rp_add_panel(&f, "What drives the terminal error (lqg, physical)",
                                   "Spearman rank correlation of the draw with the terminal RMS (1)", NULL);
        q->ncat = nd;
        q->cat = cat;
        q->xmin = -1;
        q->xmax = 1;
        q->legend = RP_LEGEND_NONE;
        rp_series *sd = rp_add_series(q, xr, yr, nd, NULL);
        if (sd) {
            sd->draw = RP_POINTS;
            sd->filled = 1;
        }
        rp_add_marker(q, RP_MARK_VLINE, 0, 0, NULL);
        st = report_figure(ctx, "robustness_drivers",
                           "The fields of the default uncertainty set with the largest rank correlation with the terminal RMS "
                           "error of the Monte Carlo above (positive: a larger draw, a larger error).",
                           &f);
    }
    rf_mem_free(&mem);
    report_text(ctx,
                "The full study (500 or more samples of 600 s) is scripts/robustness-study (docs/margins.md); the section "
                "runs %d samples of %g s. The margins of a loop are those of its linear model about the unloaded "
                "equilibrium; the Monte Carlo runs the nonlinear simulation with wind.",
                samples, dur);
#undef JN
    json_decref(o);
    free(runs), free(rc);
    fss_uncertainty_free(u);
    return st;
}

REPORT_EXPERIMENT("robustness", "Beyond the paper: margins and robustness of the controllers",
                  "docs/margins.md: fss margins, fss robustness", run);
