/* The JSON of `fss robustness --json` (fss/robustness.h, docs/margins.md "Robustness"): the
 * requirements met, the distribution of the terminal and pointing errors, the fields that drive the
 * failures. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fss/design.h"
#include "fss/modelfile.h"
#include "fss/robustness.h"
#include "io/outputs_json.h"

static json_t *num_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* the quantile q of the n sorted values (linear between order statistics; +inf stays inf) */
static double quantile(const double *s, int n, double q)
{
    if (n == 0) return NAN;
    double h = q * (n - 1);
    int lo = (int)floor(h), hi = lo + 1 < n ? lo + 1 : lo;
    if (!isfinite(s[hi]) || !isfinite(s[lo])) return s[hi];
    return s[lo] + (h - lo) * (s[hi] - s[lo]);
}

typedef struct {
    double v;
    int i;
} vi;

static int cmp_vi(const void *a, const void *b)
{
    const vi *x = a, *y = b;
    return x->v != y->v ? (x->v > y->v) - (x->v < y->v) : (x->i > y->i) - (x->i < y->i);
}

/* ranks 1..n of v (ties: their mean rank; +inf the largest); p: n scratch pairs */
static void ranks(const double *v, int n, double *r, vi *p)
{
    for (int i = 0; i < n; i++) p[i].v = v[i], p[i].i = i;
    qsort(p, (size_t)n, sizeof *p, cmp_vi);
    for (int i = 0; i < n;) {
        int j = i;
        while (j + 1 < n && p[j + 1].v == p[i].v) j++;
        double rr = 0.5 * (i + j) + 1;
        for (int k = i; k <= j; k++) r[p[k].i] = rr;
        i = j + 1;
    }
}

/* Spearman's rank correlation of x and y (NAN when either is constant) */
static double spearman(const double *x, const double *y, int n, double *rx, double *ry, vi *idx)
{
    ranks(x, n, rx, idx);
    ranks(y, n, ry, idx);
    double mx = 0, my = 0;
    for (int i = 0; i < n; i++) mx += rx[i], my += ry[i];
    mx /= n, my /= n;
    double sxy = 0, sxx = 0, syy = 0;
    for (int i = 0; i < n; i++) {
        sxy += (rx[i] - mx) * (ry[i] - my);
        sxx += (rx[i] - mx) * (rx[i] - mx);
        syy += (ry[i] - my) * (ry[i] - my);
    }
    return sxx > 0 && syy > 0 ? sxy / sqrt(sxx * syy) : NAN;
}

/* a run's error for the distribution: a run that diverged or failed counts as infinite */
static double err_of(const fss_sweep_run *r, int pointing)
{
    if (r->status || r->summary.diverged || r->summary.steps == 0) return INFINITY;
    return pointing ? r->summary.pointing_error_rms_arcmin : r->summary.terminal_error_rms_m;
}

static json_t *distribution(const fss_sweep_run *runs, int n, int pointing, double *sorted)
{
    for (int i = 0; i < n; i++) sorted[i] = err_of(&runs[i], pointing);
    qsort(sorted, (size_t)n, sizeof *sorted, cmp_double);
    json_t *o = json_object();
    json_object_set_new(o, "median", num_or_null(quantile(sorted, n, 0.5)));
    json_object_set_new(o, "p95", num_or_null(quantile(sorted, n, 0.95)));
    json_object_set_new(o, "worst", num_or_null(sorted[n - 1]));
    /* the worst of the runs that did not diverge */
    double w = NAN;
    for (int i = n - 1; i >= 0; i--)
        if (isfinite(sorted[i])) {
            w = sorted[i];
            break;
        }
    json_object_set_new(o, "worst_not_diverged", num_or_null(w));
    return o;
}

