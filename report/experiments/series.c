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
    int m = rf_count(stride, 0, t->n);
    rp_panel *q = rp_add_panel(f, "feedback force against acceleration, whole run", "platform acceleration a#dx#u (m/s#u2#d)",
                               "SAS feedback force F#dx#u (kN)");
    rp_series *s = rp_add_series(q, rf_col(mem, t, TR_AX, stride, 1.0, 0, t->n), rf_col(mem, t, TR_FX, stride, 1e-3, 0, t->n),
                                 m, rf_printf(mem, "%d samples, correlation %.3f", m, corr));
    if (s) s->draw = RP_POINTS;
}
