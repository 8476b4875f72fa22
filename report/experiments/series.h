/* Small helpers for the report's figures: memory that lives until the figure is
 * drawn (series data, labels), columns of a trace scaled to display units. */
#ifndef FSS_REPORT_EXPERIMENTS_SERIES_H
#define FSS_REPORT_EXPERIMENTS_SERIES_H

#include "experiments/sim.h"
#include "figures/plot.h"

enum { RF_MEM_MAX = 256 };

/* Allocations of one figure, freed together by rf_mem_free (zero-initialise). */
typedef struct {
    int n;
    void *p[RF_MEM_MAX];
} rf_mem;

/* n doubles owned by mem (NULL when out of memory or mem is full). */
double *rf_alloc(rf_mem *mem, int n);
/* A formatted string owned by mem ("" when out of memory). */
char *rf_printf(rf_mem *mem, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* Samples from .. to-1 (every stride-th) of channel ch of t, times scale. */
double *rf_col(rf_mem *mem, const rs_trace *t, int ch, int stride, double scale, int from, int to);
/* Number of samples rf_col returns for the same arguments. */
int rf_count(int stride, int from, int to);
/* Index of the first sample at or after time t_s. */
int rf_index(const rs_trace *t, double t_s);
void rf_mem_free(rf_mem *mem);
/* RMS of channel ch over samples [from, to); largest |value| of channel ch. */
double rf_trace_rms(const rs_trace *t, int ch, int from, int to);
double rf_trace_maxabs(const rs_trace *t, int ch);
/* Two panels: platform acceleration X and SAS feedback force X over [from, to), each over its
 * RMS, and a scatter of the whole run (about 1500 samples) with the correlation corr. */
void rf_feedback_panels(rp_figure *f, rf_mem *mem, const rs_trace *t, int from, int to, double corr,
                        const char *title);

#endif
