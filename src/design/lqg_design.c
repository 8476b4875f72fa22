/* The lqg controller's offline design (fss_lqg_create; docs/lqg.md): the coupled plant linearised
 * (fss_linearize_condensed: a function of the plant, no simulation; lumped chains condensed), sampled with a
 * zero-order hold, extended by the servo lag, the computation delay and a wind-force state; the LQR gain from the
 * discrete Riccati equation (SLICOT SB02OD, riccati.c) with the weights control.lqg.*; the Kalman filter's model of the
 * platform, the wind force, the biases and the anti-alias filters; then the filter's periodic steady
 * state (lqg_precondition). The runtime it fills: src/control/lqg.c. */
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "control/lqg_internal.h"
#include "design/design_internal.h"
#include "design/riccati.h"
#include "fss/status.h"
#include "math/rotation.h"
#include "plant/plant.h"

/* The non-zero columns of each row of the n x n matrix F (for cov_predict). */
static void f_sparsity(int n, const double *F, int *nzn, unsigned char (*nz)[NE])
{
    for (int i = 0; i < n; i++) {
        nzn[i] = 0;
        for (int k = 0; k < n; k++)
            if (F[i * n + k] != 0) nz[i][nzn[i]++] = (unsigned char)k;
    }
}

/* ZOH sampling of x' = A x + B u (n states, p inputs) over T: expm([[A, B], [0, 0]] T). */
static int sample_zoh(int n, int p, const double *A, const double *B, double T, double *Ad, double *Bd)
{
    int N = n + p;
    gsl_matrix *M = gsl_matrix_calloc((size_t)N, (size_t)N), *E = gsl_matrix_alloc((size_t)N, (size_t)N);
    if (!M || !E) {
        gsl_matrix_free(M);
        gsl_matrix_free(E);
        return FSS_ERR_NOMEM;
    }
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) gsl_matrix_set(M, (size_t)i, (size_t)j, A[i * n + j] * T);
        for (int j = 0; j < p; j++) gsl_matrix_set(M, (size_t)i, (size_t)(n + j), B[i * p + j] * T);
    }
    int st = gsl_linalg_exponential_ss(M, E, GSL_PREC_DOUBLE) ? FSS_ERR_NOCONV : FSS_OK;
    for (int i = 0; !st && i < n; i++) {
        for (int j = 0; j < n; j++) Ad[i * n + j] = gsl_matrix_get(E, (size_t)i, (size_t)j);
        for (int j = 0; j < p; j++) Bd[i * p + j] = gsl_matrix_get(E, (size_t)i, (size_t)(n + j));
    }
    gsl_matrix_free(M);
    gsl_matrix_free(E);
    return st;
}

