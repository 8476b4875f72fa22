/* fss sweep: terminal RMS error against the dynamic controller's gain over wind seeds (Fig. 20). */
#include <fcntl.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_sim_opts.h"
#include "cli_wind_opts.h"
#include "fss/sweep.h"
#include "io/outputs_json.h"
#include "sweep_par.h"

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* one streamed line per finished run */
static void stream_run(int i, const fss_sweep_run *r, void *user)
{
    int fd = *(const int *)user;
    char *line = sweep_stream_line(i, r);
    if (!line || sweep_stream_append(fd, line)) fprintf(stderr, "fss sweep: warning: cannot stream run %d\n", i);
    free(line);
}

static void progress(int done, int total, void *user)
{
    (void)user;
    fprintf(stderr, "\rsweep: %d / %d runs", done, total);
    if (done == total) fprintf(stderr, "\n");
}

static int sweep_main(const sweep_mpi *mp, int argc, char **argv);

int cmd_sweep(int argc, char **argv)
{
    sweep_mpi mp;
    sweep_mpi_start(&mp);
    int r = sweep_main(&mp, argc, argv);
    sweep_mpi_stop(&mp);
    return r;
}

static int sweep_main(const sweep_mpi *mp, int argc, char **argv)
{
    double t_start = wall_now();
    double from = 0, to = 4, step = 0.1;
    const char *gain_rot = NULL, *csv = NULL, *stream = NULL, *resume = NULL;
    int seeds = 1, jobs = 0, as_json = 0;
    const cli_opt opts[] = {
        CLI_WIND_OPTIONS,
        CLI_RUN_OPTIONS,
        {"--control", OPT_MODEL, NULL, "control.kind", "dynamic", "accepted for clarity; the sweep is of the dynamic controller"},
        {"--gain-from", OPT_DOUBLE, &from, NULL, "LAMBDA", "first gain of the grid [0]"},
        {"--gain-to", OPT_DOUBLE, &to, NULL, "LAMBDA", "last gain of the grid, inclusive [4]"},
        {"--gain-step", OPT_DOUBLE, &step, NULL, "LAMBDA", "grid spacing, > 0 [0.1]"},
        {"--gain-rot", OPT_STRING, &gain_rot, NULL, "LAMBDA", "fix the rotational gain [equal to each gain]"},
        {"--seeds", OPT_INT, &seeds, NULL, "N", "wind seeds per gain: --seed, --seed+1, ... [1]"},
        {"--jobs", OPT_INT, &jobs, NULL, "J", "threads (results are identical for any J) [number of CPUs]"},
        {"--csv", OPT_STRING, &csv, NULL, "FILE", "write one row per run: gain, gain_rot, seed, summary columns"},
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print the sweep as JSON"},
        {"--stream", OPT_STRING, &stream, NULL, "FILE", "write one JSON line per finished run to FILE (first line: the sweep), as runs finish"},
        {"--resume", OPT_STRING, &resume, NULL, "FILE", "continue the sweep streamed to FILE: its finished runs are read, not redone; new ones are appended"},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("sweep",
                      "Sweep the dynamic controller's gain lambda (Fig. 20): one coupled simulation per gain and seed;\n"
                      "a diverged run counts in diverged_count and makes its gain ineligible for best_gain.\n"
                      "Threads (--jobs) and MPI ranks (mpirun -np N fss sweep ..., when built with MPI) split the runs;\n"
                      "the results are identical for any split.",
                      opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    if (!(step > 0) || !(to >= from)) {
        fprintf(stderr, "fss sweep: --gain-step must be > 0 and --gain-to >= --gain-from (got %g, %g..%g)\n", step, from, to);
        return 2;
    }
    if (seeds < 1 || seeds > 10000) {
        fprintf(stderr, "fss sweep: --seeds %d: must be in [1, 10000]\n", seeds);
        return 2;
    }
    if (jobs < 0 || jobs > 1024) {
        fprintf(stderr, "fss sweep: --jobs %d: must be in [1, 1024]\n", jobs);
        return 2;
    }
    if (jobs == 0) jobs = (int)sysconf(_SC_NPROCESSORS_ONLN);
    int ng = (int)floor((to - from) / step + 1e-9) + 1;
    if (ng > 100000) {
        fprintf(stderr, "fss sweep: %d gains: too many (at most 100000)\n", ng);
        return 2;
    }
    double fixed_rot = NAN;
    if (gain_rot) {
        char *end;
        fixed_rot = strtod(gain_rot, &end);
        if (end == gain_rot || *end || !isfinite(fixed_rot)) {
            fprintf(stderr, "fss sweep: --gain-rot '%s': expected a finite number\n", gain_rot);
            return 2;
        }
    }
    fss_model_def def;
    if (cli_resolve_def(&mo, &def)) return 2;
    for (int i = 0; i < mo.n; i++)
        if (!strcmp(mo.path[i], "control.kind") && strcmp(mo.value[i], "dynamic")) {
            fprintf(stderr, "fss sweep: --control %s: the sweep varies the dynamic controller's gain; use --control dynamic\n", mo.value[i]);
            return 2;
        }
    def.control.kind = FSS_CONTROL_DYNAMIC; /* the gain sweep is of the dynamic controller (Sect. 8.2) */
    fss_model *m = malloc(sizeof *m);
    char err[512];
    if (!m || fss_model_init(m, &def, err, sizeof err)) {
        fprintf(stderr, "fss: invalid model: %s\n", m ? err : "out of memory");
        free(m);
        return 2;
    }
    double *gains = malloc((size_t)ng * sizeof *gains);
    fss_sweep_run *runs = malloc((size_t)ng * (size_t)seeds * sizeof *runs);
    if (!gains || !runs) {
        fprintf(stderr, "fss sweep: out of memory\n");
        free(gains);
        free(runs);
        free(m);
        return 2;
    }
    for (int i = 0; i < ng; i++) gains[i] = from + i * step;
    if (stream && resume && strcmp(stream, resume)) {
        fprintf(stderr, "fss sweep: --stream %s and --resume %s: one file (--resume continues the stream it names)\n", stream, resume);
        free(gains);
        free(runs);
        free(m);
        return 2;
    }
    /* the stream: read what finished before (rank 0), then every rank appends */
    int n = ng * seeds, fd = -1, found = 0;
    const char *spath = resume ? resume : stream;
    unsigned char *skip = calloc((size_t)n, 1);
    char *header = sweep_stream_header(gains, ng, seeds, fixed_rot, (unsigned long long)def.sim.seed,
                                       (unsigned long long)m->hash);
    int bad = !skip || !header;
    if (!bad && mp->rank == 0 && spath) {
        long good = 0;
        if (resume) bad = sweep_stream_read(resume, header, n, runs, skip, &found, &good);
        if (!bad) {
            fd = open(spath, O_WRONLY | O_CREAT | O_APPEND | (resume ? 0 : O_TRUNC), 0644);
            if (fd < 0 || (resume && ftruncate(fd, good))) {
                fprintf(stderr, "fss sweep: %s %s: cannot write\n", resume ? "--resume" : "--stream", spath);
                bad = 1;
            } else if (good == 0 && sweep_stream_append(fd, header)) {
                bad = 1;
            }
        }
        if (resume && !bad) fprintf(stderr, "fss sweep: %s: %d of %d runs finished before\n", resume, found, n);
    }
    bad = sweep_mpi_bcast_int(mp, bad);
    if (bad) { /* rank 0 said why */
        if (fd >= 0) close(fd);
        free(skip);
        free(header);
        free(gains);
        free(runs);
        free(m);
        return 2;
    }
    sweep_mpi_bcast_bytes(mp, skip, (size_t)n);
    if (spath && mp->rank != 0 && (fd = open(spath, O_WRONLY | O_APPEND)) < 0)
        fprintf(stderr, "fss sweep: warning: rank %d: cannot append to %s; its runs are still gathered\n", mp->rank, spath);
    fss_sweep_opts so = {mp->rank, mp->size, skip, fd >= 0 ? stream_run : NULL, &fd};
    fss_sweep_gains_ex(&def, gains, ng, seeds, fixed_rot, jobs, &so, runs, isatty(2) && mp->rank == 0 ? progress : NULL, NULL);
    if (fd >= 0) close(fd);
    sweep_mpi_gather(mp, runs, n, skip);
    free(skip);
    free(header);
    if (mp->rank != 0) { /* rank 0 reports */
        free(gains);
        free(runs);
        free(m);
        return 0;
    }

    int failed = 0;
    for (int i = 0; i < n; i++) failed += runs[i].status != 0;
    if (failed) fprintf(stderr, "fss sweep: warning: %d runs failed to start (counted as diverged)\n", failed);
    if (csv) {
        cli_output out;
        if (cli_output_open(&out, csv) == 0) {
            cli_provenance_comment(out.fp, m);
            fprintf(out.fp, "gain,gain_rot,seed,terminal_error_rms_m,terminal_error_max_m,pointing_error_rms_arcmin,"
                            "sas_displacement_max_m,leg_force_max_N,diverged,diverged_at_s\n");
            for (int i = 0; i < ng * seeds; i++) {
                const fss_sweep_run *u = &runs[i];
                fprintf(out.fp, "%.6g,%.6g,%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.4f\n", u->gain, u->gain_rot,
                        (unsigned long long)u->seed, u->summary.terminal_error_rms_m, u->summary.terminal_error_max_m,
                        u->summary.pointing_error_rms_arcmin, u->summary.sas_displacement_max_m,
                        u->summary.leg_force_max_N, u->summary.diverged || u->status, u->summary.diverged_at_s);
            }
            cli_output_commit(&out);
        }
    }
    json_t *o = fss_sweep_object(m, gains, ng, seeds, fixed_rot, runs, jobs, mp->size, wall_now() - t_start);
    json_t *jb = json_object_get(o, "best_gain"); /* null when every gain had a diverged run */
    double best_gain = json_is_number(jb) ? json_number_value(jb) : NAN;
    double best_rms = json_is_number(jb) ? json_number_value(json_object_get(o, "best_rms_m")) : NAN;
    if (as_json) {
        cli_print_json(o);
    } else {
        for (int i = 0; i < ng; i++) {
            json_t *mv = json_array_get(json_object_get(o, "terminal_error_rms_m_mean"), (size_t)i);
            printf("gain %6.3f  terminal error %8.3f mm RMS  diverged %lld/%d\n", gains[i],
                   json_is_real(mv) ? json_real_value(mv) * 1e3 : NAN,
                   json_integer_value(json_array_get(json_object_get(o, "diverged_count"), (size_t)i)), seeds);
        }
        if (isfinite(best_gain)) printf("best gain %.3f: %.3f mm RMS\n", best_gain, best_rms * 1e3);
    }
    json_decref(o);
    free(gains);
    free(runs);
    free(m);
    return 0;
}
