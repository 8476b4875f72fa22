/* Sampled input signals: see series.h. */
#include "sim/series.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fss/status.h"

int fss_series_set(fss_series *s, int n, int ncol, const double *t, const double *v, const char *what, char *err,
                   size_t errlen)
{
    if (n < 1) {
        if (err) snprintf(err, errlen, "%s: no samples", what);
        return FSS_ERR_INVALID;
    }
    for (int i = 0; i < n; i++) {
        int ok = isfinite(t[i]) && (i == 0 || t[i] > t[i - 1]);
        for (int k = 0; k < ncol; k++) ok = ok && isfinite(v[(size_t)i * ncol + k]);
        if (!ok) {
            if (err) snprintf(err, errlen, "%s: sample %d: times must be finite and strictly increasing, values finite", what, i + 1);
            return FSS_ERR_INVALID;
        }
    }
    double *nt = malloc((size_t)n * sizeof *nt), *nv = malloc((size_t)n * (size_t)ncol * sizeof *nv);
    if (!nt || !nv) {
        free(nt);
        free(nv);
        return FSS_ERR_NOMEM;
    }
    memcpy(nt, t, (size_t)n * sizeof *nt);
    memcpy(nv, v, (size_t)n * (size_t)ncol * sizeof *nv);
    fss_series_free(s);
    s->n = n;
    s->ncol = ncol;
    s->t = nt;
    s->v = nv;
    return FSS_OK;
}

void fss_series_at(const fss_series *s, double t, double *out)
{
    int lo = 0, hi = s->n - 1;
    double u = 0;
    if (t <= s->t[0]) {
        hi = 0;
    } else if (t >= s->t[s->n - 1]) {
        lo = hi;
    } else {
        while (hi - lo > 1) {
            int mid = (lo + hi) / 2;
            if (s->t[mid] <= t) lo = mid; else hi = mid;
        }
        u = (t - s->t[lo]) / (s->t[hi] - s->t[lo]);
    }
    const double *a = s->v + (size_t)lo * s->ncol, *b = s->v + (size_t)hi * s->ncol;
    for (int k = 0; k < s->ncol; k++) out[k] = a[k] + u * (b[k] - a[k]);
}

void fss_series_free(fss_series *s)
{
    free(s->t);
    free(s->v);
    s->t = s->v = NULL;
    s->n = 0;
}
