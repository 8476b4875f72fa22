/* The lqg controller's runtime (control.kind = lqg; fss/lqg.h, docs/lqg.md): the Kalman filter
 * with its delayed poses, the LQR on the estimate, the command limits, behind the fss_controller
 * interface. What it reads (gains, the estimator's model, its design model) comes from its design,
 * src/design/lqg_design.c; everything here runs in a control tick and never allocates. */
#include "control/lqg_internal.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cabin/cabin_eval.h"
#include "fss/status.h"
#include "math/rotation.h"

/* ---- small dense helpers (row-major) ---- */

/* P <- F P F^T + Q (tmp: n x n scratch). nzn[i], nz[i][0..nzn[i]): the columns of row i of F that
 * are not zero, ascending (f_sparsity). Every element is summed over those alone in the dense
 * product's order (a zero term adds +-0: the same bits), with the loops turned so the innermost one
 * runs along a row (vectorised): T = F P row by row, U = T^T, then row j of F U^T up to the diagonal. */
static void cov_predict(int n, const double *F, const int *nzn, unsigned char (*nz)[NE], double *P,
                        const double *Q, double *tmp)
{
    double U[NE * NE], r[NE];
    for (int i = 0; i < n; i++) {
        double *t = tmp + i * n;
        for (int j = 0; j < n; j++) t[j] = 0;
        for (int q = 0; q < nzn[i]; q++) {
            const int k = nz[i][q];
            const double f = F[i * n + k], *pk = P + k * n;
            for (int j = 0; j < n; j++) t[j] += f * pk[j];
        }
    }
    for (int i = 0; i < n; i++)
        for (int k = 0; k < n; k++) U[k * n + i] = tmp[i * n + k];
    for (int j = 0; j < n; j++) {
        for (int i = 0; i <= j; i++) r[i] = Q[i * n + j];
        for (int q = 0; q < nzn[j]; q++) {
            const int k = nz[j][q];
            const double f = F[j * n + k], *uk = U + k * n;
            for (int i = 0; i <= j; i++) r[i] += uk[i] * f;
        }
        for (int i = 0; i <= j; i++) P[i * n + j] = P[j * n + i] = r[i];
    }
}

/* scalar measurement y = h x + noise (variance r): Kalman update of x and P. kin: apply this gain
 * (frozen filter: P untouched); else compute it, and store it in kout when not NULL. */
static void scalar_update(int n, double *x, double *P, const double *h, double y, double r, const double *kin,
                          double *kout)
{
    if (kin) {
        double innov = y;
        for (int i = 0; i < n; i++) innov -= h[i] * x[i];
        for (int i = 0; i < n; i++) x[i] += kin[i] * innov;
        return;
    }
    /* h has few non-zero entries (a state, or a filtered reading and its bias): P h over those
     * alone, in the same order (the dense sum's bits: a zero term adds +-0) */
    double Ph[NE], S = r, innov = y;
    int hk[NE], nh = 0;
    for (int k = 0; k < n; k++)
        if (h[k] != 0) hk[nh++] = k;
    for (int i = 0; i < n; i++) {
        double a = 0;
        for (int q = 0; q < nh; q++) a += P[i * n + hk[q]] * h[hk[q]];
        Ph[i] = a;
        innov -= h[i] * x[i];
    }
    for (int i = 0; i < n; i++) S += h[i] * Ph[i];
    for (int i = 0; i < n; i++) x[i] += Ph[i] / S * innov;
    if (kout)
        for (int i = 0; i < n; i++) kout[i] = Ph[i] / S;
    for (int i = 0; i < n; i++)
        for (int j = i; j < n; j++) P[i * n + j] = P[j * n + i] = P[i * n + j] - Ph[i] * Ph[j] / S;
}

void fss_lqg_free(fss_lqg *c)
{
    if (!c) return;
    free(c->K);
    free(c->Phi);
    free(c->Gam);
    free(c->PhiCl);
    free(c->hist);
    free(c->hist0);
    free(c->histP);
    free(c->hist0P);
    free(c->Kf);
    free(c->Kp);
    free(c->Kr);
    free(c);
}

int fss_lqg_copy(fss_lqg *dst, const fss_lqg *src)
{
    /* the same design: the same model, or an equal one (each simulation's controller designed on its own copy) */
    if (dst->m != src->m && dst->m->hash != src->m->hash) return FSS_ERR_INVALID;
    return fss_lqg_transfer(dst, src);
}

void lqg_pose_stats_reset(fss_lqg *c)
{
    c->s_fused = -1;
    c->n_received = c->n_fused = c->n_late = c->n_dropped = c->n_before = c->lost_steps = c->age_max = 0;
}

