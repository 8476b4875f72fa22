/* The report's wind experiments: Sect. 3, Figs. 5, 6 and 8. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "report.h"

/* The paper's operational and survival thresholds of v10 (Sect. 3.1). */
static const double v10_operational_mps = 4.0, v10_survival_mps = 8.0;

/* Fig. 5: mean wind speed against height for both thresholds (Eq. 2). */
int report_exp_mean_wind(report_ctx *ctx)
{
    enum { NZ = 191 }; /* 10 .. 200 m every metre */
    const double z0 = 10.0, z1 = 200.0;
    const fss_wind_def *w = &ctx->model->def.wind;
    fss_wind_def wo = *w, ws = *w;
    wo.v10_mps = v10_operational_mps;
    ws.v10_mps = v10_survival_mps;
    double z[NZ], vo[NZ], vs[NZ];
    for (int i = 0; i < NZ; i++) {
        z[i] = z0 + (z1 - z0) * i / (NZ - 1);
        vo[i] = fss_wind_mean_speed(&wo, z[i]);
        vs[i] = fss_wind_mean_speed(&ws, z[i]);
    }
    double h = w->height_m;
    double v_op = fss_wind_mean_speed(&wo, h), v_sv = fss_wind_mean_speed(&ws, h);
    report_set_number(ctx, "mean_wind_operational", v_op, NAN, "Eq. (2) at z = %g m, alpha = %g", h, w->alpha);
    report_set_number(ctx, "mean_wind_survival", v_sv, NAN, "Eq. (2) at z = %g m, alpha = %g", h, w->alpha);
    report_setting_add(ctx, "heights", "%d from %g to %g m", NZ, z0, z1);

    rp_figure f;
    rp_figure_init(&f, 1, 1);
    rp_panel *p = rp_add_panel(&f, "Mean wind profile, Eq. (2) (Fig. 5)", "mean wind speed v#dm#u (m/s)",
                               "height z (m)");
    p->legend = RP_LEGEND_BOTTOM_RIGHT;
    p->xmin = 0;
    p->xmax = 20;
    p->ymin = 0;
    p->ymax = z1;
    char lo[64], ls[64];
    snprintf(lo, sizeof lo, "operational, v#d10#u = %g m/s", v10_operational_mps);
    snprintf(ls, sizeof ls, "survival, v#d10#u = %g m/s", v10_survival_mps);
    rp_add_series(p, vo, z, NZ, lo);
    rp_add_series(p, vs, z, NZ, ls);
    char lh[64];
    snprintf(lh, sizeof lh, "feed-cabin height (%g m)", h);
    rp_add_marker(p, RP_MARK_HLINE, 0, h, lh);
    rp_add_marker(p, RP_MARK_POINT, 6.136, 145, "paper: 6.136, 12.27 m/s");
    rp_add_marker(p, RP_MARK_POINT, 12.27, 145, NULL);
    return report_figure(ctx, "fig05_mean_wind", "Fig. 5: mean wind speed against height for the operational and "
                                                 "survival thresholds; red: the paper's values at the cabin height.",
                         &f);
}

/* Fig. 6: the Davenport spectrum (Eq. 3, beta^2 form) against the Eq. (4)
 * filter's output PSD under both white-noise conventions, 1e-4 .. 10 Hz. */
int report_exp_spectrum(report_ctx *ctx)
{
    enum { NF = 401 };
    const fss_model *m = ctx->model;
    const double f0 = 1e-4, f1 = 10.0, dt = m->def.sim.dt_s;
    const double v = m->wind.spectrum_speed_mps, L = m->def.wind.davenport_length_m, kappa = m->def.wind.kappa;
    double f[NF], dav[NF], filt[NF], unit[NF], printed[NF];
    double worst_db = 0, worst_f = f0;
    for (int i = 0; i < NF; i++) {
        f[i] = f0 * pow(f1 / f0, (double)i / (NF - 1));
        dav[i] = fss_wind_psd(m, FSS_SPECTRUM_DAVENPORT, f[i]);
        filt[i] = fss_wind_filter_psd(m, f[i]);
        unit[i] = fss_wind_filter_output_psd(m, FSS_NOISE_UNIT_VARIANCE, dt, f[i]);
        /* Eq. (3) as printed: beta, not beta^2, in the numerator */
        double beta = L * f[i] / v;
        printed[i] = 4 * kappa * v * v * beta / (f[i] * pow(1 + beta * beta, 4.0 / 3.0));
        double db = fabs(10 * log10(filt[i] / dav[i]));
        if (db > worst_db) {
            worst_db = db;
            worst_f = f[i];
        }
    }
    report_row_add(ctx, "filter_fit_max_db", "largest gap between the Eq. (4) filter and Davenport, 1e-4..10 Hz",
                   "dB", NAN, CMP_NONE, 0);
    report_set_number(ctx, "filter_fit_max_db", worst_db, NAN,
                      "|10 log10(|TF|^2 / S)| at %.3g Hz; mean speed in the spectrum %.4g m/s; the paper only "
                      "says the filter approximates Davenport well",
                      worst_f, v);
    report_setting_add(ctx, "frequencies", "%d log-spaced from %g to %g Hz", NF, f0, f1);

    rp_figure fig;
    rp_figure_init(&fig, 1, 1);
    rp_panel *p = rp_add_panel(&fig, "Davenport spectrum and the approximation filter (Fig. 6)", "frequency f (Hz)",
                               "one-sided PSD of the gust ((m/s)#u2#d/Hz)");
    p->logx = p->logy = 1;
    p->xmin = f0;
    p->xmax = f1;
    p->legend = RP_LEGEND_BOTTOM_LEFT;
    char ldav[96], lunit[96];
    snprintf(ldav, sizeof ldav, "Davenport, Eq. (3) with #gb#u2#d, v = %.4g m/s", v);
    snprintf(lunit, sizeof lunit, "filter, noise of unit variance per %g s step", dt);
    rp_add_series(p, f, dav, NF, ldav);
    rp_add_series(p, f, filt, NF, "filter |TF(j2#gpf)|#u2#d (noise PSD 1/Hz)");
    rp_series *su = rp_add_series(p, f, unit, NF, lunit);
    if (su) su->dashed = 1;
    rp_series *sp = rp_add_series(p, f, printed, NF, "Eq. (3) as printed (#gb, not #gb#u2#d)");
    if (sp) {
        sp->dashed = 1;
        sp->color = RP_GREY;
    }
    rp_add_marker(p, RP_MARK_VLINE, 0.01, 0, "paper: main wind effect near 0.01 Hz");
    return report_figure(ctx, "fig06_spectrum",
                         "Fig. 6: the Davenport spectrum and the PSD the Eq. (4) filter produces, for white noise of "
                         "one-sided PSD 1/Hz and for noise of unit variance per time step; dashed grey: Eq. (3) as "
                         "printed.",
                         &fig);
}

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
int report_exp_wind_force(report_ctx *ctx)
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
    st = report_parallel(ctx, ns, force_sample, &j);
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
