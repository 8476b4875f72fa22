/* The robust controller (control.kind = robust, docs/lqg.md "The robust controller"): lqg's runtime with its own
 * weights. Checks that would catch a wrong plumbing or a wrong equation:
 * - robust with every control.robust field at lqg's value is lqg, bit for bit (the kinds differ only by weights);
 * - integral action removes the steady offset a wrong design model leaves (design cables 20 % stiffer than the
 *   truth's, the mean wind): the mean terminal error over the last 200 s falls to a small fraction of lqg's;
 * - the initial alignment finds an accelerometer bias it was not told (1 mg on x) to within 5 %, ends before its
 *   longest time, and says so in the summary (lqg: none, NAN);
 * - the loop analyses see the steady-state controller: fss stability of robust with and without the alignment
 *   gives the same growth rate (an aligning, time-varying filter is not the analysed loop);
 * - the integrators are controller state: the state size grows by 3 integrals + the 6 of the held pose. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "fss/design.h"
#include "fss/fss.h"
#include "fss/linear.h"
#include "fss/lqg.h"
#include "fss/margins.h"
#include "control/lqg_internal.h"
#include <gsl/gsl_eigen.h>
#include "fss/sim.h"
#include "fss/modelfile.h"
#include "test.h"

typedef struct {
    double t0, sum[3];
    long n;
} mean_acc;

static void on_step(const fss_sim_record *r, void *user)
{
    mean_acc *a = user;
    if (r->t_s < a->t0) return;
    for (int k = 0; k < 3; k++) a->sum[k] += r->terminal_error_m[k];
    a->n++;
}

/* one run of truth t with the controller designed on d; the mean terminal error from t0 */
static void run(const fss_model *t, const fss_model *d, double t0, fss_sim_summary *sum, double mean[3])
{
    char err[512];
    fss_controller c;
    int st = fss_model_controller(d, &c, err, sizeof err);
    CHECK_MSG(st == FSS_OK, "%s", err);
    mean_acc a = {t0, {0, 0, 0}, 0};
    st = fss_sim_run(t, &c, sum, on_step, &a, err, sizeof err);
    CHECK_MSG(st == FSS_OK, "%s", err);
    for (int k = 0; k < 3; k++) mean[k] = a.n ? a.sum[k] / (double)a.n : NAN;
    fss_controller_free(&c);
}

static void test_robust_is_lqg_with_its_weights(void)
{
    fss_model_def a = fss_default_model_def(FSS_PRESET_PHYSICAL), b = a;
    a.control.kind = FSS_CONTROL_LQG;
    b.control.kind = FSS_CONTROL_ROBUST;
    b.control.robust = b.control.lqg;
    a.sim.duration_s = b.sim.duration_s = 60;
    fss_model *ma = test_model(&a), *mb = test_model(&b);
    fss_sim_summary sa, sb;
    double m1[3], m2[3];
    run(ma, ma, 0, &sa, m1);
    run(mb, mb, 0, &sb, m2);
    CHECK(sa.terminal_error_rms_m == sb.terminal_error_rms_m);
    CHECK(sa.pointing_error_rms_arcmin == sb.pointing_error_rms_arcmin);
    CHECK(memcmp(m1, m2, sizeof m1) == 0);
    /* and the defaults differ where docs/lqg.md says */
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    CHECK(d.control.robust.integral_time_s > 0 && d.control.lqg.integral_time_s == 0);
    CHECK(d.control.robust.design_delay_s > d.control.delay_s);
    free(ma), free(mb);
}