static int design(fss_lqg *c, const fss_linear_system *lin, const double *Ad, const double *Bd, char *err, size_t errlen)
{
    const fss_lqg_def *w = c->w;
    const int nx = c->nx;
    int nz = c->nz, nd = c->nd, ie = nx, ic = nx + NU, id = nx + NU + NU * nd, ii = id + 3;
    double *Phi = c->Phi, *Gam = c->Gam;
    double rho = exp(-c->T / w->wind_force_tau_s), a = c->alpha;
    memset(Phi, 0, sizeof(double) * (size_t)nz * nz);
    memset(Gam, 0, sizeof(double) * (size_t)nz * NU);
    /* e_n = (1 - a) e_{n-1} + a c_{n-nd}; x' = Ad x + Bd_sas e_n + Bd_force d */
    for (int i = 0; i < nx; i++) {
        for (int j = 0; j < nx; j++) Phi[i * nz + j] = Ad[i * nx + j];
        for (int k = 0; k < 3; k++) Phi[i * nz + id + k] = Bd[i * FSS_LIN_NU + k];
        for (int k = 0; k < NU; k++) {
            double b = Bd[i * FSS_LIN_NU + 6 + k];
            Phi[i * nz + ie + k] += b * (1 - a);
            if (nd > 0)
                Phi[i * nz + ic + NU * (nd - 1) + k] += b * a;
            else
                Gam[i * NU + k] += b * a;
        }
    }
    for (int k = 0; k < NU; k++) {
        Phi[(ie + k) * nz + ie + k] = 1 - a;
        if (nd > 0)
            Phi[(ie + k) * nz + ic + NU * (nd - 1) + k] = a;
        else
            Gam[(ie + k) * NU + k] = a;
        if (nd > 0) Gam[(ic + k) * NU + k] = 1; /* c_n into the first delay slot */
        for (int s = 1; s < nd; s++) Phi[(ic + NU * s + k) * nz + ic + NU * (s - 1) + k] = 1;
    }
    for (int k = 0; k < 3; k++) Phi[(id + k) * nz + id + k] = rho;
    /* integral action: i_{n+1} = i_n + T y_n, y the terminal position (rows Ct of the linear model) */
    for (int k = 0; k < 3 && c->ni; k++) { /* (the terminal's rows have no cable-mode columns: pose and SAS alone) */
        for (int j = 0; j < NX; j++) c->Ct[k][j] = lin->C[(FSS_LIN_Y_TERMINAL + k) * nx + j];
        Phi[(ii + k) * nz + ii + k] = 1;
        for (int j = 0; j < NX; j++) Phi[(ii + k) * nz + j] = c->T * c->Ct[k][j];
    }
    /* weights: terminal error and pointing (outputs 0..5 of the linear model), SAS pose, command, the platform's velocity */
    double *Qz = calloc((size_t)nz * nz, sizeof(double)), R[NU * NU] = {0};
    if (!Qz) return FSS_ERR_NOMEM;
    double wy[6];
    for (int i = 0; i < 3; i++) {
        wy[i] = 1.0 / (w->terminal_m * w->terminal_m);
        wy[3 + i] = 1.0 / (w->pointing_rad * w->pointing_rad);
    }
    for (int i = 0; i < nx; i++)
        for (int j = 0; j < nx; j++) {
            double q = 0;
            for (int k = 0; k < 6; k++) q += lin->C[k * nx + i] * wy[k] * lin->C[k * nx + j];
            Qz[i * nz + j] = q;
        }
    for (int k = 0; k < 3; k++) {
        Qz[(FSS_LIN_X_SAS_T + k) * nz + FSS_LIN_X_SAS_T + k] += 1.0 / (w->sas_m * w->sas_m);
        Qz[(FSS_LIN_X_SAS_RHO + k) * nz + FSS_LIN_X_SAS_RHO + k] += 1.0 / (w->sas_rad * w->sas_rad);
        R[k * NU + k] = 1.0 / (w->command_mps2 * w->command_mps2);
        R[(3 + k) * NU + 3 + k] = 1.0 / (w->command_radps2 * w->command_radps2);
        if (w->platform_velocity_mps > 0) /* the cabin's velocity: damping of its own modes */
            Qz[(FSS_LIN_X_V + k) * nz + FSS_LIN_X_V + k] += 1.0 / (w->platform_velocity_mps * w->platform_velocity_mps);
        if (w->platform_angular_velocity_radps > 0) /* its angular velocity: damping of its rocking modes */
            Qz[(FSS_LIN_X_W + k) * nz + FSS_LIN_X_W + k] +=
                1.0 / (w->platform_angular_velocity_radps * w->platform_angular_velocity_radps);
        if (c->ni) {
            double si = w->terminal_m * w->integral_time_s;
            Qz[(ii + k) * nz + ii + k] = 1.0 / (si * si);
        }
    }
    int info = 0;
    int st = fss_dare(nz, NU, Phi, Gam, Qz, R, NULL, c->K, &info);
    free(Qz);
    if (st) {
        if (err)
            snprintf(err, errlen, "control.kind=lqg: the discrete Riccati equation (SLICOT SB02OD) has no stabilising "
                                  "solution (info %d); check control.lqg.* weights", info);
        return st;
    }
    for (int i = 0; i < nz; i++)
        for (int j = 0; j < nz; j++) {
            double v = Phi[i * nz + j];
            for (int k = 0; k < NU; k++) v -= Gam[i * NU + k] * c->K[k * nz + j];
            c->PhiCl[i * nz + j] = v;
        }
    return FSS_OK;
}

