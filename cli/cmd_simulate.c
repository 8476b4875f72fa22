/* fss simulate: the coupled FSS under wind with a vibration controller (Sects. 7, 8). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_sim_opts.h"
#include "cli_wind_opts.h"
#include "csv_inputs.h"
#include "fss/design.h"
#include "fss/lqg.h"
#include "fss/sim.h"
#include "fss_view.h"
#include "io/outputs_json.h"

/* Why a run stopped, in words. */
static const char *diverged_text(const fss_sim_summary *sum, const fss_model *m)
{
    static char buf[160];
    switch (sum->diverged_reason) {
    case FSS_DIVERGED_NON_FINITE: return "a state became non-finite";
    case FSS_DIVERGED_TERMINAL_ERROR:
        snprintf(buf, sizeof buf, "terminal error beyond sim.divergence_bound_m = %g m", m->def.sim.divergence_bound_m);
        return buf;
    case FSS_DIVERGED_PLATFORM_OFFSET:
        snprintf(buf, sizeof buf, "platform offset beyond sim.platform_offset_bound_m = %g m", m->def.sim.platform_offset_bound_m);
        return buf;
    case FSS_DIVERGED_SAS_WORKSPACE:
        snprintf(buf, sizeof buf, "the SAS left its workspace (sas.workspace_radius_m = %g m)", m->def.sas.workspace_radius_m);
        return buf;
    case FSS_DIVERGED_LEG_STROKE:
        snprintf(buf, sizeof buf, "a SAS leg beyond its stroke (sas.leg_stroke_m = %g m)", m->def.sas.leg_stroke_m);
        return buf;
    case FSS_DIVERGED_SINGULAR: return "the equations could not be evaluated (singular pose)";
    default: return "unknown";
    }
}

/* The run's length given: --duration, --set sim.duration_s or the model file's sim.duration_s. */
static int duration_given(const cli_model_opts *mo)
{
    for (int i = 0; i < mo->n; i++)
        if (!strcmp(mo->path[i], "sim.duration_s")) return 1;
    if (!mo->model) return 0;
    json_error_t je;
    json_t *root = json_load_file(mo->model, 0, &je); /* read before (cli_resolve_model): it parses */
    int given = root && json_object_get(json_object_get(root, "sim"), "duration_s") != NULL;
    json_decref(root);
    return given;
}

