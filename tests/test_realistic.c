/* Realistic operation (issue 10): specific-force accelerometer, gyro, computation delay and SAS
 * servo lag, aerodynamic damping from the relative wind (in a steady wind: linear; in still air:
 * quadratic), structural (modal) damping. Each test
 * compares the simulation with an independent closed form or linear analysis. */
#include <gsl/gsl_eigen.h>
#include <stdlib.h>
#include <string.h>

#include "fss/cable_analysis.h"
#include "fss/fss.h"
#include "fss/sim.h"
#include "test.h"

#define CM66(a) ((const double(*)[6])(a))

/* ---- a probe controller: keeps the last accelerometer and gyro readings, commands probe_a ---- */
typedef struct {
    double f[3], g[3];
    long samples;
    double a_cmd[3];
} probe_ctx;

static void probe_init(void *ctx, const fss_model *m)
{
    (void)m;
    probe_ctx *c = ctx;
    double a[3];
    memcpy(a, c->a_cmd, sizeof a);
    memset(c, 0, sizeof *c);
    memcpy(c->a_cmd, a, sizeof a);
}

static void probe_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd)
{
    (void)m;
    probe_ctx *c = ctx;
    if (meas->accel_new) {
        memcpy(c->f, meas->accel_mps2, sizeof c->f);
        memcpy(c->g, meas->gyro_radps, sizeof c->g);
        c->samples++;
    }
    memset(cmd, 0, sizeof *cmd);
    memcpy(cmd->a_mps2, c->a_cmd, sizeof c->a_cmd);
}

/* ---- specific force: a static tilt gives g sin(tilt) ---- */
static void test_static_tilt(void)
{
    double tilt = 0.05;
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    d.wind.area_m2 = 0;
    d.sim.duration_s = 2;
    d.control.kind = FSS_CONTROL_USER;
    d.sensors.accel_specific_force = 1;
    d.cable.nominal_rotation_rad[1] = tilt; /* the platform rests tilted about Y (perturbation: an equilibrium) */
    fss_model *m = test_model(&d);
    probe_ctx pc = {0};
    fss_controller c = {.name = "probe", .init = probe_init, .update = probe_update, .ctx = &pc};
    fss_sim *s = test_sim_start(m, &c);
    while (fss_sim_step(s)) {}
    double g = -d.gravity_mps2[2];
    CHECK(pc.samples > 100);
    /* R_y(tilt)^T (0, 0, g) = (-g sin, 0, g cos) */
    NEAR(pc.f[0], -g * sin(tilt), 1e-9);
    NEAR(pc.f[1], 0.0, 1e-9);
    NEAR(pc.f[2], g * cos(tilt), 1e-9);
    NEAR(pc.g[1], 0.0, 1e-12);
    fss_sim_free(s);
    free(m);
}

/* ---- specific force: a constant platform acceleration gives it back ----
 * negligible cable stiffness, a constant force through the composite's mass centre: pure
 * translation at a = F / m (perturbation convention: gravity outside the dynamics). */
static void test_constant_acceleration(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    d.sim.duration_s = 2;
    d.control.kind = FSS_CONTROL_USER;
    d.sensors.accel_specific_force = 1;
    d.cable.modulus_pa = 1e-6;
    d.cable.damping_nspm = 0;
    fss_model *m0 = test_model(&d);
    fss_rigid_body b = fss_cabin_rigid_body(m0);
    memcpy(d.wind.application_point_m, b.com_m, sizeof b.com_m);
    fss_model *m = test_model(&d);
    probe_ctx pc = {0};
    fss_controller c = {.name = "probe", .init = probe_init, .update = probe_update, .ctx = &pc};
    fss_sim *s = test_sim_start(m, &c);
    double F = 2.0e4, t[2] = {0, 10}, v[2] = {F, F};
    char err[256];
    CHECK(fss_sim_set_wind_series(s, 2, t, v, 0, err, sizeof err) == FSS_OK);
    while (fss_sim_step(s)) {}
    double a = F / b.mass_kg, g = -d.gravity_mps2[2];
    NEAR_REL(pc.f[0], a, 1e-6);
    NEAR(pc.f[1], 0.0, 1e-6 * a);
    NEAR(pc.f[2], g, 1e-6 * a);
    fss_sim_free(s);
    free(m);
    free(m0);
}

/* ---- computation delay and servo lag: the SAS velocity under a constant command ----
 * executed a_n = a (1 - (1 - alpha)^(n - nd + 1)) for n >= nd, alpha = 1 - exp(-2 pi fc h). */