static void test_integral_removes_the_offset(void)
{
    fss_model_def t = fss_default_model_def(FSS_PRESET_PHYSICAL);
    t.sim.duration_s = 400;
    t.wind.kappa = 1e-9; /* the mean wind alone: a steady load */
    t.sensors.pose_noise_m = 0;
    fss_model_def dl = t, di = t;
    dl.control.kind = di.control.kind = FSS_CONTROL_LQG;
    dl.cable.modulus_pa = di.cable.modulus_pa = 1.2 * t.cable.modulus_pa; /* a wrong design model */
    di.control.lqg.integral_time_s = 10;
    t.control.kind = FSS_CONTROL_LQG;
    fss_model *mt = test_model(&t), *ml = test_model(&dl), *mi = test_model(&di);
    fss_sim_summary s;
    double el[3], ei[3];
    run(mt, ml, 200, &s, el);
    CHECK(!s.diverged);
    run(mt, mi, 200, &s, ei);
    CHECK(!s.diverged);
    double nl = sqrt(el[0] * el[0] + el[1] * el[1] + el[2] * el[2]), ni = sqrt(ei[0] * ei[0] + ei[1] * ei[1] + ei[2] * ei[2]);
    printf("mean terminal error over 200-400 s: lqg %.3g mm, with integral action %.3g mm\n", nl * 1e3, ni * 1e3);
    CHECK_MSG(nl > 1e-5, "the wrong design model should leave an offset: %g m", nl);
    CHECK_MSG(ni < 0.1 * nl, "integral action: %g m against %g m", ni, nl);
    free(mt), free(ml), free(mi);
}

static void test_alignment(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    d.sim.duration_s = 80;
    d.control.kind = FSS_CONTROL_ROBUST;
    d.sensors.accel_bias_mps2[0] = 0.0098; /* 1 mg, not told to the design */
    fss_model *m = test_model(&d);
    fss_sim_summary s;
    double mean[3];
    run(m, m, 0, &s, mean);
    printf("alignment: %.2f s, accelerometer bias found %.4g %.4g %.4g m/s^2\n", s.alignment_s, s.alignment_accel_bias_mps2[0],
           s.alignment_accel_bias_mps2[1], s.alignment_accel_bias_mps2[2]);
    CHECK(isfinite(s.alignment_s) && s.alignment_s > 0 && s.alignment_s < d.control.robust.alignment_max_s);
    NEAR_REL(s.alignment_accel_bias_mps2[0], 0.0098, 0.05);
    CHECK(fabs(s.alignment_accel_bias_mps2[1] - d.sensors.accel_bias_mps2[1]) < 5e-4);
    free(m);
    d.control.kind = FSS_CONTROL_LQG;
    m = test_model(&d);
    run(m, m, 0, &s, mean);
    CHECK(isnan(s.alignment_s) && isnan(s.alignment_accel_bias_mps2[0]));
    free(m);
}

static void test_analysis_sees_the_steady_loop(void)
{
    fss_model_def a = fss_default_model_def(FSS_PRESET_PHYSICAL), b;
    a.control.kind = FSS_CONTROL_ROBUST;
    b = a;
    b.control.robust.alignment_max_s = 0;
    fss_model *ma = test_model(&a), *mb = test_model(&b);
    char err[512];
    fss_controller ca, cb;
    CHECK(fss_model_controller(ma, &ca, err, sizeof err) == FSS_OK);
    CHECK(fss_model_controller(mb, &cb, err, sizeof err) == FSS_OK);
    fss_stability sa, sb;
    int st = fss_loop_stability(ma, &ca, &sa, err, sizeof err);
    CHECK_MSG(st == FSS_OK, "%s", err);
    st = fss_loop_stability(mb, &cb, &sb, err, sizeof err);
    CHECK_MSG(st == FSS_OK, "%s", err);
    printf("robust loop: growth %.6g 1/s (aligning at start), %.6g 1/s (no alignment)\n", sa.max_growth_rate_per_s,
           sb.max_growth_rate_per_s);
    CHECK(sa.max_growth_rate_per_s < 0);
    NEAR(sa.max_growth_rate_per_s, sb.max_growth_rate_per_s, 1e-9);
    /* the state: lqg's with the design's longer delay, plus 3 integrals and the held pose */
    fss_model_def c = b;
    c.control.robust.integral_time_s = 0;
    fss_model *mc = test_model(&c);
    fss_controller cc;
    CHECK(fss_model_controller(mc, &cc, err, sizeof err) == FSS_OK);
    CHECK(cb.state_size(cb.ctx) == cc.state_size(cc.ctx) + 9);
    fss_stability_free(&sa);
    fss_stability_free(&sb);
    fss_controller_free(&ca), fss_controller_free(&cb), fss_controller_free(&cc);
    free(ma), free(mb), free(mc);
}

