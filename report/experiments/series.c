/* Helpers for the report's figures (series.h). */
#include "experiments/series.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>

static void *keep(rf_mem *mem, void *p)
{
    if (!p) return NULL;
    if (mem->n >= RF_MEM_MAX) {
        free(p);
        return NULL;
    }
    mem->p[mem->n++] = p;
    return p;
}

double *rf_alloc(rf_mem *mem, int n) { return keep(mem, malloc((size_t)(n > 0 ? n : 1) * sizeof(double))); }

char *rf_printf(rf_mem *mem, const char *fmt, ...)
{
    static char empty[1] = "";
    va_list ap;
    va_start(ap, fmt);
    int need = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    char *s = need >= 0 ? keep(mem, malloc((size_t)need + 1)) : NULL;
    if (!s) return empty;
    va_start(ap, fmt);
    vsnprintf(s, (size_t)need + 1, fmt, ap);
    va_end(ap);
    return s;
}

int rf_count(int stride, int from, int to) { return to > from ? (to - from + stride - 1) / stride : 0; }

double *rf_col(rf_mem *mem, const rs_trace *t, int ch, int stride, double scale, int from, int to)
{
    int n = rf_count(stride, from, to);
    double *v = rf_alloc(mem, n);
    if (!v) return NULL;
    for (int i = 0; i < n; i++) v[i] = scale * t->v[ch][from + i * stride];
    return v;
}

int rf_index(const rs_trace *t, double t_s)
{
    int i = 0;
    while (i < t->n && t->v[TR_T][i] < t_s - 1e-9) i++;
    return i;
}

void rf_mem_free(rf_mem *mem)
{
    for (int i = 0; i < mem->n; i++) free(mem->p[i]);
    mem->n = 0;
}

/* RMS of channel ch over samples [from, to). */
double rf_trace_rms(const rs_trace *t, int ch, int from, int to)
{
    double s = 0;
    for (int i = from; i < to; i++) s += t->v[ch][i] * t->v[ch][i];
    return to > from ? sqrt(s / (to - from)) : NAN;
}

double rf_trace_maxabs(const rs_trace *t, int ch)
{
    double m = 0;
    for (int i = 0; i < t->n; i++) m = fmax(m, fabs(t->v[ch][i]));
    return m;
}

/* Two channels over [from, to), each divided by its RMS there, and a scatter of the whole
 * run (about 1500 samples): feedback force X against platform acceleration X. */
void rf_feedback_panels(rp_figure *f, rf_mem *mem, const rs_trace *t, int from, int to, double corr,
                            const char *title)
{
    int stride = t->n > 1500 ? t->n / 1500 : 1; /* about 1500 points in the scatter */
    rp_panel *p = rp_add_panel(f, title, "time t (s)", "signal / its RMS (1)");
    int n = to - from;
    double *tt = rf_col(mem, t, TR_T, 1, 1.0, from, to);
    double ra = rf_trace_rms(t, TR_AX, from, to), rf = rf_trace_rms(t, TR_FX, from, to);
    double *a = rf_col(mem, t, TR_AX, 1, ra > 0 ? 1.0 / ra : 1.0, from, to);
    double *fx = rf_col(mem, t, TR_FX, 1, rf > 0 ? 1.0 / rf : 1.0, from, to);
    rp_add_series(p, tt, a, n, rf_printf(mem, "platform acceleration a#dx#u / %.3g m/s#u2#d", ra));
    rp_add_series(p, tt, fx, n, rf_printf(mem, "SAS feedback force F#dx#u / %.3g kN", 1e-3 * rf));
    p->xmin = tt ? tt[0] : 0;
    p->xmax = tt && n > 0 ? tt[n - 1] : 1;
    /* the sample at t = 0 is left out: the wind has just switched on and the controller has not acted
     * yet (feedback force 0 at the largest acceleration), a point far from all the others */
    int s0 = t->n > 1 ? 1 : 0;
    int m = rf_count(stride, s0, t->n);
    rp_panel *q = rp_add_panel(f, "feedback force against acceleration, whole run from the first control step",
                               "platform acceleration a#dx#u (m/s#u2#d)", "SAS feedback force F#dx#u (kN)");
    rp_series *s = rp_add_series(q, rf_col(mem, t, TR_AX, stride, 1.0, s0, t->n),
                                 rf_col(mem, t, TR_FX, stride, 1e-3, s0, t->n), m,
                                 rf_printf(mem, "%d samples, correlation %.3f", m, corr));
    if (s) s->draw = RP_POINTS;
}

int rf_envelope(rf_mem *mem, const rs_trace *t, int ch, double scale, double offset, double bin_s, int from, int to,
                double **x, double **lo, double **hi)
{
    *x = *lo = *hi = NULL;
    if (to <= from || !(bin_s > 0)) return 0;
    double t0 = t->v[TR_T][from], t1 = t->v[TR_T][to - 1];
    int nb = (int)ceil((t1 - t0) / bin_s + 1e-9);
    if (nb < 1) nb = 1;
    *x = rf_alloc(mem, nb);
    *lo = rf_alloc(mem, nb);
    *hi = rf_alloc(mem, nb);
    if (!*x || !*lo || !*hi) return 0;
    int n = 0, i = from;
    for (int b = 0; b < nb && i < to; b++) {
        double end = t0 + (b + 1) * bin_s, mn = INFINITY, mx = -INFINITY;
        int first = i;
        while (i < to && (t->v[TR_T][i] < end || b == nb - 1)) {
            double v = scale * (t->v[ch][i] - offset);
            if (v < mn) mn = v;
            if (v > mx) mx = v;
            i++;
        }
        if (i == first) continue;
        (*x)[n] = 0.5 * (t->v[TR_T][first] + t->v[TR_T][i - 1]);
        (*lo)[n] = mn;
        (*hi)[n] = mx;
        n++;
    }
    return n;
}

rp_panel *rf_band_panel(rp_figure *f, rf_mem *mem, const rs_trace *t, int ch, double scale, double bin_s,
                        const char *title, const char *ylabel)
{
    double *x, *lo, *hi;
    int nb = rf_envelope(mem, t, ch, scale, 0.0, bin_s, 0, t->n, &x, &lo, &hi);
    rp_panel *p = rp_add_panel(f, title, "time t (s)", ylabel);
    if (!p) return NULL;
    rp_series *b = rp_add_series(p, x, lo, nb, NULL);
    if (b) {
        b->draw = RP_BAND;
        b->y2 = hi;
    }
    p->xmin = 0;
    p->xmax = t->n ? t->v[TR_T][t->n - 1] : 1;
    p->legend = RP_LEGEND_NONE;
    return p;
}