/* The estimator's sampled model: platform rows of the plant (and the design model's cable modes), wind force,
 * biases, previous v. */
static void estimator_model(fss_lqg *c, const double *Ad, const double *Bd)
{
    const fss_model *m = c->m;
    const fss_sensor_def *sd = &m->def.sensors;
    const fss_lqg_def *w = c->w;
    double T = c->T, rho = exp(-T / w->wind_force_tau_s);
    const int ne = c->ne, nx = c->nx, nm2 = 2 * c->nm;
    memset(c->F, 0, sizeof c->F);
    memset(c->G, 0, sizeof c->G);
    memset(c->Q, 0, sizeof c->Q);
    /* the plant's rows: the platform's 12 (estimator rows 0-11, design-model rows 0-11) and the modes' (E_Q.., NX..);
     * the SAS's states (design-model 12-23) and its executed command are known inputs */
    for (int r = 0; r < 12 + nm2; r++) {
        int i = r < 12 ? r : NX + r - 12, e = r < 12 ? r : E_Q + r - 12;
        for (int j = 0; j < 12; j++) c->F[e * ne + j] = Ad[i * nx + j];
        for (int j = 0; j < nm2; j++) c->F[e * ne + E_Q + j] = Ad[i * nx + NX + j];
        for (int k = 0; k < 3; k++) c->F[e * ne + E_F + k] = Bd[i * FSS_LIN_NU + k];
        for (int j = 0; j < 12; j++) c->G[e * NKNOWN + j] = Ad[i * nx + 12 + j];
        for (int k = 0; k < 6; k++) c->G[e * NKNOWN + 12 + k] = Bd[i * FSS_LIN_NU + 6 + k];
    }
    for (int k = 0; k < 3; k++) {
        c->F[(E_F + k) * ne + E_F + k] = rho;
        c->F[(E_BA + k) * ne + E_BA + k] = 1;
        c->F[(E_BG + k) * ne + E_BG + k] = 1;
        c->F[(E_VPREV + k) * ne + E_V + k] = 1;
    }
    /* process noise: the wind force's walk, the biases' walks (floors keep them observable-but-slow),
     * and a small model error on the platform's accelerations (linearisation, cabin flexibility) */
    double qf = w->wind_force_walk_n_per_rts, qa = fmax(sd->accel_bias_walk_mps2_per_rts, 1e-7),
           qg = fmax(sd->gyro_bias_walk_radps_per_rts, 1e-9);
    const double *qv = w->model_accel_noise_mps2_per_rthz, *qw = w->model_angular_accel_noise_radps2_per_rthz;
    for (int k = 0; k < 3; k++) {
        double qfk = k == 2 ? qf * w->wind_force_walk_vertical : qf; /* (z: the vertical) */
        c->Q[(E_F + k) * ne + E_F + k] = qfk * qfk * T;
        c->Q[(E_BA + k) * ne + E_BA + k] = qa * qa * T;
        c->Q[(E_BG + k) * ne + E_BG + k] = qg * qg * T;
        c->Q[(E_V + k) * ne + E_V + k] = qv[k] * qv[k] * T;
        c->Q[(E_W + k) * ne + E_W + k] = qw[k] * qw[k] * T;
    }
    /* the kept cable modes' accelerations: the wind on the cables, which the design model's wind force (on the cabin)
     * leaves out */
    for (int j = 0; j < c->nm; j++) {
        double qm = w->cable_mode_accel_noise_mps2_per_rthz;
        c->Q[(E_Q + c->nm + j) * ne + E_Q + c->nm + j] = qm * qm * T;
    }
    /* what the instruments sense before their anti-alias filter (rows over the core states): the
     * accelerometer (average sampling) (v_n - v_{n-1}) / T + [phi x g], the gyro w */
    double hs[6][NE];
    memset(hs, 0, sizeof hs);
    double Ta = 1.0 / sd->accel_rate_hz;
    for (int i = 0; i < 3; i++) {
        hs[i][E_V + i] = 1.0 / Ta;
        hs[i][E_VPREV + i] = -1.0 / Ta;
        hs[3 + i][E_W + i] = 1;
    }
    const double *g = m->def.gravity_mps2;
    memset(c->g_add, 0, sizeof c->g_add);
    if (sd->accel_specific_force) {
        /* f = R^T (a - g) ~ a - g + phi x g: y = f + g */
        hs[0][3 + 1] += g[2], hs[0][3 + 2] -= g[1];
        hs[1][3 + 2] += g[0], hs[1][3 + 0] -= g[2];
        hs[2][3 + 0] += g[1], hs[2][3 + 1] -= g[0];
        memcpy(c->g_add, g, sizeof c->g_add);
    }
    /* the first-order anti-alias filter of sensors.accel_bandwidth_hz as the simulation discretises
     * it at the sample period (src/sim/sim.c, sense()): s_n = (1 - al) s_{n-1} + al h x_n with
     * x_n = F x_{n-1} + G k + w, i.e. states E_FA, E_FG with rows (1 - al) e + al h F, al h G and
     * noise al h w (al = 1 without a filter: s_n = h x_n) */
    double al = sd->accel_bandwidth_hz > 0 ? 1.0 - exp(-2.0 * M_PI * sd->accel_bandwidth_hz * Ta) : 1.0, hq[6][NE];
    for (int r = 0; r < 6; r++) {
        int fr = r < 3 ? E_FA + r : E_FG + r - 3;
        for (int j = 0; j < ne; j++) {
            double a = 0, q = 0;
            for (int k = 0; k < E_CORE; k++) a += hs[r][k] * c->F[k * ne + j], q += hs[r][k] * c->Q[k * ne + j];
            c->F[fr * ne + j] = al * a;
            hq[r][j] = al * q; /* al h Q: the filtered rows' covariance with the core noise */
        }
        c->F[fr * ne + fr] += 1 - al;
        for (int j = 0; j < NKNOWN; j++) {
            double a = 0;
            for (int k = 0; k < E_CORE; k++) a += hs[r][k] * c->G[k * NKNOWN + j];
            c->G[fr * NKNOWN + j] = al * a;
        }
    }
    for (int r = 0; r < 6; r++) {
        int fr = r < 3 ? E_FA + r : E_FG + r - 3;
        for (int j = 0; j < E_CORE; j++) c->Q[fr * ne + j] = c->Q[j * ne + fr] = hq[r][j];
        for (int q = 0; q < 6; q++) {
            int fq = q < 3 ? E_FA + q : E_FG + q - 3;
            double a = 0;
            for (int k = 0; k < E_CORE; k++) a += hq[r][k] * hs[q][k];
            c->Q[fr * ne + fq] = al * a;
        }
    }
    f_sparsity(ne, c->F, c->f_nzn, c->f_nz);
    /* the readings: filtered value + bias */
    memset(c->Ha, 0, sizeof c->Ha);
    memset(c->Hg, 0, sizeof c->Hg);
    for (int i = 0; i < 3; i++) {
        c->Ha[i][E_FA + i] = 1;
        c->Ha[i][E_BA + i] = 1;
        c->Hg[i][E_FG + i] = 1;
        c->Hg[i][E_BG + i] = 1;
    }
    c->ra = fmax(sd->accel_noise_mps2, 1e-6);
    c->ra *= c->ra;
    c->rg = fmax(sd->gyro_noise_radps, 1e-7);
    c->rg *= c->rg;
    for (int k = 0; k < 3; k++) {
        c->rp[k] = fmax(sd->pose_noise_m, 1e-5);
        c->rp[k] *= c->rp[k];
        c->rp[3 + k] = fmax(sd->pose_noise_rad, 1e-6);
        c->rp[3 + k] *= c->rp[3 + k];
    }
}

