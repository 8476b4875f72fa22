/* Beyond the paper: every controller on FAST as it is (docs/margins.md, docs/lqg.md "The robust controller"):
 * none, the paper's dynamic law (lambda = 2.6), lqg and robust, each on the nominal physical preset (its own
 * design), on the nominal truth plant fast (lqg and robust designed on physical: the engineer's design model)
 * and over truth models drawn around fast from the default uncertainty set (designed on the nominal physical
 * preset); and robust with the weights for a right design model (examples/robust-right-model.json,
 * fss_robust_right_model_weights) designed on each plant's own nominal model (fast's with 12 of its cable modes,
 * the Monte Carlo's on nominal fast): the requirements met, the terminal and pointing RMS (median, 95th percentile, worst; a diverged run
 * counts as infinite), the SAS travel and leg force, the margins of the nominal physical loop, and the Monte
 * Carlo's distribution of the terminal error, robust beside lqg, against FAST's 10 mm and its own
 * semi-physical simulation's 4.8 mm (Adv. Mech. Eng. 2019, doi 10.1177/1687814019840840).
 *
 * CPU budget (default report): the Monte Carlo 5 controllers x 12 samples of 900 s (about 3.5-4.5 CPU-s each; the
 * dynamic law diverges within seconds), the nominal runs 5 x (10 physical 600 s + 2 fast 900 s seeds), four
 * margin analyses (~10 s): about 210 CPU-s. --quick: 2 samples, 30 s runs from t = 0: about 12 CPU-s. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "experiments/loops.h"
#include "experiments/runs.h"
#include "experiments/series.h"
#include "figures/figure.h"

enum { NCTL = 5, NCASE = 3, DYN = 1, LQG = 2, ROB = 3, RM = 4, CHUNK = 4, ERRLEN = 200 };
static const char *const ctl_name[NCTL] = {"none", "dynamic (the paper's law), lambda = 2.6", "lqg", "robust",
                                           "robust, right-model weights"};
static const fss_control_kind ctl_kind[NCTL] = {FSS_CONTROL_NONE, FSS_CONTROL_DYNAMIC, FSS_CONTROL_LQG, FSS_CONTROL_ROBUST,
                                                FSS_CONTROL_ROBUST};
/* the plants; [1] for a controller with a design model: designed on physical; [2] designed on each plant's nominal
 * model (RM: physical on itself, fast on fast with its cable modes) */
static const char *const case_name[3][NCASE] = {{"nominal physical", "nominal fast", "Monte Carlo around fast"},
                                                {"nominal physical (its own design)", "nominal fast, designed on physical",
                                                 "Monte Carlo around fast, designed on physical"},
                                                {"nominal physical (its own design)",
                                                 "nominal fast (its own design, 12 cable modes)",
                                                 "Monte Carlo around fast, designed on nominal fast"}};
static const double req_mm = 10.0, fast_semiphysical_mm = 4.8; /* FAST's requirement; its semi-physical result */

static void set_controller(fss_model_def *d, int c)
{
    d->control.kind = ctl_kind[c];
    if (c == DYN) d->control.gain = d->control.gain_rot = 2.6;
    if (c == RM) fss_robust_right_model_weights(&d->control.robust); /* examples/robust-right-model.json */
}
/* lqg and robust have a design model; none and the dynamic law none (their law is the model's) */
static int has_design(int c) { return c == LQG || c == ROB || c == RM; }
/* which case_name row: 0 no design model, 1 designed on physical, 2 on each plant's own nominal model */
static int design_kind(int c) { return c == RM ? 2 : has_design(c); }

/* ---- the Monte Carlo in chunks: a unit designs the controller once ---- */
typedef struct {
    int rc;
    char err[ERRLEN];
} mc_status;

typedef struct {
    const fss_model_def *nominal, *design; /* [NCTL] */
    const fss_uncertainty *u;
    int samples, chunk, nchunk;
    fss_sweep_run *runs; /* [NCTL * samples] */
    mc_status *st;       /* [NCTL * nchunk] */
} mc_batch;

