/* Gust spectra (Sect. 3.2): Davenport (Eq. 3, textbook beta^2 form) and the Kaimal and
 * von Karman alternatives, one-sided, (m/s)^2/Hz. */
#include <math.h>

#include "fss/model.h"

double fss_wind_psd(const fss_model *m, int kind, double f_hz)
{
    const fss_wind_def *w = &m->def.wind;
    double v = m->wind.spectrum_speed_mps, s2 = m->wind.sigma_mps * m->wind.sigma_mps;
    if (!(f_hz > 0) || !(v > 0)) return 0.0;
    switch (kind) {
    case FSS_SPECTRUM_DAVENPORT: {
        /* Eq. (3) with beta^2 in the numerator: S = 4 kappa v^2 beta^2 / (f (1 + beta^2)^(4/3)) */
        double b = w->davenport_length_m * f_hz / v;
        return 4.0 * w->kappa * v * v * b * b / (f_hz * pow(1.0 + b * b, 4.0 / 3.0));
    }
    case FSS_SPECTRUM_KAIMAL: {
        /* Kaimal (IEC 61400-1): f S / sigma^2 = 4 f L / v / (1 + 6 f L / v)^(5/3) */
        double x = w->kaimal_length_m / v;
        return s2 * 4.0 * x / pow(1.0 + 6.0 * f_hz * x, 5.0 / 3.0);
    }
    case FSS_SPECTRUM_KARMAN: {
        /* von Karman (IEC 61400-1 ed. 2): f S / sigma^2 = 4 f L / v / (1 + c (f L / v)^2)^(5/6) */
        double x = w->karman_length_m / v, y = f_hz * x;
        return s2 * 4.0 * x / pow(1.0 + m->wind.karman_coef * y * y, 5.0 / 6.0);
    }
    default: return 0.0;
    }
}