static void reset_state(fss_lqg *c)
{
    const fss_sensor_def *sd = &c->m->def.sensors;
    const int ne = c->ne;
    c->n = 0;
    memset(c->xh, 0, sizeof c->xh);
    memset(c->P, 0, sizeof c->P);
    memset(c->e_prev, 0, sizeof c->e_prev);
    memset(c->cbuf, 0, sizeof c->cbuf);
    /* initial uncertainty: at rest at the nominal pose; the wind force and biases unknown */
    for (int k = 0; k < 3; k++) {
        c->P[(E_POSE + k) * ne + E_POSE + k] = 1e-6;
        c->P[(E_POSE + 3 + k) * ne + E_POSE + 3 + k] = 1e-8;
        c->P[(E_V + k) * ne + E_V + k] = 1e-8;
        c->P[(E_W + k) * ne + E_W + k] = 1e-10;
        c->P[(E_VPREV + k) * ne + E_VPREV + k] = 1e-8;
        c->P[(E_FA + k) * ne + E_FA + k] = 1e-6;
        c->P[(E_FG + k) * ne + E_FG + k] = 1e-10;
        c->P[(E_F + k) * ne + E_F + k] = 1e8; /* (10 kN)^2 */
        double ba = fmax(fmax(fabs(sd->accel_bias_mps2[k]), 1e-5), 1e-4);
        double bg = fmax(fmax(fabs(sd->gyro_bias_radps[k]), 1e-7), 1e-6);
        c->P[(E_BA + k) * ne + E_BA + k] = 4 * ba * ba;
        c->P[(E_BG + k) * ne + E_BG + k] = 4 * bg * bg;
    }
    for (int j = 0; j < 2 * c->nm; j++) c->P[(E_Q + j) * ne + E_Q + j] = 1e-6; /* the cable modes: at rest, 1 mm */
    kf_slots_clear(c->hist, c->Lb + 1, ne);
    lqg_pose_stats_reset(c);
}