int fss_lqg_transfer(fss_lqg *dst, const fss_lqg *src)
{
    if (dst->L != src->L || dst->Lb != src->Lb || dst->nz != src->nz || dst->ne != src->ne) return FSS_ERR_INVALID;
    dst->n = src->n;
    dst->saturated = src->saturated;
    dst->s_fused = src->s_fused;
    dst->n_received = src->n_received, dst->n_fused = src->n_fused, dst->n_late = src->n_late;
    dst->n_dropped = src->n_dropped, dst->n_before = src->n_before;
    dst->lost_steps = src->lost_steps, dst->age_max = src->age_max;
    /* (the alignment: its state, and the filter's mode; both designs' steady-state gains are their own) */
    dst->aligning = src->aligning, dst->frozen = src->frozen, dst->align_steps = src->align_steps;
    memcpy(dst->align_b, src->align_b, sizeof dst->align_b);
    memcpy(dst->xh, src->xh, sizeof dst->xh);
    memcpy(dst->P, src->P, sizeof(double) * (size_t)src->ne * (size_t)src->ne);
    memcpy(dst->e_prev, src->e_prev, sizeof dst->e_prev);
    memcpy(dst->cbuf, src->cbuf, sizeof dst->cbuf);
    memcpy(dst->xi, src->xi, sizeof dst->xi);
    memcpy(dst->yp_held, src->yp_held, sizeof dst->yp_held);
    kf_slots_copy(dst->hist, src->hist, src->Lb + 1, src->ne);
    /* (the leg monitor: whether it runs, the run's as the alignment's mode above, and its state) */
    dst->leg_mon = src->leg_mon, dst->leg_have = src->leg_have;
    dst->leg_fault = src->leg_fault, dst->leg_fault_n = src->leg_fault_n;
    dst->leg_limit_mps = src->leg_limit_mps, dst->leg_tmax = src->leg_tmax;
    memcpy(dst->leg_ld, src->leg_ld, sizeof dst->leg_ld);
    memcpy(dst->leg_a, src->leg_a, sizeof dst->leg_a);
    memcpy(dst->leg_e, src->leg_e, sizeof dst->leg_e);
    memcpy(dst->leg_t, src->leg_t, sizeof dst->leg_t);
    memcpy(dst->leg_vmax, src->leg_vmax, sizeof dst->leg_vmax);
    return FSS_OK;
}

int fss_lqg_design(const fss_lqg *c, const double **K, const double **Phi, const double **Gamma)
{
    if (K) *K = c->K;
    if (Phi) *Phi = c->PhiCl;
    if (Gamma) *Gamma = c->Gam;
    return c->nz;
}

const double *fss_lqg_estimate(const fss_lqg *c) { return c->xh; }

int fss_lqg_estimate_size(const fss_lqg *c) { return c->ne; }

long fss_lqg_saturated_steps(const fss_lqg *c) { return c->saturated; }

void fss_lqg_pose_stats_get(const fss_lqg *c, fss_lqg_pose_stats *out)
{
    out->received = c->n_received;
    out->fused = c->n_fused;
    out->late = c->n_late;
    out->dropped = c->n_dropped;
    out->before_start = c->n_before;
    out->fusion_lost_s = (double)c->lost_steps * c->T;
    out->fusion_gap_max_s = (double)c->age_max * c->T;
    out->alignment_s = c->align_max > 0 && c->align_steps >= 0 ? (double)c->align_steps * c->T : NAN;
    for (int k = 0; k < 3; k++) {
        out->alignment_accel_bias_mps2[k] = c->align_steps >= 0 ? c->align_b[k] : NAN;
        out->alignment_gyro_bias_radps[k] = c->align_steps >= 0 ? c->align_b[3 + k] : NAN;
    }
    out->leg_fault_detected = c->leg_fault;
    out->leg_fault_detected_at_s = c->leg_fault ? (double)c->leg_fault_n * c->T : NAN;
    out->leg_fault_limit_mps = c->leg_fault ? c->leg_limit_mps : NAN;
    out->leg_shortfall_max_s = c->w->leg_fault_detection ? c->leg_tmax : NAN;
}

int fss_lqg_state_size(const fss_lqg *c)
{
    return c->ne + NU + NU * c->nd + (c->ni ? 3 + 6 : 0) + (c->L + 1) * (c->ne + NKNOWN + 6);
}

/* The steady-state controller from now on (ctrl_ops.steady): an initial alignment ended where it is, unrecorded;
 * the leg monitor off (the analysed loop is the nominal one: its memory is not loop state). */
static void lqg_steady(void *ctx)
{
    fss_lqg *c = ctx;
    c->aligning = 0;
    c->frozen = 1;
    c->leg_mon = 0;
}

void fss_lqg_state_io(fss_lqg *c, double *x, int set)
{
    /* the analysed loop is the steady-state one: a state set from outside ends an initial alignment */
    if (set && c->aligning) lqg_steady(c);
    struct {
        double *p;
        int n;
    } part[4 + MAX_DELAY_STEPS];
    int np = 0;
    part[np].p = c->xh, part[np++].n = c->ne;
    part[np].p = c->e_prev, part[np++].n = NU;
    for (int k = 0; k < c->nd; k++) part[np].p = c->cbuf[k], part[np++].n = NU;
    if (c->ni) {
        part[np].p = c->xi, part[np++].n = 3;
        part[np].p = c->yp_held, part[np++].n = 6;
    }
    for (int k = 0; k < np; k++) {
        if (set)
            memcpy(part[k].p, x, sizeof(double) * (size_t)part[k].n);
        else
            memcpy(x, part[k].p, sizeof(double) * (size_t)part[k].n);
        x += part[k].n;
    }
    int S = c->L + 1, Sb = c->Lb + 1;
    for (int k = 0; k < S; k++) { /* newest first: the layout is the same at every period */
        kf_slot *h = &c->hist[(((c->n - 1 - k) % Sb) + Sb) % Sb];
        double *v[4] = {h->xh, h->known, h->ya, h->yg};
        const int len[4] = {c->ne, NKNOWN, 3, 3};
        for (int q = 0; q < 4; q++) {
            if (set)
                memcpy(v[q], x, sizeof(double) * (size_t)len[q]);
            else
                memcpy(x, v[q], sizeof(double) * (size_t)len[q]);
            x += len[q];
        }
    }
    /* (the slots' marks of fused poses are not state: with poses in order at the design latency, the analysed
     * loop's timing, a coming pose reads only marks of slots written since, which their writing cleared) */
}

