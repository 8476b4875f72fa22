/* Controller design: the discrete Riccati solver (SLICOT SB02OD) against closed forms and an
 * independent fixed-point iteration; the lqg controller: its sampled design loop and its sampled
 * nonlinear loop are stable, its estimator's error stays bounded with noise, bias and latency. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "design/riccati.h"
#include "fss/lqg.h"
#include "fss/fss.h"
#include "fss/linear.h"
#include "fss/sim.h"
#include "sim/sim_hooks.h"
#include "test.h"

static fss_model *make(int preset, double duration_s)
{
    fss_model_def d = fss_default_model_def((fss_preset)preset);
    d.control.kind = FSS_CONTROL_LQG;
    d.sim.duration_s = duration_s;
    fss_model *m = malloc(sizeof *m);
    char err[512];
    int st = fss_model_init(m, &d, err, sizeof err);
    CHECK_MSG(st == FSS_OK, "%s", err);
    return m;
}

/* The design's closed loop Phi - Gamma K (fss_lqg_design): every eigenvalue inside the unit circle,
 * and K is what puts them there: the open loop Phi = (Phi - Gamma K) + Gamma K has the SAS's twelve
 * integrators (its pose and velocity integrate the commanded acceleration: z = 1), the closed loop
 * none near z = 1. The wind-force state, which no command moves, keeps its eigenvalue
 * exp(-T / control.lqg.wind_force_tau_s) in the closed loop. */
static int near_one(const double *re, const double *im, int n, double tol)
{
    int k = 0;
    for (int i = 0; i < n; i++) k += hypot(re[i] - 1, im[i]) < tol;
    return k;
}

static void test_lqg_design_stable(void)
{
    for (int p = 0; p < 2; p++) {
        fss_model *m = make(p, 10);
        fss_lqg *c = NULL;
        char err[512];
        int st = fss_lqg_create(m, &c, err, sizeof err);
        CHECK_MSG(st == FSS_OK, "%s", err);
        if (st) continue;
        const double *K, *Phi, *Gam;
        int nz = fss_lqg_design(c, &K, &Phi, &Gam);
        double *re = malloc(sizeof(double) * (size_t)nz), *im = malloc(sizeof(double) * (size_t)nz);
        double *ol = malloc(sizeof(double) * (size_t)nz * nz);
        CHECK(fss_linear_eigenvalues(Phi, nz, re, im) == nz);
        double rmax = 0, rho = exp(-m->def.sim.dt_s / m->def.control.lqg.wind_force_tau_s), drho = INFINITY;
        for (int i = 0; i < nz; i++) rmax = fmax(rmax, hypot(re[i], im[i])), drho = fmin(drho, hypot(re[i] - rho, im[i]));
        int cl_one = near_one(re, im, nz, 1e-6);
        for (int i = 0; i < nz; i++)
            for (int j = 0; j < nz; j++) {
                double v = Phi[i * nz + j];
                for (int k = 0; k < 6; k++) v += Gam[i * 6 + k] * K[k * nz + j];
                ol[i * nz + j] = v;
            }
        CHECK(fss_linear_eigenvalues(ol, nz, re, im) == nz);
        int ol_one = near_one(re, im, nz, 1e-6);
        printf("lqg design (preset %d): %d states, closed-loop spectral radius %.9f, eigenvalues within 1e-6 of z = 1: "
               "open loop %d, closed loop %d; the wind-force state's exp(-T/tau) = %.9f found to %.1e\n", p, nz, rmax,
               ol_one, cl_one, rho, drho);
        CHECK(rmax < 1.0);
        CHECK(ol_one >= 12 && cl_one == 0);
        CHECK(drho < 1e-9);
        free(re);
        free(im);
        free(ol);
        fss_lqg_free(c);
        free(m);
    }
}

