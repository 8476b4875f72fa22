/* Beyond the paper: FAST as built, the preset fast (docs/assumptions.md "Preset fast", docs/cable.md, docs/wind.md):
 * measured against modelled lowest frequency and damping (Li, Sun, Li, Yao, Universe 10(12):450, 2024), the
 * coupled modes with the cable modes and their damping, what would have to change to bring the lowest mode into
 * the measured band (a sensitivity table, nothing tuned), the 3-D wind field's spectra and coherence against
 * their models, the sky coverage, and the uncontrolled and lqg response of the truth plant beside the physical
 * preset (lqg designed on the physical preset: the engineer's design model).
 *
 * CPU budget (default report): modes and sensitivity ~5 s, the field check ~2 s, the coverage ~9 s, the runs
 * 4 variants x 3 seeds (fast: 900 s with lumped cables, ~3 s; with lqg ~6 s). --quick: 30 s runs, coarse grids. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "experiments/runs.h"
#include "figures/figure.h"
#include "figures/wind_check.h"
#include "fss/lumped.h"
#include "fss/modelfile.h"
#include "fss/plan.h"

/* the measured band of the lowest cabin-cable mode and the measured damping (Li et al., Universe 2024) */
static const double band_lo_hz = 0.12, band_hi_hz = 0.2, zeta_meas = 0.004;
static const double req_rms_mm = 10.0; /* FAST's accuracy requirement of the feed (fast-facts) */

/* the lowest coupled mode of def (undamped frequency, Hz) and its label; NaN on failure */
static double lowest_mode(const fss_model_def *def, fss_lumped_mode *out, char *err, size_t errlen)
{
    fss_model *m = malloc(sizeof *m);
    double f = NAN;
    if (m && !fss_model_init(m, def, err, errlen)) {
        fss_lumped_mode md;
        if (fss_lumped_modes_about(m, NULL, 1, &md, err, errlen) == 1) {
            f = md.frequency_hz;
            if (out) *out = md;
        }
    }
    free(m);
    return f;
}

/* The sensitivity parameters: def with the parameter scaled by k. */
enum { NPAR = 5 };
static const char *const par_name[NPAR] = {"cable axial stiffness EA (cable.modulus_pa)",
                                           "drive-side length (cable.drive_length_m, all six)",
                                           "cabin mass (every part's mass and inertia)",
                                           "cable mass per length (cable.density_kgpm3)",
                                           "pretension at fixed masses (the weight carried: gravity_mps2)"};
static void scaled(const fss_model_def *base, int p, double k, fss_model_def *d)
{
    *d = *base;
    switch (p) {
    case 0: d->cable.modulus_pa *= k; break;
    case 1:
        for (int j = 0; j < 6; j++) d->cable.drive_length_m[j] *= k;
        break;
    case 2: {
        fss_body_def *parts[] = {&d->cabin.platform, &d->cabin.framework, &d->cabin.sas_base,
                                 &d->sas.leg_base_side, &d->sas.leg_platform_side, &d->sas.end_effector};
        for (int i = 0; i < 6; i++) {
            parts[i]->mass_kg *= k;
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) parts[i]->inertia_kgm2[a][b] *= k;
        }
        break;
    }
    case 3: d->cable.density_kgpm3 *= k; break;
    default:
        for (int i = 0; i < 3; i++) d->gravity_mps2[i] *= k;
        break;
    }
}

/* The scale k of parameter p that puts the lowest mode at f_target: Newton on ln f against ln k with the
 * local elasticity, bracketed to [1/50, 50]; NaN when it is not reached there. */
