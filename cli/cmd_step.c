/* fss step: step response of the cable robot carrying the whole cabin (Sect. 6, Fig. 13). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cable_opts.h"
#include "cli.h"
#include "fss/cable_analysis.h"

static const char *const offset_names[6] = {"x_m", "y_m", "z_m", "a_rad", "b_rad", "c_rad"};

static json_t *axes_json(const double v[6])
{
    json_t *o = json_object();
    for (int i = 0; i < 6; i++) json_object_set_new(o, offset_names[i], json_real(v[i]));
    return o;
}

/* The modal frequency (about the loaded equilibrium) nearest to f; NAN if the modes fail. */
static double nearest_mode(const fss_model *m, int axis, double magnitude, double f)
{
    double ext[6] = {0}, best = NAN;
    ext[axis] = magnitude;
    fss_modes md;
    char err[256];
    if (m->def.cable.model == FSS_CABLE_LUMPED) { /* the coupled platform + cable modes */
        fss_lumped_mode lm[60];
        int n = fss_lumped_modes_about(m, ext, 60, lm, err, sizeof err);
        for (int k = 0; k < n; k++)
            if (isnan(best) || fabs(lm[k].frequency_hz - f) < fabs(best - f)) best = lm[k].frequency_hz;
        return best;
    }
    if (fss_cable_modes(m, ext, &md, err, sizeof err)) return NAN;
    for (int k = 0; k < 6; k++)
        if (isnan(best) || fabs(md.frequency_hz[k] - f) < fabs(best - f)) best = md.frequency_hz[k];
    return best;
}

