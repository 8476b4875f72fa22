/* Cost of one control update of the built-in dynamic controller (Sect. 8.2) as an embedded,
 * real-time loop would call it at 100 Hz: a new accelerometer sample, then update(). Prints
 * nanoseconds per update (wall clock, median of 7 batches).
 *   build/bench_control [updates_per_batch]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "fss/fss.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    long n = argc > 1 ? atol(argv[1]) : 1000000;
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    d.control.kind = FSS_CONTROL_DYNAMIC;
    fss_model *m = malloc(sizeof *m);
    char err[256];
    if (!m || fss_model_init(m, &d, err, sizeof err)) {
        fprintf(stderr, "bench_control: %s\n", m ? err : "out of memory");
        return 1;
    }
    fss_builtin_ctx ctx;
    fss_controller c = fss_builtin_controller(m, &ctx);
    if (c.init) c.init(c.ctx, m);
    fss_measurement meas;
    memset(&meas, 0, sizeof meas);
    for (int i = 0; i < 3; i++) meas.R_GB[i][i] = 1.0;
    fss_sas_command cmd;
    double t[7], sink = 0;
    for (int b = 0; b < 7; b++) {
        double t0 = now();
        for (long k = 0; k < n; k++) {
            meas.t_s = k * 0.01;
            meas.accel_new = 1;
            meas.accel_mps2[0] = 1e-3 * (double)(k & 15);
            meas.accel_radps2[1] = 1e-5 * (double)(k & 7);
            c.update(c.ctx, m, &meas, &cmd);
            sink += cmd.a_mps2[0];
        }
        t[b] = (now() - t0) / (double)n;
    }
    qsort(t, 7, sizeof t[0], cmp);
    printf("dynamic controller update: %.1f ns per call (median of 7 x %ld; checksum %g)\n", t[3] * 1e9, n, sink);
    free(m);
    return 0;
}