/* ---- run ---- */

/* one filter step into slot: predict from prev (NULL: the first step) with its known inputs, then
 * the slot's inertial samples */
static void filter_step(fss_lqg *c, double *x, double *P, const kf_slot *prev, const kf_slot *slot, const double *kin,
                        double *kout)
{
    if (prev) {
        const int ne = c->ne;
        double xn[NE];
        for (int i = 0; i < ne; i++) {
            double a = 0;
            for (int k = 0; k < ne; k++) a += c->F[i * ne + k] * x[k];
            for (int k = 0; k < NKNOWN; k++) a += c->G[i * NKNOWN + k] * prev->known[k];
            xn[i] = a;
        }
        memcpy(x, xn, sizeof(double) * (size_t)ne);
        if (!kin) cov_predict(ne, c->F, c->f_nzn, c->f_nz, P, c->Q, c->tmp);
    }
    if (slot->accel_new && prev) {
        for (int i = 0; i < 6; i++)
            scalar_update(c->ne, x, P, i < 3 ? c->Ha[i] : c->Hg[i - 3], i < 3 ? slot->ya[i] : slot->yg[i - 3],
                          i < 3 ? c->ra : c->rg, kin ? kin + i * c->ne : NULL, kout ? kout + i * c->ne : NULL);
    }
}

/* the pose y (position offset, rotation vector) fused into x (and P); kin, kout as scalar_update's (6 x NE) */
static void pose_update(fss_lqg *c, double *x, const double y[6], const double *kin, double *kout)
{
    double h[NE];
    for (int i = 0; i < 6; i++) {
        memset(h, 0, sizeof h);
        h[E_POSE + i] = 1;
        scalar_update(c->ne, x, c->P, h, y[i], c->rp[i], kin ? kin + i * c->ne : NULL, kout ? kout + i * c->ne : NULL);
    }
}

static void lqg_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd);

/* Run the filter's covariance to its periodic steady state: the update on zero data with the
 * sampling pattern of the run (pose every 1/pose_rate_hz, taken pose_latency_s earlier), for a whole
 * number of pose periods and history lengths; the run then starts with these covariances (a
 * time-invariant loop from t = 0, as fss stability analyses it). */
void lqg_precondition(fss_lqg *c)
{
    const fss_model *m = c->m;
    int S = c->L + 1, Sb = c->Lb + 1; /* (the period of the pattern: the latency's; the ring: the history's) */
    long pose_steps = c->pose_steps;
    long a = S, b = pose_steps;
    while (b) { /* lcm(S, pose_steps) */
        long r = a % b;
        a = b;
        b = r;
    }
    long period = S / a * pose_steps, N = period * (long)ceil(30.0 / (c->T * (double)period));
    fss_measurement meas;
    memset(&meas, 0, sizeof meas);
    memcpy(meas.sas_t_m, m->def.sas.nominal_position_m, sizeof meas.sas_t_m);
    fss_sas_command cmd;
    for (long n = 0; n < N; n++) {
        meas.t_s = (double)n * c->T;
        meas.accel_new = 1;
        meas.pose_new = n % pose_steps == 0;
        meas.pose_time_s = meas.t_s - c->L * c->T;
        for (int i = 0; i < 3; i++) meas.accel_mps2[i] = -c->g_add[i]; /* at rest: f = -g */
        c->recording = n >= N - pose_steps; /* the last pose period: one arrival at its start */
        lqg_update(c, m, &meas, &cmd);
    }
    c->recording = 0;
    c->frozen = 1;
    /* keep the covariances (phase-aligned: N is a multiple of the latency's history length; a longer ring's
     * slots are alike once the gains are frozen, which never read the slots' covariances), clear the rest */
    c->n = 0;
    memset(c->xh, 0, sizeof c->xh);
    memset(c->e_prev, 0, sizeof c->e_prev);
    memset(c->cbuf, 0, sizeof c->cbuf);
    memset(c->xi, 0, sizeof c->xi);
    memset(c->yp_held, 0, sizeof c->yp_held);
    for (int k = 0; k < Sb; k++) {
        memset(c->hist[k].xh, 0, sizeof c->hist[k].xh);
        memset(c->hist[k].known, 0, sizeof c->hist[k].known);
        c->hist[k].accel_new = c->hist[k].pose_in = 0;
    }
    memcpy(c->P0, c->P, sizeof c->P);
    kf_slots_copy(c->hist0, c->hist, Sb, c->ne);
    lqg_pose_stats_reset(c);
}

