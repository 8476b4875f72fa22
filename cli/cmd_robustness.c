/* fss robustness: Monte Carlo over an uncertain truth model, the controller designed once on the
 * nominal (or design) model (fss/robustness.h, docs/margins.md "Robustness"). Threads, MPI ranks and
 * streams as fss sweep (cli/sweep_par.c). */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_sim_opts.h"
#include "cli_wind_opts.h"
#include "fss/lqg.h"
#include "fss/robustness.h"
#include "io/output_file.h"
#include "io/outputs_json.h"
#include "sweep_par.h"

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void progress(int done, int total, void *user) { cli_progress_update(user, done, total, "runs"); }

static int robustness_main(sweep_mpi *mp, int argc, char **argv);

int cmd_robustness(int argc, char **argv)
{
    sweep_mpi mp;
    int r = sweep_mpi_start(&mp, "robustness", argc, argv);
    if (!r) {
        r = robustness_main(&mp, argc, argv);
        if (!mp.agreed) r = sweep_mpi_agree(&mp, "robustness", r, 0);
    }
    sweep_mpi_stop(&mp);
    return r;
}

static void print_dist(const char *what, json_t *d, double scale, const char *unit)
{
    json_t *v[4] = {json_object_get(d, "median"), json_object_get(d, "p95"), json_object_get(d, "worst"),
                    json_object_get(d, "worst_not_diverged")};
    printf("%s: median ", what);
    for (int k = 0; k < 4; k++) {
        if (k == 1) printf(", 95th percentile ");
        if (k == 2) printf(", worst ");
        if (k == 3) printf(" (worst that did not diverge ");
        if (json_is_number(v[k]))
            printf("%.4g %s", json_number_value(v[k]) * scale, unit);
        else
            printf("%s", k == 3 ? "none" : "diverged");
        if (k == 3) printf(")");
    }
    printf("\n");
}

