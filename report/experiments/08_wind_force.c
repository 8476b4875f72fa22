/* Sect. 3.3, Eq. (5), Fig. 8: a wind-force sample. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "figures/figure.h"

/* One wind-force sample of the run length (Eq. 5): mean and standard deviation. */
typedef struct {
    const fss_model *m;
    double dt, duration;
    int n;          /* steps */
    double *force;  /* n samples of seed 0 (NULL: statistics only) */
    double *mean, *std; /* per seed */
} force_job;

static int force_sample(int k, void *user)
{
    force_job *j = user;
    fss_wind_gen *g = NULL;
    int st = fss_wind_gen_create(j->m, j->m->def.sim.seed + (uint64_t)k, j->dt, j->duration, &g);
    if (st) return st;
    double s = 0, s2 = 0;
    for (int i = 0; i < j->n; i++) {
        double t = i * j->dt;
        double F = fss_wind_force(j->m, t, fss_wind_gen_next(g));
        if (k == 0 && j->force) j->force[i] = F;
        s += F;
        s2 += F * F;
    }
    fss_wind_gen_free(g);
    j->mean[k] = s / j->n;
    j->std[k] = sqrt(fmax(0, s2 / j->n - j->mean[k] * j->mean[k]));
    return 0;
}

static void mean_std(const double *x, int n, double *mean, double *sd)
{
    double s = 0, s2 = 0;
    for (int i = 0; i < n; i++) s += x[i];
    *mean = s / n;
    for (int i = 0; i < n; i++) s2 += (x[i] - *mean) * (x[i] - *mean);
    *sd = n > 1 ? sqrt(s2 / (n - 1)) : NAN;
}

/* Fig. 8: a wind force sample over the run (Eq. 5), and its statistics over the seeds. */
static int run(report_ctx *ctx)
{
    const fss_model *m = ctx->model;
    force_job j = {.m = m, .dt = m->def.sim.dt_s, .duration = report_pick(ctx, m->def.sim.duration_s, 600.0)};
    j.n = (int)lround(j.duration / j.dt);
    int ns = ctx->seeds;
    j.force = malloc((size_t)j.n * sizeof *j.force);
    double *t = malloc((size_t)j.n * sizeof *t);
    j.mean = malloc((size_t)ns * sizeof *j.mean);
    j.std = malloc((size_t)ns * sizeof *j.std);
    int st = 2;
    if (!j.force || !t || !j.mean || !j.std) {
        snprintf(ctx->err, sizeof ctx->err, "out of memory (%d samples)", j.n);
        goto done;
    }
    const report_slots out[3] = {{j.mean, sizeof *j.mean, sizeof *j.mean, ns},
                                 {j.std, sizeof *j.std, sizeof *j.std, ns},
                                 {j.force, 0, (size_t)j.n * sizeof *j.force, 1}}; /* seed 0's series */
    st = report_parallel(ctx, ns, force_sample, &j, out, 3);
    if (st) {
        snprintf(ctx->err, sizeof ctx->err, "wind generator: %s", fss_status_string(st));
        goto done;
    }
    for (int i = 0; i < j.n; i++) t[i] = i * j.dt;

    /* the expected mean force 1/2 rho A (v_m^2 + sigma_g^2), sigma_g^2 from the generator */
    fss_wind_gen *g = NULL;
    double var = 0;
    if (fss_wind_gen_create(m, m->def.sim.seed, j.dt, j.duration, &g) == FSS_OK) var = fss_wind_gen_variance(g);
    fss_wind_gen_free(g);
    const fss_wind_def *w = &m->def.wind;
    double vm = m->wind.v_mean_mps, expect = 0.5 * w->air_density_kgpm3 * w->area_m2 * (vm * vm + var);
    double mm, ms, sm, ss;
    mean_std(j.mean, ns, &mm, &ms);
    mean_std(j.std, ns, &sm, &ss);
    report_seed_values(ctx, "mean wind force over the run", "N", j.mean, ns);
    report_seed_values(ctx, "standard deviation of the wind force", "N", j.std, ns);
    report_row_add(ctx, "wind_force_mean", "mean wind force on the cabin over the run (Eq. 5)", "N", NAN,
                   CMP_NONE, 0);
    report_set_number(ctx, "wind_force_mean", mm, ms,
                      "%d seed(s) of %g s; expected 1/2 rho A (v_m^2 + sigma_g^2) = %.5g N with v_m = %.4g m/s, "
                      "sigma_g = %.3g m/s",
                      ns, j.duration, expect, vm, sqrt(var));
    report_row_add(ctx, "wind_force_std", "standard deviation of the wind force over the run", "N", NAN, CMP_NONE,
                   0);
    report_set_number(ctx, "wind_force_std", sm, ss, "%d seed(s); noise convention %s", ns,
                      w->noise == FSS_NOISE_PSD ? "psd (one-sided 1/Hz)" : "unit variance per step");
    report_setting_add(ctx, "duration", "%g s at dt = %g s, %d seed(s), figure: seed %llu", j.duration, j.dt, ns,
                       (unsigned long long)m->def.sim.seed);

    for (int i = 0; i < j.n; i++) j.force[i] *= 1e-3; /* kN for the figure */
    rp_figure fig;
    rp_figure_init(&fig, 1, 1);
    rp_panel *p = rp_add_panel(&fig, "Wind force on the feed cabin, Eq. (5) (Fig. 8)", "time t (s)",
                               "wind force F (kN)");
    p->xmin = 0;
    p->xmax = j.duration;
    p->legend = RP_LEGEND_TOP_RIGHT;
    char ls[128], lm[96];
    snprintf(ls, sizeof ls, "sample, seed %llu, v#d10#u = %g m/s", (unsigned long long)m->def.sim.seed, w->v10_mps);
    snprintf(lm, sizeof lm, "mean wind only: %.4g kN", 0.5e-3 * w->air_density_kgpm3 * w->area_m2 * vm * vm);
    rp_add_series(p, t, j.force, j.n, ls);
    double mx[2] = {0, j.duration}, fm = 0.5e-3 * w->air_density_kgpm3 * w->area_m2 * vm * vm, my[2] = {fm, fm};
    rp_series *sm_line = rp_add_series(p, mx, my, 2, lm);
    if (sm_line) {
        sm_line->dashed = 1;
        sm_line->color = RP_GREY;
    }
    st = report_figure(ctx, "fig08_wind_force",
                       "Fig. 8: a sample of the wind force (mean wind plus Eq. (4) gust) used by the simulations.",
                       &fig);
done:
    free(j.force);
    free(t);
    free(j.mean);
    free(j.std);
    return st;
}

REPORT_EXPERIMENT("fig08", "Wind force sample", "Sect. 3.3, Eq. (5), Fig. 8", run);