int lqg_design_check(const fss_model *m, char *err, size_t errlen)
{
    const fss_model_def *d = &m->def;
    double T = d->sim.dt_s;
    if (lqg_design_delay_steps(m, lqg_weights_of(d)) > MAX_DELAY_STEPS) {
        if (err)
            snprintf(err, errlen, "control.delay_s=%g, control.lqg.design_delay_s=%g: control.kind=lqg models at most %d "
                     "steps of delay (sim.dt_s=%g)", d->control.delay_s, lqg_weights_of(d)->design_delay_s, MAX_DELAY_STEPS, T);
        return FSS_ERR_INVALID;
    }
    if (fabs(d->sensors.accel_rate_hz * T - 1.0) > 1e-9 || d->sensors.accel_sampling != FSS_ACCEL_AVERAGE) {
        if (err)
            snprintf(err, errlen, "sensors.accel_rate_hz=%g: control.kind=lqg needs an averaging accelerometer sampled at "
                                  "every step (1/sim.dt_s = %g Hz)", d->sensors.accel_rate_hz, 1.0 / T);
        return FSS_ERR_INVALID;
    }
    return FSS_OK; /* lumped cables: their chains condensed (fss_linearize_condensed) */
}

int fss_lqg_create(const fss_model *m, fss_lqg **out, char *err, size_t errlen)
{
    *out = NULL;
    const fss_model_def *d = &m->def;
    double T = d->sim.dt_s;
    const fss_lqg_def *w = lqg_weights_of(d);
    int nd = lqg_design_delay_steps(m, w);
    int st0 = lqg_design_check(m, err, errlen);
    if (st0) return st0;
    fss_lqg *c = calloc(1, sizeof *c);
    if (!c) return FSS_ERR_NOMEM;
    c->ops = &lqg_ctrl_ops;
    c->m = m;
    c->w = w;
    c->T = T;
    c->nd = nd;
    c->alpha = m->timing.servo_alpha;
    c->t_resp = T * (1 + nd) + (d->sas.servo_bandwidth_hz > 0 ? 1.0 / (2.0 * M_PI * d->sas.servo_bandwidth_hz) : 0.0);
    c->L = m->timing.pose_latency_steps;
    /* the history: the latency and the margin for late poses (control.lqg.latency_margin_s) */
    c->Lb = (int)floor((d->sensors.pose_latency_s + w->latency_margin_s) / T + 0.5);
    if (c->Lb < c->L) c->Lb = c->L;
    c->ni = w->integral_time_s > 0 ? 3 : 0;
    c->align_max = (long)floor(w->alignment_max_s / T + 0.5);
    m3_store(rot_zyx(d->sas.nominal_angles_rad[0], d->sas.nominal_angles_rad[1], d->sas.nominal_angles_rad[2]),
             c->leg_RP0); /* the leg monitor's nominal B R_P (as the plant's, src/plant/compensation.c) */
    c->leg_d0 = m->timing.delay_steps < nd ? m->timing.delay_steps : nd;
    c->nm = d->cable.model == FSS_CABLE_LUMPED ? w->design_cable_modes : 0;
    c->nx = NX + 2 * c->nm;
    c->ne = FSS_LQG_NE + 2 * c->nm;
    c->nz = c->nx + NU + NU * nd + 3 + c->ni;
    size_t nz = (size_t)c->nz;
    c->K = malloc(sizeof(double) * NU * nz);
    c->Phi = malloc(sizeof(double) * nz * nz);
    c->Gam = malloc(sizeof(double) * nz * NU);
    c->PhiCl = malloc(sizeof(double) * nz * nz);
    c->hist = calloc((size_t)c->Lb + 1, sizeof *c->hist);
    c->hist0 = calloc((size_t)c->Lb + 1, sizeof *c->hist0);
    c->histP = calloc(((size_t)c->Lb + 1) * (size_t)c->ne * (size_t)c->ne, sizeof(double));
    c->hist0P = calloc(((size_t)c->Lb + 1) * (size_t)c->ne * (size_t)c->ne, sizeof(double));
    for (int k = 0; c->hist && c->hist0 && c->histP && c->hist0P && k <= c->Lb; k++) {
        c->hist[k].P = c->histP + (size_t)k * (size_t)c->ne * (size_t)c->ne;
        c->hist0[k].P = c->hist0P + (size_t)k * (size_t)c->ne * (size_t)c->ne;
    }
    c->pose_steps = m->timing.pose_period_steps;
    const size_t ne = (size_t)c->ne, nx = (size_t)c->nx;
    c->Kf = calloc((size_t)c->pose_steps * 6 * ne, sizeof(double));
    c->Kp = calloc(6 * ne, sizeof(double));
    c->Kr = calloc((size_t)(c->L + 1) * 6 * ne, sizeof(double));
    fss_linear_system lin;
    memset(&lin, 0, sizeof lin);
    double *Ad = malloc(sizeof(double) * nx * nx), *Bd = malloc(sizeof(double) * nx * FSS_LIN_NU);
    int st = (c->K && c->Phi && c->Gam && c->PhiCl && c->hist && c->hist0 && c->histP && c->hist0P && c->Kf && c->Kp && c->Kr && Ad && Bd)
                 ? FSS_OK
                 : FSS_ERR_NOMEM;
    /* the design model: lumped chains condensed, c->nm of their modes kept (fss_linearize_condensed_modes) */
    if (!st) st = fss_linearize_condensed_modes(m, c->nm, &lin, NULL, err, errlen);
    if (st == FSS_ERR_INVALID && c->nm > 0 && err) { /* (too many modes for the chains: name the field) */
        char why[400];
        snprintf(why, sizeof why, "%s", err);
        snprintf(err, errlen, "control.%s.design_cable_modes=%d: %s", fss_control_name(d->control.kind), c->nm, why);
    }
    if (!st && lin.nx != c->nx) st = FSS_ERR_INVALID;
    if (!st) {
        st = sample_zoh(c->nx, FSS_LIN_NU, lin.A, lin.B, T, Ad, Bd);
        if (st && err) snprintf(err, errlen, "control.kind=lqg: sampling the linearised plant failed");
    }
    if (!st) st = design(c, &lin, Ad, Bd, err, errlen);
    if (!st) estimator_model(c, Ad, Bd);
    fss_linear_system_free(&lin);
    free(Ad);
    free(Bd);
    if (st) {
        fss_lqg_free(c);
        return st;
    }
    reset_state(c);
    lqg_precondition(c);
    *out = c;
    return FSS_OK;
}