static int mc_unit(int k, void *user)
{
    const mc_batch *b = user;
    int c = k / b->nchunk, q = k % b->nchunk;
    mc_status *s = &b->st[k];
    memset(s, 0, sizeof *s);
    s->rc = rs_robustness_part(&b->nominal[c], &b->design[c], b->u, b->samples, q * b->chunk, b->chunk,
                               b->runs + (size_t)c * b->samples, s->err, sizeof s->err);
    return 0;
}

/* ---- one cell of the table: a controller on a plant, over its runs ---- */
typedef struct {
    int n, met, diverged, failed; /* failed: the run could not start (its status) */
    double te[3], pe[3];          /* terminal (m) and pointing (arcmin) RMS: median, 95th percentile, worst; inf: diverged */
    double sas_m, leg_N;          /* max SAS displacement and leg force of the runs that did not diverge (NaN: none) */
    double div_s[2];              /* the earliest and the latest divergence (NaN: none diverged) */
    int div_reason;               /* the diverged runs' fss_diverged_reason (0: none diverged, -1: several) */
    char err[ERRLEN];             /* the error of a cell that could not run at all ("": it ran) */
} cell;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* the q quantile of n sorted values, linear between order statistics (fss robustness --json's rule) */
static double quantile(const double *s, int n, double q)
{
    double h = q * (n - 1);
    int lo = (int)floor(h), hi = lo + 1 < n ? lo + 1 : lo;
    return isfinite(s[lo]) && isfinite(s[hi]) ? s[lo] + (h - lo) * (s[hi] - s[lo]) : s[hi];
}

static void cell_of(const fss_sweep_run *r, int n, double *scratch, cell *out)
{
    memset(out, 0, sizeof *out);
    out->n = n;
    out->sas_m = out->leg_N = out->div_s[0] = out->div_s[1] = NAN;
    for (int p = 0; p < 2; p++) {
        for (int i = 0; i < n; i++) {
            int bad = r[i].status || r[i].summary.diverged || r[i].summary.steps == 0;
            scratch[i] = bad ? INFINITY : p ? r[i].summary.pointing_error_rms_arcmin : r[i].summary.terminal_error_rms_m;
        }
        qsort(scratch, (size_t)n, sizeof *scratch, cmp_double);
        double *q = p ? out->pe : out->te;
        q[0] = quantile(scratch, n, 0.5), q[1] = quantile(scratch, n, 0.95), q[2] = scratch[n - 1];
    }
    for (int i = 0; i < n; i++) {
        out->met += fss_run_meets_requirements(&r[i]);
        out->failed += r[i].status != 0;
        out->diverged += !r[i].status && r[i].summary.diverged;
        if (!r[i].status && r[i].summary.diverged) {
            double t = r[i].summary.diverged_at_s;
            out->div_s[0] = isnan(out->div_s[0]) ? t : fmin(out->div_s[0], t);
            out->div_s[1] = isnan(out->div_s[1]) ? t : fmax(out->div_s[1], t);
            int why = r[i].summary.diverged_reason;
            out->div_reason = !out->div_reason || out->div_reason == why ? why : -1;
        }
        if (r[i].status || r[i].summary.diverged) continue;
        out->sas_m = fmax(isnan(out->sas_m) ? 0 : out->sas_m, r[i].summary.sas_displacement_max_m);
        out->leg_N = fmax(isnan(out->leg_N) ? 0 : out->leg_N, r[i].summary.leg_force_max_N);
    }
}

/* a number of the table: "diverged" for a diverged run's infinity, "-" for none */
static const char *num(char *buf, size_t n, double v, double scale)
{
    if (isinf(v)) return snprintf(buf, n, "diverged"), buf;
    if (!isfinite(v)) return snprintf(buf, n, "-"), buf;
    snprintf(buf, n, "%.3g", v * scale);
    return buf;
}
/* median / 95th percentile / worst (v[3]) as text; one "diverged" when the median did */
static const char *triple(char *buf, size_t n, const double *v, double scale)
{
    char a[3][32];
    if (isinf(v[0])) return snprintf(buf, n, "diverged"), buf;
    snprintf(buf, n, "%s / %s / %s", num(a[0], 32, v[0], scale), num(a[1], 32, v[1], scale), num(a[2], 32, v[2], scale));
    return buf;
}
/* a margin: "inf" when none is lost */
static const char *margin(char *buf, size_t n, double v, double scale)
{
    if (!isfinite(v)) return snprintf(buf, n, "%s", v > 0 ? "inf" : "-"), buf;
    snprintf(buf, n, "%.3g", v * scale);
    return buf;
}

/* the margins of controller c's nominal physical loop, as text */
static void margin_text(const rs_margin_result *r, int c, char *out, size_t n)
{
    const fss_margins *g = &r->mg;
    char a[4][32];
    if (c == 0) snprintf(out, n, "no feedback");
    else if (r->rc) snprintf(out, n, "error: %.140s", r->err);
    else if (!g->stable) snprintf(out, n, "unstable (growth %+.2e 1/s)", g->max_growth_rate_per_s);
    else
        snprintf(out, n, "%.3g .. %s, +-%s deg; %s / %s ms", g->input.gain_low, margin(a[0], 32, g->input.gain_high, 1),
                 margin(a[1], 32, g->input.phase_deg, 1), margin(a[2], 32, g->input_delay_margin_s, 1e3),
                 margin(a[3], 32, g->output_delay_margin_s, 1e3));
}

static void sweep_runs_of(const rs_run *r, int n, fss_sweep_run *out)
{
    for (int i = 0; i < n; i++) {
        memset(&out[i], 0, sizeof out[i]);
        out[i].gain = r[i].def.control.gain, out[i].gain_rot = r[i].def.control.gain_rot;
        out[i].seed = r[i].def.sim.seed;
        out[i].summary = r[i].sum;
        out[i].status = r[i].status;
    }
}

/* the Monte Carlo's sorted finite terminal RMS values (mm) of one controller: the CDF's points */
static int cdf_points(const fss_sweep_run *r, int n, double *x, double *y)
{
    int m = 0;
    for (int i = 0; i < n; i++)
        if (!r[i].status && !r[i].summary.diverged && r[i].summary.steps > 0) x[m++] = r[i].summary.terminal_error_rms_m * 1e3;
    qsort(x, (size_t)m, sizeof *x, cmp_double);
    for (int i = 0; i < m; i++) y[i] = (i + 1.0) / n; /* the diverged runs are the missing top */
    return m;
}

static int run(report_ctx *ctx)
{
    const fss_model *P = ctx->physical, *F = ctx->fast;
    int Np = rs_seeds(ctx), Nf = Np < 2 ? Np : 2; /* (a fast run with lqg costs about 3.5 CPU-s) */
    int S = (int)report_pick(ctx, 12, 2), chunk = S < CHUNK ? S : CHUNK, nchunk = S / chunk;
    if (S % chunk) {
        snprintf(ctx->err, sizeof ctx->err, "samples %d: a multiple of %d", S, chunk);
        return 2;
    }
    /* the models: the physical preset (its own design), fast (designed on physical) */
    fss_model_def pdef[NCTL], fdef[NCTL], pdes[NCTL];
    for (int c = 0; c < NCTL; c++) {
        pdef[c] = P->def, fdef[c] = F->def, pdes[c] = P->def;
        set_controller(&pdef[c], c), set_controller(&fdef[c], c), set_controller(&pdes[c], c);
        if (ctx->quick) {
            pdef[c].sim.duration_s = rs_duration(ctx, P), pdef[c].sim.stats_from_s = 0;
            fdef[c].sim.duration_s = rs_duration(ctx, F), fdef[c].sim.stats_from_s = 0;
        }
    }
    report_setting_add(ctx, "nominal runs", "physical: %d seeds x %g s (statistics from %g s); fast: %d seeds x %g s (from %g s)",
                       Np, pdef[0].sim.duration_s, pdef[0].sim.stats_from_s, Nf, fdef[0].sim.duration_s,
                       fdef[0].sim.stats_from_s);
    report_setting_add(ctx, "Monte Carlo", "%d truth models around fast from the default uncertainty set (sample seed 1), "
                       "one wind seed (%llu), %g s each", S, (unsigned long long)fdef[0].sim.seed, fdef[0].sim.duration_s);

    /* ---- the nominal runs ---- */
    int nrun = NCTL * (Np + Nf);
    rs_run *runs = calloc((size_t)nrun, sizeof *runs);
    fss_sweep_run *sw = calloc((size_t)(nrun + NCTL * S), sizeof *sw), *mc = sw ? sw + nrun : NULL;
    rs_margin_result *mres = calloc(NCTL, sizeof *mres);
    mc_status *mst = calloc((size_t)(NCTL * nchunk), sizeof *mst);
    double *scratch = malloc((size_t)(Np + Nf + S) * sizeof *scratch);
    fss_uncertainty *u = NULL;
    cell cl[NCTL][NCASE];
    rf_mem mem = {0};
    int st = runs && sw && mres && mst && scratch ? 0 : 2;
    if (st) snprintf(ctx->err, sizeof ctx->err, "out of memory");
    for (int c = 0; c < NCTL && !st; c++) {
        rs_run *rp = runs + c * Np, *rf = runs + NCTL * Np + c * Nf;
        rs_seed_runs(rp, Np, &pdef[c]);
        rs_seed_runs(rf, Nf, &fdef[c]);
        for (int k = 0; k < Nf; k++) rf[k].design = c != RM && has_design(c) ? &pdes[c] : NULL; /* (RM: on fast itself) */
    }
    if (!st && rs_run_all(ctx, runs, nrun)) { /* a run that could not start is its cell's error, not the section's */
        int any = 0, nomem = 0;
        for (int i = 0; i < nrun; i++) any |= runs[i].status != 0, nomem |= runs[i].status == FSS_ERR_NOMEM;
        if (nomem || !any) st = 2;
        else ctx->err[0] = 0;
    }
    for (int c = 0; c < NCTL && !st; c++)
        for (int k = 0; k < 2; k++) {
            rs_run *r = k ? runs + NCTL * Np + c * Nf : runs + c * Np;
            int n = k ? Nf : Np;
            sweep_runs_of(r, n, sw + (r - runs));
            cell_of(sw + (r - runs), n, scratch, &cl[c][k]);
            for (int i = 0; i < n; i++)
                if (r[i].status && !cl[c][k].err[0] && cl[c][k].failed == n)
                    snprintf(cl[c][k].err, ERRLEN, "%.*s", ERRLEN - 1, r[i].err[0] ? r[i].err : fss_status_string(r[i].status));
        }

    /* ---- the margins of the nominal physical loops ---- */
    if (!st) st = rs_margins_all(ctx, pdef + 1, NCTL - 1, mres + 1); /* (none: no loop) */

    /* ---- the Monte Carlo around fast ---- */
    char err[400] = "";
    if (!st && fss_uncertainty_parse(fss_uncertainty_default(), "default", &fdef[0], &u, err, sizeof err)) {
        snprintf(ctx->err, sizeof ctx->err, "the default uncertainty set on the preset fast: %s", err);
        st = 2;
    }
    fss_model_def mdes[NCTL];
    for (int c = 0; c < NCTL; c++) mdes[c] = c != RM && has_design(c) ? pdes[c] : fdef[c]; /* (RM: on nominal fast) */
    if (!st) {
        mc_batch b = {fdef, mdes, u, S, chunk, nchunk, mc, mst};
        report_slots sl[2] = {{mc, (size_t)chunk * sizeof *mc, (size_t)chunk * sizeof *mc, NCTL * nchunk},
                              {mst, sizeof *mst, sizeof *mst, NCTL * nchunk}};
        st = report_parallel(ctx, NCTL * nchunk, mc_unit, &b, sl, 2);
    }
    for (int c = 0; c < NCTL && !st; c++) {
        cell_of(mc + (size_t)c * S, S, scratch, &cl[c][2]);
        for (int q = 0; q < nchunk; q++)
            if (mst[c * nchunk + q].rc && !cl[c][2].err[0])
                snprintf(cl[c][2].err, ERRLEN, "%s",
                         mst[c * nchunk + q].err[0] ? mst[c * nchunk + q].err : fss_status_string(mst[c * nchunk + q].rc));
    }

    /* ---- the table ---- */
    report_block *t = NULL;
    if (!st) {
        report_text(ctx,
                    "Every controller at v10 = 4 m/s on three plants: the nominal physical preset (its own design), the "
                    "nominal truth plant fast (lqg and robust designed on physical; none and the dynamic law have no "
                    "design model) and %d truth models drawn around fast from the default uncertainty set (fss robustness "
                    "--model F --design-model P --uncertainty default, F the preset fast, P the preset physical). Robust "
                    "with the right-model weights (examples/robust-right-model.json) is designed on each plant's own "
                    "nominal model instead: physical on itself, fast on fast with 12 of its cable modes kept, the Monte "
                    "Carlo on nominal fast (--model F --design-model F, both with the file's weights). A run "
                    "meets the requirements with terminal RMS <= 10 mm, pointing RMS <= 8 arcmin, no limit exceeded and "
                    "not diverged; a diverged run counts as infinite error. SAS travel and leg force (with gravity) are "
                    "the largest of the runs that did not diverge. The margins are those of the nominal physical loop "
                    "(fss margins --preset physical --control C): the input disk margin (every SAS channel at once) and "
                    "the smallest loop-at-a-time delay margins at the SAS command and at the measurements.",
                    S);
        t = report_table_begin(ctx, "study",
                               "Every controller on FAST as it is: nominal physical, nominal fast, and the Monte Carlo "
                               "around fast (lqg and robust designed on physical, the right-model weights on each plant's own "
                               "nominal model)",
                               "controller\tplant\truns\trequirements met\tdiverged\tterminal RMS median / 95th percentile / "
                               "worst (mm)\tpointing RMS median / 95th percentile / worst (arcmin)\tSAS travel max (mm)\tleg "
                               "force max (kN)\tmargins of the nominal physical loop: input disk gain, phase; delay, input / "
                               "output");
    }
    for (int c = 0; c < NCTL && t; c++)
        for (int k = 0; k < NCASE; k++) {
            const cell *e = &cl[c][k];
            char mg[160] = "-", b[2][32], tx[2][112];
            if (!k) margin_text(&mres[c], c, mg, sizeof mg); /* (the nominal physical loop's, on its row) */
            if (e->err[0]) {
                report_table_row(t, "%s\t%s\terror: %s\t-\t-\t-\t-\t-\t-\t%s", ctl_name[c], case_name[design_kind(c)][k],
                                 e->err, mg);
                continue;
            }
            char runs_txt[64];
            if (e->failed) snprintf(runs_txt, sizeof runs_txt, "%d (%d could not start)", e->n, e->failed);
            else snprintf(runs_txt, sizeof runs_txt, "%d", e->n);
            report_table_row(t, "%s\t%s\t%s\t%d (%.0f %%)\t%d\t%s\t%s\t%s\t%s\t%s", ctl_name[c], case_name[design_kind(c)][k],
                             runs_txt, e->met, 100.0 * e->met / e->n, e->diverged, triple(tx[0], sizeof tx[0], e->te, 1e3),
                             triple(tx[1], sizeof tx[1], e->pe, 1), num(b[0], 32, e->sas_m, 1e3),
                             num(b[1], 32, e->leg_N, 1e-3), mg);
        }

    /* ---- rows: the Monte Carlo of lqg and robust ---- */
    for (int c = LQG; c <= ROB && !st; c++) {
        const cell *e = &cl[c][2];
        char id[64], q[200];
        snprintf(id, sizeof id, "study_%s_met_fraction", c == ROB ? "robust" : "lqg");
        snprintf(q, sizeof q, "%s designed on physical, run on truth models around fast (default uncertainty set): share "
                 "that meets 10 mm and 8 arcmin RMS", ctl_name[c]);
        report_row_add(ctx, id, q, "1", NAN, CMP_NONE, 0);
        if (e->err[0]) report_set_number(ctx, id, NAN, NAN, "not computed: %s", e->err);
        else
            report_set_number(ctx, id, (double)e->met / e->n, NAN,
                              "fss robustness --model F --design-model P --control %s --uncertainty default --samples %d "
                              "(F: preset fast, P: preset physical): %d of %d met, %d diverged", ctl_name[c], S, e->met, e->n,
                              e->diverged);
        snprintf(id, sizeof id, "study_%s_terminal_median", c == ROB ? "robust" : "lqg");
        snprintf(q, sizeof q, "%s designed on physical, truth models around fast: median terminal RMS error", ctl_name[c]);
        report_row_add(ctx, id, q, "mm", NAN, CMP_NONE, 0);
        if (e->err[0] || !isfinite(e->te[0]))
            report_set_number(ctx, id, NAN, NAN, "not computed: %s", e->err[0] ? e->err : "half of the runs or more diverged");
        else
            report_set_number(ctx, id, e->te[0] * 1e3, NAN, "the same %d runs: 95th percentile %.3g mm, worst %.3g mm", S,
                              e->te[1] * 1e3, e->te[2] * 1e3);
    }

    /* ---- the text: what the numbers say ---- */
    if (!st) {
        const cell *l = &cl[LQG][2], *r = &cl[ROB][2], *lp = &cl[LQG][0], *rp = &cl[ROB][0];
        char a[6][32];
        if (!l->err[0] && !r->err[0])
            report_text(ctx,
                        "Over %d truth models drawn around fast, robust designed on the nominal physical preset met the "
                        "requirements in %d (lqg: %d), with a median terminal RMS of %s mm (lqg %s mm) and a worst of %s mm "
                        "(lqg %s mm); FAST's own semi-physical simulation of its built cabin controller reached 4.8 mm RMS "
                        "(Adv. Mech. Eng. 2019). The section's Monte Carlo is small: the study of docs/margins.md "
                        "(scripts/controller-study) runs 500 samples.",
                        S, r->met, l->met, num(a[0], 32, r->te[0], 1e3), num(a[1], 32, l->te[0], 1e3),
                        num(a[2], 32, r->te[2], 1e3), num(a[3], 32, l->te[2], 1e3));
        const cell *m = &cl[RM][2], *mp = &cl[RM][0], *mf = &cl[RM][1];
        if (!m->err[0] && !mp->err[0] && !mf->err[0]) {
            char b[5][32];
            report_text(ctx,
                        "Robust with the right-model weights, each plant designed on its own nominal model (fast's with 12 "
                        "of its cable modes): %s mm median terminal RMS on physical, %s mm on nominal fast, and over the "
                        "same %d truth models %d met, median %s mm, worst %s mm. Its median is above 1 mm for the reason "
                        "of docs/margins.md: the uncertainty set's correlated pose error, which a pose-referenced loop "
                        "follows.",
                        num(b[0], 32, mp->te[0], 1e3), num(b[1], 32, mf->te[0], 1e3), S, m->met,
                        num(b[2], 32, m->te[0], 1e3), num(b[3], 32, m->te[2], 1e3));
        }
        if (!lp->err[0] && !rp->err[0])
            report_text(ctx,
                        "On the nominal physical preset, where the design model is the plant, robust holds %s mm median "
                        "terminal RMS %s lqg's %s mm (%d seeds).",
                        num(a[4], 32, rp->te[0], 1e3), rp->te[0] > lp->te[0] ? "against" : "beside",
                        num(a[5], 32, lp->te[0], 1e3), Np);
        const cell *d = cl[DYN];
        if (!d[0].err[0] && !d[1].err[0] && !d[2].err[0] && d[0].diverged + d[1].diverged + d[2].diverged > 0) {
            char g[64] = "not analysed";
            if (!mres[DYN].rc)
                snprintf(g, sizeof g, "%s (growth %+.2g 1/s)", mres[DYN].mg.stable ? "stable" : "unstable",
                         mres[DYN].mg.max_growth_rate_per_s);
            double t0 = INFINITY, t1 = -INFINITY;
            int why = 0;
            for (int k = 0; k < NCASE; k++)
                if (d[k].diverged) {
                    t0 = fmin(t0, d[k].div_s[0]), t1 = fmax(t1, d[k].div_s[1]);
                    why = !why || why == d[k].div_reason ? d[k].div_reason : -1;
                }
            report_text(ctx,
                        "The paper's dynamic law (lambda = 2.6, without delay compensation) diverged in %d of %d runs on "
                        "physical, %d of %d on fast and %d of %d in the Monte Carlo, %.3g to %.3g s after the start (%s%s); "
                        "its sampled loop on physical is %s (docs/stability.md).",
                        d[0].diverged, d[0].n, d[1].diverged, d[1].n, d[2].diverged, d[2].n, t0, t1,
                        why > 0 ? "every one: " : "", why == FSS_DIVERGED_SAS_WORKSPACE ? "the SAS left its workspace"
                        : why > 0 ? fss_diverged_reason_name(why) : "for several reasons", g);
        }
    }

    /* ---- the figure: the Monte Carlo's terminal error, robust beside lqg ---- */
    if (!st) {
        static const int drawn[3] = {LQG, ROB, RM};
        static const int color[3] = {1, 3, 2};
        static const char *const label[3] = {"lqg, designed on physical", "robust, designed on physical",
                                             "robust, right-model weights, designed on fast"};
        rp_figure f;
        rp_figure_init(&f, 1, 1);
        f.width_px = 1200;
        char foot[256];
        f.footer = report_footer_models(ctx, F, P, foot, sizeof foot);
        rp_panel *p = rp_add_panel(&f, "Truth models around fast",
                                   "terminal error RMS (mm)", "fraction of the runs at or below (1)");
        p->subtitle = rf_printf(&mem, "%d samples x %g s; met: lqg %d, robust %d, right-model %d", S,
                                fdef[0].sim.duration_s, cl[LQG][2].met, cl[ROB][2].met, cl[RM][2].met);
        double lo = 0.1, hi = 100;
        for (int j = 0; j < 3; j++) {
            int c = drawn[j];
            double *x = rf_alloc(&mem, S), *y = rf_alloc(&mem, S);
            if (!x || !y) continue;
            int m = cdf_points(mc + (size_t)c * S, S, x, y);
            if (m > 0) lo = fmin(lo, pow(10, floor(log10(x[0])))), hi = fmax(hi, pow(10, ceil(log10(x[m - 1]))));
            rp_series *s = rp_add_series(p, x, y, m, label[j]);
            if (s) s->draw = RP_LINE_POINTS, s->filled = 1, s->color = color[j];
        }
        static const double xs[2] = {fast_semiphysical_mm, fast_semiphysical_mm}, ys[2] = {0, 1};
        rp_series *g = rp_add_series(p, xs, ys, 2, "FAST semi-physical: 4.8 mm");
        if (g) g->color = RP_GREY, g->dashed = 1, g->width = 2;
        rp_add_marker(p, RP_MARK_VLINE, req_mm, 0, "requirement: 10 mm");
        p->logx = 1;
        p->xmin = lo, p->xmax = hi, p->ymin = 0, p->ymax = 1;
        p->legend = RP_LEGEND_OUTSIDE_RIGHT;
        st = report_figure(ctx, "study_cdf",
                           "lqg and robust designed on the nominal physical preset, and robust with the right-model weights "
                           "designed on nominal fast with 12 of its cable modes, run on truth models drawn around the "
                           "preset fast from the default uncertainty set: the distribution of the terminal RMS error, with "
                           "FAST's 10 mm requirement and the 4.8 mm RMS of FAST's own semi-physical simulation of its "
                           "cabin controller (doi 10.1177/1687814019840840); runs that diverged are the missing top.",
                           &f);
    }
    rf_mem_free(&mem);
    fss_uncertainty_free(u);
    if (runs) rs_free(runs, nrun);
    free(runs), free(sw), free(mres), free(mst), free(scratch);
    return st;
}

REPORT_EXPERIMENT("study", "Beyond the paper: every controller on FAST as it is, nominal and over the uncertainty set",
                  "docs/margins.md, docs/lqg.md (The robust controller)", run);