static void test_delay_and_servo(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    d.wind.area_m2 = 0;
    d.sim.duration_s = 0.5;
    d.control.kind = FSS_CONTROL_USER;
    d.control.delay_s = 0.03;
    d.sas.servo_bandwidth_hz = 5;
    fss_model *m = test_model(&d);
    probe_ctx pc = {.a_cmd = {0.01, 0, 0}};
    fss_controller c = {.name = "probe", .init = probe_init, .update = probe_update, .ctx = &pc};
    fss_sim *s = test_sim_start(m, &c);
    long n = 0;
    while (fss_sim_step(s)) n++;
    double h = d.sim.dt_s, al = 1 - exp(-2 * M_PI * 5 * h), v = 0;
    int nd = 3;
    for (long k = nd; k < n; k++) v += h * 0.01 * (1 - pow(1 - al, (double)(k - nd + 1)));
    double tP[3], rho[3], vP[3], wP[3];
    fss_sim_sas(s, tP, rho, vP, wP);
    NEAR_REL(vP[0], v, 1e-9);
    CHECK(v < 0.01 * (n - nd) * h * 0.95); /* the lag is visible */
    fss_sim_free(s);
    free(m);
}

/* ---- free decay: damping ratio of a mode measured from the simulation ---- */
/* M and K of the whole cabin on its cables at the nominal pose (the matrices fss_cable_modes uses). */
static void mass_stiffness(const fss_model *m, fss_modes *md)
{
    fss_rigid_body b = fss_cabin_rigid_body(m);
    fss_platform_state p = fss_platform_nominal(m);
    double R[3][3];
    fss_platform_rotation(m, p.phi_rad, R);
    fss_platform_mass_matrix(m, &b, (const double(*)[3])R, md->M);
    fss_cable_stiffness(m, &b, p.t_m, (const double(*)[3])R, md->K);
}

/* Undamped modes of (K, M) (symmetrised), unit modal mass: shapes[k][i]. */
static void undamped_modes(const fss_modes *md, double w_radps[6], double shapes[6][6])
{
    gsl_matrix *K = gsl_matrix_alloc(6, 6), *M = gsl_matrix_alloc(6, 6), *V = gsl_matrix_alloc(6, 6);
    gsl_vector *w2 = gsl_vector_alloc(6);
    gsl_eigen_gensymmv_workspace *ws = gsl_eigen_gensymmv_alloc(6);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            gsl_matrix_set(K, i, j, 0.5 * (md->K[i][j] + md->K[j][i]));
            gsl_matrix_set(M, i, j, 0.5 * (md->M[i][j] + md->M[j][i]));
        }
    gsl_eigen_gensymmv(K, M, w2, V, ws);
    gsl_eigen_gensymmv_sort(w2, V, GSL_EIGEN_SORT_VAL_ASC);
    for (int k = 0; k < 6; k++) {
        double mk = 0;
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) mk += gsl_matrix_get(V, i, k) * md->M[i][j] * gsl_matrix_get(V, j, k);
        w_radps[k] = sqrt(gsl_vector_get(w2, k));
        for (int i = 0; i < 6; i++) shapes[k][i] = gsl_matrix_get(V, i, k) / sqrt(mk);
    }
    gsl_eigen_gensymmv_free(ws);
    gsl_vector_free(w2);
    gsl_matrix_free(V);
    gsl_matrix_free(M);
    gsl_matrix_free(K);
}

/* Run m under a constant wind series (force or speed) and measure the damping ratio of mode k from
 * its modal coordinate q = phi^T M x: least-squares slope of log half-cycle amplitudes vs time. */