/* the sampled nonlinear loop (fss stability) is stable for both presets */
static void test_lqg_loop_stable(void)
{
    for (int p = 0; p < 2; p++) {
        fss_model *m = make(p, 10);
        fss_stability st;
        char err[512];
        int rc = fss_closed_loop_stability(m, &st, err, sizeof err);
        CHECK_MSG(rc == FSS_OK, "%s", err);
        if (rc) continue;
        printf("lqg loop (preset %d): max growth %.5f 1/s at %.3f Hz\n", p, st.max_growth_rate_per_s, st.critical_frequency_hz);
        CHECK(st.stable);
        fss_stability_free(&st);
        free(m);
    }
}

/* physical preset (pose 0.24 s late with 2 mm noise, specific-force accelerometer with bias and
 * noise, gyro, servo lag, delay), 200 s: the estimate follows the true platform state, and the
 * estimator's error and the terminal error are those docs/lqg.md documents. The documented values are
 * the mean and standard deviation over seeds 1..20 (FSS_TEST_SEEDS=20 build/test_control prints them);
 * a run of any seed must lie within 3 standard deviations of that mean (a worse estimator, a gain
 * off by a third, a latency the filter ignores all leave the band). */
enum { DOC_SEEDS = 20 };
static const double doc_est_mm[2] = {0.4425, 0.0348};   /* position error RMS after 20 s: mean, std (docs/lqg.md) */
static const double doc_rot_rad[2] = {1.16e-5, 0.24e-5}; /* rotation error RMS: mean, std */
static const double doc_term_mm[2] = {0.4572, 0.0360};  /* terminal RMS: mean, std (fss sweep --duration 200) */

static void test_lqg_estimator_bounded(void)
{
    const char *ev = getenv("FSS_TEST_SEEDS");
    int nseeds = ev ? atoi(ev) : 1;
    if (nseeds < 1 || nseeds > 1000) nseeds = 1;
    double se = 0, se2 = 0, sr = 0, sr2 = 0, st = 0, st2 = 0;
    for (int seed = 1; seed <= nseeds; seed++) {
        fss_model *m = make(FSS_PRESET_PHYSICAL, 200);
        fss_model_def d = m->def;
        d.sim.seed = (uint64_t)seed;
        char err[512];
        CHECK_MSG(fss_model_init(m, &d, err, sizeof err) == FSS_OK, "%s", err);
        fss_lqg *c = NULL;
        CHECK(fss_lqg_create(m, &c, err, sizeof err) == FSS_OK);
        fss_controller k = fss_lqg_controller(c);
        fss_sim *s = NULL;
        CHECK(fss_sim_create(m, &k, &s, err, sizeof err) == FSS_OK);
        double e2 = 0, emax = 0, r2 = 0, rmax = 0;
        long n = 0;
        while (fss_sim_step(s)) {
            const double *x = fss_lqg_estimate(c); /* after the update at the step just taken: its start */
            const fss_sim_record *r = fss_sim_last(s);
            if (r->t_s < 20) continue;
            double e = 0, rr = 0;
            for (int i = 0; i < 3; i++) {
                double dd = x[i] - r->platform_offset_m[i], q = x[3 + i] - r->platform_phi_rad[i];
                e += dd * dd;
                rr += q * q;
            }
            e2 += e, r2 += rr, n++;
            emax = fmax(emax, sqrt(e)), rmax = fmax(rmax, sqrt(rr));
        }
        fss_sim_summary sum;
        fss_sim_get_summary(s, &sum);
        double erms = sqrt(e2 / n) * 1e3, rrms = sqrt(r2 / n), trms = sum.terminal_error_rms_m * 1e3;
        printf("lqg estimator (physical, 200 s, seed %d): position error %.3f mm RMS (max %.3f), rotation %.2e rad RMS "
               "(max %.2e); terminal %.3f mm RMS\n", seed, erms, emax * 1e3, rrms, rmax, trms);
        CHECK(!sum.diverged);
        CHECK_MSG(fabs(erms - doc_est_mm[0]) <= 3 * doc_est_mm[1], "estimator error %.3f mm, documented %.3f +- %.3f",
                  erms, doc_est_mm[0], doc_est_mm[1]);
        CHECK_MSG(fabs(rrms - doc_rot_rad[0]) <= 3 * doc_rot_rad[1], "rotation error %.3g rad, documented %.3g +- %.2g",
                  rrms, doc_rot_rad[0], doc_rot_rad[1]);
        CHECK_MSG(fabs(trms - doc_term_mm[0]) <= 3 * doc_term_mm[1], "terminal %.3f mm, documented %.3f +- %.3f", trms,
                  doc_term_mm[0], doc_term_mm[1]);
        CHECK(emax < 3 * m->def.sensors.pose_noise_m); /* far better than one pose measurement */
        se += erms, se2 += erms * erms, sr += rrms, sr2 += rrms * rrms, st += trms, st2 += trms * trms;
        fss_sim_free(s);
        fss_lqg_free(c);
        free(m);
    }
    if (nseeds > 1) {
        double N = nseeds;
#define SD_(s1, s2) sqrt(fmax(0, ((s2) - (s1) * (s1) / N) / (N - 1)))
        printf("lqg estimator over seeds 1..%d (physical, 200 s): position error %.4f +- %.4f mm RMS, rotation "
               "%.3g +- %.2g rad RMS, terminal %.4f +- %.4f mm RMS\n",
               nseeds, se / N, SD_(se, se2), sr / N, SD_(sr, sr2), st / N, SD_(st, st2));
#undef SD_
    }
}

