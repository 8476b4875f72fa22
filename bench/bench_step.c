/* Speed of one coupled simulation step, as a ratio against a baseline measured in the same
 * process: the rigid-composite cable-robot RK4 step (fss_platform_rk4_step), which has the same
 * integrator but no cabin dynamics. Also: simulated seconds per wall-clock second.
 *   build/bench_step [steps]
 */
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "fss/fss.h"

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

int main(int argc, char **argv)
{
    long steps = argc > 1 ? atol(argv[1]) : 20000;
    for (int preset = 0; preset < 2; preset++) {
        fss_model_def d = fss_default_model_def((fss_preset)preset);
        d.sim.duration_s = steps * d.sim.dt_s;
        d.control.kind = FSS_CONTROL_DYNAMIC;
        fss_model *m = malloc(sizeof *m);
        char err[256];
        if (fss_model_init(m, &d, err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            return 1;
        }
        /* baseline: the rigid composite under a constant load */
        fss_rigid_body b = fss_cabin_rigid_body(m);
        fss_platform_state ps = fss_platform_nominal(m);
        double ext[6] = {3500, 0, 0, 0, 0, 0};
        double t0 = now();
        for (long k = 0; k < steps; k++) fss_platform_rk4_step(m, &b, ext, d.sim.dt_s, &ps, NULL);
        double t_rigid = (now() - t0) / steps;
        /* the coupled step, with and without the per-record feedback force */
        double t_coupled[2];
        for (int detail = 0; detail < 2; detail++) {
            fss_sim *s;
            if (fss_sim_create(m, NULL, &s, err, sizeof err)) {
                fprintf(stderr, "%s\n", err);
                return 1;
            }
            fss_sim_set_detail(s, detail);
            t0 = now();
            long k = 0;
            while (fss_sim_step(s)) k++;
            t_coupled[detail] = (now() - t0) / (k ? k : 1);
            fss_sim_free(s);
        }
        printf("preset %-8s rigid RK4 step %7.2f us | coupled step %7.2f us (x%.1f), with feedback force %7.2f us (x%.1f) | "
               "%.0f simulated s per s\n",
               fss_preset_name(preset), t_rigid * 1e6, t_coupled[0] * 1e6, t_coupled[0] / t_rigid, t_coupled[1] * 1e6,
               t_coupled[1] / t_rigid, d.sim.dt_s / t_coupled[0]);
        free(m);
    }
    return 0;
}