static void lqg_init(void *ctx, const fss_model *m)
{
    (void)m;
    fss_lqg *c = ctx;
    /* a fresh run: zero state, the preconditioned covariances */
    c->n = 0;
    c->saturated = 0;
    lqg_pose_stats_reset(c);
    memset(c->xh, 0, sizeof c->xh);
    memset(c->e_prev, 0, sizeof c->e_prev);
    memset(c->cbuf, 0, sizeof c->cbuf);
    memset(c->xi, 0, sizeof c->xi);
    memset(c->yp_held, 0, sizeof c->yp_held);
    memcpy(c->P, c->P0, sizeof(double) * (size_t)c->ne * (size_t)c->ne);
    kf_slots_copy(c->hist, c->hist0, c->Lb + 1, c->ne);
    c->align_steps = -1;
    memset(c->align_b, 0, sizeof c->align_b);
    c->aligning = c->align_max > 0;
    c->frozen = !c->aligning;
    c->leg_mon = c->w->leg_fault_detection;
    c->leg_have = c->leg_fault = 0;
    c->leg_fault_n = -1;
    c->leg_limit_mps = c->leg_tmax = 0;
    memset(c->leg_t, 0, sizeof c->leg_t);
    memset(c->leg_vmax, 0, sizeof c->leg_vmax);
    memset(c->leg_e, 0, sizeof c->leg_e);
    if (c->aligning) /* the time-varying filter from the steady state's covariances, the biases' widened */
        for (int k = 0; k < 3; k++) {
            double pa = c->w->alignment_accel_bias_prior_mps2, pg = c->w->alignment_gyro_bias_prior_radps;
            const int ne = c->ne;
            for (int j = 0; j < ne; j++) {
                c->P[(E_BA + k) * ne + j] = c->P[j * ne + E_BA + k] = 0;
                c->P[(E_BG + k) * ne + j] = c->P[j * ne + E_BG + k] = 0;
            }
            c->P[(E_BA + k) * ne + E_BA + k] = pa * pa;
            c->P[(E_BG + k) * ne + E_BG + k] = pg * pg;
        }
}

/* The initial alignment's end: its bias covariances within 4x of the steady state's (2x in std), or its longest
 * time; the filter then runs on its steady-state gains from the estimate it reached. */
static void alignment_check(fss_lqg *c)
{
    int done = c->n >= c->align_max;
    if (!done) {
        done = 1;
        for (int k = 0; k < 3 && done; k++)
            done = c->P[(E_BA + k) * c->ne + E_BA + k] <= 4 * c->P0[(E_BA + k) * c->ne + E_BA + k] &&
                   c->P[(E_BG + k) * c->ne + E_BG + k] <= 4 * c->P0[(E_BG + k) * c->ne + E_BG + k];
    }
    if (!done) return;
    c->aligning = 0;
    c->frozen = 1;
    c->align_steps = c->n;
    for (int k = 0; k < 3; k++) c->align_b[k] = c->xh[E_BA + k], c->align_b[3 + k] = c->xh[E_BG + k];
}

/* Tracking (meas->ref_active; docs/tracking.md): the design is about the nominal pose, so the controller
 * runs on the deviations from the plan in the design's frames. The inertial samples become
 * R_planned f - a_ref (the specific force turned back by the planned orientation, the planned
 * acceleration removed: the design's a + dphi x g) and the same for the gyro, minus w_ref; the SAS's encoder readings and the
 * command are turned between the actual SAS base and the design's by Q = R_GB,design^T R_GB,planned. */
static void lqg_track_frame(const fss_model *m, const fss_measurement *in, fss_measurement *out, m3 *Q)
{
    *out = *in;
    /* m is the design's model (its nominal pose: the plan's middle one or the nominal) */
    m3 Rnom = rot_exp(v3_load(m->def.cable.nominal_rotation_rad)), Rabs = m3_load(in->ref_R);
    m3 Bd = m3_mul(Rnom, m3_mul(m3_rot_y(m->def.cabin.theta_b_rad), m3_rot_x(m->def.cabin.theta_a_rad)));
    m3 Bp = m3_mul(Rabs, m3_mul(m3_rot_y(in->thB_rad), m3_rot_x(in->thA_rad)));
    *Q = m3_mul(m3_transpose(Bd), Bp);
    /* the inertial samples: R_abs R_C^T = exp(-[dphi]x) brings f back to the global axes of the design's
     * accelerometer model, y = a + dphi x g */
    v3 f = v3_load(in->accel_mps2);
    if (m->def.sensors.accel_specific_force) f = m3_mulv(Rabs, f);
    v3_store(v3_sub(f, v3_load(in->ref_a_mps2)), out->accel_mps2);
    v3_store(v3_sub(v3_load(in->accel_radps2), v3_load(in->ref_e_radps2)), out->accel_radps2);
    v3_store(v3_sub(m3_mulv(Rabs, v3_load(in->gyro_radps)), v3_load(in->ref_w_radps)), out->gyro_radps);
    v3 p0 = v3_load(m->def.sas.nominal_position_m);
    v3_store(v3_add(p0, m3_mulv(*Q, v3_sub(v3_load(in->sas_t_m), p0))), out->sas_t_m);
    v3_store(m3_mulv(*Q, v3_load(in->sas_rho_rad)), out->sas_rho_rad);
    v3_store(m3_mulv(*Q, v3_load(in->sas_v_mps)), out->sas_v_mps);
    v3_store(m3_mulv(*Q, v3_load(in->sas_w_radps)), out->sas_w_radps);
}

