/* Sampled input signals (a measured wind, an A-B rotator trajectory): n samples of ncol
 * values at strictly increasing times, interpolated linearly and held at the ends. Internal. */
#ifndef FSS_SIM_SERIES_H
#define FSS_SIM_SERIES_H

#include <stddef.h>

typedef struct {
    int n, ncol;
    double *t; /* n times (s) */
    double *v; /* n x ncol values, row-major */
} fss_series;

/* Copy the samples into s (replacing what it held). what names the signal in messages. */
int fss_series_set(fss_series *s, int n, int ncol, const double *t, const double *v, const char *what, char *err,
                   size_t errlen);
/* Values at time t into out[ncol]. No allocation. */
void fss_series_at(const fss_series *s, double t, double *out);
void fss_series_free(fss_series *s);

#endif