/* saturation with anti-windup: a workspace (15 mm) smaller than the mean wind's offset (~18 mm at
 * v10 = 4): the limits hold the SAS inside it, the run does not diverge, the estimator (fed the
 * command as applied) stays as good as unsaturated; without the limits the same run leaves it */
static void run_limited(double fraction, double amax, int *diverged, double *sas_max, double *erms, long *nsat)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    d.control.kind = FSS_CONTROL_LQG;
    d.sim.duration_s = getenv("FSS_SANITIZED") ? 40 : 100;
    d.sas.workspace_radius_m = 0.015;
    d.control.lqg.workspace_fraction = fraction;
    if (isfinite(amax)) d.control.lqg.accel_max_mps2 = amax; /* NAN: the default */
    fss_model *m = malloc(sizeof *m);
    char err[512];
    CHECK_MSG(fss_model_init(m, &d, err, sizeof err) == FSS_OK, "%s", err);
    fss_lqg *c = NULL;
    CHECK(fss_lqg_create(m, &c, err, sizeof err) == FSS_OK);
    fss_controller k = fss_lqg_controller(c);
    fss_sim *s = NULL;
    CHECK(fss_sim_create(m, &k, &s, err, sizeof err) == FSS_OK);
    double e2 = 0;
    long n = 0;
    while (fss_sim_step(s)) {
        const double *x = fss_lqg_estimate(c);
        const fss_sim_record *r = fss_sim_last(s);
        if (r->t_s < 20) continue;
        for (int i = 0; i < 3; i++) e2 += (x[i] - r->platform_offset_m[i]) * (x[i] - r->platform_offset_m[i]);
        n++;
    }
    fss_sim_summary sum;
    fss_sim_get_summary(s, &sum);
    *diverged = sum.diverged;
    *sas_max = sum.sas_displacement_max_m;
    *erms = n ? sqrt(e2 / n) : NAN;
    *nsat = fss_lqg_saturated_steps(c);
    fss_sim_free(s);
    fss_lqg_free(c);
    free(m);
}

static void test_lqg_saturation(void)
{
    int div;
    double sas, erms;
    long nsat;
    run_limited(0.9, NAN, &div, &sas, &erms, &nsat);
    printf("lqg saturation (workspace 15 mm): diverged %d, SAS max %.2f mm, estimator %.3f mm RMS, %ld steps saturated\n",
           div, sas * 1e3, erms * 1e3, nsat);
    CHECK(!div);
    CHECK(sas <= 0.015);
    CHECK(nsat > 100);
    CHECK(erms < 0.5 * 0.002); /* as good as unsaturated (sensors.pose_noise_m = 2 mm) */
    run_limited(100, 1e4, &div, &sas, &erms, &nsat); /* the limits out of reach */
    printf("lqg without limits (workspace 15 mm): diverged %d, SAS max %.2f mm, %ld steps saturated\n", div, sas * 1e3, nsat);
    CHECK(div || sas > 0.015);
    CHECK(nsat == 0);
}