/* The braking limit along the unit vector nh: the SAS (position p, velocity v relative to nominal)
 * may move along nh only as fast as it can still stop, braking at half of accel_max, before the
 * sphere of radius rl (v <= sqrt(accel_max s), s the distance to the sphere along nh; pushed back
 * when outside), the commands already on their way (executed now, delayed) acting for the response
 * time t_resp first. Lowers u's component along nh to that; returns 1 when it did. */
static int brake_along(const fss_lqg *c, const double p[3], const double v[3], const double nh[3], double rl, double u[NU])
{
    double amax = c->w->accel_max_mps2, tr = c->t_resp;
    double ur = 0, vr = 0, ap = 0, b = 0, q = 0;
    for (int i = 0; i < 3; i++) {
        ur += u[i] * nh[i];
        vr += v[i] * nh[i];
        ap += c->e_prev[i] * nh[i];
    }
    for (int k = 0; k < c->nd; k++) {
        double a = 0;
        for (int i = 0; i < 3; i++) a += c->cbuf[k][i] * nh[i];
        ap = fmax(ap, a);
    }
    double v1 = vr + ap * tr; /* speed along nh and position after t_resp */
    for (int i = 0; i < 3; i++) {
        double p1 = p[i] + (v[i] + 0.5 * ap * tr * nh[i]) * tr;
        b += p1 * nh[i];
        q += p1 * p1;
    }
    /* distance to the sphere along nh (negative outside: minus the depth) */
    double dist = q <= rl * rl ? -b + sqrt(fmax(b * b + rl * rl - q, 0)) : rl - sqrt(q);
    double vallow = dist >= 0 ? sqrt(amax * dist) : -sqrt(amax * -dist); /* sqrt(2 (amax / 2) s) */
    double urmax = (vallow - v1) / tr;
    if (ur <= urmax) return 0;
    for (int i = 0; i < 3; i++) u[i] += (urmax - ur) * nh[i];
    return 1;
}

/* The command limits (docs/lqg.md, "Workspace and limits"): the braking limit outward (along the
 * SAS's offset) and along its motion (which may cross the centre), within r_lim =
 * workspace_fraction x sas.workspace_radius_m; then the norms of the translational and the angular
 * command at accel_max and angular_accel_max. Returns 1 when u changed. */
static int saturate(const fss_lqg *c, const fss_measurement *meas, double u[NU])
{
    const fss_model_def *d = &c->m->def;
    const fss_lqg_def *w = c->w;
    double rl = w->workspace_fraction * d->sas.workspace_radius_m, p[3], v[3], r = 0, vn = 0, nh[3];
    for (int i = 0; i < 3; i++) {
        p[i] = meas->sas_t_m[i] - d->sas.nominal_position_m[i];
        v[i] = meas->sas_v_mps[i];
        r += p[i] * p[i];
        vn += v[i] * v[i];
    }
    r = sqrt(r), vn = sqrt(vn);
    /* the norms first (the LQR's own direction), then the brakes, then the norms again: a brake is
     * never diluted by a large command across it */
    const double lim[2] = {w->accel_max_mps2, w->angular_accel_max_radps2};
    int sat = 0;
    for (int pass = 0; pass < 2; pass++) {
        for (int g = 0; g < 2; g++) {
            double *x = u + 3 * g, n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
            if (n > lim[g] * (1 + 1e-12)) {
                for (int i = 0; i < 3; i++) x[i] *= lim[g] / n;
                sat = 1;
            }
        }
        if (pass) break;
        if (r > 1e-12) {
            for (int i = 0; i < 3; i++) nh[i] = p[i] / r;
            sat |= brake_along(c, p, v, nh, rl, u);
        }
        if (vn > 1e-9) {
            for (int i = 0; i < 3; i++) nh[i] = v[i] / vn;
            sat |= brake_along(c, p, v, nh, rl, u);
        }
    }
    return sat;
}

/* ---- the leg monitor (docs/lqg.md, "A stuck leg") ---- */

void lqg_leg_project(const double J[6], double want, double u[6])
{
    double n2 = 0, d = want;
    for (int k = 0; k < 6; k++) n2 += J[k] * J[k], d -= J[k] * u[k];
    if (!(n2 > 0)) return;
    for (int k = 0; k < 6; k++) u[k] += J[k] * d / n2;
}

/* Each leg's length rate L_i' and the map of its length acceleration L_i'' = J_i . acc + c_i (A.16 in {B},
 * cabin_sas_leg_rate) from the encoders (raw: in the SAS base's own frame) and the design's SAS geometry, J_i turned
 * into the design's SAS frame of the command (tracking: acc = Q^T u, so J . acc = (Q J) . u). */