int cmd_step(int argc, char **argv)
{
    const char *axis_name = NULL, *csv = NULL;
    double magnitude = 500.0, duration = 120.0;
    int as_json = 0;
    const cli_opt opts[] = {
        {"--axis", OPT_STRING, &axis_name, NULL, "x|y|z|a|b|c", "loaded axis: force along X, Y, Z or moment about X, Y, Z (required)"},
        {"--magnitude", OPT_DOUBLE, &magnitude, NULL, "N|N*M", "step force (N) or moment (N m) at the cable-platform centre [500]"},
        {"--duration", OPT_DOUBLE, &duration, NULL, "S", "length of the run (s) [120]"},
        {"--dt", OPT_MODEL, NULL, "sim.dt_s", "S", "RK4 step h (s)"},
        CABLE_MODEL_OPTS,
        {"--csv", OPT_STRING, &csv, NULL, "FILE", "write the response: t_s,x_m,y_m,z_m,a_rad,b_rad,c_rad (offsets from the nominal pose)"},
        {"--json", OPT_FLAG, &as_json, NULL, NULL, "print frequency_hz, static_offset, stiffness, ... as JSON"},
        {NULL, 0, NULL, NULL, NULL, NULL}};
    cli_model_opts mo;
    int r = cli_parse("step",
                      "Step response of the cable platform carrying the whole feed cabin: a constant load switched on "
                      "at t = 0 with the cabin at rest in its unloaded equilibrium (fixed-step RK4, h = sim.dt_s). "
                      "Reports the dominant frequency of the loaded coordinate (peak of its Hann-windowed spectrum), "
                      "the static offset it oscillates about (Hann-weighted mean; cross-checked against K^-1 w and the "
                      "nonlinear equilibrium) and the stiffness magnitude / static offset.",
                      opts, argc, argv, &mo);
    if (r) return r == 1 ? 0 : 2;
    if (!axis_name) {
        fprintf(stderr, "fss step: --axis is required: x|y|z|a|b|c\n");
        return 2;
    }
    int axis = fss_axis_from_name(axis_name);
    if (axis < 0) {
        fprintf(stderr, "fss step: --axis '%s': must be x|y|z|a|b|c (force along X, Y, Z; moment about X, Y, Z)\n", axis_name);
        return 2;
    }
    if (magnitude == 0) {
        fprintf(stderr, "fss step: --magnitude 0: must be non-zero (N or N m)\n");
        return 2;
    }
    if (!(duration > 0)) {
        fprintf(stderr, "fss step: --duration %g: must be > 0 (s)\n", duration);
        return 2;
    }
    fss_model m;
    if (cli_resolve_model(&mo, &m)) return 2;
    const double dt = m.def.sim.dt_s;
    if (duration < 64 * dt || duration / dt > 1e8) {
        fprintf(stderr, "fss step: --duration %g: must be between 64 steps (%g s) and 1e8 steps of sim.dt_s=%g s\n", duration,
                64 * dt, dt);
        return 2;
    }
    size_t n = fss_step_samples(duration, dt);
    double *rec = malloc(n * 7 * sizeof *rec);
    if (!rec) {
        fprintf(stderr, "fss step: out of memory for %zu samples\n", n);
        return 1;
    }
    fss_step_result res;
    char err[512];
    int st = fss_step_response(&m, axis, magnitude, duration, rec, n, &res, err, sizeof err);
    if (st) {
        fprintf(stderr, "fss step: %s\n", err);
        free(rec);
        return st == FSS_ERR_INVALID ? 2 : 1;
    }
    const int rot = axis >= 3;
    const char *ou = rot ? "rad" : "m", *ku = rot ? "N m/rad" : "N/m", *mu = rot ? "N m" : "N";
    if (csv) {
        cli_output o;
        if (cli_output_open(&o, csv)) {
            free(rec);
            return 1;
        }
        cli_provenance_comment(o.fp, &m);
        fprintf(o.fp, "# step along %s, magnitude %g %s at the cable-platform centre, h = %g s\n", axis_name, magnitude, mu, dt);
        fprintf(o.fp, "t_s,x_m,y_m,z_m,a_rad,b_rad,c_rad\n");
        for (size_t i = 0; i < n; i++) {
            const double *row = rec + 7 * i;
            fprintf(o.fp, "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", row[0], row[1], row[2], row[3], row[4], row[5], row[6]);
        }
        if (cli_output_commit(&o)) {
            free(rec);
            return 1;
        }
    }
    free(rec);
    double fmode = nearest_mode(&m, axis, magnitude, res.frequency_hz);
    /* a record of too few periods cannot resolve the level the response oscillates about */
    if (fabs(res.static_offset - res.static_offset_linear) > 0.05 * fabs(res.static_offset_linear))
        fprintf(stderr,
                "fss step: warning: the static offset %.4g differs by %.0f %% from K^-1 w = %.4g: the run is too short "
                "to resolve the response (it covers %.1f periods of %.4g Hz); use a longer --duration\n",
                res.static_offset, 100.0 * fabs(res.static_offset / res.static_offset_linear - 1.0),
                res.static_offset_linear, duration * res.frequency_hz, res.frequency_hz);
    if (as_json) {
        json_t *root = json_object();
        json_object_set_new(root, "axis", json_string(axis_name));
        json_object_set_new(root, "magnitude", json_real(magnitude));
        json_object_set_new(root, "magnitude_unit", json_string(mu));
        json_object_set_new(root, "duration_s", json_real(res.duration_s));
        json_object_set_new(root, "dt_s", json_real(res.dt_s));
        json_object_set_new(root, "samples", json_integer((json_int_t)res.samples));
        json_object_set_new(root, "frequency_hz", json_real(res.frequency_hz));
        json_object_set_new(root, "modal_frequency_hz", isnan(fmode) ? json_null() : json_real(fmode));
        json_object_set_new(root, "static_offset", json_real(res.static_offset));
        json_object_set_new(root, "static_offset_unit", json_string(ou));
        json_object_set_new(root, "static_offset_linear", json_real(res.static_offset_linear));
        json_object_set_new(root, "static_offset_newton", json_real(res.static_offset_newton));
        json_object_set_new(root, "stiffness", json_real(res.stiffness));
        json_object_set_new(root, "stiffness_unit", json_string(ku));
        json_object_set_new(root, "stiffness_linear", json_real(res.stiffness_linear));
        json_object_set_new(root, "mean_offset", axes_json(res.mean_offset));
        json_object_set_new(root, "max_abs_offset", axes_json(res.max_abs_offset));
        json_object_set_new(root, "cable_slack_steps", json_integer(res.slack_steps));
        json_object_set_new(root, "cable_slack_max", json_integer(res.slack_max));
        json_object_set_new(root, "cable_convention",
                            json_string(m.def.cable.convention == FSS_CABLE_PRETENSIONED ? "pretensioned" : "perturbation"));
        json_object_set_new(root, "provenance", cli_provenance(&m));
        cli_print_json(root);
        json_decref(root);
    } else {
        printf("step %s %g %s (%s, %g s, h = %g s): frequency %.5f Hz (nearest mode %.5f Hz), static offset %.6g %s "
               "(K^-1 w %.6g, equilibrium %.6g), stiffness %.5g %s, slack steps %ld\n",
               axis_name, magnitude, mu, m.def.cable.convention == FSS_CABLE_PRETENSIONED ? "pretensioned" : "perturbation",
               duration, dt, res.frequency_hz, fmode, res.static_offset, ou, res.static_offset_linear,
               res.static_offset_newton, res.stiffness, ku, res.slack_steps);
    }
    return 0;
}
