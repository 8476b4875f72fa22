/* Internal helpers of the wind model (src/wind/), not part of the public API. */
#ifndef FSS_WIND_INTERNAL_H
#define FSS_WIND_INTERNAL_H

#include <stddef.h>

#include "fss/model.h"

/* Build the speed-scaled Eq. (4) filter, its state space and ZOH matrices into m->wind. */
int wind_filter_init(fss_model *m, char *err, size_t errlen);

/* 3x3 matrices are row-major double[9], vectors double[3].
 * Stationary covariance of x' = A x + B w with w of one-sided PSD 1 /Hz (two-sided 1/2):
 * A P + P A' + B B' / 2 = 0. Returns 0, or -1 if singular. */
int wind_lyap_continuous(const double *A, const double *B, double *P);

/* Stationary covariance of x+ = Ad x + Bd w with var(w) = q: P = Ad P Ad' + q Bd Bd'. */
int wind_lyap_discrete(const double *Ad, const double *Bd, double q, double *P);

#endif
