/* Helpers for the report's figures (report_figs.h). */
#include "report_figs.h"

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