static double needed_scale(const fss_model_def *base, int p, double f_target, double f1, double e1, fss_lumped_mode *at,
                           char *err, size_t n)
{
    double lk = 0, lf = log(f1), e = e1, lo = log(1.0 / 50), hi = log(50.0);
    for (int it = 0; it < 12; it++) {
        if (!(fabs(e) > 1e-4)) return NAN; /* the frequency does not depend on it */
        double step = (log(f_target) - lf) / e, nk = lk + step;
        if (nk < lo) nk = lo;
        if (nk > hi) nk = hi;
        fss_model_def d;
        scaled(base, p, exp(nk), &d);
        double f = lowest_mode(&d, at, err, n);
        if (!isfinite(f)) return NAN;
        if (fabs(log(f / f_target)) < 1e-4) return exp(nk);
        if (nk != lk) e = (log(f) - lf) / (nk - lk);
        if ((nk == lo || nk == hi) && (log(f_target) - log(f)) * e * (nk == hi ? 1 : -1) > 0) return NAN; /* beyond */
        lk = nk, lf = log(f);
    }
    return NAN;
}

/* the field check (the fast preset's own field model), its table and figure */
static int wind_check(report_ctx *ctx, const fss_model *F)
{
    fss_wind_check_opts o = fss_wind_check_default_opts();
    o.duration_s = report_pick(ctx, o.duration_s, 1800.0);
    o.groups = (int)report_pick(ctx, o.groups, 2);
    fss_wind_check *c = malloc(sizeof *c);
    if (!c) {
        snprintf(ctx->err, sizeof ctx->err, "out of memory");
        return 2;
    }
    if (fss_wind_field_check(F, F->def.sim.seed, &o, c, ctx->err, sizeof ctx->err)) {
        free(c);
        return 2;
    }
    report_block *t = report_table_begin(
        ctx, "fast_wind_check",
        "The preset fast's 3-D wind field against its models (fss wind --preset fast --field-check): the largest "
        "error of the Welch PSD over the 1/3-octave bands 0.01-2 Hz per component, and of the co-coherence over "
        "octave bands at three lateral separations",
        "component\tPSD max |error| (dB)\tcoherence max |error| at 2 m\tat 6.5 m\tat 13 m");
    static const char *const comp[3] = {"u (along the wind)", "v (across)", "w (vertical)"};
    double psd_worst = 0, coh_worst = 0;
    for (int k = 0; k < 3; k++) {
        report_table_row(t, "%s\t%.3f\t%.4f\t%.4f\t%.4f", comp[k], c->psd_max_db[k], c->coh_max_err[k][0],
                         c->coh_max_err[k][1], c->coh_max_err[k][2]);
        psd_worst = fmax(psd_worst, c->psd_max_db[k]);
        for (int q = 0; q < 3; q++) coh_worst = fmax(coh_worst, c->coh_max_err[k][q]);
    }
    report_text(ctx,
                "The field the truth plant is driven by (Davenport's u spectrum at v10 with Kaimal's v and w, "
                "Davenport's coherence, the Veers method) checked as a wind engineer checks TurbSim's: %d groups of "
                "probes, %.0f s each: PSD within %.2f dB of the target spectra and co-coherence within %.3f of the "
                "model (the goals: 1 dB and 0.05).",
                o.groups, o.duration_s, psd_worst, coh_worst);
    report_row_add(ctx, "fast_wind_psd_db", "3-D wind field: largest PSD error over 0.01-2 Hz, u v w (preset fast)", "dB",
                   NAN, CMP_AT_MOST, 1.0);
    report_set_number(ctx, "fast_wind_psd_db", psd_worst, NAN, "%d groups x %.0f s", o.groups, o.duration_s);
    report_row_add(ctx, "fast_wind_coherence", "3-D wind field: largest co-coherence error at 2, 6.5, 13 m (preset fast)",
                   "1", NAN, CMP_AT_MOST, 0.05);
    report_set_number(ctx, "fast_wind_coherence", coh_worst, NAN, "the same field");
    static rp_wind_check_buf buf; /* (one experiment runs at a time) */
    rp_figure fig;
    char foot[256];
    rp_wind_check_figure(&fig, &buf, F, &o, c, report_footer_models(ctx, F, NULL, foot, sizeof foot));
    int st = report_figure(ctx, "fast_wind_check",
                           "Preset fast: the 3-D wind field's premultiplied spectra f S(f) of u, v, w against their "
                           "targets (top left) and each component's co-coherence at 2, 6.5 and 13 m across the wind "
                           "against Davenport's model; points: Welch estimates in bands.",
                           &fig);
    free(c);
    return st;
}

