/* fss — wind disturbance model: Sect. 3, Eqs. (1)-(5). */
#ifndef FSS_WIND_H
#define FSS_WIND_H

#include "fss/def.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Quantities derived once from fss_wind_def (part of the immutable fss_model). */
typedef struct {
    double v_mean_mps;         /* Eq. (2): mean speed at the cabin height */
    double spectrum_speed_mps; /* the mean speed used in the spectra (cabin or v10) */
} fss_wind_model;

/* Eq. (2): mean wind speed at height z_m (m/s). */
double fss_wind_mean_speed(const fss_wind_def *w, double z_m);

/* Derive fss_wind_model for m (called by fss_model_init). */
int fss_wind_init(fss_model *m, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