/* the estimator models the accelerometer's and gyro's anti-alias filter: a 5 Hz filter (six times
 * slower than the physical preset's 30 Hz) leaves the run as without one (an estimator that ignored
 * it: 4x the pointing error at 10 Hz, and an unstable loop) */
static void test_lqg_antialias(void)
{
    double pt[2], tr[2];
    for (int q = 0; q < 2; q++) {
        fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
        d.control.kind = FSS_CONTROL_LQG;
        d.sim.duration_s = getenv("FSS_SANITIZED") ? 40 : 100;
        d.sensors.accel_bandwidth_hz = q ? 5.0 : 0.0;
        fss_model *m = malloc(sizeof *m);
        char err[512];
        CHECK_MSG(fss_model_init(m, &d, err, sizeof err) == FSS_OK, "%s", err);
        fss_sim *s = NULL;
        CHECK_MSG(fss_model_sim_create(m, &s, err, sizeof err) == FSS_OK, "%s", err);
        while (fss_sim_step(s)) {
        }
        fss_sim_summary sum;
        fss_sim_get_summary(s, &sum);
        pt[q] = sum.pointing_error_rms_arcmin;
        tr[q] = sum.terminal_error_rms_m;
        fss_sim_free(s);
        free(m);
    }
    printf("lqg with a 5 Hz anti-alias filter: pointing %.4f arcmin RMS (none: %.4f), terminal %.4f mm (none: %.4f)\n",
           pt[1], pt[0], tr[1] * 1e3, tr[0] * 1e3);
    NEAR_REL(pt[1], pt[0], 0.05);
    NEAR_REL(tr[1], tr[0], 0.02);
}

/* scalar x+ = x + T u, cost q x^2 + r u^2: T^2 X^2 - q T^2 X - q r = 0 */
static void test_scalar_integrator(void)
{
    double T = 0.1, q = 2.0, r = 0.5, A = 1, B = T, X, K;
    CHECK(fss_dare(1, 1, &A, &B, &q, &r, &X, &K, NULL) == 0);
    double Xc = (q * T * T + sqrt(q * q * T * T * T * T + 4 * T * T * q * r)) / (2 * T * T);
    NEAR_REL(X, Xc, 1e-10);
    NEAR_REL(K, T * Xc / (r + T * T * Xc), 1e-10);
}

/* double integrator (position, velocity) sampled at T with ZOH: compare with iterating the
 * Riccati difference equation to convergence, and check the closed loop is stable */
static void test_double_integrator(void)
{
    double T = 0.05;
    double A[4] = {1, T, 0, 1}, B[2] = {T * T / 2, T}, Q[4] = {1, 0, 0, 0.1}, R[1] = {0.01}, X[4], K[2];
    CHECK(fss_dare(2, 1, A, B, Q, R, X, K, NULL) == 0);
    double P[4] = {0, 0, 0, 0};
    for (int it = 0; it < 200000; it++) {
        /* P <- A'PA - A'PB (R + B'PB)^-1 B'PA + Q */
        double PB[2] = {P[0] * B[0] + P[1] * B[1], P[2] * B[0] + P[3] * B[1]};
        double g = R[0] + B[0] * PB[0] + B[1] * PB[1];
        double BPA[2] = {PB[0] * A[0] + PB[1] * A[2], PB[0] * A[1] + PB[1] * A[3]};
        double PA[4] = {P[0] * A[0] + P[1] * A[2], P[0] * A[1] + P[1] * A[3], P[2] * A[0] + P[3] * A[2],
                        P[2] * A[1] + P[3] * A[3]};
        double N[4];
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                N[2 * i + j] = A[i] * PA[j] + A[2 + i] * PA[2 + j] - BPA[i] * BPA[j] / g + Q[2 * i + j];
        memcpy(P, N, sizeof P);
    }
    for (int i = 0; i < 4; i++) NEAR_REL(X[i], P[i], 1e-8);
    /* closed loop A - B K: eigenvalues inside the unit circle (trace/determinant test) */
    double c[4] = {A[0] - B[0] * K[0], A[1] - B[0] * K[1], A[2] - B[1] * K[0], A[3] - B[1] * K[1]};
    double tr = c[0] + c[3], det = c[0] * c[3] - c[1] * c[2];
    CHECK(fabs(det) < 1 && fabs(tr) < 1 + det);
}

