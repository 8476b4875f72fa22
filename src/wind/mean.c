/* Mean wind profile (Sect. 3.1, Eq. 2), the wind force (Sect. 3.3, Eq. 5) and the
 * derived wind quantities of the model. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fss/model.h"
#include "math/vec3.h"
#include "wind/wind_internal.h"

/* Eq. (2): v_m(z) = v10 (z / 10)^alpha */
double fss_wind_mean_speed(const fss_wind_def *w, double z_m)
{
    return w->v10_mps * pow(z_m / w->ref_height_m, w->alpha);
}

double fss_wind_mean_at(const fss_model *m, double t_s)
{
    double ramp = m->def.wind.mean_ramp_s;
    if (!(t_s >= 0)) return 0.0;
    if (ramp > 0 && t_s < ramp) return m->wind.v_mean_mps * (t_s / ramp);
    return m->wind.v_mean_mps;
}

/* Eq. (5): p = 1/2 rho v^2 on the effective area A; |v| v keeps the sign of the flow */
double fss_wind_force(const fss_model *m, double t_s, double v_gust_mps)
{
    const fss_wind_def *w = &m->def.wind;
    double v = fss_wind_mean_at(m, t_s) + v_gust_mps; /* Eq. (1) */
    return 0.5 * w->air_density_kgpm3 * w->area_m2 * fabs(v) * v;
}

void fss_wind_force_vec(const fss_model *m, double t_s, double v_gust_mps, double F_n[3])
{
    double f = fss_wind_force(m, t_s, v_gust_mps);
    for (int i = 0; i < 3; i++) F_n[i] = f * m->wind.direction[i];
}

int fss_wind_init(fss_model *m, char *err, size_t errlen)
{
    const fss_wind_def *w = &m->def.wind;
    memset(&m->wind, 0, sizeof m->wind);
    m->wind.v_mean_mps = fss_wind_mean_speed(w, w->height_m);
    m->wind.spectrum_speed_mps = w->spectrum_speed == FSS_SPEED_V10 ? w->v10_mps : m->wind.v_mean_mps;
    /* the Davenport variance 6 kappa v^2 (the integral of Eq. 3), shared by Kaimal and von Karman */
    m->wind.sigma_mps = sqrt(6.0 * w->kappa) * m->wind.spectrum_speed_mps;
    v3_store(v3_unit(v3_load(w->direction)), m->wind.direction);
    {
        double g = tgamma(1.0 / 3.0) / tgamma(5.0 / 6.0);
        m->wind.karman_coef = 4.0 * M_PI * g * g;
    }
    if (!isfinite(m->wind.v_mean_mps) || !isfinite(m->wind.spectrum_speed_mps)) {
        if (err) snprintf(err, errlen, "wind: mean speed v_m(%g m) is not finite (check wind.height_m, wind.alpha)", w->height_m);
        return FSS_ERR_INVALID;
    }
    return wind_filter_init(m, err, errlen);
}