static int leg_maps(fss_lqg *c, const fss_measurement *raw, const m3 *Q, int track)
{
    const fss_sas_def *sd = &c->m->def.sas;
    double BRP[3][3], L;
    m3_store(m3_mul(rot_exp(v3_load(raw->sas_rho_rad)), m3_load(CM33(c->leg_RP0))), BRP);
    for (int i = 0; i < 6; i++) {
        double *J = c->leg_J[i];
        if (cabin_sas_leg_rate(sd, i, raw->sas_t_m, CM33(BRP), raw->sas_v_mps, raw->sas_w_radps, &L, &c->leg_L[i], J,
                               &c->leg_c[i]))
            return FSS_ERR_SINGULAR;
        if (track) {
            v3_store(m3_mulv(*Q, v3_load(J)), J);
            v3_store(m3_mulv(*Q, v3_load(J + 3)), J + 3);
        }
    }
    return FSS_OK;
}

/* Detection: each leg's measured length acceleration over the last step, (L'_n - L'_n-1) / T, against the one the
 * command executed over it (leg_e) should have given, the mean of J . e + c at the step's two ends (the trapezoid:
 * J and c move with the SAS). leg_e is the command executed with the design model's own delay control.delay_s and
 * servo lag, not a longer delay the design assumes (which would put the expected motion steps late). A leg falls
 * short when it executed less than half of that along it while that is above leg_fault_accel_mps2 (a leg at a
 * speed limit executes nothing further; an actuator's gain error of the uncertainty set, 0.85-1.15, executes nearly
 * all of it); its time falling short grows by T then, falls by T when it executed it, and the leg whose time first
 * reaches leg_fault_persistence_s (the longest, when several do) is declared limited, its limit the largest |L'| it
 * had while falling short. */
static void leg_detect(fss_lqg *c)
{
    const double T = c->T, amin = c->w->leg_fault_accel_mps2, tp = c->w->leg_fault_persistence_s;
    int best = -1;
    for (int i = 0; i < 6; i++) {
        double a1 = c->leg_c[i];
        for (int k = 0; k < NU; k++) a1 += c->leg_J[i][k] * c->leg_e[k];
        double ae = 0.5 * (c->leg_a[i] + a1), am = (c->leg_L[i] - c->leg_ld[i]) / T;
        if (fabs(ae) > amin) {
            int shortfall = am * ae < 0.5 * ae * ae;
            c->leg_t[i] += shortfall ? T : -T;
            if (shortfall) c->leg_vmax[i] = fmax(c->leg_vmax[i], fabs(c->leg_L[i]));
            if (c->leg_t[i] <= 0) c->leg_t[i] = 0, c->leg_vmax[i] = 0;
        }
        c->leg_tmax = fmax(c->leg_tmax, c->leg_t[i]);
        if (c->leg_t[i] >= tp && (best < 0 || c->leg_t[i] > c->leg_t[best])) best = i;
    }
    if (best < 0) return;
    c->leg_fault = best + 1;
    c->leg_fault_n = c->n;
    c->leg_limit_mps = c->leg_vmax[best];
}

/* Reconfiguration: the command u made one the other five legs can execute with the declared leg held, the
 * minimum-norm change along its J (lqg_leg_project) that brings its length acceleration within what it can do:
 * toward its measured limit +-v from its rate L' over the command's response time, (+-v - L') / t_resp (a stuck
 * leg, v = 0: its rate kept at zero). */
static void leg_hold(fss_lqg *c, double u[NU])
{
    int i = c->leg_fault - 1;
    double v = c->leg_limit_mps, ld = c->leg_L[i], a = c->leg_c[i];
    for (int k = 0; k < NU; k++) a += c->leg_J[i][k] * u[k];
    double lo = (-v - ld) / c->t_resp, hi = (v - ld) / c->t_resp, want = a < lo ? lo : a > hi ? hi : a;
    if (want != a) lqg_leg_project(c->leg_J[i], want - c->leg_c[i], u);
}