/* The public API (fss/lqg.h) as an embedding program uses it, passed to fss_sim_create, gives the run
 * of the model's own controller (fss_model_sim_run, fss/design.h) bit for bit. */
static void test_lqg_embedded_equals_builtin(void)
{
    fss_model *m = make(FSS_PRESET_PHYSICAL, 30);
    char err[512];
    fss_sim_summary a, b;
    CHECK(fss_model_sim_run(m, &a, NULL, NULL, err, sizeof err) == FSS_OK);
    fss_lqg *c = NULL;
    CHECK(fss_lqg_create(m, &c, err, sizeof err) == FSS_OK);
    fss_controller k = fss_lqg_controller(c);
    CHECK(fss_sim_run(m, &k, &b, NULL, NULL, err, sizeof err) == FSS_OK);
    printf("lqg embedded: terminal %.6f mm RMS (built-in %.6f), %ld saturated steps (built-in %ld)\n",
           b.terminal_error_rms_m * 1e3, a.terminal_error_rms_m * 1e3, fss_lqg_saturated_steps(c),
           a.command_saturated_steps);
    CHECK(a.steps == b.steps && a.steps > 0 && !a.diverged);
    CHECK(a.terminal_error_rms_m == b.terminal_error_rms_m && a.pointing_error_rms_arcmin == b.pointing_error_rms_arcmin);
    CHECK(a.sas_displacement_max_m == b.sas_displacement_max_m && a.leg_force_max_N == b.leg_force_max_N);
    CHECK(a.terminal_error_rms_m > 0);
    CHECK(fss_lqg_saturated_steps(c) == a.command_saturated_steps);
    fss_lqg_free(c);
    free(m);
}

/* A controller designed on one model (the design model) runs in a simulation of another (the truth
 * model): the law's parameters and lqg's step counts come from the design model, the sensors, the
 * actuator and the plant from the truth. (1) the dynamic law designed with gain 2.6 on a truth whose
 * control.gain is 1: the run of the design model itself, bit for bit (the simulation reads no
 * control.* of its own), not the truth's own run. (2) lqg designed with the physical preset's pose
 * latency (0.24 s) in a truth without latency: the loop carries the truth's pose history and the
 * design's filter memory; the run differs from both matched ones. (3) without a controller a
 * simulation of control.kind = lqg refuses (it never designs). */
static fss_sim_summary run_with(const fss_model *truth, const fss_model *design, fss_sim **keep)
{
    fss_controller c;
    fss_sim *s = NULL;
    char err[512];
    fss_sim_summary sum;
    memset(&sum, 0, sizeof sum);
    CHECK_MSG(fss_model_controller(design, &c, err, sizeof err) == FSS_OK, "%s", err);
    CHECK_MSG(fss_sim_create(truth, &c, &s, err, sizeof err) == FSS_OK, "%s", err);
    if (keep) { /* not run: for its layout; the simulation releases the (lqg) controller */
        *keep = s;
        fss_sim_own_controller_(s);
        return sum;
    }
    while (fss_sim_step(s)) {
    }
    fss_sim_get_summary(s, &sum);
    fss_sim_free(s);
    fss_controller_free(&c);
    return sum;
}

/* The dynamic law's nominal frame (Sect. 8.2, Eq. 18): B t_P'' = lambda (G R_C C R_B)^T a_C with the
 * platform at its nominal orientation and C R_B = R(Y, theta_B) R(X, theta_A) at the rotator's encoder
 * angles. Both angles non-zero (the order matters), a non-zero nominal rotation, both accelerometer
 * conventions: the command equals the frame built here from the closed forms of R(X), R(Y) and
 * Rodrigues' formula, and not the one of the swapped order. With specific force the law first turns
 * the reading f (in {C}) into a = G R_C f + g. */