static double measured_ratio(const fss_model *m, int is_speed, double value, int k, const double shape[6],
                             double w_radps, const double M[6][6])
{
    fss_sim *s = test_sim_start(m, NULL);
    double t[2] = {0, 1e4}, v[2] = {value, value};
    char err[256];
    CHECK(fss_sim_set_wind_series(s, 2, t, v, is_speed, err, sizeof err) == FSS_OK);
    double Ms[6] = {0};
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) Ms[i] += M[i][j] * shape[j];
    double qm2 = 0, qm1 = 0, last_ext = NAN, sx = 0, sy = 0, sxx = 0, sxy = 0;
    long n = 0, next = 0;
    int npts = 0;
    (void)k;
    while (fss_sim_step(s)) {
        const fss_sim_record *r = fss_sim_last(s);
        double x[6];
        for (int i = 0; i < 3; i++) {
            x[i] = r->platform_offset_m[i];
            x[3 + i] = r->platform_phi_rad[i];
        }
        double q = 0;
        for (int i = 0; i < 6; i++) q += Ms[i] * x[i];
        if (n >= 2 && (qm1 - qm2) * (q - qm1) < 0) { /* an extremum at step n - 1 */
            if (isfinite(last_ext) && next++ > 0) {
                double A = fabs(qm1 - last_ext), tt = r->t_s;
                double y = log(A);
                sx += tt, sy += y, sxx += tt * tt, sxy += tt * y;
                npts++;
            }
            last_ext = qm1;
        }
        qm2 = qm1;
        qm1 = q;
        n++;
    }
    fss_sim_free(s);
    double slope = (npts * sxy - sx * sy) / (npts * sxx - sx * sx);
    CHECK(npts > 20);
    return -slope / w_radps;
}

static void decay_def(fss_model_def *d)
{
    /* physical: pretensioned cables, well-separated modes (the paper preset's x, y and twist modes
     * lie within 0.01 Hz of each other); damping only from the effect under test */
    *d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    d->cable.damping_nspm = 0;
    d->cable.structural_damping_ratio = 0;
    d->wind.relative_velocity = 0;
    d->sim.duration_s = 60;
    d->sim.divergence_bound_m = 10;
}

/* structural damping: the heave mode (force along Z) and the x sway (force along X) decay at the
 * given ratio (the lowest, tilt, mode shares its x excitation with the sway and its measured
 * decrement is biased by the sway's residue in the projection: not used) */
static void test_structural_decay(void)
{
    for (int axis = 2; axis >= 0; axis -= 2) {
        fss_model_def d;
        decay_def(&d);
        d.cable.structural_damping_ratio = 0.01;
        memset(d.wind.direction, 0, sizeof d.wind.direction);
        d.wind.direction[axis] = 1;
        fss_model *m = test_model(&d);
        fss_modes md;
        mass_stiffness(m, &md);
        double w[6], sh[6][6];
        undamped_modes(&md, w, sh);
        int k = axis == 2 ? 2 : 3;
        double z = measured_ratio(m, 0, 2e4, k, sh[k], w[k], CM66(md.M));
        printf("structural damping: mode %d (%.3f Hz) measured %.5f, set 0.01\n", k + 1, w[k] / (2 * M_PI), z);
        NEAR(z, 0.01, 0.0003);
        free(m);
    }
}

/* aerodynamic damping: Eq. (5) with the relative wind linearised about a steady wind V gives
 * C = rho A V d d^T at the application point; the modal ratio by eigenanalysis of (M, K, C) */
static void test_aerodynamic_decay(void)
{
    double V = 8.0;
    fss_model_def d;
    decay_def(&d);
    d.wind.relative_velocity = 1;
    fss_model *m = test_model(&d);
    fss_modes md, pred;
    char err[256];
    mass_stiffness(m, &md);
    double C[6][6] = {{0}}, w[6], sh[6][6];
    C[0][0] = d.wind.air_density_kgpm3 * d.wind.area_m2 * V; /* wind along X at O_C */
    CHECK(fss_modes_from_matrices(CM66(md.M), CM66(md.K), CM66(C), &pred, err, sizeof err) == FSS_OK);
    undamped_modes(&md, w, sh);
    int k = 3; /* the x sway: its damping ratio is the largest */
    double z = measured_ratio(m, 1, V, k, sh[k], w[k], CM66(md.M));
    printf("aerodynamic damping at V = %g m/s: mode %d (%.3f Hz) measured %.5f, predicted %.5f\n", V, k + 1,
           w[k] / (2 * M_PI), z, pred.damping_ratio[k]);
    CHECK(pred.damping_ratio[k] > 1e-3);
    NEAR_REL(z, pred.damping_ratio[k], 0.05);
    /* without the relative velocity the same run is undamped */
    d.wind.relative_velocity = 0;
    fss_model *m0 = test_model(&d);
    double z0 = measured_ratio(m0, 1, V, k, sh[k], w[k], CM66(md.M));
    NEAR(z0, 0.0, 1e-4);
    free(m0);
    free(m);
}

