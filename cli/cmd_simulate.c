/* fss simulate: the coupled FSS under wind with a vibration controller (Sects. 7, 8). */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "cli_sim_opts.h"
#include "cli_wind_opts.h"
#include "csv_table.h"
#include "fss/sim.h"
#include "io/outputs_json.h"

/* Read a wind CSV: columns t_s and force_N (or v_mps), times strictly increasing. */
int cli_read_wind_csv(const char *path, double **t_out, double **v_out, int *n_out, int *is_speed)
{
    cli_csv t;
    if (cli_csv_read(path, "--wind", &t)) return 2;
    int ct = cli_csv_col(&t, "t_s"), cf = cli_csv_col(&t, "force_N"), cv = cli_csv_col(&t, "v_mps");
    if (ct < 0 || (cf < 0 && cv < 0)) {
        fprintf(stderr, "fss: --wind %s: the header must name the columns t_s and force_N (or v_mps)\n", path);
        cli_csv_free(&t);
        return 2;
    }
    *is_speed = cf < 0;
    int c = cf >= 0 ? cf : cv;
    double *tv = malloc((size_t)t.nrows * sizeof *tv), *vv = malloc((size_t)t.nrows * sizeof *vv);
    if (!tv || !vv) {
        fprintf(stderr, "fss: out of memory\n");
        free(tv);
        free(vv);
        cli_csv_free(&t);
        return 2;
    }
    for (int i = 0; i < t.nrows; i++) {
        tv[i] = cli_csv_at(&t, i, ct);
        vv[i] = cli_csv_at(&t, i, c);
        if (i && !(tv[i] > tv[i - 1])) {
            fprintf(stderr, "fss: --wind %s: line %d: t_s=%g must be greater than the previous %g\n", path, t.line[i], tv[i], tv[i - 1]);
            free(tv);
            free(vv);
            cli_csv_free(&t);
            return 2;
        }
    }
    *t_out = tv;
    *v_out = vv;
    *n_out = t.nrows;
    cli_csv_free(&t);
    return 0;
}

/* Read an A-B rotator trajectory: t_s, thetaA_rad, thetaB_rad and optionally the rate columns
 * thetaA_radps, thetaA_radps2, thetaB_radps, thetaB_radps2 (absent ones by finite differences). */
static int read_rotator_csv(const char *path, fss_sim *s)
{
    cli_csv t;
    if (cli_csv_read(path, "--ab", &t)) return 2;
    static const char *const names[6] = {"thetaA_rad", "thetaA_radps", "thetaA_radps2", "thetaB_rad", "thetaB_radps", "thetaB_radps2"};
    int ct = cli_csv_col(&t, "t_s"), col[6];
    for (int k = 0; k < 6; k++) col[k] = cli_csv_col(&t, names[k]);
    if (ct < 0 || col[0] < 0 || col[3] < 0) {
        fprintf(stderr, "fss: --ab %s: the header must name the columns t_s, thetaA_rad, thetaB_rad\n", path);
        cli_csv_free(&t);
        return 2;
    }
    int n = t.nrows, rc = 0;
    double *tv = malloc((size_t)n * sizeof *tv), (*ab)[6] = malloc((size_t)n * sizeof *ab);
    if (!tv || !ab) rc = 2;
    for (int i = 0; !rc && i < n; i++) {
        tv[i] = cli_csv_at(&t, i, ct);
        for (int k = 0; k < 6; k++) ab[i][k] = col[k] >= 0 ? cli_csv_at(&t, i, col[k]) : 0.0;
    }
    /* rates not given: central differences (one-sided at the ends; zero for a single sample) */
    for (int k = 1; !rc && k < 6; k++) {
        if (k == 3 || col[k] >= 0) continue;
        for (int i = 0; i < n; i++) {
            int a = i > 0 ? i - 1 : i, b = i < n - 1 ? i + 1 : i;
            ab[i][k] = b > a ? (ab[b][k - 1] - ab[a][k - 1]) / (tv[b] - tv[a]) : 0.0;
        }
    }
    char err[256];
    if (!rc && fss_sim_set_rotator_trajectory(s, n, tv, (const double(*)[6])ab, err, sizeof err)) {
        fprintf(stderr, "fss: --ab %s: %s\n", path, err);
        rc = 2;
    }
    free(tv);
    free(ab);
    cli_csv_free(&t);
    return rc;
}

static void write_header(FILE *fp)
{
    for (int i = 0; i < fss_sim_column_count(); i++) fprintf(fp, "%s%s", i ? "," : "", fss_sim_column_name(i));
    fputc('\n', fp);
}

static void write_row(FILE *fp, const fss_sim_record *r)
{
    char row[2048];
    fss_sim_record_csv(r, row, sizeof row);
    fputs(row, fp);
    fputc('\n', fp);
}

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