static void mat_mul3(double A[3][3], double B[3][3], double C[3][3])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) C[i][j] = A[i][0] * B[0][j] + A[i][1] * B[1][j] + A[i][2] * B[2][j];
}

static void rodrigues(const double r[3], double R[3][3])
{
    double th = sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]), k[3] = {r[0] / th, r[1] / th, r[2] / th};
    double K[3][3] = {{0, -k[2], k[1]}, {k[2], 0, -k[0]}, {-k[1], k[0], 0}}, K2[3][3];
    mat_mul3(K, K, K2);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) R[i][j] = (i == j) + sin(th) * K[i][j] + (1 - cos(th)) * K2[i][j];
}

static void test_dynamic_law_frame(void)
{
    const double thA = 0.31, thB = -0.47, rnom[3] = {0.05, -0.08, 0.6}, lam = 2.6, lam_rot = -1.0;
    const double a_in[3] = {0.013, -0.021, 0.007}, e_in[3] = {-0.0011, 0.0017, 0.0023};
    double ca = cos(thA), sa = sin(thA), cb = cos(thB), sb = sin(thB);
    double Rx[3][3] = {{1, 0, 0}, {0, ca, -sa}, {0, sa, ca}}, Ry[3][3] = {{cb, 0, sb}, {0, 1, 0}, {-sb, 0, cb}};
    double Rn[3][3], RCB[3][3], RBC[3][3], RGB[3][3], RGBs[3][3];
    rodrigues(rnom, Rn);
    mat_mul3(Ry, Rx, RCB);
    mat_mul3(Rx, Ry, RBC); /* the swapped order */
    mat_mul3(Rn, RCB, RGB);
    mat_mul3(Rn, RBC, RGBs);
    for (int sf = 0; sf < 2; sf++) {
        fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
        d.control.kind = FSS_CONTROL_DYNAMIC;
        d.control.gain = lam;
        d.control.gain_rot = lam_rot;
        d.control.frame = FSS_FRAME_NOMINAL;
        d.sensors.accel_specific_force = sf;
        memcpy(d.cable.nominal_rotation_rad, rnom, sizeof rnom);
        fss_model *m = test_model(&d);
        fss_builtin_ctx ctx;
        fss_controller c = fss_builtin_controller(m, &ctx);
        c.init(c.ctx, m);
        fss_measurement meas;
        memset(&meas, 0, sizeof meas);
        meas.accel_new = 1;
        meas.thA_rad = thA;
        meas.thB_rad = thB;
        memcpy(meas.accel_mps2, a_in, sizeof a_in);
        memcpy(meas.accel_radps2, e_in, sizeof e_in);
        fss_sas_command cmd;
        memset(&cmd, 0, sizeof cmd);
        c.update(c.ctx, m, &meas, &cmd);
        double a[3], want_a[3], want_e[3], swap_a[3], dev = 0, dswap = 0;
        for (int i = 0; i < 3; i++) /* the global acceleration the law must see */
            a[i] = sf ? Rn[i][0] * a_in[0] + Rn[i][1] * a_in[1] + Rn[i][2] * a_in[2] + m->def.gravity_mps2[i] : a_in[i];
        for (int j = 0; j < 3; j++) {
            want_a[j] = want_e[j] = swap_a[j] = 0;
            for (int i = 0; i < 3; i++) {
                want_a[j] += lam * RGB[i][j] * a[i];
                want_e[j] += lam_rot * RGB[i][j] * e_in[i];
                swap_a[j] += lam * RGBs[i][j] * a[i];
            }
        }
        for (int j = 0; j < 3; j++) {
            dev = fmax(dev, fmax(fabs(cmd.a_mps2[j] - want_a[j]), fabs(cmd.e_radps2[j] - want_e[j])));
            dswap = fmax(dswap, fabs(want_a[j] - swap_a[j]));
        }
        printf("dynamic law, nominal frame (theta_A %.2f, theta_B %.2f, specific force %d): command off the frame "
               "R(Y) R(X) by %.2e (the swapped order would differ by %.2e)\n", thA, thB, sf, dev, dswap);
        CHECK(dev < 1e-12 * (1 + sf * 25));
        CHECK(dswap > 1e-3 * lam * (sf ? 9.8 : 0.02)); /* the order is visible at these angles */
        free(m);
    }
}

