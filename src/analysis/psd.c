/* Welch power spectral density estimate over GSL's mixed-radix real FFT. */
#include <gsl/gsl_fft_real.h>
#include <math.h>
#include <stdlib.h>

#include "fss/analysis.h"
#include "fss/status.h"

struct fss_psd {
    fss_psd_opts o;
    gsl_fft_real_wavetable *wt;
    gsl_fft_real_workspace *ws;
    double *window; /* [L] */
    double *seg;    /* [L] */
    double wsum2;   /* sum of window^2 */
};

fss_psd_opts fss_psd_default_opts(size_t segment_length)
{
    fss_psd_opts o = {segment_length, 0.5, FSS_WINDOW_HANN, FSS_DETREND_MEAN};
    return o;
}

int fss_psd_create(const fss_psd_opts *opts, fss_psd **out)
{
    *out = NULL;
    if (opts->segment_length < 8 || !(opts->overlap >= 0 && opts->overlap < 1) ||
        (opts->window != FSS_WINDOW_HANN && opts->window != FSS_WINDOW_RECT) ||
        (opts->detrend != FSS_DETREND_MEAN && opts->detrend != FSS_DETREND_NONE && opts->detrend != FSS_DETREND_LINEAR))
        return FSS_ERR_INVALID;
    size_t L = opts->segment_length;
    fss_psd *p = calloc(1, sizeof *p);
    if (!p) return FSS_ERR_NOMEM;
    p->o = *opts;
    p->wt = gsl_fft_real_wavetable_alloc(L);
    p->ws = gsl_fft_real_workspace_alloc(L);
    p->window = malloc(L * sizeof *p->window);
    p->seg = malloc(L * sizeof *p->seg);
    if (!p->wt || !p->ws || !p->window || !p->seg) {
        fss_psd_free(p);
        return FSS_ERR_NOMEM;
    }
    p->wsum2 = 0;
    for (size_t i = 0; i < L; i++) {
        /* periodic Hann: 0.5 (1 - cos(2 pi i / L)) */
        double w = opts->window == FSS_WINDOW_HANN ? 0.5 * (1.0 - cos(2.0 * M_PI * (double)i / (double)L)) : 1.0;
        p->window[i] = w;
        p->wsum2 += w * w;
    }
    *out = p;
    return FSS_OK;
}

void fss_psd_free(fss_psd *p)
{
    if (!p) return;
    gsl_fft_real_wavetable_free(p->wt);
    gsl_fft_real_workspace_free(p->ws);
    free(p->window);
    free(p->seg);
    free(p);
}

size_t fss_psd_bins(const fss_psd *p)
{
    return p->o.segment_length / 2 + 1;
}

/* Remove the mean or the least-squares line from y[0..L-1]. */
static void detrend(double *y, size_t L, int kind)
{
    if (kind == FSS_DETREND_NONE) return;
    double sy = 0, sty = 0, tm = 0.5 * (double)(L - 1), stt = 0;
    for (size_t i = 0; i < L; i++) sy += y[i];
    double mean = sy / (double)L, slope = 0;
    if (kind == FSS_DETREND_LINEAR) {
        for (size_t i = 0; i < L; i++) {
            double t = (double)i - tm;
            sty += t * (y[i] - mean);
            stt += t * t;
        }
        slope = sty / stt;
    }
    for (size_t i = 0; i < L; i++) y[i] -= mean + slope * ((double)i - tm);
}

int fss_psd_welch(fss_psd *p, const double *x, size_t stride, size_t n, double dt_s, double *f_hz, double *psd,
                  size_t *nseg)
{
    size_t L = p->o.segment_length, nb = L / 2 + 1;
    if (nseg) *nseg = 0;
    if (n < L || !(dt_s > 0) || stride < 1) return FSS_ERR_INVALID;
    size_t hop = (size_t)floor((double)L * (1.0 - p->o.overlap) + 0.5);
    if (hop < 1) hop = 1;
    for (size_t k = 0; k < nb; k++) psd[k] = 0;
    size_t count = 0;
    for (size_t s0 = 0; s0 + L <= n; s0 += hop, count++) {
        double *y = p->seg;
        for (size_t i = 0; i < L; i++) y[i] = x[(s0 + i) * stride];
        detrend(y, L, p->o.detrend);
        for (size_t i = 0; i < L; i++) y[i] *= p->window[i];
        gsl_fft_real_transform(y, 1, L, p->wt, p->ws);
        /* halfcomplex: y[0] = Re Y_0, y[2k-1] = Re Y_k, y[2k] = Im Y_k, y[L-1] = Re Y_{L/2} (L even) */
        psd[0] += y[0] * y[0];
        for (size_t k = 1; k < nb; k++) {
            if (2 * k == L) {
                psd[k] += y[L - 1] * y[L - 1];
            } else {
                double re = y[2 * k - 1], im = y[2 * k];
                psd[k] += 2.0 * (re * re + im * im);
            }
        }
    }
    double scale = dt_s / (p->wsum2 * (double)count);
    for (size_t k = 0; k < nb; k++) {
        psd[k] *= scale;
        if (f_hz) f_hz[k] = (double)k / ((double)L * dt_s);
    }
    if (nseg) *nseg = count;
    return FSS_OK;
}
