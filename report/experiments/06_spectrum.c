/* Sect. 3.2, Eqs. (3)-(4), Fig. 6: the Davenport spectrum and the gust filter. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "figures/figure.h"

/* Fig. 6: the Davenport spectrum (Eq. 3, beta^2 form) against the Eq. (4)
 * filter's output PSD under both white-noise conventions, 1e-4 .. 10 Hz. */
static int run(report_ctx *ctx)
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

REPORT_EXPERIMENT("fig06", "Davenport spectrum and the gust filter", "Sect. 3.2, Eqs. (3)-(4), Fig. 6", run);
