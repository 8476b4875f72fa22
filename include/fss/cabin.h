/* fss — the feed cabin: A-B rotator and SAS (Sect. 5, Appendix A). */
#ifndef FSS_CABIN_H
#define FSS_CABIN_H

#include "fss/def.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { FSS_CABIN_NPARTS = 16 }; /* platform, framework, SAS base, 6 x 2 leg parts, end effector */

/* One rigid part of the cabin at the initial state, expressed in {C}. */
typedef struct {
    const char *name;        /* "cable_platform", "framework", "sas_base", "leg1_base_side", ... */
    double mass_kg;
    double com_m[3];         /* mass centre in {C}, from the cable-platform centre */
    double inertia_kgm2[3][3]; /* about its own mass centre, axes of {C} */
} fss_cabin_part;

/* Quantities derived once (part of the immutable fss_model). */
typedef struct {
    fss_cabin_part part[FSS_CABIN_NPARTS];
    double mass_kg;              /* composite mass of the whole feed cabin incl. cable platform */
    double com_m[3];             /* composite mass centre in {C} */
    double inertia_kgm2[3][3];   /* composite inertia about the cable-platform centre, axes of {C} */
    double terminal_m[3];        /* origin of {P} (FSS terminal) in {C} at the initial state */
    double leg_length0_m[6];     /* SAS leg lengths at the nominal pose */
} fss_cabin_model;

/* Derive fss_cabin_model for m (called by fss_model_init). */
int fss_cabin_init(fss_model *m, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