static void test_design_and_truth(void)
{
    fss_model_def dd = fss_default_model_def(FSS_PRESET_PAPER);
    dd.control.kind = FSS_CONTROL_DYNAMIC;
    dd.sim.duration_s = 60;
    fss_model_def dt = dd;
    dt.control.gain = dt.control.gain_rot = 1.0;
    fss_model *D = test_model(&dd), *T = test_model(&dt);
    fss_sim_summary x = run_with(T, D, NULL), y = run_with(D, D, NULL), z = run_with(T, T, NULL);
    CHECK(x.steps > 0 && !memcmp(&x, &y, sizeof x));
    CHECK(x.terminal_error_rms_m != z.terminal_error_rms_m);
    printf("dynamic law designed with gain 2.6, truth gain 1: terminal %.6f mm RMS (the design model's run %.6f, the "
           "truth's own %.6f)\n", x.terminal_error_rms_m * 1e3, y.terminal_error_rms_m * 1e3, z.terminal_error_rms_m * 1e3);
    free(D), free(T);

    dd = fss_default_model_def(FSS_PRESET_PHYSICAL);
    dd.control.kind = FSS_CONTROL_LQG;
    dd.sim.duration_s = 30;
    dt = dd;
    dt.sensors.pose_latency_s = 0;
    D = test_model(&dd), T = test_model(&dt);
    CHECK(D->timing.pose_latency_steps > 0 && T->timing.pose_latency_steps == 0);
    fss_sim *sa, *sb, *sc;
    run_with(T, D, &sa), run_with(T, T, &sb), run_with(D, D, &sc);
    /* loop state: plant, held command, accelerometer, built-in memory, pose history (the truth's), sensors,
     * delayed commands, the controller's memory (its filter's history: the design's latency) */
    int ha = T->timing.pose_latency_steps + 1, hc = D->timing.pose_latency_steps + 1;
    CHECK(fss_sim_loop_size_(sa) - fss_sim_loop_size_(sc) == 6 * (ha - hc)); /* same design, truth's history */
    CHECK(fss_sim_loop_size_(sa) > fss_sim_loop_size_(sb)); /* same truth, the design's longer filter memory */
    fss_sim *ss[3] = {sa, sb, sc};
    fss_sim_summary r[3];
    for (int i = 0; i < 3; i++) {
        while (fss_sim_step(ss[i])) {
        }
        fss_sim_get_summary(ss[i], &r[i]);
        fss_sim_free(ss[i]);
    }
    printf("lqg designed with 0.24 s pose latency in a truth without: terminal %.4f mm RMS (the truth's own design %.4f, "
           "the design's own truth %.4f)\n", r[0].terminal_error_rms_m * 1e3, r[1].terminal_error_rms_m * 1e3,
           r[2].terminal_error_rms_m * 1e3);
    CHECK(!r[0].diverged && r[0].steps == r[1].steps);
    CHECK(r[0].terminal_error_rms_m != r[1].terminal_error_rms_m && r[0].terminal_error_rms_m != r[2].terminal_error_rms_m);

    fss_sim *none = NULL;
    char err[512] = "";
    CHECK(fss_sim_create(D, NULL, &none, err, sizeof err) == FSS_ERR_INVALID && none == NULL);
    CHECK(strstr(err, "fss_model_controller") != NULL);
    free(D), free(T);
}

int main(void)
{
    test_scalar_integrator();
    test_double_integrator();
    test_lqg_design_stable();
    test_lqg_loop_stable();
    test_lqg_estimator_bounded();
    test_lqg_saturation();
    test_lqg_antialias();
    test_lqg_embedded_equals_builtin();
    test_design_and_truth();
    test_dynamic_law_frame();
    printf("%d passed, %d failed\n", test_passed_, test_failed_);
    return test_failed_ ? 1 : 0;
}
