/* A controller on a plant it was not designed on (docs/lqg.md, "On a plant it was not designed on"): the
 * controller designed once on the design model (the preset with --design-set PATH=VALUE), then run in
 * simulations of the truth model (the preset with --set PATH=VALUE) for --seeds seeds. Prints one JSON line per
 * seed and one for all (mean, worst, diverged), for scripts/imperfect-table:
 *   build/bench_truth [--preset physical] [--control lqg] [--seeds 3] [--seed 1] [--duration 600]
 *                     [--design-set PATH=VALUE]... [--set PATH=VALUE]...
 * (until fss simulate takes a design model of its own). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fss/fss.h"

enum { MAX_SETS = 32 };

static int apply(fss_model_def *d, const char *kv, char *err, size_t n)
{
    char path[256];
    const char *eq = strchr(kv, '=');
    if (!eq || (size_t)(eq - kv) >= sizeof path) {
        snprintf(err, n, "%s: expected PATH=VALUE", kv);
        return FSS_ERR_INVALID;
    }
    memcpy(path, kv, (size_t)(eq - kv));
    path[eq - kv] = 0;
    return fss_model_def_set(d, path, eq + 1, err, n);
}

static void usage(void)
{
    fprintf(stderr, "usage: bench_truth [--preset paper|physical] [--control none|kinematic|dynamic|lqg|robust] [--seeds N] "
                    "[--seed S] [--duration S] [--design-set PATH=VALUE]... [--set PATH=VALUE]...\n"
                    "  the controller designed on the preset with the --design-set changes, run on the preset with "
                    "the --set changes\n");
}

int main(int argc, char **argv)
{
    const char *preset = "physical", *control = "lqg", *dset[MAX_SETS], *tset[MAX_SETS];
    int nd = 0, nt = 0, seeds = 3;
    unsigned long long seed0 = 1;
    double duration = 600;
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        if (!v) {
            usage();
            return 2;
        }
        if (!strcmp(a, "--preset")) preset = v;
        else if (!strcmp(a, "--control")) control = v;
        else if (!strcmp(a, "--seeds")) seeds = atoi(v);
        else if (!strcmp(a, "--seed")) seed0 = strtoull(v, NULL, 10);
        else if (!strcmp(a, "--duration")) duration = atof(v);
        else if (!strcmp(a, "--design-set") && nd < MAX_SETS) dset[nd++] = v;
        else if (!strcmp(a, "--set") && nt < MAX_SETS) tset[nt++] = v;
        else {
            usage();
            return 2;
        }
        i++;
    }
    int p = fss_preset_from_name(preset);
    if (p < 0 || seeds < 1 || !(duration > 0)) {
        usage();
        return 2;
    }
    char err[512], dur[64];
    snprintf(dur, sizeof dur, "%.17g", duration);
    fss_model_def dd = fss_default_model_def((fss_preset)p);
    int st = fss_model_def_set(&dd, "control.kind", control, err, sizeof err);
    if (!st) st = fss_model_def_set(&dd, "sim.duration_s", dur, err, sizeof err);
    fss_model_def td = dd;
    for (int k = 0; !st && k < nd; k++) st = apply(&dd, dset[k], err, sizeof err);
    for (int k = 0; !st && k < nt; k++) st = apply(&td, tset[k], err, sizeof err);
    fss_model *design = malloc(sizeof *design), *truth = malloc(sizeof *truth);
    if (!st && (!design || !truth)) st = FSS_ERR_NOMEM;
    if (!st) st = fss_model_init(design, &dd, err, sizeof err);
    fss_controller c = {0};
    if (!st) st = fss_model_controller(design, &c, err, sizeof err);
    double sum_rms = 0, worst_rms = 0, worst_max = 0, sum_pt = 0, worst_pt = 0;
    int diverged = 0, ok = 0;
    for (int k = 0; !st && k < seeds; k++) {
        td.sim.seed = seed0 + (unsigned long long)k;
        if ((st = fss_model_init(truth, &td, err, sizeof err))) break;
        fss_sim_summary s;
        if ((st = fss_sim_run(truth, &c, &s, NULL, NULL, err, sizeof err))) break;
        printf("{\"seed\": %llu, \"terminal_error_rms_m\": %.9g, \"terminal_error_max_m\": %.9g, "
               "\"pointing_error_rms_arcmin\": %.9g, \"sas_displacement_max_m\": %.9g, \"diverged\": %s, "
               "\"diverged_reason\": \"%s\", \"diverged_at_s\": %.9g, \"command_saturated_steps\": %ld, "
               "\"poses_sampled\": %ld, \"poses_lost\": %ld, \"poses_fused\": %ld, \"poses_late\": %ld, "
               "\"poses_dropped\": %ld, \"pose_fusion_lost_s\": %.9g, \"pose_fusion_gap_max_s\": %.9g}\n",
               (unsigned long long)td.sim.seed, s.terminal_error_rms_m, s.terminal_error_max_m, s.pointing_error_rms_arcmin,
               s.sas_displacement_max_m, s.diverged ? "true" : "false", fss_diverged_reason_name(s.diverged_reason),
               s.diverged ? s.diverged_at_s : -1.0, s.command_saturated_steps, s.poses_sampled, s.poses_lost, s.poses_fused,
               s.poses_late, s.poses_dropped, s.pose_estimator ? s.pose_fusion_lost_s : -1.0,
               s.pose_estimator ? s.pose_fusion_gap_max_s : -1.0);
        if (s.diverged) {
            diverged++;
            continue;
        }
        ok++;
        sum_rms += s.terminal_error_rms_m;
        sum_pt += s.pointing_error_rms_arcmin;
        worst_rms = fmax(worst_rms, s.terminal_error_rms_m);
        worst_max = fmax(worst_max, s.terminal_error_max_m);
        worst_pt = fmax(worst_pt, s.pointing_error_rms_arcmin);
    }
    if (st) {
        fprintf(stderr, "bench_truth: %s\n", err[0] ? err : fss_status_string(st));
        fss_controller_free(&c);
        free(design);
        free(truth);
        return 1;
    }
    printf("{\"all\": true, \"seeds\": %d, \"diverged\": %d, \"terminal_error_rms_m_mean\": %.9g, "
           "\"terminal_error_rms_m_worst\": %.9g, \"terminal_error_max_m\": %.9g, \"pointing_error_rms_arcmin_mean\": %.9g, "
           "\"pointing_error_rms_arcmin_worst\": %.9g}\n",
           seeds, diverged, ok ? sum_rms / ok : -1.0, ok ? worst_rms : -1.0, ok ? worst_max : -1.0, ok ? sum_pt / ok : -1.0,
           ok ? worst_pt : -1.0);
    fss_controller_free(&c);
    free(design);
    free(truth);
    return 0;
}
