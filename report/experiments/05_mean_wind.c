/* Sect. 3.1, Eq. (2), Fig. 5: the mean wind profile. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "figures/figure.h"

/* The paper's operational and survival thresholds of v10 (Sect. 3.1). */
static const double v10_operational_mps = 4.0, v10_survival_mps = 8.0;

/* Fig. 5: mean wind speed against height for both thresholds (Eq. 2). */
static int run(report_ctx *ctx)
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

REPORT_EXPERIMENT("fig05", "Mean wind profile", "Sect. 3.1, Eq. (2), Fig. 5", run);