/* the least damping ratio of the LQR's closed-loop poles (eig of PhiCl = Phi - Gam K, the design model under state
 * feedback, period T) between f0 and f1 Hz */
static double regulator_damping(const fss_model *m, double f0, double f1)
{
    char err[512];
    fss_lqg *c;
    CHECK_MSG(fss_lqg_create(m, &c, err, sizeof err) == FSS_OK, "%s", err);
    int n = c->nz;
    gsl_matrix *A = gsl_matrix_alloc(n, n);
    gsl_vector_complex *ev = gsl_vector_complex_alloc(n);
    gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc(n);
    for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) gsl_matrix_set(A, i, j, c->PhiCl[i * n + j]);
    gsl_eigen_nonsymm(A, ev, w);
    double z = INFINITY;
    for (int i = 0; i < n; i++) {
        gsl_complex e = gsl_vector_complex_get(ev, i);
        double r = log(hypot(GSL_REAL(e), GSL_IMAG(e))), th = fabs(atan2(GSL_IMAG(e), GSL_REAL(e)));
        double f = th / (2 * M_PI * c->T), zeta = -r / hypot(r, th);
        if (f >= f0 && f <= f1 && zeta < z) z = zeta;
    }
    gsl_eigen_nonsymm_free(w);
    gsl_vector_complex_free(ev);
    gsl_matrix_free(A);
    fss_lqg_free(c);
    return z;
}

/* A weight's effect on the LQR and the loop: the least damping ratio of the regulator's poles in f0..f1 Hz with the
 * weight (model ma) is at least `ratio` times that without (mb), and the input disk margin reaches alpha 2/3 (gain
 * 0.5..2 with +-36.9 deg) with it, the delay margin staying above 50 ms, and is smaller without. Frees both;
 * returns the alpha without. */
static double check_weight(fss_model *ma, fss_model *mb, const char *what, double f0, double f1, double ratio)
{
    char err[512];
    double za = regulator_damping(ma, f0, f1), zb = regulator_damping(mb, f0, f1);
    printf("least damping ratio of the LQR's closed-loop poles in %g-%g Hz (%s): %.4g with the weight, %.4g without\n", f0,
           f1, what, za, zb);
    CHECK(za > ratio * zb);
    fss_margins ga, gb;
    CHECK_MSG(fss_model_margins(ma, &ga, err, sizeof err) == FSS_OK, "%s", err);
    CHECK_MSG(fss_model_margins(mb, &gb, err, sizeof err) == FSS_OK, "%s", err);
    printf("input disk margin alpha %.4g at %.3g Hz (without: %.4g at %.3g Hz); input delay margin %.4g ms\n",
           ga.input.alpha, ga.input.frequency_hz, gb.input.alpha, gb.input.frequency_hz, 1e3 * ga.input_delay_margin_s);
    CHECK(ga.input.alpha >= 2.0 / 3.0);
    CHECK(gb.input.alpha < ga.input.alpha);
    CHECK(ga.input_delay_margin_s >= 0.05);
    free(ma), free(mb);
    return gb.input.alpha;
}

/* The cabin's velocity in the LQR's cost (platform_velocity_mps): the loop damps the cabin's own x and y modes
 * (0.94 Hz, damping ratio 0.0054 open loop, fss modes) more than without it, and the input disk margin is no
 * longer set by them: alpha rises to at least 2/3 (gain 0.5..2 with +-36.9 deg). A weight on the wrong states
 * (or none) leaves both as they were. */
static void test_velocity_weight_damps_the_cabin(void)
{
    fss_model_def a = fss_default_model_def(FSS_PRESET_PHYSICAL), b;
    a.control.kind = FSS_CONTROL_ROBUST;
    a.control.robust.alignment_max_s = 0;
    b = a;
    b.control.robust.platform_velocity_mps = 0;
    check_weight(test_model(&a), test_model(&b), "the x and y modes, velocity weight", 0.9, 1.0, 1.5);
}

