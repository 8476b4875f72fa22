/* fss — the built model: a validated definition plus every quantity derived
 * from it once (nominal cable lengths, discretised gust filter, composite
 * cabin mass properties, ...). Immutable after fss_model_init(). */
#ifndef FSS_MODEL_H
#define FSS_MODEL_H

#include "fss/def.h"
#include "fss/status.h"
#include "fss/wind.h"
#include "fss/cable.h"
#include "fss/cabin.h"

#ifdef __cplusplus
extern "C" {
#endif

struct fss_model {
    fss_model_def def;      /* the definition it was built from (validated) */
    fss_wind_model wind;    /* derived wind quantities (fss/wind.h) */
    fss_cabin_model cabin;  /* derived cabin quantities (fss/cabin.h) */
    fss_cable_model cable;  /* derived cable-robot quantities (fss/cable.h) */
    uint64_t hash;          /* FNV-1a hash of the canonical JSON of def (provenance) */
};

/* Work and memory bounds checked by fss_model_init before any run: the steps of one run
 * (sim.duration_s / sim.dt_s) and the pose-latency history (sensors.pose_latency_s / sim.dt_s). */
#define FSS_MAX_STEPS 100000000
#define FSS_MAX_HISTORY 1000000

/* Validate def (every field's range, then cross-field checks) and build the
 * model into *m. On failure returns a status and writes "field=value: reason
 * (accepted range, unit)" into err (err may be NULL; errlen its size). */
int fss_model_init(fss_model *m, const fss_model_def *def, char *err, size_t errlen);

/* Range-check every field of def (the checks fss_model_init does first). */
int fss_model_def_validate(const fss_model_def *def, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