int cmd_simulate(int argc, char **argv)
{
    const char *csv = NULL, *wind_file = NULL, *gain = NULL, *gain_rot = NULL, *ab_file = NULL;
    int as_json = 0, every = 1;
    const cli_opt opts[] = {
        CLI_WIND_OPTIONS,
        CLI_SIM_OPTIONS,
        {"--gain", OPT_STRING, &gain, NULL, "LAMBDA",
         "dynamic-control gain lambda; sets --gain-rot too [model control.gain; paper default 2.6]"},
        {"--gain-rot", OPT_STRING, &gain_rot, NULL, "LAMBDA",
         "rotational gain, overriding --gain [model control.gain_rot; paper default 2.6]"},
        {"--wind", OPT_STRING, &wind_file, NULL, "FILE.csv",
         "measured wind instead of the generator: columns t_s,force_N (or t_s,v_mps), interpolated linearly"},
        {"--ab", OPT_STRING, &ab_file, NULL, "FILE.csv",
         "A-B rotator trajectory: t_s,thetaA_rad,thetaB_rad [,thetaA_radps,...]; default: constant angles"},
        {"--csv", OPT_STRING, &csv, NULL, "FILE", "write the time series (columns with units: docs/sim.md)"},
        {"--every", OPT_INT, &every, NULL, "N", "write every N-th step to the CSV [1]"},
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print the summary as JSON"},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("simulate",
                      "Coupled FSS simulation under wind: cable robot + A-B rotator + SAS with a vibration controller\n"
                      "(Sects. 7, 8). Without --csv and --json a one-line summary is printed.",
                      opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    if (every < 1) {
        fprintf(stderr, "fss simulate: --every %d: must be >= 1\n", every);
        return 2;
    }
    if (cli_add_gain_overrides(&mo, gain, gain_rot)) return 2;
    fss_model *m = malloc(sizeof *m);
    if (!m || cli_resolve_model(&mo, m) || cli_check_gain_use("simulate", &mo, m)) {
        free(m);
        return 2;
    }
    if (m->def.control.kind == FSS_CONTROL_USER) {
        fprintf(stderr, "fss simulate: control.kind=user: a user controller is given through the C API "
                        "(fss_sim_create; examples/user_controller.c); the command line takes none|kinematic|dynamic\n");
        free(m);
        return 2;
    }
    double *wt = NULL, *wv = NULL;
    int wn = 0, is_speed = 0;
    if (wind_file && cli_read_wind_csv(wind_file, &wt, &wv, &wn, &is_speed)) {
        free(m);
        return 2;
    }
    char err[512];
    fss_sim *s;
    int st = fss_sim_create(m, NULL, &s, err, sizeof err);
    if (!st && wn) st = fss_sim_set_wind_series(s, wn, wt, wv, is_speed, err, sizeof err);
    free(wt);
    free(wv);
    if (!st && ab_file && read_rotator_csv(ab_file, s)) {
        fss_sim_free(s);
        free(m);
        return 2;
    }
    if (st) {
        fprintf(stderr, "fss simulate: %s\n", err);
        fss_sim_free(s);
        free(m);
        return 2;
    }
    cli_output out;
    if (csv) {
        if (cli_output_open(&out, csv)) {
            fss_sim_free(s);
            free(m);
            return 2;
        }
        cli_provenance_comment(out.fp, m);
        fprintf(out.fp, "# control=%s gain=%g gain_rot=%g wind=%s\n", fss_control_name(m->def.control.kind),
                m->def.control.gain, m->def.control.gain_rot, wind_file ? wind_file : "generator");
        write_header(out.fp);
    } else {
        fss_sim_set_detail(s, 0);
    }
    /* the linear stability of this run's sampled loop (about the unloaded equilibrium; cheap) */
    char serr[512];
    fss_stability stab;
    int have_stab = fss_closed_loop_stability(m, &stab, serr, sizeof serr) == 0;
    if (!have_stab) fprintf(stderr, "fss simulate: warning: no closed-loop stability: %s\n", serr);
    int tty = isatty(2);
    long total = fss_sim_total_steps(s), k = 0;
    while (fss_sim_step(s)) {
        if (csv && k % every == 0) write_row(out.fp, fss_sim_last(s));
        k++;
        if (tty && k % 2000 == 0) fprintf(stderr, "\rsimulate: %.0f / %.0f s", fss_sim_time(s), total * m->def.sim.dt_s);
    }
    if (tty) fprintf(stderr, "\r%60s\r", "");
    fss_sim_summary sum;
    fss_sim_get_summary(s, &sum);
    if (sum.diverged) {
        if (csv) write_row(out.fp, fss_sim_last(s)); /* the state that exceeded the bound */
        fprintf(stderr, "fss simulate: warning: the run diverged at t = %.2f s (%s); outputs cover the run up to then\n",
                sum.diverged_at_s, diverged_text(&sum, m));
    }
    if (csv && cli_output_commit(&out)) {
        if (have_stab) fss_stability_free(&stab);
        fss_sim_free(s);
        free(m);
        return 2;
    }
    if (as_json) {
        json_t *o = fss_sim_summary_object(m, &sum, have_stab ? &stab : NULL); /* with control, gains, provenance */
        cli_print_json(o);
        json_decref(o);
    } else if (!csv) {
        printf("terminal error %.2f mm RMS (max %.2f mm), pointing %.2f arcmin RMS, platform offset max %.2f mm, "
               "SAS displacement max %.2f mm, leg force max %.0f N",
               sum.terminal_error_rms_m * 1e3, sum.terminal_error_max_m * 1e3, sum.pointing_error_rms_arcmin,
               sum.platform_offset_max_m * 1e3, sum.sas_displacement_max_m * 1e3, sum.leg_force_max_N);
        static const char *const limit_text[3] = {"SAS workspace", "leg stroke", "leg force"};
        for (int q = 0; q < 3; q++)
            if (sum.limit_steps[q])
                printf("; %s limit exceeded in %ld steps from t = %.2f s", limit_text[q], sum.limit_steps[q],
                       sum.first_limit_at_s[q]);
        if (sum.diverged) printf("; DIVERGED at t = %.2f s: %s", sum.diverged_at_s, diverged_text(&sum, m));
        if (have_stab && !stab.stable)
            printf("; closed loop NOT STABLE (growth %.3g 1/s at %.3g Hz%s)", stab.max_growth_rate_per_s,
                   stab.critical_frequency_hz, stab.excited_integrators ? ", drifting integrator" : "");
        printf("\n");
    }
    if (have_stab) fss_stability_free(&stab);
    fss_sim_free(s);
    free(m);
    return 0;
}
