/* Mean wind profile, Sect. 3.1. */
#include <math.h>
#include <string.h>

#include "fss/model.h"

/* Eq. (2): v_m(z) = v10 (z / 10)^alpha */
double fss_wind_mean_speed(const fss_wind_def *w, double z_m)
{
    return w->v10_mps * pow(z_m / w->ref_height_m, w->alpha);
}

int fss_wind_init(fss_model *m, char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    const fss_wind_def *w = &m->def.wind;
    memset(&m->wind, 0, sizeof m->wind);
    m->wind.v_mean_mps = fss_wind_mean_speed(w, w->height_m);
    m->wind.spectrum_speed_mps = w->spectrum_speed == FSS_SPEED_V10 ? w->v10_mps : m->wind.v_mean_mps;
    return FSS_OK;
}