/* the sky coverage of the preset (fss_plan_coverage) and its map */
static int coverage(report_ctx *ctx, const fss_model *F)
{
    int nzen = (int)report_pick(ctx, 8, 3), naz = (int)report_pick(ctx, 24, 8);
    size_t n = fss_coverage_count(nzen, naz);
    fss_coverage_point *pts = calloc(n, sizeof *pts);
    double *x[2] = {rs_buffer(ctx, (int)n), rs_buffer(ctx, (int)n)}, *y[2] = {rs_buffer(ctx, (int)n), rs_buffer(ctx, (int)n)};
    enum { NC = 121 };
    double cx[4][NC], cy[4][NC];
    fss_coverage_summary sum;
    int st = pts && x[0] && x[1] && y[0] && y[1] ? 0 : 2;
    if (st) snprintf(ctx->err, sizeof ctx->err, "out of memory");
    if (!st && fss_plan_coverage(F, F->def.site.zenith_limit_rad, nzen, naz, pts, n, &sum, NULL, NULL, ctx->err,
                                 sizeof ctx->err))
        st = 2;
    if (!st) {
        int k[2] = {0, 0};
        for (size_t i = 0; i < n; i++) { /* north up, east to the right; radius = zenith angle (deg) */
            int c = pts[i].exists ? 0 : 1;
            double z = pts[i].zenith_rad * 180 / M_PI, a = pts[i].azimuth_rad;
            x[c][k[c]] = z * sin(a), y[c][k[c]] = z * cos(a), k[c]++;
        }
        for (int r = 0; r < 4; r++)
            for (int i = 0; i < NC; i++) cx[r][i] = 10 * (r + 1) * sin(2 * M_PI * i / (NC - 1)), cy[r][i] = 10 * (r + 1) * cos(2 * M_PI * i / (NC - 1));
        rp_figure fig;
        rp_figure_init(&fig, 1, 1);
        fig.width_px = fig.height_px = 800;
        char foot[256];
        fig.footer = report_footer_models(ctx, F, NULL, foot, sizeof foot);
        rp_panel *p = rp_add_panel(&fig, "Sky coverage of the preset fast to 40 deg", "east (zenith angle, deg)",
                                   "north (zenith angle, deg)");
        p->subtitle = "a source's direction: a pose with every tension within the limits, or none";
        p->xmin = p->ymin = -42, p->xmax = p->ymax = 42;
        for (int r = 0; r < 4; r++) {
            rp_series *s = rp_add_series(p, cx[r], cy[r], NC, r == 3 ? "10, 20, 30, 40 deg" : NULL);
            if (s) s->color = 5, s->width = 0.8;
        }
        rp_series *s = rp_add_series(p, x[0], y[0], k[0], "a pose within the limits");
        if (s) s->draw = RP_POINTS, s->filled = 1, s->color = 3;
        s = rp_add_series(p, x[1], y[1], k[1], "no pose within the limits");
        if (s) s->draw = RP_POINTS, s->filled = 1, s->color = 2;
        report_text(ctx,
                    "Sky coverage (fss plan --coverage --preset fast, %d x %d cells to %.0f deg): a pose within the tilt "
                    "ranges (14 deg platform, 26.4 deg rotator, 30 deg yaw) keeps every tension within %.0f..%.0f kN "
                    "over %.3f of the cap's solid angle, at %d of %d azimuths on its edge; the planned pose does so "
                    "over %.3f. The planner's statics are straight cables' (docs/tracking.md): the 30 t cabin of the "
                    "preset carries less weight than App. B's 36.2 t, so its tensions are lower throughout.",
                    nzen, naz, F->def.site.zenith_limit_rad * 180 / M_PI, F->def.site.tension_min_N / 1e3,
                    F->def.site.tension_max_N / 1e3, sum.fraction_exists, sum.edge_exists, naz, sum.fraction_planned);
        report_row_add(ctx, "fast_sky_coverage", "sky coverage at 40 deg: fraction of the cap with a pose within the limits "
                                                 "(preset fast)", "1", NAN, CMP_NONE, 0);
        report_set_number(ctx, "fast_sky_coverage", sum.fraction_exists, NAN, "%d of %d azimuths on the edge",
                          sum.edge_exists, naz);
        st = report_figure(ctx, "fast_coverage",
                           "Preset fast: the sky cap to 40 deg zenith angle seen from above (north up, east right, "
                           "radius = zenith angle of the source), each cell's direction marked by whether a pose of "
                           "platform tilt, yaw and rotator within their ranges keeps all six tensions within the limits.",
                           &fig);
    }
    free(pts);
    for (int c = 0; c < 2; c++) free(x[c]), free(y[c]);
    return st;
}