static void lqg_update(void *ctx, const fss_model *sim_model, const fss_measurement *meas, fss_sas_command *cmd)
{
    (void)sim_model;
    fss_lqg *c = ctx;
    const fss_model *m = c->m; /* the design model: its nominal pose, SAS and limits */
    fss_measurement mt;
    const fss_measurement *raw = meas;
    m3 Q = m3_identity();
    int track = meas->ref_active;
    if (track) {
        lqg_track_frame(m, meas, &mt, &Q);
        meas = &mt;
    }
    if (c->aligning) alignment_check(c);
    int S = c->Lb + 1;
    long n = c->n;
    kf_slot *slot = &c->hist[n % S], *prev = n > 0 ? &c->hist[(n - 1) % S] : NULL;
    /* (prev is overwritten only when S = 1: keep its known inputs first) */
    kf_slot prev_copy;
    if (prev) {
        prev_copy = *prev;
        prev = &prev_copy;
    }
    slot->accel_new = meas->accel_new;
    slot->pose_in = 0;
    for (int i = 0; i < 3; i++) {
        slot->ya[i] = meas->accel_mps2[i] + c->g_add[i];
        slot->yg[i] = meas->gyro_radps[i];
    }
    /* the gains: frozen (the periodic steady state, by phase of the pose period) or computed, and
     * then recorded during the preconditioning's last period */
    int ph = (int)(n % c->pose_steps);
    double *kf = c->Kf + (size_t)ph * 6 * c->ne;
    filter_step(c, c->xh, c->P, prev, slot, c->frozen ? kf : NULL, c->recording ? kf : NULL);
    memcpy(slot->xh, c->xh, sizeof c->xh);
    const size_t Pbytes = sizeof(double) * (size_t)c->ne * (size_t)c->ne;
    if (!c->frozen) memcpy(slot->P, c->P, Pbytes);
    /* a pose taken at step s (nominally L steps ago): fused there when the history still holds it, then the
     * filter run forward again to now, re-fusing every newer pose already fused on the way (one that came
     * earlier, out of order); otherwise counted (docs/lqg.md, "Late and lost poses"). Its age in steps from
     * the two times (not its time against a count of updates): the controller behaves the same whenever its
     * clock started, as a loop analysis that restores its memory needs */
    long s = n - (long)floor((meas->t_s - meas->pose_time_s) / c->T + 0.5);
    int fuse = 0;
    if (meas->pose_new) {
        c->n_received++;
        if (s < 0)
            c->n_before++;
        else if (s > n || n - s > c->Lb || c->hist[s % S].pose_in) /* (a second pose of one step: dropped) */
            c->n_dropped++;
        else
            fuse = 1;
    }
    if (fuse) {
        c->n_fused++;
        if (n - s > c->L) c->n_late++;
        int newest = s > c->s_fused;
        if (newest) c->s_fused = s;
        kf_slot *ms = &c->hist[s % S];
        double x[NE];
        memcpy(ms->yp, meas->pose_t_m, sizeof meas->pose_t_m);
        memcpy(ms->yp + 3, meas->pose_phi_rad, sizeof meas->pose_phi_rad);
        ms->pose_in = 1;
        if (newest) memcpy(c->yp_held, ms->yp, sizeof c->yp_held); /* the newest pose: the integral's */
        memcpy(x, ms->xh, sizeof x);
        if (!c->frozen) memcpy(c->P, ms->P, Pbytes);
        pose_update(c, x, ms->yp, c->frozen ? c->Kp : NULL, c->recording ? c->Kp : NULL);
        memcpy(ms->xh, x, sizeof x);
        if (!c->frozen) memcpy(ms->P, c->P, Pbytes);
        long last = s; /* the newest pose of the re-run */
        for (long j = s + 1; j <= n; j++) {
            kf_slot *sj = &c->hist[j % S];
            /* the frozen gains of the nominal pattern at this age of the newest pose: the re-run's up to the
             * design latency, then the forward steps' by the phase after an on-time arrival (a late pose) */
            long k = j - last;
            double *kr = k <= c->L ? c->Kr + (size_t)(k - 1) * 6 * c->ne
                                   : c->Kf + (size_t)((k - c->L) % c->pose_steps) * 6 * c->ne;
            filter_step(c, x, c->P, &c->hist[(j - 1) % S], sj, c->frozen ? kr : NULL, c->recording && k <= c->L ? kr : NULL);
            if (sj->pose_in) { /* a newer pose fused before this one came */
                pose_update(c, x, sj->yp, c->frozen ? c->Kp : NULL, NULL);
                last = j;
            }
            memcpy(sj->xh, x, sizeof x);
            if (!c->frozen) memcpy(sj->P, c->P, Pbytes);
        }
        memcpy(c->xh, x, sizeof x);
    }
    /* the age of the newest fused pose (the run's start: the filter's prior); beyond the history plus one pose
     * period, a pose the filter could have fused did not come */
    long age = n - (c->s_fused > 0 ? c->s_fused : 0);
    if (age >= c->Lb + c->pose_steps) c->lost_steps++;
    if (age > c->age_max) c->age_max = age;
    /* LQR on z = [platform 12, SAS 12 (encoders), cable modes 2 nm, executed command, delayed commands, wind force,
     * integral] */
    int nz = c->nz, nd = c->nd, nx = c->nx;
    double z[NXM + NU + NU * MAX_DELAY_STEPS + 3 + 3];
    memcpy(z, c->xh, 12 * sizeof(double));
    memcpy(z + NX, c->xh + E_Q, sizeof(double) * 2 * (size_t)c->nm);
    for (int i = 0; i < 3; i++) {
        z[FSS_LIN_X_SAS_T + i] = meas->sas_t_m[i] - m->def.sas.nominal_position_m[i];
        z[FSS_LIN_X_SAS_RHO + i] = meas->sas_rho_rad[i];
        z[FSS_LIN_X_SAS_V + i] = meas->sas_v_mps[i];
        z[FSS_LIN_X_SAS_W + i] = meas->sas_w_radps[i];
    }
    memcpy(z + nx, c->e_prev, sizeof c->e_prev);
    for (int s2 = 0; s2 < nd; s2++) memcpy(z + nx + NU + NU * s2, c->cbuf[s2], sizeof c->cbuf[s2]);
    memcpy(z + nx + NU + NU * nd, c->xh + E_F, 3 * sizeof(double));
    /* integral action (docs/lqg.md, "Integral action"): the terminal position as measured, the newest pose and the
     * encoders (not the estimate, whose mean a wrong design model biases) */
    double yt[3] = {0, 0, 0};
    if (c->ni) {
        memcpy(z + nx + NU + NU * nd + 3, c->xi, sizeof c->xi);
        for (int k = 0; k < 3; k++) {
            double a = 0;
            for (int j = 0; j < 6; j++) a += c->Ct[k][j] * c->yp_held[j] + c->Ct[k][12 + j] * z[12 + j];
            yt[k] = a;
        }
    }
    double u[NU];
    for (int k = 0; k < NU; k++) {
        double a = 0;
        for (int j = 0; j < nz; j++) a -= c->K[k * nz + j] * z[j];
        u[k] = a;
    }
    /* the leg monitor: a leg declared limited held before and after the limits (its constraint the last word: what
     * the SAS cannot execute otherwise) */
    int legs = c->leg_mon && leg_maps(c, raw, &Q, track) == FSS_OK;
    if (legs && !c->leg_fault && c->leg_have) leg_detect(c);
    if (legs && c->leg_fault) leg_hold(c, u);
    /* the limits; the filter and the delay/servo model below get the command as applied (the
     * observer-based anti-windup: no estimate or model state winds up on commands never executed) */
    int sat = saturate(c, meas, u);
    if (sat) c->saturated++;
    if (legs && c->leg_fault) leg_hold(c, u);
    /* the integral advances with this step's reading (x_{n+1} = x_n + T y_n), held while the command is limited
     * (conditional integration: no wind-up on commands never executed) */
    if (c->ni && !sat && age < c->Lb + c->pose_steps) /* (and while poses come: a lost pose's reading is stale) */
        for (int k = 0; k < 3; k++) c->xi[k] += c->T * yt[k];
    /* what the SAS will execute over this step (the sim's delay and servo, see actuate()) */
    double cd[NU], e[NU];
    memcpy(cd, nd > 0 ? c->cbuf[nd - 1] : u, sizeof cd);
    for (int k = 0; k < NU; k++) e[k] = c->e_prev[k] + c->alpha * (cd[k] - c->e_prev[k]);
    if (legs) { /* the leg monitor's: the design model's own delay (not a longer one the design assumes) */
        const double *c0 = c->leg_d0 > 0 ? c->cbuf[c->leg_d0 - 1] : u;
        for (int k = 0; k < NU; k++) c->leg_e[k] += c->alpha * (c0[k] - c->leg_e[k]);
    }
    for (int s2 = nd - 1; s2 > 0; s2--) memcpy(c->cbuf[s2], c->cbuf[s2 - 1], sizeof c->cbuf[s2]);
    if (nd > 0) memcpy(c->cbuf[0], u, sizeof u);
    memcpy(c->e_prev, e, sizeof e);
    c->leg_have = legs;
    if (legs) /* each leg's rate now, and its acceleration expected from what is executed next */
        for (int i = 0; i < 6; i++) {
            double a = c->leg_c[i];
            for (int k = 0; k < NU; k++) a += c->leg_J[i][k] * c->leg_e[k];
            c->leg_a[i] = a, c->leg_ld[i] = c->leg_L[i];
        }
    memcpy(slot->known, z + 12, 12 * sizeof(double));
    memcpy(slot->known + 12, e, sizeof e);
    memcpy(cmd->a_mps2, u, 3 * sizeof(double));
    memcpy(cmd->e_radps2, u + 3, 3 * sizeof(double));
    if (track) { /* back from the design's SAS frame to the actual one */
        v3_store(m3_tmulv(Q, v3_load(u)), cmd->a_mps2);
        v3_store(m3_tmulv(Q, v3_load(u + 3)), cmd->e_radps2);
    }
    c->n++;
}

