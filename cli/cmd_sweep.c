/* fss sweep: terminal RMS error against the dynamic controller's gain over wind seeds (Fig. 20). */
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
#include "fss/sweep.h"
#include "text/number_text.h"
#include "io/output_file.h"
#include "io/outputs_json.h"
#include "sweep_par.h"

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static void progress(int done, int total, void *user)
{
    cli_progress_update(user, done, total, "runs"); /* called under the pool's lock */
}

static int sweep_main(sweep_mpi *mp, int argc, char **argv);

int cmd_sweep(int argc, char **argv)
{
    sweep_mpi mp;
    int r = sweep_mpi_start(&mp, "sweep", argc, argv); /* every rank: the same arguments */
    if (!r) {
        r = sweep_main(&mp, argc, argv);
        /* stopped before the ranks agreed (bad input): the other ranks learn it in the same call */
        if (!mp.agreed) r = sweep_mpi_agree(&mp, "sweep", r, 0);
    }
    sweep_mpi_stop(&mp);
    return r;
}

static int sweep_main(sweep_mpi *mp, int argc, char **argv)
{
    double t_start = wall_now();
    double from = NAN, to = NAN, step = NAN, vfrom = NAN, vto = NAN, vstep = NAN; /* NAN: not given */
    const char *gain_rot = NULL, *csv = NULL, *stream = NULL, *resume = NULL;
    int seeds = 1, jobs = 0, as_json = 0;
    /* the controllers that sweep the wind, from the field table (one source: cli_choices) */
    char wk[128], h_ctl[400], h_vf[300], h_vt[300], h_vs[300], summary[1200];
    cli_choices("control.kind", "dynamic", wk, sizeof wk);
    snprintf(h_ctl, sizeof h_ctl, "dynamic: the gain sweep (Fig. 20); %s: a sweep over the mean wind (--v10-from ..) and "
             "the seeds [dynamic, whatever the model's control.kind]", wk);
    snprintf(h_vf, sizeof h_vf, "first mean wind speed wind.v10_mps of the grid [the model's] (--control %s)", wk);
    snprintf(h_vt, sizeof h_vt, "last mean wind speed, inclusive [--v10-from] (--control %s)", wk);
    snprintf(h_vs, sizeof h_vs, "wind speed spacing, > 0 [1] (--control %s)", wk);
    snprintf(summary, sizeof summary,
             "Sweep the dynamic controller's gain lambda (Fig. 20): one coupled simulation per gain and seed;\n"
             "a diverged run counts in diverged_count and makes its gain ineligible for best_gain.\n"
             "With --control %s: one simulation per mean wind speed (--v10-from, --v10-to,\n"
             "--v10-step) and seed, with the statistics over the seeds and the requirements met per speed.\n"
             "Threads (--jobs) and MPI ranks (mpirun -np N fss sweep ..., when built with MPI) split the runs;\n"
             "the results are identical for any split.", wk);
    const char *ctl = NULL;
    const cli_opt opts[] = {
        CLI_WIND_OPTIONS,
        CLI_RUN_OPTIONS,
        CLI_DESIGN_OPTIONS,
        {"--control", OPT_STRING, &ctl, NULL, "NAME", h_ctl},
        {"--gain-from", OPT_DOUBLE, &from, NULL, "LAMBDA", "first gain of the grid [0] (dynamic only)"},
        {"--gain-to", OPT_DOUBLE, &to, NULL, "LAMBDA", "last gain of the grid, inclusive [4] (dynamic only)"},
        {"--gain-step", OPT_DOUBLE, &step, NULL, "LAMBDA", "grid spacing, > 0 [0.1] (dynamic only)"},
        {"--gain-rot", OPT_STRING, &gain_rot, NULL, "LAMBDA", "fix the rotational gain [equal to each gain] (dynamic only)"},
        {"--v10-from", OPT_DOUBLE, &vfrom, NULL, "M/S", h_vf},
        {"--v10-to", OPT_DOUBLE, &vto, NULL, "M/S", h_vt},
        {"--v10-step", OPT_DOUBLE, &vstep, NULL, "M/S", h_vs},
        {"--seeds", OPT_INT, &seeds, NULL, "N", "wind seeds per gain: --seed, --seed+1, ... [1]"},
        {"--jobs", OPT_INT, &jobs, NULL, "J", "threads (results are identical for any J) [0: the number of online CPUs, shared by the MPI ranks on this host]"},
        {"--csv", OPT_STRING, &csv, NULL, "FILE", "write one row per run: gain, gain_rot, seed, summary columns"},
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print the sweep as JSON"},
        {"--stream", OPT_STRING, &stream, NULL, "FILE", "write one JSON line per finished run to FILE (first line: the sweep), as runs finish"},
        {"--resume", OPT_STRING, &resume, NULL, "FILE", "continue the sweep streamed to FILE: its finished runs are read, not redone; new ones are appended"},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("sweep", summary, opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    if (ctl) { /* a model field set from the command line, after the others (its place among them does not matter) */
        if (!cli_check_choice("sweep", "--control", "control.kind", ctl)) return CLI_EXIT_INPUT;
        if (mo.n >= CLI_MAX_OVERRIDES) return CLI_EXIT_INPUT;
        mo.option[mo.n] = "--control";
        mo.path[mo.n] = "control.kind";
        mo.value[mo.n++] = ctl;
    }
    /* every option is checked before any run starts */
    const char *kind = "dynamic";
    for (int i = 0; i < mo.n; i++)
        if (!strcmp(mo.path[i], "control.kind")) kind = mo.value[i];
    int by_wind = strcmp(kind, "dynamic") != 0; /* a sweep over wind.v10_mps instead of the gain */
    if (!strcmp(kind, "user")) { /* from --set */
        fprintf(stderr, "fss sweep: control.kind=user: a user controller is given through the C API; the command line "
                        "sweeps dynamic (gains) or %s (wind speeds)\n", wk);
        return CLI_EXIT_INPUT;
    }
    {
        const char *gname[4] = {"--gain-from", "--gain-to", "--gain-step", "--gain-rot"};
        const char *vname[3] = {"--v10-from", "--v10-to", "--v10-step"};
        int ggiven[4] = {!isnan(from), !isnan(to), !isnan(step), gain_rot != NULL};
        int vgiven[3] = {!isnan(vfrom), !isnan(vto), !isnan(vstep)};
        for (int q = 0; by_wind && q < 4; q++)
            if (ggiven[q]) {
                fprintf(stderr, "fss sweep: %s: the gain grid is the dynamic controller's; --control %s sweeps the mean "
                                "wind (--v10-from, --v10-to, --v10-step) and the seeds\n", gname[q], kind);
                return CLI_EXIT_INPUT;
            }
        for (int q = 0; !by_wind && q < 3; q++)
            if (vgiven[q]) {
                fprintf(stderr, "fss sweep: %s: the wind-speed grid is for --control %s; the dynamic "
                                "controller's sweep is over its gain (--gain-from, --gain-to, --gain-step)\n", vname[q], wk);
                return CLI_EXIT_INPUT;
            }
    }
    if (isnan(from)) from = 0;
    if (isnan(to)) to = 4;
    if (isnan(step)) step = 0.1;
    fss_model_def def;
    if (cli_resolve_def(&mo, &def)) return 2;
    if (by_wind) {
        if (isnan(vfrom)) vfrom = def.wind.v10_mps;
        if (isnan(vto)) vto = vfrom;
        if (isnan(vstep)) vstep = 1;
        if (!(vstep > 0) || !(vto >= vfrom)) {
            fprintf(stderr, "fss sweep: --v10-step must be > 0 and --v10-to >= --v10-from (got %g, %g..%g)\n", vstep, vfrom, vto);
            return CLI_EXIT_INPUT;
        }
        from = vfrom, to = vto, step = vstep;
    }
    if (!(step > 0) || !(to >= from)) {
        fprintf(stderr, "fss sweep: --gain-step must be > 0 and --gain-to >= --gain-from (got %g, %g..%g)\n", step, from, to);
        return CLI_EXIT_INPUT;
    }
    if (jobs == 0) { /* every online CPU, shared by the ranks on this host */
        long n = sysconf(_SC_NPROCESSORS_ONLN) / sweep_mpi_local_size(mp);
        jobs = n < 1 ? 1 : (n > FSS_SWEEP_MAX_JOBS ? FSS_SWEEP_MAX_JOBS : (int)n);
    }
    /* the grid size in floating point first: a tiny --gain-step must not overflow an int (the
     * values, seeds, threads and --gain-rot are checked by fss_sweep_check below) */
    double ngd = floor((to - from) / step + 1e-9) + 1;
    enum { MAX_GAINS = FSS_SWEEP_MAX_GAINS, MAX_RUNS = FSS_SWEEP_MAX_RUNS };
    if (!(ngd <= MAX_GAINS) || (seeds > 0 && ngd * seeds > MAX_RUNS)) {
        const char *what = by_wind ? "speeds" : "gains";
        fprintf(stderr, "fss sweep: %.4g %s x %d seeds = %.4g runs: at most %d %s and %d runs (raise %s)\n", ngd, what,
                seeds, ngd * seeds, MAX_GAINS, what, MAX_RUNS, by_wind ? "--v10-step" : "--gain-step");
        return CLI_EXIT_INPUT;
    }
    int ng = (int)ngd;
    double fixed_rot = NAN;
    if (gain_rot) {
        int st = fss_number_parse_str(gain_rot, &fixed_rot);
        if (st) {
            fprintf(stderr, "fss sweep: --gain-rot '%s': expected a finite number: %s\n", gain_rot, fss_number_error(st));
            return CLI_EXIT_INPUT;
        }
    }
    if (!by_wind) def.control.kind = FSS_CONTROL_DYNAMIC; /* the gain sweep is of the dynamic controller (Sect. 8.2) */
    fss_model *m = malloc(sizeof *m);
    char err[512];
    if (!m || fss_model_init(m, &def, err, sizeof err)) {
        fprintf(stderr, "fss: invalid model: %s\n", m ? err : "out of memory");
        int bad = m ? CLI_EXIT_INPUT : CLI_EXIT_INTERNAL;
        free(m);
        return bad;
    }
    if (cli_check_wind_length(m, "sweep")) {
        free(m);
        return CLI_EXIT_INPUT;
    }
    /* the design model: every run's controller is designed on it with the run's gain or wind speed and seed */
    fss_model *dm = NULL;
    if (cli_resolve_design(&mo, m, &dm)) {
        free(m);
        return CLI_EXIT_INPUT;
    }
    fss_model_def ddef = dm->def;
    if (!by_wind) ddef.control.kind = FSS_CONTROL_DYNAMIC;
    const fss_model_def *design = dm != m ? &ddef : NULL;
    cli_design_free(dm, m);
    double *gains = malloc((size_t)ng * sizeof *gains);
    fss_sweep_run *runs = malloc((size_t)ng * (size_t)seeds * sizeof *runs);
    if (!gains || !runs) {
        fprintf(stderr, "fss sweep: out of memory\n");
        free(gains);
        free(runs);
        free(m);
        return CLI_EXIT_INTERNAL;
    }
    for (int i = 0; i < ng; i++) gains[i] = from + i * step;
    int agreed = 0;
    if (fss_sweep_check(by_wind ? "wind.v10_mps" : NULL, gains, ng, seeds, fixed_rot, jobs, err, sizeof err)) {
        fprintf(stderr, "fss sweep: %s\n", err); /* the library's check: the same in the Python package */
        agreed = 2;
    }
    if (!agreed && stream && resume && strcmp(stream, resume)) {
        fprintf(stderr, "fss sweep: --stream %s and --resume %s: one file (--resume continues the stream it names)\n", stream, resume);
        agreed = 2;
    }
    /* every rank built the same model and accepted its input, or none runs (collective) */
    /* (the design model too: its hash folded in) */
    if ((agreed = sweep_mpi_agree(mp, "sweep", agreed,
                                  (unsigned long long)m->hash ^ (design ? 0x9e3779b97f4a7c15ULL * fss_model_def_hash(design) : 0)))) {
        free(gains);
        free(runs);
        free(m);
        return agreed;
    }
    /* the stream: locked and read by rank 0 (what finished before), then every rank appends */
    int n = ng * seeds, fd = -1;
    unsigned char *skip = calloc((size_t)n, 1);
    sweep_stream_spec spec = {by_wind ? "wind.v10_mps" : NULL, gains, ng, seeds, fixed_rot,
                              (unsigned long long)def.sim.seed, (unsigned long long)m->hash, def.control.gain,
                              def.control.gain_rot, 0, NULL};
    spec.design_hash = design ? fss_model_def_hash(design) : 0;
    char *header = sweep_stream_header(&spec);
    int bad = !skip || !header ? CLI_EXIT_INTERNAL : 0;
    bad = sweep_mpi_max_int(mp, bad);
    if (!bad) bad = sweep_stream_open(mp, "sweep", stream, resume, header, &spec, n, runs, skip, &fd);
    if (bad) {
        free(skip);
        free(header);
        free(gains);
        free(runs);
        free(m);
        return bad;
    }
    sweep_stream_state sst = {fd, &spec, 0, ""};
    fss_sweep_opts so = {mp->rank, mp->size, skip, fd >= 0 ? sweep_stream_run : NULL, &sst, NULL, design};
    cli_progress prog; /* in place on a terminal, a line at least every 10 s in a log */
    cli_progress_begin(&prog, "fss sweep");
    if (by_wind)
        fss_sweep_field_ex(&def, "wind.v10_mps", gains, ng, seeds, jobs, &so, runs, mp->rank == 0 ? progress : NULL, &prog);
    else
        fss_sweep_gains_ex(&def, gains, ng, seeds, fixed_rot, jobs, &so, runs, mp->rank == 0 ? progress : NULL, &prog);
    cli_progress_end(&prog);
    int stream_rc = sweep_stream_failed(&sst, "sweep", stream, resume);
    if (fd >= 0 && mp->rank != 0) close(fd); /* rank 0 holds the stream's lock until every rank is done */
    sweep_mpi_gather(mp, runs, n, skip);
    stream_rc = sweep_mpi_max_int(mp, stream_rc); /* a rank that could not stream: exit 4 */
    if (fd >= 0 && mp->rank == 0) close(fd);
    free(skip);
    free(header);
    if (mp->rank != 0) { /* rank 0 reports */
        free(gains);
        free(runs);
        free(m);
        return stream_rc;
    }

    int failed = 0;
    for (int i = 0; i < n; i++) failed += runs[i].status != 0;
    if (failed) fprintf(stderr, "fss sweep: warning: %d runs failed to start (counted as diverged)\n", failed);
    int rc = stream_rc;
    if (csv) {
        cli_output out;
        int orc = cli_output_open(&out, csv);
        if (orc && !rc) rc = orc;
        if (orc == 0) {
            cli_provenance_comment(out.fp, m);
            if (design)
                fprintf(out.fp, "# design_model_hash=%016llx (every run's controller designed on it with the run's %s and seed)\n",
                        (unsigned long long)fss_model_def_hash(design), by_wind ? "wind speed" : "gain");
            fprintf(out.fp, "%s,seed,terminal_error_rms_m,terminal_error_max_m,pointing_error_rms_arcmin,"
                            "sas_displacement_max_m,leg_force_max_N,%sdiverged,diverged_at_s\n",
                    by_wind ? "v10_mps" : "gain,gain_rot", by_wind ? "command_saturated_steps," : "");
            for (int i = 0; i < ng * seeds; i++) {
                const fss_sweep_run *u = &runs[i];
                if (by_wind) {
                    fprintf(out.fp, "%.6g,%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%ld,%d,%.4f\n", gains[i / seeds],
                            (unsigned long long)u->seed, u->summary.terminal_error_rms_m, u->summary.terminal_error_max_m,
                            u->summary.pointing_error_rms_arcmin, u->summary.sas_displacement_max_m,
                            u->summary.leg_force_max_N, u->summary.command_saturated_steps,
                            u->summary.diverged || u->status, u->summary.diverged_at_s);
                    continue;
                }
                fprintf(out.fp, "%.6g,%.6g,%llu,%.9g,%.9g,%.9g,%.9g,%.9g,%d,%.4f\n", u->gain, u->gain_rot,
                        (unsigned long long)u->seed, u->summary.terminal_error_rms_m, u->summary.terminal_error_max_m,
                        u->summary.pointing_error_rms_arcmin, u->summary.sas_displacement_max_m,
                        u->summary.leg_force_max_N, u->summary.diverged || u->status, u->summary.diverged_at_s);
            }
            int crc = cli_output_commit(&out);
            if (!rc) rc = crc;
        }
    }
    if (by_wind) {
        json_t *o = fss_sweep_field_object_design(m, design, "wind.v10_mps", gains, ng, seeds, runs, jobs, mp->size,
                                                  wall_now() - t_start);
        if (as_json) {
            cli_print_json(o);
        } else {
#define AT(k) json_array_get(json_object_get(o, k), (size_t)i)
#define MM(k) (json_is_number(AT(k)) ? json_number_value(AT(k)) * 1e3 : NAN)
#define NUMV(k) (json_is_number(AT(k)) ? json_number_value(AT(k)) : NAN)
            for (int i = 0; i < ng; i++) {
                /* statistics over the seeds that did not diverge (the diverged ones counted apart: never a NaN);
                 * the saturated steps are a sum over every seed, and the loop's stability is the linearised one's */
                json_t *stab = AT("closed_loop_stable");
                long long nd = json_integer_value(AT("diverged_count")), ok = seeds - nd;
                printf("v10 %6.2f m/s  ", gains[i]);
                if (ok == 0)
                    printf("all %d seed(s) diverged", seeds);
                else
                    printf("terminal %.3f mm RMS, mean of %lld seed(s)%s (worst %.3f; max |error| of every seed %.2f)  pointing %.3f arcmin "
                           "RMS (worst %.3f)  SAS max %.1f mm",
                           MM("terminal_error_rms_m_mean"), ok, nd ? " that did not diverge" : "", MM("terminal_error_rms_m_worst"),
                           MM("terminal_error_max_m"), NUMV("pointing_error_rms_arcmin_mean"),
                           NUMV("pointing_error_rms_arcmin_worst"), MM("sas_displacement_max_m"));
                printf("  diverged %lld/%d  requirements met %lld/%d", nd, seeds, json_integer_value(AT("requirements_met")), seeds);
                if (fss_control_model_based(m->def.control.kind))
                    printf("  commands saturated %lld steps (sum over the %d seeds)", json_integer_value(AT("command_saturated_steps")), seeds);
                printf("  linearised loop %s\n",
                       json_is_boolean(stab) ? (json_is_true(stab) ? "stable" : "NOT STABLE") : "not analysed");
            }
#undef AT
#undef MM
#undef NUMV
        }
        json_decref(o);
        free(gains);
        free(runs);
        free(m);
        return rc;
    }
    json_t *o = fss_sweep_object_design(m, design, gains, ng, seeds, fixed_rot, runs, jobs, mp->size, wall_now() - t_start);
    json_t *jb = json_object_get(o, "best_gain"); /* null when every gain had a diverged run */
    double best_gain = json_is_number(jb) ? json_number_value(jb) : NAN;
    double best_rms = json_is_number(jb) ? json_number_value(json_object_get(o, "best_rms_m")) : NAN;
    if (as_json) {
        cli_print_json(o);
    } else {
        for (int i = 0; i < ng; i++) {
            json_t *mv = json_array_get(json_object_get(o, "terminal_error_rms_m_mean"), (size_t)i);
            json_t *gv = json_array_get(json_object_get(o, "closed_loop_growth_rate_per_s"), (size_t)i);
            long long nd = json_integer_value(json_array_get(json_object_get(o, "diverged_count"), (size_t)i));
            char rms[96] = "all seeds diverged     "; /* no RMS: never a NaN */
            if (json_is_real(mv))
                snprintf(rms, sizeof rms, "terminal error %8.3f mm RMS%s", json_real_value(mv) * 1e3,
                         nd ? " (mean of the seeds that did not diverge)" : "");
            printf("gain %6.3f  %s  diverged %lld/%d  linearised loop %s (growth %+.3g 1/s)\n", gains[i], rms, nd, seeds,
                   json_is_true(json_array_get(json_object_get(o, "closed_loop_stable"), (size_t)i)) ? "stable" : "NOT STABLE",
                   json_is_real(gv) ? json_real_value(gv) : NAN);
        }
        if (isfinite(best_gain)) printf("best gain %.3f: %.3f mm RMS\n", best_gain, best_rms * 1e3);
    }
    json_decref(o);
    free(gains);
    free(runs);
    free(m);
    return rc;
}