/* examples/robust-right-model.json over the preset */
static fss_model_def right_model(fss_preset preset)
{
    char path[1024], err[512];
    const char *src = getenv("FSS_SOURCE_DIR");
    snprintf(path, sizeof path, "%s/examples/robust-right-model.json", src ? src : ".");
    fss_model_def d = fss_default_model_def(preset);
    CHECK_MSG(fss_model_def_load_file(&d, path, err, sizeof err) == FSS_OK, "%s", err);
    return d;
}

/* The platform's angular velocity in the LQR's cost (platform_angular_velocity_radps), on the weights of
 * examples/robust-right-model.json (robust for a design model that is right: no integral, a model trusted): the
 * LQR's poles at the cabin's rocking modes (0.36-0.45 Hz, fss modes) are damped more with the weight than without,
 * and the input disk margin reaches alpha 2/3 with it (the delay margin staying above 50 ms) and not without. */
static void test_angular_velocity_weight_damps_the_rocking(void)
{
    fss_model_def a = right_model(FSS_PRESET_PHYSICAL), b;
    a.control.robust.alignment_max_s = 0;
    CHECK(a.control.kind == FSS_CONTROL_ROBUST && a.control.robust.platform_angular_velocity_radps > 0);
    b = a;
    b.control.robust.platform_angular_velocity_radps = 0;
    /* without it the disk margin is below 2/3 (at the rocking modes) */
    CHECK(check_weight(test_model(&a), test_model(&b), "the rocking modes, angular velocity weight", 0.3, 0.45, 1.3) < 2.0 / 3.0);
}

/* A design that trusts its model (examples/robust-right-model.json) on fast, designed on fast itself: with the lumped
 * chains condensed whole (design_cable_modes 0: no cable modes) its sampled loop is unstable, with the file's 12
 * modes kept it is stable (docs/lqg.md, "Design model"). The cable modes are what its model lacked. */
static void test_cable_modes_stabilise_a_trusting_design_on_fast(void)
{
    char err[512];
    fss_model_def a = right_model(FSS_PRESET_FAST), b;
    CHECK(a.cable.model == FSS_CABLE_LUMPED && a.control.robust.design_cable_modes == 12);
    a.control.robust.alignment_max_s = 0;
    b = a;
    b.control.robust.design_cable_modes = 0;
    double g[2];
    for (int k = 0; k < 2; k++) {
        fss_model *m = test_model(k ? &b : &a);
        fss_stability st;
        CHECK_MSG(fss_closed_loop_stability(m, &st, err, sizeof err) == FSS_OK, "%s", err);
        g[k] = st.max_growth_rate_per_s;
        fss_stability_free(&st);
        free(m);
    }
    printf("trusting weights on fast designed on fast: growth rate %.3g 1/s with 12 cable modes, %.3g 1/s without\n",
           g[0], g[1]);
    CHECK(g[0] < 0 && g[1] > 0);
}

/* examples/robust-right-model.json sets what fss_robust_right_model_weights sets (the report's study uses the
 * function): the file over the physical preset equals robust's defaults with the function applied, field by field */
static void test_right_model_file_is_the_library_set(void)
{
    fss_model_def a = right_model(FSS_PRESET_PHYSICAL), b = fss_default_model_def(FSS_PRESET_PHYSICAL);
    fss_robust_right_model_weights(&b.control.robust);
    b.control.kind = FSS_CONTROL_ROBUST;
    CHECK(!memcmp(&a.control.robust, &b.control.robust, sizeof a.control.robust));
    CHECK(a.control.kind == b.control.kind);
    b.control.robust.design_cable_modes = 0; /* (the comparison can fail) */
    CHECK(memcmp(&a.control.robust, &b.control.robust, sizeof a.control.robust) != 0);
}

int main(void)
{
    test_robust_is_lqg_with_its_weights();
    test_integral_removes_the_offset();
    test_alignment();
    test_analysis_sees_the_steady_loop();
    test_velocity_weight_damps_the_cabin();
    test_angular_velocity_weight_damps_the_rocking();
    test_cable_modes_stabilise_a_trusting_design_on_fast();
    test_right_model_file_is_the_library_set();
    printf("%d passed, %d failed\n", test_passed_, test_failed_);
    return test_failed_ ? 1 : 0;
}