/* the fields in which the fast preset differs from the physical one, with their sources */
static void params_table(report_ctx *ctx, const fss_model *F, const fss_model *P)
{
    report_block *t = report_table_begin(ctx, "fast_params",
                                         "The fields in which the preset fast (FAST as built) differs from the preset "
                                         "physical (fss params --preset fast; sources and reasons in docs/assumptions.md)",
                                         "field\tphysical\tfast\tsource");
    int n = 0;
    for (int i = 0; i < fss_model_field_count(); i++) {
        fss_field_info fi;
        char a[160], b[160];
        fss_model_field_info(i, &fi);
        if (!strcmp(fi.path, "preset")) continue;
        if (fss_model_def_get_text(&P->def, fi.path, a, sizeof a) || fss_model_def_get_text(&F->def, fi.path, b, sizeof b))
            continue;
        if (!strcmp(a, b)) continue;
        report_table_row(t, "%s\t%.60s\t%.60s\t%s", fi.path, a, b, fi.source);
        n++;
    }
    report_text(ctx, "%d fields differ; every other field is the physical preset's.", n);
}

static int run(report_ctx *ctx)
{
    const fss_model *F = ctx->fast, *P = ctx->physical;
    params_table(ctx, F, P);

    /* ---- the modes: measured against modelled ---- */
    enum { NM = 200 };
    fss_lumped_mode *md = malloc(NM * sizeof *md);
    if (!md) {
        snprintf(ctx->err, sizeof ctx->err, "out of memory");
        return 2;
    }
    int nm = fss_lumped_modes_about(F, NULL, NM, md, ctx->err, sizeof ctx->err);
    double damped[4];
    if (nm < 1 || fss_lumped_damped_about(F, NULL, damped, ctx->err, sizeof ctx->err)) {
        free(md);
        return 2;
    }
    int kp = -1, k20 = -1; /* the lowest platform-labelled mode, the lowest with 20 % of its energy in the platform */
    double zmin = INFINITY;
    for (int k = nm - 1; k >= 0; k--) {
        if (md[k].cable == 0) kp = k;
        if (md[k].platform_share >= 0.2) k20 = k;
    }
    for (int k = 0; k < nm; k++) zmin = fmin(zmin, md[k].damping_ratio);
    report_block *t = report_table_begin(
        ctx, "fast_modes",
        "The lowest coupled modes of the preset fast (fss modes --preset fast): platform, lumped cables (8 elements) "
        "and drive sides about the still-air equilibrium, with the mean wind's aerodynamic damping; damping ratio "
        "phi^T C phi / (2 omega) of each mode (cable dampers, drag, structural damping)",
        "mode\tfrequency (Hz)\tdamping ratio\tplatform energy share\tlabel");
    int show = (int)report_pick(ctx, 24, 12);
    for (int k = 0; k < nm && k < show; k++)
        report_table_row(t, "%d\t%.4f\t%.4f\t%.3f\t%s", k + 1, md[k].frequency_hz, md[k].damping_ratio, md[k].platform_share,
                         md[k].label);
    report_block *c = report_table_begin(ctx, "fast_measured",
                                         "FAST measured (Li, Sun, Li, Yao, Universe 10(12):450, 2024, doi "
                                         "10.3390/universe10120450: the cabin's inertial navigation in 2022-23) against "
                                         "the preset fast",
                                         "quantity\tmeasured\tpreset fast\tcommand");
    report_table_row(c, "lowest frequency of the cabin-cable system\t%.2f-%.2f Hz\t%.4f Hz (%s; %.0f %% of its energy in "
                        "the platform)\tfss modes --preset fast", band_lo_hz, band_hi_hz, md[0].frequency_hz, md[0].label,
                     100 * md[0].platform_share);
    if (k20 >= 0)
        report_table_row(c, "lowest mode with >= 20 %% of its energy in the platform\t-\t%.4f Hz (%s)\tthe same",
                         md[k20].frequency_hz, md[k20].label);
    if (kp >= 0)
        report_table_row(c, "lowest platform mode (>= 50 %% in the platform)\t-\t%.4f Hz (%s)\tthe same",
                         md[kp].frequency_hz, md[kp].label);
    report_table_row(c, "damping ratio\t>= %.3f\tsmallest %.4f (damped eigenproblem, %.0f modes, at %.3f Hz); lowest "
                        "mode %.4f\tthe same", zeta_meas, damped[0], damped[3], damped[1], md[0].damping_ratio);
    double gap = md[0].frequency_hz / band_hi_hz - 1;
    report_row_add(ctx, "fast_lowest_mode_hz", "lowest cabin-cable mode, preset fast (measured 0.12-0.2 Hz, Li et al. 2024)",
                   "Hz", NAN, CMP_AT_MOST, band_hi_hz);
    report_set_number(ctx, "fast_lowest_mode_hz", md[0].frequency_hz, NAN, "%s", md[0].label);
    if (md[0].frequency_hz > band_hi_hz)
        report_row_why(ctx, "fast_lowest_mode_hz",
                       "%.1f %% above the measured band's upper edge from the modelled physics (nothing tuned); the "
                       "section's sensitivity table says which element would have to change by how much", 100 * gap);
    report_row_add(ctx, "fast_damping_min", "smallest damping ratio over every mode of the preset fast (measured >= 0.004)",
                   "1", NAN, CMP_AT_LEAST, zeta_meas);
    report_set_number(ctx, "fast_damping_min", damped[0], NAN, "damped eigenproblem of %.0f modes", damped[3]);

    /* ---- the sensitivity of the lowest mode ---- */
    fss_model_def base = F->def;
    base.cable.structural_damping_ratio = 0; /* (frequencies: undamped; the damping matrix is not needed) */
    base.wind.model = FSS_WIND_SCALAR;
    double f0 = lowest_mode(&base, NULL, ctx->err, sizeof ctx->err);
    if (!isfinite(f0)) {
        free(md);
        return 2;
    }
    report_block *s = report_table_begin(
        ctx, "fast_sensitivity",
        "What would bring the lowest mode of the preset fast into the measured band: its elasticity d ln f / d ln p "
        "by central differences (+-1 %), d f / d p, and the factor on p that alone puts the lowest mode at the "
        "band's upper edge 0.2 Hz (none within x1/50..x50: -; where another mode becomes the lowest, it is named)",
        "parameter p\tvalue\telasticity\td f_lowest / d p\tfactor for 0.2 Hz");
    double e[NPAR], need[NPAR], pv[NPAR] = {base.cable.modulus_pa, base.cable.drive_length_m[0], F->cabin.mass_kg,
                                            base.cable.density_kgpm3, fabs(base.gravity_mps2[2])};
    static const char *const pu[NPAR] = {"Pa", "m", "kg", "kg/m^3", "m/s^2"};
    for (int p = 0; p < NPAR; p++) {
        fss_model_def dp, dm;
        scaled(&base, p, 1.01, &dp);
        scaled(&base, p, 1.0 / 1.01, &dm);
        double fp = lowest_mode(&dp, NULL, ctx->err, sizeof ctx->err), fm = lowest_mode(&dm, NULL, ctx->err, sizeof ctx->err);
        e[p] = log(fp / fm) / (2 * log(1.01));
        fss_lumped_mode at;
        need[p] = needed_scale(&base, p, band_hi_hz, f0, e[p], &at, ctx->err, sizeof ctx->err);
        char nb[96];
        if (isfinite(need[p]))
            snprintf(nb, sizeof nb, "x%.3g (%+.0f %%)%s%s", need[p], 100 * (need[p] - 1),
                     strcmp(at.label, md[0].label) ? ", the lowest mode then: " : "", strcmp(at.label, md[0].label) ? at.label : "");
        else
            snprintf(nb, sizeof nb, "-");
        report_table_row(s, "%s\t%.4g %s\t%+.3f\t%.3g Hz per %s\t%s", par_name[p], pv[p], pu[p], e[p], e[p] * f0 / pv[p], pu[p], nb);
    }
    int best = -1;
    for (int p = 0; p < NPAR; p++)
        if (isfinite(need[p]) && (best < 0 || fabs(log(need[p])) < fabs(log(need[best])))) best = p;
    report_text(ctx,
                "Measured (Li et al. 2024): the lowest cabin-cable mode at about %.2f-%.2f Hz, damping ratio at least %.3f. "
                "Modelled from the physics of the preset (lumped cables with mass and drag, drive sides of %.0f m, the "
                "30 t cabin, the measured damping on every mode): the lowest mode is %.4f Hz, %s, %.1f %% above the "
                "band's upper edge, with %.0f %% of its kinetic energy in the platform (the lowest with at least 20 %%: "
                "%.4f Hz; the lowest platform mode: %.4f Hz). Every one of the %.0f modes is damped at least %.4f "
                "(damped eigenproblem; the modal estimates %.4f and up): the measured bound holds on every mode by "
                "construction of the structural damping, and the cable modes gain the drag's aerodynamic damping in the "
                "mean wind. No parameter was tuned to close the frequency gap: the lowest mode is a cable's own "
                "transverse mode, sqrt(T / mu) / 2 L, set by the tension and the cable's mass per length; the factor "
                "closest to 1 that would alone put it at 0.2 Hz is %s x%.3g. The measured range is over the operating "
                "poses (off the zenith the lowest mode falls, docs/cable.md's map) and the real cables' mass per length "
                "(strands, sheath, the curtain mechanism's cables hung on them) is not published.",
                band_lo_hz, band_hi_hz, zeta_meas, base.cable.drive_length_m[0], md[0].frequency_hz, md[0].label, 100 * gap,
                100 * md[0].platform_share, k20 >= 0 ? md[k20].frequency_hz : NAN, kp >= 0 ? md[kp].frequency_hz : NAN,
                damped[3], damped[0], zmin, best >= 0 ? par_name[best] : "none", best >= 0 ? need[best] : NAN);
    free(md);

    /* ---- the wind field and the sky ---- */
    int st = wind_check(ctx, F);
    if (!st) st = coverage(ctx, F);
    if (st) return st;

    /* ---- the response: uncontrolled and lqg (designed on the physical preset), fast beside physical ---- */
    enum { NV = 7 };
    static const char *const vname[NV] = {"physical, no control", "physical, lqg (its own design)",
                                          "fast, no control", "fast, lqg designed on physical",
                                          "fast, lqg designed on fast with straight cables",
                                          "physical, robust (its own design)", "fast, robust designed on physical"};
    int N = rs_seeds(ctx);
    if (N > 3) N = 3; /* (a fast run with lqg costs about 6 CPU-s) */
    rs_run *runs = calloc((size_t)(NV * N), sizeof *runs);
    if (!runs) {
        snprintf(ctx->err, sizeof ctx->err, "out of memory");
        return 2;
    }
    /* the designs: the physical preset's, and the truth preset's own parameters with straight cables (30 t, drive
     * sides in series, the 3-D wind's aerodynamic damping in its linearisation; no chains: fss linearize has none) */
    fss_model_def design = P->def, design2 = F->def, design3 = P->def;
    design.control.kind = design2.control.kind = FSS_CONTROL_LQG;
    design3.control.kind = FSS_CONTROL_ROBUST;
    design2.cable.model = FSS_CABLE_STRAIGHT;
    design2.cable.structural_damping_modes = FSS_DAMPING_PLATFORM;
    for (int v = 0; v < NV; v++) {
        fss_model_def d = v < 2 || v == 5 ? P->def : F->def;
        d.control.kind = v >= 5 ? FSS_CONTROL_ROBUST : v == 1 || v >= 3 ? FSS_CONTROL_LQG : FSS_CONTROL_NONE;
        if (ctx->quick) d.sim.duration_s = rs_duration(ctx, v < 2 ? P : F), d.sim.stats_from_s = 0;
        rs_seed_runs(runs + v * N, N, &d);
        for (int k = 0; k < N; k++) {
            runs[v * N + k].design = v == 3 ? &design : v == 4 ? &design2 : v == 6 ? &design3 : NULL;
            if (k == 0) runs[v * N + k].trace_every = 10;
        }
    }
    st = rs_run_all(ctx, runs, NV * N);
    double *vals = rs_buffer(ctx, N);
    if (st || !vals) {
        free(vals);
        rs_free(runs, NV * N);
        free(runs);
        return 2;
    }
    report_block *w = report_table_begin(
        ctx, "fast_response",
        "Uncontrolled and lqg response, v10 = 4 m/s: the physical preset (600 s from rest, statistics from t = 0) "
        "beside the truth plant fast (900 s from the mean-wind equilibrium, statistics from 300 s); lqg in fast is "
        "the physical preset's design running on the truth plant (mean +/- sd over the same seeds)",
        "run\tterminal RMS (mm)\tterminal max (mm)\tpointing RMS (arcmin)\tplatform max offset (mm)\tSAS max (mm)\tdiverged");
    report_stat rms[NV], pt[NV];
    for (int v = 0; v < NV; v++) {
        char a1[64], a2[64], a3[64], a4[64], a5[64];
        rms[v] = rs_stat(runs + v * N, N, rs_rms_mm, vals);
        pt[v] = rs_stat(runs + v * N, N, rs_point_arcmin, vals);
        report_stat mx = rs_stat(runs + v * N, N, rs_max_mm, vals), pl = rs_stat(runs + v * N, N, rs_platform_mm, vals);
        report_stat sas = rs_stat(runs + v * N, N, rs_sas_mm, vals);
        report_table_row(w, "%s\t%s\t%s\t%s\t%s\t%s\t%d of %d", vname[v], rs_fmt(a1, sizeof a1, rms[v], 2),
                         rs_fmt(a2, sizeof a2, mx, 1), rs_fmt(a3, sizeof a3, pt[v], 2), rs_fmt(a4, sizeof a4, pl, 1),
                         rs_fmt(a5, sizeof a5, sas, 1), rs_diverged(runs + v * N, N), N);
    }
    report_row_add(ctx, "fast_none_terminal_rms", "terminal RMS error, no control, preset fast (truth plant), v10 = 4 m/s",
                   "mm", NAN, CMP_NONE, 0);
    rs_set_stat(ctx, "fast_none_terminal_rms", rms[2], "statistics from 300 s of 900 s, from the mean-wind equilibrium");
    report_row_add(ctx, "fast_lqg_terminal_rms", "terminal RMS error, lqg designed on physical, run in preset fast",
                   "mm", NAN, CMP_AT_MOST, req_rms_mm);
    rs_set_stat(ctx, "fast_lqg_terminal_rms", rms[3], "the same runs");
    report_row_add(ctx, "fast_lqg_own_terminal_rms", "terminal RMS error, lqg designed on fast with straight cables, run in "
                   "preset fast", "mm", NAN, CMP_AT_MOST, req_rms_mm);
    rs_set_stat(ctx, "fast_lqg_own_terminal_rms", rms[4], "the same seeds");
    report_row_add(ctx, "physical_robust_terminal_rms", "terminal RMS error, robust (its own design), preset physical, "
                   "v10 = 4 m/s", "mm", NAN, CMP_AT_MOST, req_rms_mm);
    rs_set_stat(ctx, "physical_robust_terminal_rms", rms[5], "600 s from rest, statistics from t = 0 (docs/lqg.md)");
    report_row_add(ctx, "fast_robust_terminal_rms", "terminal RMS error, robust designed on physical, run in preset fast",
                   "mm", NAN, CMP_AT_MOST, req_rms_mm);
    rs_set_stat(ctx, "fast_robust_terminal_rms", rms[6], "the same seeds (docs/lqg.md: the Monte Carlo over the uncertainty set)");
    report_text(ctx,
                "The lqg controller designed on the engineer's model (physical: straight massless cables, scalar "
                "gust at one point) runs on the truth plant: terminal error %.2f mm RMS against %.2f mm on its own "
                "design model (uncontrolled %.1f and %.1f mm; pointing %.2f and %.2f arcmin with lqg), %d seed(s)%s. "
                "Most of it is a steady error of a few mm along the wind (the figure): the truth plant's cables sag "
                "and carry drag, so its static response to the wind (platform offset against tilt) is not the design "
                "model's, and the filter's wind-force state cannot match both measured offset and tilt. Designed on "
                "the truth preset's own parameters with straight cables instead (the 30 t cabin, drive sides, the "
                "3-D wind's aerodynamic damping): %.2f mm. The cable modes and the chains' statics are outside every "
                "design fss linearize can make today: the difference is the controllers' robustness to them.",
                rms[3].mean, rms[1].mean, rms[2].mean, rms[0].mean, pt[3].mean, pt[1].mean, N,
                ctx->quick ? " (--quick: 30 s runs, statistics from t = 0)" : "", rms[4].mean);
    /* the first seed's terminal X error over time */
    rp_figure fig;
    rp_figure_init(&fig, 1, 2);
    fig.height_px = 900;
    char foot[256];
    fig.footer = report_footer_models(ctx, P, F, foot, sizeof foot);
    rp_panel *p1 = rp_add_panel(&fig, "No control", "t (s)", "terminal error x (mm)");
    rp_panel *p2 = rp_add_panel(&fig, "lqg and robust (designed on physical)", "t (s)", "terminal error x (mm)");
    if (!ctx->quick) {
        rp_add_marker(p1, RP_MARK_VLINE, F->def.sim.stats_from_s, 0, "fast: statistics from here");
        rp_add_marker(p2, RP_MARK_VLINE, F->def.sim.stats_from_s, 0, NULL);
    }
    double *ym[NV] = {0};
    static const int drawn[5] = {0, 1, 2, 3, 6}; /* (and robust on fast beside lqg) */
    /* the legend: the panel says no control or designed on physical, the line its plant and controller */
    static const char *const label[NV] = {"physical", "physical, lqg", "fast (truth plant)", "fast, lqg", NULL, NULL,
                                          "fast, robust"};
    for (int q5 = 0; q5 < 5 && !st; q5++) {
        int v = drawn[q5];
        const rs_trace *tr = &runs[v * N].tr;
        if (!(ym[v] = rs_buffer(ctx, tr->n > 0 ? tr->n : 1))) st = 2;
        for (int i = 0; !st && i < tr->n; i++) ym[v][i] = tr->v[TR_EX][i] * 1e3;
        if (!st) {
            rp_series *q = rp_add_series(v == 6 || v % 2 ? p2 : p1, tr->v[TR_T], ym[v], tr->n, label[v]);
            if (q) q->color = v == 6 ? 3 : v < 2 ? 1 : 2, q->width = 1.2;
        }
    }
    if (!st)
        st = report_figure(ctx, "fast_response",
                           "Terminal error along the wind, first seed: the physical preset (from rest) and the truth "
                           "plant fast (from the mean-wind equilibrium), without control and with lqg designed on the "
                           "physical preset; below also robust designed on the physical preset, on fast.",
                           &fig);
    for (int v = 0; v < NV; v++) free(ym[v]);
    free(vals);
    rs_free(runs, NV * N);
    free(runs);
    return st;
}

REPORT_EXPERIMENT("fast", "Beyond the paper: FAST as built (the truth plant, preset fast)",
                  "docs/assumptions.md (Preset fast), Li et al. 2024", run);