/* aerodynamic damping in still air: F = -1/2 rho A |u| u is quadratic, so a free oscillation decays
 * as dA/dt = -(4 / (3 pi)) c w A^2 (eta'' + w^2 eta = -c |eta'| eta', c = 1/2 rho A |phi_z|^3 for
 * the unit-modal-mass coordinate eta, x = phi eta; the loss per cycle of c |eta'|^3): 1/A grows
 * linearly at (4 / (3 pi)) c w, i.e. an equivalent damping ratio zeta(A) = (4 / (3 pi)) c A. The heave mode (pure z, uncoupled), wind along Z at O_C, set swinging
 * by a 0.5 s gust of 20 m/s, then still air. Without the relative velocity it does not decay. */
static double still_air_slope(const fss_model *m, const double shape[6], double w, const double M[6][6], double *amp)
{
    fss_sim *s = test_sim_start(m, NULL);
    double t[4] = {0, 0.5, 0.51, 1e4}, v[4] = {20, 20, 0, 0};
    char err[256];
    CHECK(fss_sim_set_wind_series(s, 4, t, v, 1, err, sizeof err) == FSS_OK);
    double Ms[6] = {0};
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) Ms[i] += M[i][j] * shape[j];
    double qm2 = 0, qm1 = 0, last = NAN, sx = 0, sy = 0, sxx = 0, sxy = 0;
    long n = 0;
    int npts = 0;
    *amp = 0;
    while (fss_sim_step(s)) {
        const fss_sim_record *r = fss_sim_last(s);
        double q = 0;
        for (int i = 0; i < 3; i++) q += Ms[i] * r->platform_offset_m[i] + Ms[3 + i] * r->platform_phi_rad[i];
        if (n >= 2 && (qm1 - qm2) * (q - qm1) < 0) { /* an extremum at step n - 1 */
            if (isfinite(last) && r->t_s > 5) { /* half-cycle amplitude H = 2 A */
                double A = 0.5 * fabs(qm1 - last), y = 1.0 / A, tt = r->t_s - 0.25 * 2 * M_PI / w;
                sx += tt, sy += y, sxx += tt * tt, sxy += tt * y;
                npts++;
                if (*amp == 0) *amp = A;
            }
            last = qm1;
        }
        qm2 = qm1;
        qm1 = q;
        n++;
    }
    fss_sim_free(s);
    CHECK(npts > 20);
    return (npts * sxy - sx * sy) / (npts * sxx - sx * sx); /* d(1/A)/dt */
}

static void test_still_air_decay(void)
{
    fss_model_def d;
    decay_def(&d);
    d.wind.relative_velocity = 1;
    d.sim.duration_s = getenv("FSS_SANITIZED") ? 40 : 120;
    memset(d.wind.direction, 0, sizeof d.wind.direction);
    d.wind.direction[2] = 1;
    memset(d.wind.application_point_m, 0, sizeof d.wind.application_point_m);
    fss_model *m = test_model(&d);
    fss_modes md;
    mass_stiffness(m, &md);
    double w[6], sh[6][6], amp;
    undamped_modes(&md, w, sh);
    int k = 2; /* heave */
    CHECK(fabs(sh[k][2]) * sqrt(md.M[2][2]) > 0.999); /* pure z */
    double c = 0.5 * d.wind.air_density_kgpm3 * d.wind.area_m2 * pow(fabs(sh[k][2]), 3);
    double pred = 4.0 / (3.0 * M_PI) * c * w[k], slope = still_air_slope(m, sh[k], w[k], CM66(md.M), &amp);
    printf("still-air aerodynamic damping: heave %.3f Hz, modal amplitude %.4g, d(1/A)/dt measured %.5g, predicted %.5g "
           "(zeta(A) = %.2e)\n", w[k] / (2 * M_PI), amp, slope, pred, 4.0 / (3.0 * M_PI) * c * amp);
    NEAR_REL(slope, pred, 0.01);
    d.wind.relative_velocity = 0; /* the force then ignores the motion: no decay in still air */
    fss_model *m0 = test_model(&d);
    double slope0 = still_air_slope(m0, sh[k], w[k], CM66(md.M), &amp);
    printf("  without the relative velocity: d(1/A)/dt %.3g\n", slope0);
    CHECK(fabs(slope0) < 0.02 * pred);
    free(m0);
    free(m);
}

int main(void)
{
    test_static_tilt();
    test_constant_acceleration();
    test_delay_and_servo();
    test_structural_decay();
    test_aerodynamic_decay();
    test_still_air_decay();
    printf("%d passed, %d failed\n", test_passed_, test_failed_);
    return test_failed_ ? 1 : 0;
}