static int robustness_main(sweep_mpi *mp, int argc, char **argv)
{
    double t_start = wall_now();
    const char *gain = NULL, *gain_rot = NULL, *csv = NULL, *stream = NULL, *resume = NULL, *ufile = NULL;
    int samples = 100, seeds = 1, jobs = 0, as_json = 0, sample_seed = 1;
    const cli_opt opts[] = {
        CLI_WIND_OPTIONS,
        CLI_SIM_OPTIONS,
        CLI_DESIGN_OPTIONS,
        {"--gain", OPT_STRING, &gain, NULL, "LAMBDA", "dynamic-control gain lambda; sets --gain-rot too [model control.gain]"},
        {"--gain-rot", OPT_STRING, &gain_rot, NULL, "LAMBDA", "rotational gain, overriding --gain [model control.gain_rot]"},
        {"--uncertainty", OPT_STRING, &ufile, NULL, "FILE",
         "the uncertainty set: per model field a uniform, log-uniform or bounded normal draw, absolute or relative "
         "(docs/margins.md), or default: the built-in set of examples/uncertainty/default.json [required]"},
        {"--samples", OPT_INT, &samples, NULL, "N", "truth models drawn from the set [100]"},
        {"--seeds", OPT_INT, &seeds, NULL, "S", "wind seeds per sample: --seed, --seed+1, ... (the same for every sample) [1]"},
        {"--sample-seed", OPT_INT, &sample_seed, NULL, "N", "seed of the draws: sample i depends only on it and i [1]"},
        {"--jobs", OPT_INT, &jobs, NULL, "J", "threads (results are identical for any J) [0: the online CPUs, shared by the MPI ranks on this host]"},
        {"--csv", OPT_STRING, &csv, NULL, "FILE", "write one row per run: sample, seed, every draw, the summary's errors"},
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print the study as JSON"},
        {"--stream", OPT_STRING, &stream, NULL, "FILE", "write one JSON line per finished run to FILE (first line: the study), as runs finish"},
        {"--resume", OPT_STRING, &resume, NULL, "FILE", "continue the study streamed to FILE: its finished runs are read, not redone"},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("robustness",
                      "A controller on plants it was not designed on: draw --samples truth models from an uncertainty "
                      "set (--uncertainty FILE), design the controller once on the nominal model (or --design-model / "
                      "--design-set), run it on each (the model's duration, 600 s in the presets; --seeds wind seeds "
                      "each) and report the fraction that meets FAST's requirements (10 mm and 8 arcmin RMS, no limit "
                      "exceeded), the distribution of the errors, the diverged runs and the fields that drive the "
                      "failures (Spearman's rank correlation with the terminal error; the worst runs' draws). Threads "
                      "(--jobs) and MPI ranks (mpirun -np N fss robustness ...) split the runs; the results are "
                      "identical for any split.",
                      opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    if (!ufile) {
        fprintf(stderr, "fss robustness: --uncertainty FILE is required (examples/uncertainty/default.json is a start)\n");
        return CLI_EXIT_INPUT;
    }
    if (samples < 1 || samples > FSS_ROBUSTNESS_MAX_SAMPLES || seeds < 1 || seeds > FSS_SWEEP_MAX_SEEDS ||
        (long)samples * seeds > FSS_SWEEP_MAX_RUNS) {
        fprintf(stderr, "fss robustness: --samples %d, --seeds %d: 1..%d samples, 1..%d seeds, at most %d runs\n", samples, seeds,
                FSS_ROBUSTNESS_MAX_SAMPLES, FSS_SWEEP_MAX_SEEDS, FSS_SWEEP_MAX_RUNS);
        return CLI_EXIT_INPUT;
    }
    if (sample_seed < 0) {
        fprintf(stderr, "fss robustness: --sample-seed %d: must be >= 0\n", sample_seed);
        return CLI_EXIT_INPUT;
    }
    if (stream && resume && strcmp(stream, resume)) {
        fprintf(stderr, "fss robustness: --stream %s and --resume %s: one file (--resume continues the stream it names)\n", stream, resume);
        return CLI_EXIT_INPUT;
    }
    fss_model *m = NULL, *dm = NULL;
    if (cli_resolve_models("robustness", &mo, gain, gain_rot, &m, &dm)) return CLI_EXIT_INPUT;
    if (dm->def.control.kind == FSS_CONTROL_USER || cli_check_wind_length(m, "robustness")) {
        if (dm->def.control.kind == FSS_CONTROL_USER)
            fprintf(stderr, "fss robustness: control.kind=user: a user controller is given through the C API (fss_robustness_run)\n");
        cli_design_free(dm, m);
        free(m);
        return CLI_EXIT_INPUT;
    }
    char err[1024] = "";
    /* "default": the built-in set (examples/uncertainty/default.json) */
    char *text = !strcmp(ufile, "default") ? strdup(fss_uncertainty_default()) : fss_model_file_read(ufile, err, sizeof err, NULL);
    fss_uncertainty *u = NULL;
    int agreed = 0;
    if (!text) {
        fprintf(stderr, "fss robustness: --uncertainty %s\n", err);
        agreed = CLI_EXIT_INPUT;
    } else if (fss_uncertainty_parse(text, ufile, &m->def, &u, err, sizeof err)) {
        fprintf(stderr, "fss robustness: --uncertainty %s\n", err);
        agreed = CLI_EXIT_INPUT;
    }
    free(text);
    /* every sample's draw must be a model (checked before any run: a bad draw is bad input) */
    for (int i = 0; !agreed && i < samples; i++) {
        fss_model_def d;
        if (fss_uncertainty_sample(u, (uint64_t)sample_seed, i, &d, NULL, NULL, err, sizeof err)) {
            fprintf(stderr, "fss robustness: --uncertainty %s: sample %d: %s\n", ufile, i, err);
            agreed = CLI_EXIT_INPUT;
        }
    }
    if (jobs == 0) {
        long nc = sysconf(_SC_NPROCESSORS_ONLN) / sweep_mpi_local_size(mp);
        jobs = nc < 1 ? 1 : (nc > FSS_SWEEP_MAX_JOBS ? FSS_SWEEP_MAX_JOBS : (int)nc);
    }
    if (!agreed && (jobs < 1 || jobs > FSS_SWEEP_MAX_JOBS)) {
        fprintf(stderr, "fss robustness: --jobs %d: 0..%d\n", jobs, FSS_SWEEP_MAX_JOBS);
        agreed = CLI_EXIT_INPUT;
    }
    /* what this study is: the truth's and the design's models, the set and the sample seed */
    unsigned long long h = 1469598103934665603ULL;
    unsigned long long part[4] = {(unsigned long long)m->hash, (unsigned long long)dm->hash,
                                  u ? (unsigned long long)fss_uncertainty_hash(u) : 0, (unsigned long long)sample_seed};
    for (int k = 0; k < 4; k++)
        for (int b = 0; b < 8; b++) h = (h ^ ((part[k] >> (8 * b)) & 0xff)) * 1099511628211ULL;
    if ((agreed = sweep_mpi_agree(mp, "robustness", agreed, h))) {
        fss_uncertainty_free(u);
        cli_design_free(dm, m);
        free(m);
        return agreed;
    }
    int n = samples * seeds, fd = -1;
    double *index = malloc((size_t)samples * sizeof *index);
    fss_sweep_run *runs = calloc((size_t)n, sizeof *runs);
    unsigned char *skip = calloc((size_t)n, 1);
    if (index)
        for (int i = 0; i < samples; i++) index[i] = i;
    sweep_stream_spec spec = {"robustness.sample", index, samples, seeds, NAN, (unsigned long long)m->def.sim.seed, h,
                              dm->def.control.gain, dm->def.control.gain_rot, dm != m ? (unsigned long long)dm->hash : 0,
                              "robustness"};
    char *header = index ? sweep_stream_header(&spec) : NULL;
    int bad = !index || !runs || !skip || !header ? CLI_EXIT_INTERNAL : 0;
    if (bad) fprintf(stderr, "fss robustness: out of memory\n");
    bad = sweep_mpi_max_int(mp, bad);
    if (!bad) bad = sweep_stream_open(mp, "robustness", stream, resume, header, &spec, n, runs, skip, &fd);
    sweep_stream_state sst = {fd, &spec, 0, ""};
    int rc = bad;
    if (!bad) {
        fss_sweep_opts so = {mp->rank, mp->size, skip, fd >= 0 ? sweep_stream_run : NULL, &sst, NULL, NULL};
        cli_progress prog;
        cli_progress_begin(&prog, "fss robustness");
        int st = fss_robustness_run(&m->def, &dm->def, u, (uint64_t)sample_seed, samples, seeds, jobs, &so, runs,
                                    mp->rank == 0 ? progress : NULL, &prog, err, sizeof err);
        cli_progress_end(&prog);
        if (st) {
            fprintf(stderr, "fss robustness: %s\n", err);
            rc = cli_exit_status(st);
        }
        int src = sweep_stream_failed(&sst, "robustness", stream, resume);
        if (!rc) rc = src;
        if (fd >= 0 && mp->rank != 0) close(fd);
        sweep_mpi_gather(mp, runs, n, skip);
        rc = sweep_mpi_max_int(mp, rc);
    }
    if (fd >= 0 && mp->rank == 0) close(fd);
    free(header);
    free(skip);
    if (mp->rank != 0 || bad || rc == CLI_EXIT_INTERNAL || rc == CLI_EXIT_INPUT) {
        free(index);
        free(runs);
        fss_uncertainty_free(u);
        cli_design_free(dm, m);
        free(m);
        return rc;
    }
    int nf = fss_uncertainty_count(u);
    if (csv) {
        cli_output out;
        int orc = cli_output_open(&out, csv);
        if (orc && !rc) rc = orc;
        if (!orc) {
            cli_provenance_comment(out.fp, m);
            fprintf(out.fp, "# robustness: uncertainty %s, sample_seed %d, design_model_hash %016llx\n", ufile, sample_seed,
                    (unsigned long long)dm->hash);
            fprintf(out.fp, "sample,seed");
            for (int j = 0; j < nf; j++) fprintf(out.fp, ",%s", fss_uncertainty_name(u, j));
            fprintf(out.fp, ",terminal_error_rms_m,terminal_error_max_m,pointing_error_rms_arcmin,sas_displacement_max_m,"
                            "workspace_violations,diverged,diverged_at_s,meets_requirements\n");
            double *dr = malloc((size_t)(nf ? nf : 1) * sizeof *dr);
            for (int i = 0; dr && i < n; i++) {
                const fss_sweep_run *q = &runs[i];
                fss_uncertainty_sample(u, (uint64_t)sample_seed, i / seeds, NULL, dr, NULL, NULL, 0);
                fprintf(out.fp, "%d,%llu", i / seeds, (unsigned long long)q->seed);
                for (int j = 0; j < nf; j++) fprintf(out.fp, ",%.10g", dr[j]);
                fprintf(out.fp, ",%.9g,%.9g,%.9g,%.9g,%ld,%d,%.4f,%d\n", q->summary.terminal_error_rms_m, q->summary.terminal_error_max_m,
                        q->summary.pointing_error_rms_arcmin, q->summary.sas_displacement_max_m, q->summary.workspace_violations,
                        q->status || q->summary.diverged, q->summary.diverged_at_s, fss_run_meets_requirements(q));
            }
            free(dr);
            int crc = cli_output_commit(&out);
            if (!rc) rc = crc;
        }
    }
    json_t *o = fss_robustness_object(m, dm, u, ufile, (uint64_t)sample_seed, samples, seeds, runs, jobs, mp->size,
                                      wall_now() - t_start);
    if (!o) {
        fprintf(stderr, "fss robustness: out of memory\n");
        rc = CLI_EXIT_INTERNAL;
    } else if (as_json) {
        cli_print_json(o);
    } else {
        long long met = json_integer_value(json_object_get(o, "met")), nd = json_integer_value(json_object_get(o, "diverged"));
        long long nl = json_integer_value(json_object_get(o, "limits_exceeded"));
        printf("# fss robustness, preset %s, control %s, %d samples x %d seeds = %d runs of %g s, uncertainty %s (%d fields), "
               "designed on model %016llx\n", fss_preset_name(m->def.preset), fss_control_name(dm->def.control.kind), samples, seeds,
               n, m->def.sim.duration_s, ufile, nf, (unsigned long long)dm->hash);
        printf("requirements (10 mm, 8 arcmin RMS, no limit exceeded) met: %lld of %d runs (%.1f %%); diverged %lld; a limit "
               "exceeded in %lld\n", met, n, 100.0 * met / n, nd, nl);
        const fss_lqg_def *lw = fss_lqg_weights(&dm->def);
        if (fss_control_model_based(dm->def.control.kind) && lw->leg_fault_detection) /* (the model-based controllers' leg monitor: docs/lqg.md, "A stuck leg") */
            printf("leg monitor (control.%s.leg_fault_detection): a SAS leg declared limited in %lld of %d runs; the longest "
                   "net shortfall %.2f s (declared at %g s)\n", fss_control_name(dm->def.control.kind),
                   json_integer_value(json_object_get(o, "leg_fault_detections")), n,
                   json_number_value(json_object_get(o, "leg_shortfall_max_s")), lw->leg_fault_persistence_s);
        print_dist("terminal error RMS", json_object_get(o, "terminal_error_rms_m"), 1e3, "mm");
        print_dist("pointing error RMS", json_object_get(o, "pointing_error_rms_arcmin"), 1, "arcmin");
        printf("drivers (Spearman's rank correlation of the draw with the terminal error RMS; mean draw failing / meeting):\n");
        json_t *dv = json_object_get(o, "drivers");
        for (size_t k = 0; k < json_array_size(dv); k++) {
            json_t *e = json_array_get(dv, k), *rh = json_object_get(e, "spearman_terminal_rms");
            json_t *mf = json_object_get(e, "mean_draw_failing"), *mm = json_object_get(e, "mean_draw_meeting");
            printf("  %-32s %+7.3f   %-12.5g / %-12.5g\n", json_string_value(json_object_get(e, "field")),
                   json_is_number(rh) ? json_number_value(rh) : NAN, json_is_number(mf) ? json_number_value(mf) : NAN,
                   json_is_number(mm) ? json_number_value(mm) : NAN);
        }
        json_t *wr = json_object_get(o, "worst_runs");
        printf("worst runs:\n");
        for (size_t k = 0; k < json_array_size(wr); k++) {
            json_t *e = json_array_get(wr, k), *te = json_object_get(e, "terminal_error_rms_m");
            printf("  sample %lld seed %lld: ", json_integer_value(json_object_get(e, "sample")),
                   json_integer_value(json_object_get(e, "seed")));
            if (json_is_true(json_object_get(e, "diverged")))
                printf("DIVERGED at %.1f s", json_number_value(json_object_get(e, "diverged_at_s")));
            else if (json_is_number(te))
                printf("%.3f mm RMS, %.3f arcmin", json_number_value(te) * 1e3,
                       json_number_value(json_object_get(e, "pointing_error_rms_arcmin")));
            else
                printf("failed to start");
            printf("%s\n", json_is_true(json_object_get(e, "meets_requirements")) ? "" : " (requirements missed)");
        }
    }
    json_decref(o);
    free(index);
    free(runs);
    fss_uncertainty_free(u);
    cli_design_free(dm, m);
    free(m);
    return rc;
}
