/* fss — the cable-driven Stewart manipulator: Sect. 4, Eqs. (6)-(11). */
#ifndef FSS_CABLE_H
#define FSS_CABLE_H

#include "fss/def.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Quantities derived once from fss_cable_def (part of the immutable fss_model). */
typedef struct {
    double length0_m[6];      /* L_Cj0: cable lengths at the nominal pose (Eq. 7) */
    double stiffness_npm[6];  /* K_j = A E / L (Eq. 11; L = unstretched length) */
    double unstretched_m[6];  /* zero-force lengths: L_Cj0 (perturbation) or L_Cj0 - T0/K (pretensioned) */
    double tension0_n[6];     /* static tensions at the nominal pose (0 in the perturbation convention) */
} fss_cable_model;

/* Derive fss_cable_model for m (called by fss_model_init after the cabin). */
int fss_cable_init(fss_model *m, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
