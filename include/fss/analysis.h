/* fss — signal analysis helpers shared by the commands and the report. */
#ifndef FSS_ANALYSIS_H
#define FSS_ANALYSIS_H

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Welch power spectral density (over GSL's mixed-radix real FFT) ---- */

typedef enum { FSS_WINDOW_HANN = 0, FSS_WINDOW_RECT } fss_psd_window;
typedef enum { FSS_DETREND_MEAN = 0, FSS_DETREND_NONE, FSS_DETREND_LINEAR } fss_psd_detrend;

typedef struct {
    size_t segment_length; /* samples per segment, >= 8 (any length; powers of 2 are fastest) */
    double overlap;        /* fraction of a segment shared with the next, in [0, 1), default 0.5 */
    int window;            /* fss_psd_window, default Hann (periodic) */
    int detrend;           /* fss_psd_detrend applied to each segment, default mean */
} fss_psd_opts;

/* Defaults: the given segment length, 50 % overlap, Hann window, mean removed per segment. */
fss_psd_opts fss_psd_default_opts(size_t segment_length);

typedef struct fss_psd fss_psd; /* workspace: FFT tables, window, one segment buffer */

/* Allocate a workspace for opts (copied). Returns FSS_OK, FSS_ERR_INVALID (bad options)
 * or FSS_ERR_NOMEM. */
int fss_psd_create(const fss_psd_opts *opts, fss_psd **out);
void fss_psd_free(fss_psd *p); /* NULL allowed */

/* Number of frequency bins of the estimate: segment_length / 2 + 1 (0 .. Nyquist). */
size_t fss_psd_bins(const fss_psd *p);

/* One-sided PSD (units of x^2 per Hz) of x[0], x[stride], ..., x[(n-1) stride] sampled at
 * dt_s, by Welch's method: the average over segments of (2 dt / sum w^2) |FFT(w x)|^2 (factor 1
 * instead of 2 at 0 and Nyquist), so that sum(psd) df estimates the variance of a stationary signal.
 * f_hz (may be NULL) and psd must hold fss_psd_bins(p) values; nseg (may be NULL) receives the
 * number of segments averaged. No allocation. Returns FSS_OK or FSS_ERR_INVALID (n shorter than a
 * segment, dt_s not positive). */
int fss_psd_welch(fss_psd *p, const double *x, size_t stride, size_t n, double dt_s, double *f_hz, double *psd,
                  size_t *nseg);

#ifdef __cplusplus
}
#endif
#endif