json_t *fss_robustness_object(const fss_model *nominal, const fss_model *design, const fss_uncertainty *u, const char *set_name,
                              uint64_t seed, int samples, int seeds, const fss_sweep_run *runs, int jobs, int ranks_n, double wall_s)
{
    if (!design) design = nominal;
    int n = samples * seeds, nf = fss_uncertainty_count(u);
    double *sorted = malloc((size_t)n * sizeof *sorted), *x = malloc((size_t)n * sizeof *x), *y = malloc((size_t)n * sizeof *y);
    double *yp = malloc((size_t)n * sizeof *yp), *rx = malloc((size_t)n * sizeof *rx), *ry = malloc((size_t)n * sizeof *ry);
    double *draws = malloc((size_t)samples * (nf ? nf : 1) * sizeof *draws);
    vi *idx = malloc((size_t)n * sizeof *idx);
    int top[5], ntop = 0;
    json_t *o = json_object();
    if (!sorted || !x || !y || !yp || !rx || !ry || !draws || !idx) {
        free(sorted), free(x), free(y), free(yp), free(rx), free(ry), free(draws), free(idx);
        json_decref(o);
        return NULL;
    }
    for (int i = 0; i < samples; i++) fss_uncertainty_sample(u, seed, i, NULL, draws + (size_t)i * nf, NULL, NULL, 0);
    int met = 0, diverged = 0, limits = 0, failed = 0, leg_faults = 0;
    double shortfall = NAN;
    for (int i = 0; i < n; i++) {
        const fss_sweep_run *r = &runs[i];
        met += fss_run_meets_requirements(r);
        failed += r->status != 0;
        diverged += !r->status && r->summary.diverged;
        limits += !r->status && r->summary.workspace_violations > 0;
        leg_faults += !r->status && r->summary.leg_fault_detected > 0;
        if (!r->status && isfinite(r->summary.leg_shortfall_max_s))
            shortfall = isnan(shortfall) ? r->summary.leg_shortfall_max_s : fmax(shortfall, r->summary.leg_shortfall_max_s);
        y[i] = err_of(r, 0);
        yp[i] = err_of(r, 1);
    }
    json_object_set_new(o, "control", json_string(fss_control_name(design->def.control.kind)));
    json_object_set_new(o, "samples", json_integer(samples));
    json_object_set_new(o, "seeds", json_integer(seeds));
    json_object_set_new(o, "runs", json_integer(n));
    json_object_set_new(o, "sample_seed", json_integer((json_int_t)seed));
    json_object_set_new(o, "first_seed", json_integer((json_int_t)nominal->def.sim.seed));
    json_object_set_new(o, "duration_s", json_real(nominal->def.sim.duration_s));
    json_t *req = json_object();
    json_object_set_new(req, "terminal_error_rms_m", json_real(0.010));
    json_object_set_new(req, "pointing_error_rms_arcmin", json_real(8.0));
    json_object_set_new(req, "no_limit_exceeded", json_true());
    json_object_set_new(o, "requirements", req);
    json_object_set_new(o, "met", json_integer(met));
    json_object_set_new(o, "met_fraction", json_real((double)met / n));
    json_object_set_new(o, "diverged", json_integer(diverged));
    json_object_set_new(o, "limits_exceeded", json_integer(limits));
    json_object_set_new(o, "failed_to_start", json_integer(failed));
    /* runs in which the controller's leg monitor declared a SAS leg limited (docs/lqg.md, "A stuck leg") */
    json_object_set_new(o, "leg_fault_detections", json_integer(leg_faults));
    json_object_set_new(o, "leg_shortfall_max_s", isfinite(shortfall) ? json_real(shortfall) : json_null());
    json_object_set_new(o, "terminal_error_rms_m", distribution(runs, n, 0, sorted));
    json_object_set_new(o, "pointing_error_rms_arcmin", distribution(runs, n, 1, sorted));
    /* the drivers: each field's rank correlation with the run's errors (a diverged run ranks last) and
     * its mean draw over the runs that fail and those that meet the requirements */
    json_t *drv = json_array(), *fields = json_array();
    double rho[FSS_ROBUSTNESS_MAX_FIELDS];
    int order[FSS_ROBUSTNESS_MAX_FIELDS];
    for (int j = 0; j < nf; j++) {
        for (int i = 0; i < n; i++) x[i] = draws[(size_t)(i / seeds) * nf + j];
        rho[j] = spearman(x, y, n, rx, ry, idx);
        order[j] = j;
        const char *dist;
        int rel;
        double lo, hi, mean, sigma;
        fss_uncertainty_describe(u, j, &dist, &rel, &lo, &hi, &mean, &sigma);
        json_t *f = json_object();
        json_object_set_new(f, "field", json_string(fss_uncertainty_name(u, j)));
        json_object_set_new(f, "distribution", json_string(dist));
        json_object_set_new(f, "relative", json_boolean(rel));
        json_object_set_new(f, "range", json_pack("[f,f]", lo, hi));
        if (isfinite(sigma)) {
            json_object_set_new(f, "mean", json_real(mean));
            json_object_set_new(f, "sigma", json_real(sigma));
        }
        json_array_append_new(fields, f);
    }
    for (int a = 1; a < nf; a++) { /* by |rho|, descending (an undefined one last) */
        int k = order[a], b = a - 1;
        double ka = isfinite(rho[k]) ? fabs(rho[k]) : -1;
        while (b >= 0 && (isfinite(rho[order[b]]) ? fabs(rho[order[b]]) : -1) < ka) order[b + 1] = order[b], b--;
        order[b + 1] = k;
    }
    for (int a = 0; a < nf; a++) {
        int j = order[a];
        for (int i = 0; i < n; i++) x[i] = draws[(size_t)(i / seeds) * nf + j];
        double sf = 0, sp = 0;
        int nfail = 0, npass = 0;
        for (int i = 0; i < n; i++) {
            if (fss_run_meets_requirements(&runs[i]))
                sp += x[i], npass++;
            else
                sf += x[i], nfail++;
        }
        json_t *d = json_object();
        json_object_set_new(d, "field", json_string(fss_uncertainty_name(u, j)));
        json_object_set_new(d, "spearman_terminal_rms", num_or_null(rho[j]));
        json_object_set_new(d, "spearman_pointing_rms", num_or_null(spearman(x, yp, n, rx, ry, idx)));
        json_object_set_new(d, "mean_draw_failing", nfail ? json_real(sf / nfail) : json_null());
        json_object_set_new(d, "mean_draw_meeting", npass ? json_real(sp / npass) : json_null());
        json_array_append_new(drv, d);
    }
    json_object_set_new(o, "drivers", drv);
    /* the worst runs, with their draws */
    json_t *worst = json_array();
    /* by terminal error, descending; diverged runs first, the earlier the worse */
    for (int q = 0; q < 5 && q < n; q++) {
        int best = -1;
        for (int i = 0; i < n; i++) {
            int taken = 0;
            for (int t = 0; t < ntop; t++) taken |= top[t] == i;
            if (taken) continue;
            if (best < 0) {
                best = i;
                continue;
            }
            const fss_sweep_run *a = &runs[best], *b = &runs[i];
            int worse = isinf(y[i]) && isinf(y[best]) ? (b->summary.diverged_at_s < a->summary.diverged_at_s) : y[i] > y[best];
            if (worse) best = i;
        }
        top[ntop++] = best;
    }
    for (int q = 0; q < ntop; q++) {
        const fss_sweep_run *r = &runs[top[q]];
        json_t *w = json_object(), *dr = json_object();
        json_object_set_new(w, "sample", json_integer(top[q] / seeds));
        json_object_set_new(w, "seed", json_integer((json_int_t)r->seed));
        json_object_set_new(w, "terminal_error_rms_m", r->status ? json_null() : num_or_null(r->summary.terminal_error_rms_m));
        json_object_set_new(w, "pointing_error_rms_arcmin", r->status ? json_null() : num_or_null(r->summary.pointing_error_rms_arcmin));
        json_object_set_new(w, "diverged", json_boolean(!r->status && r->summary.diverged));
        json_object_set_new(w, "diverged_at_s", !r->status && r->summary.diverged ? json_real(r->summary.diverged_at_s) : json_null());
        json_object_set_new(w, "meets_requirements", json_boolean(fss_run_meets_requirements(r)));
        for (int j = 0; j < nf; j++) json_object_set_new(dr, fss_uncertainty_name(u, j), json_real(draws[(size_t)(top[q] / seeds) * nf + j]));
        json_object_set_new(w, "draws", dr);
        json_array_append_new(worst, w);
    }
    json_object_set_new(o, "worst_runs", worst);
    json_t *us = json_object();
    char h[32];
    snprintf(h, sizeof h, "%016llx", (unsigned long long)fss_uncertainty_hash(u));
    json_object_set_new(us, "file", set_name ? json_string(set_name) : json_null());
    json_object_set_new(us, "hash", json_string(h));
    json_object_set_new(us, "fields", fields);
    json_object_set_new(o, "uncertainty", us);
    json_t *p = fss_provenance_object(nominal);
    snprintf(h, sizeof h, "%016llx", (unsigned long long)design->hash);
    json_object_set_new(p, "design_model_hash", json_string(h));
    json_object_set_new(o, "provenance", p);
    json_object_set_new(o, "jobs", json_integer(jobs));
    json_object_set_new(o, "ranks", json_integer(ranks_n));
    json_object_set_new(o, "wall_s", json_real(wall_s));
    free(sorted), free(x), free(y), free(yp), free(rx), free(ry), free(draws), free(idx);
    return o;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

char *fss_robustness_json(const fss_model *nominal, const fss_model *design, const char *uncertainty_text, const char *set_name,
                          uint64_t sample_seed, int samples, int seeds, int jobs, const volatile int *stop, char *err, size_t errlen)
{
    if (!design) design = nominal;
    double t0 = wall_now();
    fss_uncertainty *u = NULL;
    if (fss_uncertainty_parse(uncertainty_text, set_name, &nominal->def, &u, err, errlen)) return NULL;
    if (samples < 1 || seeds < 1 || (long)samples * seeds > FSS_SWEEP_MAX_RUNS || jobs < 1 || jobs > FSS_SWEEP_MAX_JOBS) {
        if (err)
            snprintf(err, errlen, "samples %d, seeds %d, jobs %d: 1.. samples and seeds, at most %d runs, 1..%d jobs", samples, seeds, jobs,
                     FSS_SWEEP_MAX_RUNS, FSS_SWEEP_MAX_JOBS);
        fss_uncertainty_free(u);
        return NULL;
    }
    fss_sweep_run *runs = calloc((size_t)samples * seeds, sizeof *runs);
    if (!runs) {
        fss_uncertainty_free(u);
        return NULL;
    }
    fss_sweep_opts so = {0, 1, NULL, NULL, NULL, stop, NULL};
    int st = fss_robustness_run(&nominal->def, &design->def, u, sample_seed, samples, seeds, jobs, &so, runs, NULL, NULL, err, errlen);
    char *t = NULL;
    if (!st && stop && *stop) {
        if (err) snprintf(err, errlen, "stopped before the end");
    } else if (!st) {
        t = fss_json_print_text(fss_robustness_object(nominal, design, u, set_name, sample_seed, samples, seeds, runs, jobs, 1,
                                                      wall_now() - t0));
    }
    free(runs);
    fss_uncertainty_free(u);
    return t;
}