int cmd_simulate(int argc, char **argv)
{
    const char *csv = NULL, *wind_file = NULL, *gain = NULL, *gain_rot = NULL, *ab_file = NULL, *path_file = NULL,
               *view_file = NULL;
    int as_json = 0, every = 1, want_stab = 0;
    const cli_opt opts[] = {
        CLI_WIND_OPTIONS,
        CLI_SIM_OPTIONS,
        CLI_DESIGN_OPTIONS,
        {"--gain", OPT_STRING, &gain, NULL, "LAMBDA",
         "dynamic-control gain lambda; sets --gain-rot too [model control.gain; paper default 2.6]"},
        {"--gain-rot", OPT_STRING, &gain_rot, NULL, "LAMBDA",
         "rotational gain, overriding --gain [model control.gain_rot; paper default 2.6]"},
        {"--wind", OPT_STRING, &wind_file, NULL, "FILE.csv",
         "measured wind instead of the generator: columns t_s,force_N (or t_s,v_mps), interpolated linearly"},
        {"--ab", OPT_STRING, &ab_file, NULL, "FILE.csv",
         "A-B rotator trajectory: t_s,thetaA_rad,thetaB_rad [,thetaA_radps,...]; default: constant angles"},
        {"--path", OPT_STRING, &path_file, NULL, "PLAN.csv",
         "track a plan of fss plan --csv (docs/tracking.md): start on its first pose (t = 0: at rest there, or with "
         "--start equilibrium at the mean wind's static equilibrium with its lengths), winches drive the "
         "cables to the lengths of the model's inverse statics at each planned pose, the rotator follows the planned "
         "angles, target and pointing reference move with the plan; the run covers the whole plan unless --duration (or "
         "sim.duration_s in --set or the model file) says otherwise; needs cable.convention=pretensioned (--preset physical)"},
        {"--csv", OPT_STRING, &csv, NULL, "FILE", "write the time series (columns with units: docs/sim.md)"},
        {"--every", OPT_INT, &every, NULL, "N", "write every N-th step to the CSV [1]"},
        {"--view", OPT_STRING, &view_file, NULL, "FILE.html",
         "write the run as a self-contained HTML page that animates it in 3-D (as fss view; docs/view.md)"},
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print the summary as JSON"},
        {"--stability", OPT_FLAG, &want_stab, NULL, NULL,
         "analyse the sampled closed loop's linear stability (fss stability) for the summary; always done except for "
         "--control lqg (a loop of ~1,450 states, ~1.5 s), whose summary otherwise says \"not computed\""},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("simulate",
                      "Coupled FSS simulation under wind: cable robot + A-B rotator + SAS with a vibration controller\n"
                      "(Sects. 7, 8). A one-line summary goes to stdout (JSON with --json), the time series to --csv FILE.\n"
                      "A run that diverges (terminal error beyond sim.divergence_bound_m or a non-finite value) is a\n"
                      "result: it stops there, is flagged (diverged) and exits 0.",
                      opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    if (every < 1) {
        fprintf(stderr, "fss simulate: --every %d: must be >= 1\n", every);
        return CLI_EXIT_INPUT;
    }
    if (cli_add_gain_overrides(&mo, gain, gain_rot)) return CLI_EXIT_INPUT;
    fss_model *m = malloc(sizeof *m);
    if (!m) {
        fprintf(stderr, "fss simulate: out of memory\n");
        return CLI_EXIT_INTERNAL;
    }
    if (cli_resolve_model(&mo, m) || cli_check_gain_use("simulate", &mo, m)) {
        free(m);
        return CLI_EXIT_INPUT;
    }
    if (m->def.control.kind == FSS_CONTROL_USER) { /* from --set or the model file */
        char list[128];
        fprintf(stderr, "fss simulate: control.kind=user: a user controller is given through the C API "
                        "(fss_sim_create; examples/user_controller.c); the command line takes %s\n",
                cli_choices("control.kind", NULL, list, sizeof list));
        free(m);
        return CLI_EXIT_INPUT;
    }
    if (!wind_file && cli_check_wind_length(m, "simulate")) {
        free(m);
        return CLI_EXIT_INPUT;
    }
    fss_track_point *trk = NULL;
    int tn = 0;
    double plan_s = 0; /* the plan's length (s) */
    if (path_file) {
        const char *why = ab_file ? "--ab: the plan drives the rotator; give one of --path and --ab"
                          : m->def.cable.convention != FSS_CABLE_PRETENSIONED
                              ? "cable.convention=perturbation (the paper preset): its tensions are changes about the "
                                "nominal pose and mean nothing far from it; tracking needs cable.convention=pretensioned "
                                "(--preset physical, or --set cable.convention=pretensioned)"
                          : m->def.control.kind == FSS_CONTROL_KINEMATIC && m->def.control.kinematic_mode == FSS_KIN_CONTINUOUS
                              ? "control.kinematic_mode=continuous (the ideal compensation) does not follow a moving target"
                              : NULL;
        if (why) {
            fprintf(stderr, "fss simulate: --path %s: %s\n", path_file, why);
            free(m);
            return CLI_EXIT_INPUT;
        }
        int rp = cli_read_path_csv(path_file, m, &trk, &tn);
        if (rp) {
            free(m);
            return rp;
        }
        /* the whole plan unless the run's length was given (--duration, --set, the model file) */
        plan_s = trk[tn - 1].t_s - trk[0].t_s;
        static char dur[40];
        if (!duration_given(&mo) && mo.n < CLI_MAX_OVERRIDES) {
            snprintf(dur, sizeof dur, "%.17g", plan_s);
            mo.option[mo.n] = "--path";
            mo.path[mo.n] = "sim.duration_s";
            mo.value[mo.n++] = dur;
            if (cli_resolve_model(&mo, m) || cli_check_wind_length(m, "simulate")) {
                free(trk);
                free(m);
                return CLI_EXIT_INPUT;
            }
            fprintf(stderr, "fss simulate: --path %s: the run covers the whole plan, %.0f s (--duration S runs less or more)\n",
                    path_file, plan_s);
        } else if (m->def.sim.duration_s < plan_s - 1e-9) {
            fprintf(stderr, "fss simulate: note: --path %s: sim.duration_s = %g s runs the first %g s of the plan's %.0f s\n",
                    path_file, m->def.sim.duration_s, m->def.sim.duration_s, plan_s);
        } else if (m->def.sim.duration_s > plan_s + 1e-9) {
            fprintf(stderr, "fss simulate: note: --path %s: the plan ends at %.0f s; until sim.duration_s = %g s the "
                            "platform holds its last planned pose\n", path_file, plan_s, m->def.sim.duration_s);
        }
    }
    double *wt = NULL, *wv = NULL;
    int wn = 0, is_speed = 0, rc = 0;
    if (wind_file && (rc = cli_read_wind_csv(wind_file, &wt, &wv, &wn, &is_speed))) {
        free(trk);
        free(m);
        return rc;
    }
    char err[512] = "";
    fss_sim *s = NULL;
    fss_model *dm = NULL; /* the design model: m itself without --design-model / --design-set */
    if (cli_resolve_design(&mo, m, &dm)) {
        free(wt);
        free(wv);
        free(trk);
        free(m);
        return CLI_EXIT_INPUT;
    }
    /* the design model's own controller (a tracking run's: designed along the plan), run by the
     * simulation of the truth model m */
    fss_controller ctrl;
    int st = trk ? fss_model_controller_track(dm, tn, trk, &ctrl, err, sizeof err) : fss_model_controller(dm, &ctrl, err, sizeof err);
    /* the sampled loop's linear stability (about the unloaded equilibrium; cheap except for lqg, whose
     * filter memory makes the loop ~1,600 states: only with --stability). With a design model apart
     * from the truth it analyses this controller, before the run starts it (its memory is then reset) */
    char serr[512];
    fss_stability stab;
    int do_stab = want_stab || !fss_control_model_based(dm->def.control.kind), have_stab = 0;
    if (!st && do_stab) {
        have_stab = (dm == m ? fss_closed_loop_stability(m, &stab, serr, sizeof serr)
                             : fss_loop_stability(m, &ctrl, &stab, serr, sizeof serr)) == 0;
        if (!have_stab) fprintf(stderr, "fss simulate: warning: no closed-loop stability: %s\n", serr);
    }
    if (st) {
        if (trk && !strncmp(err, "track:", 6))
            fprintf(stderr, "fss simulate: --path %s: %s\n", path_file, err);
        else
            fprintf(stderr, "fss simulate: %s\n", err[0] ? err : fss_status_string(st));
        rc = cli_exit_status(st);
    }
    if (!rc && (st = fss_sim_create(m, &ctrl, &s, err, sizeof err))) {
        fprintf(stderr, "fss simulate: %s\n", err[0] ? err : fss_status_string(st));
        rc = cli_exit_status(st);
    }
    if (!rc && wn && (st = fss_sim_set_wind_series(s, wn, wt, wv, is_speed, err, sizeof err))) {
        fprintf(stderr, "fss simulate: --wind %s: %s\n", wind_file, err);
        rc = CLI_EXIT_INPUT;
    }
    free(wt);
    free(wv);
    if (!rc && ab_file) rc = cli_read_rotator_csv(ab_file, s);
    if (!rc && trk && (st = fss_sim_set_track(s, tn, trk, err, sizeof err))) {
        fprintf(stderr, "fss simulate: --path %s: %s\n", path_file, err);
        rc = cli_exit_status(st);
    }
    free(trk);
    cli_output out = {0}, vout = {0};
    int nn = rc ? 0 : fss_sim_cable_nodes(s, NULL); /* lumped chains: their nodes go to the CSV and the view */
    double *nodes = nn ? malloc((size_t)(18 * nn) * sizeof *nodes) : NULL;
    if (nn && !nodes) rc = CLI_EXIT_INTERNAL;
    if (!rc && view_file && !fss_view_available()) {
        fprintf(stderr, "fss simulate: --view: this fss was built without the viewer (three.js): install node and npm, "
                        "run scripts/install-deps (npm ci in view/) and rebuild (docs/view.md)\n");
        rc = CLI_EXIT_INPUT;
    }
    if (!rc && csv && (rc = cli_output_open(&out, csv)) == 0) {
        cli_provenance_comment(out.fp, m);
        char wname[2 * CLI_PATH_MAX], pname[2 * CLI_PATH_MAX];
        fprintf(out.fp, "# control=%s gain=%g gain_rot=%g wind=%s path=%s\n", fss_control_name(m->def.control.kind),
                m->def.control.gain, m->def.control.gain_rot,
                wind_file ? cli_comment_text(wind_file, wname, sizeof wname) : "generator",
                path_file ? cli_comment_text(path_file, pname, sizeof pname) : "none");
        if (dm != m) fprintf(out.fp, "# design_model_hash=%016llx (the controller's design model; the run's is model_hash)\n",
                             (unsigned long long)dm->hash);
        cli_model_comment(out.fp, m);
        cli_sim_csv_header(out.fp, nn);
    }
    fss_view *view = NULL;
    if (!rc && view_file && (rc = cli_output_open(&vout, view_file)) == 0) {
        static char title[256];
        snprintf(title, sizeof title, "preset %s, control %s, v10 = %g m/s, seed %llu%s%s", fss_preset_name(m->def.preset),
                 fss_control_name(m->def.control.kind), m->def.wind.v10_mps, (unsigned long long)m->def.sim.seed,
                 path_file ? ", tracking " : "", path_file ? path_file : "");
        fss_view_opts vo = {.title = title, .source = "fss simulate",
                            .t_end_s = (double)fss_sim_total_steps(s) * m->def.sim.dt_s};
        if ((st = fss_view_create(m, &vo, &view, err, sizeof err))) {
            fprintf(stderr, "fss simulate: --view: %s\n", err);
            rc = cli_exit_status(st);
        }
    }
    if (rc) {
        if (csv) cli_output_abort(&out);
        if (view_file) cli_output_abort(&vout);
        fss_view_free(view);
        free(nodes);
        if (have_stab) fss_stability_free(&stab);
        fss_sim_free(s);
        fss_controller_free(&ctrl);
        cli_design_free(dm, m);
        free(m);
        return rc;
    }
    if (!csv) fss_sim_set_detail(s, 0);
    cli_progress prog;
    cli_progress_begin(&prog, "fss simulate");
    long total = fss_sim_total_steps(s), k = 0;
    for (;;) {
        fss_platform_state p; /* the state at the time of the record the next step makes */
        fss_sim_platform(s, &p);
        if (nn) fss_sim_cable_nodes(s, nodes);
        int more = fss_sim_step(s);
        fss_sim_summary now;
        if (!more) fss_sim_get_summary(s, &now);
        if (!more && !now.diverged) break; /* the end: no record */
        /* every record; a run that diverges ends with the state that exceeded the bound */
        if (csv && (k % every == 0 || !more)) cli_sim_csv_row(out.fp, fss_sim_last(s), &p, nodes, nn);
        if (view && (st = fss_view_add(view, fss_sim_last(s), &p, nodes, nn, err, sizeof err))) {
            fprintf(stderr, "fss simulate: --view: %s\n", err);
            rc = cli_exit_status(st);
            break;
        }
        if (!more) break;
        k++;
        if (k % 1000 == 0) cli_progress_update(&prog, fss_sim_time(s), (double)total * m->def.sim.dt_s, "s simulated");
    }
    cli_progress_end(&prog);
    free(nodes);
    fss_sim_summary sum;
    fss_sim_get_summary(s, &sum);
    if (sum.diverged)
        fprintf(stderr, "fss simulate: warning: the run diverged at t = %.2f s (%s); outputs cover the run up to then\n",
                sum.diverged_at_s, diverged_text(&sum, m));
    if (sum.pose_estimator && sum.poses_dropped)
        fprintf(stderr, "fss simulate: warning: the estimator dropped %ld of %ld poses delivered (older than its history of "
                        "sensors.pose_latency_s + control.%s.latency_margin_s = %g s)\n",
                sum.poses_dropped, sum.poses_delivered, dm->def.control.kind == FSS_CONTROL_ROBUST ? "robust" : "lqg",
                dm->def.sensors.pose_latency_s + fss_lqg_weights(&dm->def)->latency_margin_s);
    if (sum.pose_estimator && sum.pose_fusion_lost_s > 0)
        fprintf(stderr, "fss simulate: warning: the estimator ran %.2f s in all without an expected pose (longest %.2f s "
                        "since the newest pose it fused was taken)\n", sum.pose_fusion_lost_s, sum.pose_fusion_gap_max_s);
    if (!rc && view && (st = fss_view_write(view, vout.fp, err, sizeof err))) {
        fprintf(stderr, "fss simulate: --view %s: %s\n", view_file, err);
        rc = cli_exit_status(st);
    }
    fss_view_free(view);
    if (view_file) {
        if (rc) cli_output_abort(&vout);
        else rc = cli_output_commit(&vout);
    }
    if (csv) {
        if (rc) cli_output_abort(&out);
        else rc = cli_output_commit(&out);
    }
    if (rc) {
        if (have_stab) fss_stability_free(&stab);
        fss_sim_free(s);
        fss_controller_free(&ctrl);
        cli_design_free(dm, m);
        free(m);
        return rc;
    }
    if (as_json) {
        json_t *o = fss_sim_summary_object(m, &sum, have_stab ? &stab : NULL); /* with control, gains, provenance */
        if (dm != m) cli_add_design_controller(o, dm);
        else cli_add_design_hash(o, dm);
        cli_print_json(o);
        json_decref(o);
    } else if (!out.is_stdout && sum.steps == 0) {
        printf("no statistics: the run diverged at t = %.2f s, before the statistics window starts at sim.stats_from_s = %g s\n",
               sum.diverged_at_s, m->def.sim.stats_from_s);
    } else if (!out.is_stdout) { /* not beside a CSV written to stdout */
        /* a diverged run leads with it: its statistics cover only the time before */
        if (sum.diverged)
            printf("DIVERGED at t = %.2f s (%s); up to then: ", sum.diverged_at_s, diverged_text(&sum, m));
        printf("terminal error %.2f mm RMS (max %.2f mm), pointing %.2f arcmin RMS, platform offset max %.2f mm, "
               "SAS displacement max %.2f mm, leg force max %.0f N",
               sum.terminal_error_rms_m * 1e3, sum.terminal_error_max_m * 1e3, sum.pointing_error_rms_arcmin,
               sum.platform_offset_max_m * 1e3, sum.sas_displacement_max_m * 1e3, sum.leg_force_max_N);
        static const char *const limit_text[3] = {"SAS workspace", "leg stroke", "leg force"};
        for (int q = 0; q < 3; q++)
            if (sum.limit_steps[q])
                printf("; %s limit exceeded in %ld steps from t = %.2f s", limit_text[q], sum.limit_steps[q],
                       sum.first_limit_at_s[q]);
        if (sum.tracking)
            printf("; tracking the plan over %.0f s of its %.0f s: winch speed max %.4g m/s, cable tensions %.0f to %.0f N",
                   sum.t_end_s, plan_s, sum.winch_speed_max_mps, sum.cable_tension_min_N, sum.cable_tension_max_N);
        if (sum.poses_lost > sum.poses_lost_outage)
            printf("; %ld of %ld poses lost (sensors.pose_dropout_*)", sum.poses_lost - sum.poses_lost_outage, sum.poses_sampled);
        if (sum.pose_outage_events)
            printf("; %ld poses lost in the pose outage (sensors.pose_outage_*)", sum.poses_lost_outage);
        if (sum.leg_saturated_steps)
            printf("; leg %d at its speed limit in %ld steps, %ld times (sas.leg_saturated)", m->def.sas.leg_saturated,
                   sum.leg_saturated_steps, sum.leg_saturation_events);
        if (sum.leg_fault_detected)
            printf("; controller: leg %d declared limited (at most %.2f mm/s) at t = %.2f s, held since (control.%s.leg_fault_detection)",
                   sum.leg_fault_detected, sum.leg_fault_limit_mps * 1e3, sum.leg_fault_detected_at_s,
                   fss_control_name(dm->def.control.kind));
        if (sum.pose_estimator && (sum.poses_late || sum.poses_dropped))
            printf("; estimator: %ld poses fused late, %ld dropped", sum.poses_late, sum.poses_dropped);
        if (sum.pose_estimator && sum.pose_fusion_lost_s > 0)
            printf("; pose fusion lost for %.2f s (longest %.2f s without a newer pose)", sum.pose_fusion_lost_s,
                   sum.pose_fusion_gap_max_s);
        if (have_stab && !stab.stable)
            printf("; closed loop NOT STABLE (growth %.3g 1/s at %.3g Hz%s)", stab.max_growth_rate_per_s,
                   stab.critical_frequency_hz, stab.excited_integrators ? ", drifting integrator" : "");
        if (dm != m) printf("; controller designed on model %016llx, run on %016llx", (unsigned long long)dm->hash,
                            (unsigned long long)m->hash);
        printf("; statistics from t = %g s of %g s, start %s\n", m->def.sim.stats_from_s, sum.t_end_s,
               m->def.sim.start == FSS_START_EQUILIBRIUM ? "at the mean-wind equilibrium" : "at rest");
    }
    if (have_stab) fss_stability_free(&stab);
    fss_sim_free(s);
    fss_controller_free(&ctrl);
    cli_design_free(dm, m);
    free(m);
    return 0;
}