static int ops_copy(void *dst, const void *src) { return fss_lqg_copy(dst, src); }
static int ops_state_size(const void *ctx) { return fss_lqg_state_size(ctx); }
static void ops_state_io(void *ctx, double *x, int set) { fss_lqg_state_io(ctx, x, set); }
static long ops_saturated(const void *ctx) { return fss_lqg_saturated_steps(ctx); }
static void ops_free(void *ctx) { fss_lqg_free(ctx); }
static void ops_pose_stats(const void *ctx, fss_lqg_pose_stats *out) { fss_lqg_pose_stats_get(ctx, out); }
const ctrl_ops lqg_ctrl_ops = {lqg_init,      ops_copy, ops_state_size, ops_state_io,
                               ops_saturated, ops_free, ops_pose_stats, lqg_steady};

/* the memory through fss_controller's state callbacks: fss_lqg_state_io's */
static int pub_state_size(const void *ctx) { return fss_lqg_state_size(ctx); }
static void pub_get_state(const void *ctx, double *x) { fss_lqg_state_io((fss_lqg *)ctx, x, 0); /* reads only */ }
static void pub_set_state(void *ctx, const double *x) { fss_lqg_state_io(ctx, (double *)x, 1); /* writes ctx only */ }

fss_controller fss_lqg_controller(fss_lqg *c)
{
    fss_controller k = {fss_control_name(c->m->def.control.kind), ctrl_object_init, lqg_update, c, pub_state_size, pub_get_state, pub_set_state};
    return k;
}
