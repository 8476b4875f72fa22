/* The coupled FSS simulation (Sects. 7, 8; fss/sim.h, docs/sim.md): creating one for a truth model
 * and a controller (it never designs one), its inputs (a measured wind, a rotator trajectory, a
 * planned path), copying it, its summary. One step: step.c; the plant it integrates: src/plant/. */
#include "fss/sim.h"

#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fss/cable_analysis.h"
#include "fss/lqg.h"
#include "fss/lumped.h"
#include "fss/plan.h"
#include "math/rotation.h"
#include "sim/inputs.h"
#include "sim/sim_internal.h"

/* The arena: the pose history, the delayed commands, the jitter's queue of poses and the lumped chains
 * (state, stage state, the four stages' derivatives) in one allocation, copied whole by fss_sim_copy. */
static int arena_init(fss_sim *s)
{
    size_t nh = 6 * (size_t)s->hist_n, nd = sizeof(fss_sas_command) / sizeof(double) * (size_t)s->cmd_hist_n;
    size_t nq = 8 * (size_t)s->pose_queue_n, nc = s->P.nc;
    s->arena_n = nh + nd + nq + 6 * nc;
    if (!(s->arena = calloc(s->arena_n, sizeof *s->arena))) return FSS_ERR_NOMEM;
    s->hist = (double(*)[6])s->arena;
    s->cmd_hist = (fss_sas_command *)(void *)(s->arena + nh);
    s->pose_queue = (double(*)[8])(s->arena + nh + nd);
    if (nc) {
        s->yc = s->arena + nh + nd + nq;
        s->yct = s->yc + nc;
        for (int k = 0; k < 4; k++) s->kc[k] = s->yc + (2 + k) * nc;
        s->yc_stage = s->yc;
        s->dyc_stage = s->kc[0];
    }
    return FSS_OK;
}

/* Release a simulation's reference to its field (the last one frees it). */
static void field_release(sim_field *f)
{
    if (f && atomic_fetch_sub(&f->refs, 1) == 1) {
        fss_wind_field_free(f->f);
        free(f);
    }
}

/* The mean-wind equilibrium of sim.start = equilibrium (the SAS at nominal, the rigid composite): the
 * wrench of the mean wind (ramp complete) on the cabin at the nominal orientation, Eq. (5) at its point or
 * the field's panels at rest; with lumped cables the platform and the chains together, the chains carrying
 * their own drag in the mean wind too. */
static int start_equilibrium(fss_sim *s, char *err, size_t errlen)
{
    const fss_model *m = s->m;
    fss_rigid_body b = fss_cabin_rigid_body(m);
    fss_platform_state eq;
    double ext[6], R[3][3], z3[3] = {0, 0, 0};
    fss_platform_rotation(m, z3, R);
    if (s->P.field_model) {
        fss_wind_mean_velocity(m, s->P.wpts, s->P.npts, 1e30, s->P.wV);
        fss_wind_cabin_wrench(m, s->P.wpts, s->P.ncab, s->P.wV, CM33(R), z3, z3, ext);
    } else {
        double Fm = fss_wind_force(m, 1e30, 0.0); /* mean force, ramp complete */
        double Fv[3] = {Fm * m->wind.direction[0], Fm * m->wind.direction[1], Fm * m->wind.direction[2]};
        fss_wrench_at_point(CM33(R), m->def.wind.application_point_m, Fv, ext);
    }
    int st;
    if (s->P.lumped) {
        if (s->P.field_model)
            fss_lumped_set_wind_velocities(s->P.lumped, s->P.wV + 3 * (size_t)s->P.ncab);
        else
            fss_lumped_set_wind(s->P.lumped, 1e30, 0.0);
        st = fss_lumped_equilibrium(s->P.lumped, &b, ext, &eq, s->yc, err, errlen);
        /* (each evaluation sets the chains' wind again) */
        if (!s->P.field_model) fss_lumped_set_wind(s->P.lumped, 0.0, 0.0);
    } else {
        st = fss_cable_equilibrium(m, &b, ext, &eq, NULL, NULL, err, errlen);
    }
    if (!st) fss_platform_state_pack(&eq, s->st.y + PY_T);
    if (st && err) { /* the field that asked for it, then why */
        char why[400];
        snprintf(why, sizeof why, "%s", err);
        snprintf(err, errlen, "sim.start=equilibrium: no static equilibrium under the mean wind at the nominal pose (%s); "
                 "sim.start=rest starts the run at rest there instead", why);
    }
    return st;
}

int fss_sim_create(const fss_model *m, const fss_controller *controller, fss_sim **out, char *err, size_t errlen)
{
    *out = NULL;
    fss_sim *s = calloc(1, sizeof *s);
    if (!s) return FSS_ERR_NOMEM;
    s->m = m;
    /* what the controller's law asks of the simulation, from its design model (without a controller
     * the built-in law of m): 'none' never moves the SAS (the cabin may be locked), and the kinematic
     * law's continuous mode is the ideal compensation (the SAS pose follows the true platform) */
    int law = controller ? fss_builtin_kind(controller) : m->def.control.kind == FSS_CONTROL_USER ? -1 : m->def.control.kind;
    const fss_model *design = !controller ? m : law >= 0 ? ((const fss_builtin_ctx *)controller->ctx)->m : NULL;
    int continuous = law == FSS_CONTROL_KINEMATIC && design->def.control.kinematic_mode == FSS_KIN_CONTINUOUS;
    if (continuous && m->def.sas.leg_saturated) {
        if (err)
            snprintf(err, errlen, "sas.leg_saturated=%d: a saturated leg limits the acceleration the SAS executes, and "
                     "control.kinematic_mode=continuous (the ideal compensation: the SAS pose follows the platform) "
                     "executes none; use another mode or controller, or sas.leg_saturated=0", m->def.sas.leg_saturated);
        fss_sim_free(s);
        return FSS_ERR_INVALID;
    }
    int st = plant_init(&s->P, m, continuous, err, errlen);
    if (st) {
        fss_sim_free(s);
        return st;
    }
    plant_in_init(&s->P, &s->st.in);
    /* the controller, never designed here: a built-in law runs in the simulation's own memory (bctx,
     * copied with the state), any other as given */
    if (!controller && fss_control_model_based(m->def.control.kind)) {
        if (err)
            snprintf(err, errlen, "control.kind=lqg: a simulation runs the controller it is given and designs none: pass "
                                  "fss_model_controller's (fss/design.h), or create it with fss_model_sim_create");
        fss_sim_free(s);
        return FSS_ERR_INVALID;
    }
    if (!controller) {
        s->ctrl = fss_builtin_controller(m, &s->st.bctx);
    } else if (law >= 0) { /* (a controller of fss_builtin_controller) */
        s->st.bctx = *(const fss_builtin_ctx *)controller->ctx;
        s->ctrl = *controller;
        s->ctrl.ctx = &s->st.bctx;
    } else {
        s->ctrl = *controller;
    }
    s->ctrl_ops = ctrl_ops_of(&s->ctrl);
    if (s->ctrl.init) s->ctrl.init(s->ctrl.ctx, m);
    st = fss_wind_gen_create(m, m->def.sim.seed, m->def.sim.dt_s, m->def.sim.duration_s, &s->wind);
    if (st) {
        if (err) snprintf(err, errlen, "cannot create the wind generator: %s", fss_status_string(st));
        fss_sim_free(s);
        return st;
    }
    if (s->P.field_model) { /* the run's 3-D field at the plant's points, generated once (all its memory here) */
        s->field = calloc(1, sizeof *s->field);
        st = s->field ? fss_wind_field_create(m, m->def.sim.seed, s->P.wpts, s->P.npts, m->def.sim.duration_s, &s->field->f,
                                              err, errlen)
                      : FSS_ERR_NOMEM;
        if (st) {
            if (err && st == FSS_ERR_NOMEM) snprintf(err, errlen, "wind.model=field: out of memory for the field");
            free(s->field);
            s->field = NULL;
            fss_sim_free(s);
            return st;
        }
        atomic_init(&s->field->refs, 1);
        plant_set_wind_field(&s->P, s->field->f);
    }
    s->rng = gsl_rng_alloc(gsl_rng_mt19937);
    s->rng_imp = gsl_rng_alloc(gsl_rng_mt19937);
    /* the pose history covers the latency and, with jitter, its largest extra and the queue's wait (at most
     * one pose is delivered a step); the command ring the computation delay and the transport delay (one
     * more command with a fraction of a step) */
    const fss_timing_model *tm = &m->timing;
    int jit = tm->pose_jitter_steps;
    s->pose_queue_n = jit > 0 ? 2 * (jit / tm->pose_period_steps + 2) : 0;
    s->hist_n = tm->pose_latency_steps + 1 + (jit > 0 ? jit + s->pose_queue_n : 0);
    s->cmd_hist_n = tm->delay_steps + tm->transport_steps + (tm->transport_frac > 0) + 1;
    if (!s->rng || !s->rng_imp || arena_init(s)) {
        fss_sim_free(s);
        return FSS_ERR_NOMEM;
    }
    gsl_rng_set(s->rng, (unsigned long)(m->def.sim.seed * 2654435761u + 12345u));
    gsl_rng_set(s->rng_imp, (unsigned long)(m->def.sim.seed * 2246822519u + 3266489917u));
    const fss_sensor_def *sd = &m->def.sensors;
    memcpy(s->st.acc_bias, sd->accel_bias_mps2, 3 * sizeof(double));
    memcpy(s->st.acc_bias + 3, sd->gyro_bias_radps, 3 * sizeof(double));
    for (int i = 0; i < 3; i++) { /* (added only where set: the same bits without) */
        if (sd->accel_bias_unmodelled_mps2[i] != 0) s->st.acc_bias[i] += sd->accel_bias_unmodelled_mps2[i];
        if (sd->gyro_bias_unmodelled_radps[i] != 0) s->st.acc_bias[3 + i] += sd->gyro_bias_unmodelled_radps[i];
    }
    /* the triads: reading = diag(scale) exp([theta]x)^T x, applied only where not ideal */
    const double *sc[2] = {sd->accel_scale_factor, sd->gyro_scale_factor}, *th[2] = {sd->accel_misalignment_rad, sd->gyro_misalignment_rad};
    for (int q = 0; q < 2; q++) {
        int ideal = 1;
        for (int i = 0; i < 3; i++) ideal &= sc[q][i] == 1.0 && th[q][i] == 0.0;
        m3 R = rot_exp(v3_load(th[q]));
        double (*M)[3] = q ? s->Mg : s->Ma;
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) M[i][j] = sc[q][i] * R.m[j][i];
        *(q ? &s->triad_g : &s->triad_a) = !ideal;
    }
    for (int k = 0; k < 6; k++) s->act_gain |= m->def.sas.actuator_gain[k] != 1.0;
    plant_state_nominal(&s->P, s->st.y);
    /* the built-in 'none' controller never moves the SAS and the rotator stays put (until a
     * trajectory is set): the cabin is locked, one rigid body with the platform */
    s->st.locked = law == FSS_CONTROL_NONE && !continuous && m->def.cable.model != FSS_CABLE_LUMPED; /* the chains enter in evaluate() only */
    if (s->st.locked && (st = plant_lock(&s->P, &s->st.in, s->st.y + PY_SAS_T))) {
        if (err) snprintf(err, errlen, "the locked cabin: %s", fss_status_string(st));
        fss_sim_free(s);
        return st;
    }
    if (m->def.sim.start == FSS_START_EQUILIBRIUM && (st = start_equilibrium(s, err, errlen))) {
        fss_sim_free(s);
        return st;
    }
    if (s->P.lumped && m->def.sim.start != FSS_START_EQUILIBRIUM) { /* the chains start in static equilibrium with
                                                                       the platform's initial pose */
        fss_platform_state p;
        fss_platform_state_unpack(s->st.y + PY_T, &p);
        if ((st = fss_lumped_static(s->P.lumped, &p, s->yc, err, errlen))) {
            fss_sim_free(s);
            return st;
        }
    }
    for (int k = 0; k < s->hist_n; k++) { /* the pose history: the initial pose */
        memcpy(s->hist[k], s->st.y + PY_T, 3 * sizeof(double));
        memcpy(s->hist[k] + 3, s->st.y + PY_PHI, 3 * sizeof(double));
    }
    s->st.diverged_at = NAN;
    s->st.min_T = INFINITY;
    for (int i = 0; i < 3; i++) s->st.meas.ref_R[i][i] = 1.0;
    for (int k = 0; k < 3; k++) s->st.first_limit_at[k] = NAN;
    s->st.detail = 1;
    *out = s;
    return FSS_OK;
}

void fss_sim_free(fss_sim *s)
{
    if (!s) return;
    fss_wind_gen_free(s->wind);
    field_release(s->field);
    if (s->own_ctrl && s->ctrl_ops && s->ctrl_ops->free) s->ctrl_ops->free(s->ctrl.ctx);
    if (s->rng) gsl_rng_free(s->rng);
    if (s->rng_imp) gsl_rng_free(s->rng_imp);
    free(s->arena);
    fss_series_free(&s->wind_series);
    fss_series_free(&s->ab);
    fss_series_free(&s->trk);
    plant_free(&s->P);
    free(s);
}

int fss_sim_set_rotator_trajectory(fss_sim *s, int n, const double *t_s, const double (*ab)[6], char *err, size_t errlen)
{
    if (s->P.continuous) {
        if (err) snprintf(err, errlen, "rotator trajectory: not available with the ideal (continuous) kinematic compensation");
        return FSS_ERR_INVALID;
    }
    int st = fss_series_set(&s->ab, n, 6, t_s, &ab[0][0], "rotator trajectory", err, errlen);
    if (!st) rotator_at(s, fss_sim_time(s));
    if (!st) s->st.locked = 0; /* the rotator moves: the full cabin from now on */
    return st;
}

/* Drive sides (fss/lumped.h): at rest the span takes s_j = (T_1,j - Td0_j) / kd_j of cable over the pulley
 * from the drive side, Td0_j the first element's tension at the nominal pose. Where the planned pose's
 * tension at the tower differs from the nominal pose's, the span would be longer by that much than the
 * winch's length: the winches pay out s_j less, so that the span is the pose's (the catenary's tension at
 * the anchor end T_A in both: the chains' own first-element tension differs from it by O(1/n), the same
 * at both poses to first order). *out: a copy of p with those lengths (allocated). */
static int drive_payout(const fss_sim *s, int n, const fss_track_point *p, fss_track_point **out, char *err,
                        size_t errlen)
{
    const fss_model *m = s->m;
    double kd[6], zero[3] = {0};
    fss_lumped_drive_stiffness(s->P.lumped, kd);
    fss_cable_inverse nom, inv;
    int st = fss_cable_inverse_statics(m, m->def.cable.nominal_position_m, zero, m->def.cabin.theta_a_rad,
                                       m->def.cabin.theta_b_rad, &nom, err, errlen);
    fss_track_point *q = st ? NULL : malloc((size_t)n * sizeof *q);
    if (!st && !q) st = FSS_ERR_NOMEM;
    for (int i = 0; i < n && !st; i++) {
        q[i] = p[i];
        st = fss_cable_inverse_statics(m, p[i].platform_m, p[i].platform_phi_rad, p[i].theta_a_rad, p[i].theta_b_rad,
                                       &inv, err, errlen);
        /* (tension_phys_max_N: the anchor end's, the towers' tops being above the platform) */
        for (int j = 0; j < 6 && !st; j++)
            q[i].unstretched_m[j] -= (inv.tension_phys_max_N[j] - nom.tension_phys_max_N[j]) / kd[j];
    }
    if (st) {
        free(q);
        q = NULL;
    }
    *out = q;
    return st;
}

/* The platform's acceleration (r: {a; eps}) at the pose offset q (position, rotation vector) from the state
 * x0 of track_equilibrium: the chains (lumped) first in static equilibrium with that pose under their mean
 * drag, then the plant's own evaluation with the mean wind. x: the evaluated state (and chains). */
typedef struct {
    fss_sim *s;
    plant_in in;
    double F;              /* the scalar model's mean force (N; 0 with the field) */
    const double *x0;      /* the state on the plan's pose */
    double *x, *dx;        /* PY_N + nc each */
    eval_out *o;
} track_eq;

static int track_eq_residual(track_eq *c, const double q[6], double r[6], char *err, size_t errlen)
{
    fss_plant *P = &c->s->P;
    memcpy(c->x, c->x0, PY_N * sizeof *c->x);
    for (int i = 0; i < 3; i++) c->x[PY_T + i] += q[i], c->x[PY_PHI + i] += q[3 + i];
    int st = FSS_OK;
    if (P->lumped) {
        fss_platform_state p;
        fss_platform_state_unpack(c->x + PY_T, &p);
        if (P->field_model) {
            fss_wind_mean_velocity(P->m, P->wpts, P->npts, 1e30, P->wV);
            fss_lumped_set_wind_velocities(P->lumped, P->wV + 3 * (size_t)P->ncab);
        } else {
            fss_lumped_set_wind(P->lumped, 1e30, 0.0);
        }
        st = fss_lumped_static(P->lumped, &p, c->x + PY_N, err, errlen);
    }
    fss_sas_command cmd;
    memset(&cmd, 0, sizeof cmd);
    if (!st && (st = fss_plant_derivative(P, &c->in, 1e30, c->x, &cmd, c->F, c->dx, c->o)))
        snprintf(err, errlen, "the plant's evaluation: %s", fss_status_string(st));
    if (!st)
        for (int i = 0; i < 3; i++) r[i] = c->dx[PY_V + i], r[3 + i] = c->dx[PY_W + i];
    for (int i = 0; i < 6 && !st; i++)
        if (!isfinite(r[i])) st = FSS_ERR_SINGULAR, snprintf(err, errlen, "the platform's acceleration is not finite");
    return st;
}

/* The merit of a residual: the largest acceleration, the angular ones at 10 m. */
static double track_eq_merit(const double r[6])
{
    double f = 0;
    for (int i = 0; i < 6; i++) f = fmax(f, fabs(r[i]) * (i < 3 ? 1.0 : 10.0));
    return f;
}

/* sim.start = equilibrium on a track: the platform at rest where the mean wind (ramp complete, no turbulence:
 * what start_equilibrium balances on a fixed target) balances the cables and the weights, with the winches at
 * the plan's first lengths, the rotator at its first angles (at rest) and the SAS at nominal; with lumped
 * cables the chains and the drive sides' pulley nodes in static equilibrium with it, carrying their own mean
 * drag. Newton on the platform's pose from the plan's (where the model's statics put it without wind), on the
 * plant's own evaluation (fss_plant_derivative: the full cabin at rest): the residual is the platform's
 * acceleration, below 1e-9 g (a wrench of 1e-9 of the weight), the Jacobian by forward differences. The
 * state s->st.y on the plan's pose in, the equilibrium out (and the chains' s->yc). */
static int track_equilibrium(fss_sim *s, char *err, size_t errlen)
{
    const fss_model *m = s->m;
    fss_plant *P = &s->P;
    const size_t nx = PY_N + P->nc;
    track_eq c = {.s = s, .in = s->st.in, .x0 = s->st.y};
    c.x = calloc(2 * nx, sizeof *c.x);
    c.o = calloc(1, sizeof *c.o); /* (its stage zeroed before the first evaluation) */
    if (!c.x || !c.o) {
        free(c.x);
        free(c.o);
        return FSS_ERR_NOMEM;
    }
    c.dx = c.x + nx;
    c.in.ab[1] = c.in.ab[2] = c.in.ab[4] = c.in.ab[5] = 0.0; /* the rotator at rest */
    memset(c.in.winch_a, 0, sizeof c.in.winch_a);
    memset(c.in.ext_wrench, 0, sizeof c.in.ext_wrench);
    c.in.gust_mps = 0.0;
    c.in.still_air = c.in.wind_lin = 0;
    c.in.wind_mean = 1;
    c.F = P->field_model ? 0.0 : fss_wind_force(m, 1e30, 0.0); /* the mean force, ramp complete */
    const double g = sqrt(m->def.gravity_mps2[0] * m->def.gravity_mps2[0] + m->def.gravity_mps2[1] * m->def.gravity_mps2[1] +
                          m->def.gravity_mps2[2] * m->def.gravity_mps2[2]);
    const double tol = 1e-9 * (g > 0 ? g : 9.81), hq = 1e-6; /* (m, rad: forward differences) */
    double q[6] = {0}, r[6], f = INFINITY;
    char why[400] = "";
    int st = track_eq_residual(&c, q, r, why, sizeof why), it = 0;
    if (!st) f = track_eq_merit(r);
    for (; !st && f > tol && it < 40; it++) {
        mat6 J;
        for (int k = 0; k < 6 && !st; k++) {
            double qk[6], rk[6];
            memcpy(qk, q, sizeof qk);
            qk[k] += hq;
            st = track_eq_residual(&c, qk, rk, why, sizeof why);
            for (int i = 0; i < 6; i++) J.a[i][k] = (rk[i] - r[i]) / hq;
        }
        double dq[6], mr[6];
        for (int i = 0; i < 6; i++) mr[i] = -r[i];
        if (!st && mat6_solve(&J, mr, dq)) {
            snprintf(why, sizeof why, "the platform's stiffness is singular there (slack cables?)");
            st = FSS_ERR_SINGULAR;
        }
        /* the full step, halved while the residual does not decrease */
        double lam = 1.0, qn[6], rn[6], fn = INFINITY;
        for (int k = 0; k < 30 && !st; k++, lam *= 0.5) {
            for (int i = 0; i < 6; i++) qn[i] = q[i] + lam * dq[i];
            st = track_eq_residual(&c, qn, rn, why, sizeof why);
            if (!st && (fn = track_eq_merit(rn)) < f) break;
        }
        if (st) break;
        if (!(fn < f)) break; /* no descent: reported below */
        memcpy(q, qn, sizeof q);
        memcpy(r, rn, sizeof r);
        f = fn;
    }
    if (!st && !(f <= tol)) {
        snprintf(why, sizeof why, "Newton on the platform's pose did not converge (acceleration %.3g m/s^2 after %d steps)",
                 f, it);
        st = FSS_ERR_NOCONV;
    }
    if (!st) st = track_eq_residual(&c, q, r, why, sizeof why); /* the chains at the solution */
    if (st) {
        if (err)
            snprintf(err, errlen, "sim.start=equilibrium: no static equilibrium under the mean wind at the plan's first "
                     "pose (%s); sim.start=rest starts the run at rest on that pose instead", why);
    } else {
        memcpy(s->st.y + PY_T, c.x + PY_T, 6 * sizeof(double)); /* (at rest: the velocities stay zero) */
        if (P->nc) memcpy(s->yc, c.x + PY_N, P->nc * sizeof *s->yc);
        if (P->lumped && !P->field_model) fss_lumped_set_wind(P->lumped, 0.0, 0.0); /* (each evaluation sets it again) */
    }
    free(c.x);
    free(c.o);
    return st;
}

int fss_sim_set_track(fss_sim *s, int n, const fss_track_point *p, char *err, size_t errlen)
{
    const fss_model *m = s->m;
    const char *why = NULL;
    if (s->st.n != 0) why = "a track must be set before the first step";
    else if (s->P.perturbation)
        why = "cable.convention=perturbation: its tensions are changes about the nominal pose and mean nothing far "
              "from it; tracking needs cable.convention=pretensioned (the physical preset)";
    else if (s->P.continuous) why = "control.kinematic_mode=continuous (the ideal compensation) does not follow a moving target";
    else if (s->ab.n) why = "a rotator trajectory is already set: the plan drives the rotator";
    else if (n < 2) why = "a track needs at least 2 samples";
    else if (!s->P.lumped && fss_cable_has_drive(m))
        why = "cable.drive_length_m > 0 with straight cables: the winches' lengths are the spans' and the plan's inverse "
              "statics has no drive side; track with cable.model=lumped (the pulley node takes the drive side)";
    if (why) {
        if (err) snprintf(err, errlen, "track: %s", why);
        return FSS_ERR_INVALID;
    }
    double dL[6] = {0}; /* lumped: the chains' own lengths differ from the catenary's by O(1/n^2) */
    if (s->P.lumped) {
        fss_lumped_lengths(s->P.lumped, dL);
        for (int j = 0; j < 6; j++) dL[j] -= m->cable.unstretched_m[j];
    }
    fss_track_point *pd = NULL; /* with drive sides: the points with the winches' lengths */
    int st = s->P.lumped && fss_lumped_drive(s->P.lumped) ? drive_payout(s, n, p, &pd, err, errlen) : FSS_OK;
    if (!st) st = fss_track_from_points(n, pd ? pd : p, dL, &s->trk, err, errlen);
    free(pd);
    if (st) return st;
    s->st.in.tracking = 1;
    s->st.locked = 0; /* the rotator moves: the full cabin */
    rotator_at(s, 0.0);
    /* at rest on the first pose, the winches at its lengths, the SAS at nominal (sim.start = rest), or from there
     * at the mean wind's static equilibrium with the same lengths, angles and SAS (sim.start = equilibrium) */
    double *y = s->st.y;
    memset(y, 0, sizeof s->st.y);
    memcpy(y + PY_T, s->st.ref + FSS_TRK_T, 3 * sizeof(double));
    memcpy(y + PY_PHI, s->st.ref + FSS_TRK_PHI, 3 * sizeof(double));
    memcpy(y + PY_SAS_T, m->def.sas.nominal_position_m, 3 * sizeof(double));
    memcpy(y + PY_WINCH, s->st.ref + FSS_TRK_L0, 6 * sizeof(double));
    if (s->P.lumped) fss_lumped_set_lengths(s->P.lumped, s->st.y + PY_WINCH);
    if (m->def.sim.start == FSS_START_EQUILIBRIUM) {
        if ((st = track_equilibrium(s, err, errlen))) return st;
    } else if (s->P.lumped) {
        fss_platform_state ps;
        fss_platform_state_unpack(s->st.y + PY_T, &ps);
        st = fss_lumped_static(s->P.lumped, &ps, s->yc, err, errlen);
        if (st) return st;
    }
    for (int k = 0; k < s->hist_n; k++) memcpy(s->hist[k], y + PY_T, 6 * sizeof(double)); /* (t and phi) */
    return FSS_OK;
}

int fss_sim_set_wind_series(fss_sim *s, int n, const double *t_s, const double *value, int is_speed, char *err,
                            size_t errlen)
{
    if (s->P.field_model) {
        if (err)
            snprintf(err, errlen, "wind.model=field: the wind is the run's 3-D field; a measured series (force or speed at "
                                  "one point) replaces only the scalar model (wind.model=scalar)");
        return FSS_ERR_INVALID;
    }
    int st = fss_series_set(&s->wind_series, n, 1, t_s, value, "wind series", err, errlen);
    if (!st) s->st.wind_is_speed = is_speed;
    return st;
}

const char *fss_diverged_reason_name(int reason)
{
    static const char *const names[] = {"none",        "non_finite",    "terminal_error", "platform_offset",
                                        "sas_workspace", "leg_stroke", "singular"};
    return reason >= 0 && reason <= FSS_DIVERGED_SINGULAR ? names[reason] : "unknown";
}

const char *fss_limit_name(int index)
{
    static const char *const names[] = {"sas_workspace", "leg_stroke", "leg_force"};
    return index >= 0 && index < 3 ? names[index] : "unknown";
}

const fss_sim_record *fss_sim_last(const fss_sim *s) { return &s->st.rec; }

void fss_sim_get_summary(const fss_sim *s, fss_sim_summary *o)
{
    memset(o, 0, sizeof *o);
    double n = s->st.ns > 0 ? (double)s->st.ns : 1.0;
    o->steps = s->st.ns;
    o->t_end_s = (double)s->st.n * s->m->def.sim.dt_s;
    o->terminal_error_rms_m = sqrt(s->st.sum_e2 / n);
    o->terminal_error_max_m = s->st.max_e;
    for (int i = 0; i < 3; i++) {
        o->terminal_error_rms_xyz_m[i] = sqrt(s->st.sum_exyz2[i] / n);
        o->platform_offset_max_xyz_m[i] = s->st.max_off_xyz[i];
    }
    o->pointing_error_rms_arcmin = sqrt(s->st.sum_p2 / n);
    o->pointing_error_max_arcmin = s->st.max_p;
    o->platform_offset_max_m = s->st.max_off;
    o->sas_displacement_max_m = s->st.max_sas;
    o->leg_force_max_N = s->st.max_F;
    o->leg_force_deviation_max_N = s->st.max_dF;
    o->cable_slack_steps = s->st.slack_steps;
    o->workspace_violations = s->st.limit_steps;
    for (int k = 0; k < 3; k++) {
        o->limit_steps[k] = s->st.limit_kind_steps[k];
        o->first_limit_at_s[k] = s->st.first_limit_at[k];
    }
    o->winch_speed_max_mps = s->st.max_winch_v;
    o->winch_accel_max_mps2 = s->st.max_winch_a;
    o->cable_tension_min_N = s->st.ns ? s->st.min_T : NAN;
    o->cable_tension_max_N = s->st.ns ? s->st.max_T : NAN;
    o->tracking = s->st.in.tracking;
    o->diverged = s->st.diverged;
    o->diverged_reason = s->st.diverged_reason;
    o->diverged_at_s = s->st.diverged ? s->st.diverged_at : NAN;
    o->command_saturated_steps = s->ctrl_ops && s->ctrl_ops->saturated_steps ? s->ctrl_ops->saturated_steps(s->ctrl.ctx) : 0;
    /* the poses: what the sensor did, and what the controller's estimator did with them */
    o->poses_sampled = s->st.poses_sampled;
    o->poses_lost = s->st.poses_lost;
    o->poses_delivered = s->st.poses_delivered;
    o->pose_fusion_lost_s = o->pose_fusion_gap_max_s = o->alignment_s = o->leg_fault_detected_at_s = o->leg_fault_limit_mps =
        o->leg_shortfall_max_s = NAN;
    for (int k = 0; k < 3; k++) o->alignment_accel_bias_mps2[k] = o->alignment_gyro_bias_radps[k] = NAN;
    if (s->ctrl_ops && s->ctrl_ops->pose_stats) {
        fss_lqg_pose_stats ps;
        s->ctrl_ops->pose_stats(s->ctrl.ctx, &ps);
        o->pose_estimator = 1;
        o->poses_fused = ps.fused;
        o->poses_late = ps.late;
        o->poses_dropped = ps.dropped;
        o->poses_before_start = ps.before_start;
        o->pose_fusion_lost_s = ps.fusion_lost_s;
        o->pose_fusion_gap_max_s = ps.fusion_gap_max_s;
        o->alignment_s = ps.alignment_s;
        memcpy(o->alignment_accel_bias_mps2, ps.alignment_accel_bias_mps2, sizeof ps.alignment_accel_bias_mps2);
        memcpy(o->alignment_gyro_bias_radps, ps.alignment_gyro_bias_radps, sizeof ps.alignment_gyro_bias_radps);
        o->leg_fault_detected = ps.leg_fault_detected;
        o->leg_fault_detected_at_s = ps.leg_fault_detected_at_s;
        o->leg_fault_limit_mps = ps.leg_fault_limit_mps;
        o->leg_shortfall_max_s = ps.leg_shortfall_max_s;
    }
    /* the truth's faults */
    o->pose_outage_events = s->st.pose_outage_events;
    o->poses_lost_outage = s->st.poses_lost_outage;
    o->leg_saturated_steps = s->st.leg_sat_steps;
    o->leg_saturation_events = s->st.leg_sat_events;
}

void fss_sim_work(const fss_sim *s, double work_J[4]) { memcpy(work_J, s->st.y + PY_WORK, 4 * sizeof(double)); }

double fss_sim_time(const fss_sim *s) { return (double)s->st.n * s->m->def.sim.dt_s; }

void fss_sim_platform(const fss_sim *s, fss_platform_state *out) { fss_platform_state_unpack(s->st.y + PY_T, out); }

int fss_sim_cable_nodes(const fss_sim *s, double *xyz_m)
{
    if (!s->P.lumped) return 0;
    int n = fss_lumped_nodes(s->P.lumped);
    if (xyz_m) memcpy(xyz_m, s->yc, (size_t)(18 * n) * sizeof *xyz_m); /* positions first (fss/lumped.h) */
    return n;
}

void fss_sim_sas(const fss_sim *s, double tP_m[3], double rho_rad[3], double vP_mps[3], double wP_radps[3])
{
    memcpy(tP_m, s->st.y + PY_SAS_T, 3 * sizeof(double));
    memcpy(rho_rad, s->st.y + PY_SAS_RHO, 3 * sizeof(double));
    memcpy(vP_mps, s->st.y + PY_SAS_V, 3 * sizeof(double));
    memcpy(wP_radps, s->st.y + PY_SAS_W, 3 * sizeof(double));
}

long fss_sim_total_steps(const fss_sim *s) { return s->m->timing.steps; }

void fss_sim_set_detail(fss_sim *s, int detail) { s->st.detail = detail; }

int fss_sim_copy(fss_sim *dst, const fss_sim *src)
{
    /* the same setup: model, controller kind, arena layout, locked cabin (plant_lock) */
    if (dst->m != src->m || dst->arena_n != src->arena_n || dst->hist_n != src->hist_n || dst->ctrl_ops != src->ctrl_ops ||
        (src->st.locked && !dst->st.locked && !dst->P.lock_ready))
        return FSS_ERR_INVALID;
    if (src->ctrl_ops && src->ctrl_ops->copy) { /* a library controller's run state, by the controller */
        int stq = src->ctrl_ops->copy(dst->ctrl.ctx, src->ctrl.ctx);
        if (stq) return stq;
    }
    /* the owned objects: input series, wind generator (all that may fail first), RNG */
    fss_series ws = {0}, ab = {0}, trk = {0};
    int st = src->wind_series.n ? fss_series_set(&ws, src->wind_series.n, 1, src->wind_series.t, src->wind_series.v,
                                                 "wind series", NULL, 0) : FSS_OK;
    if (!st && src->ab.n) st = fss_series_set(&ab, src->ab.n, 6, src->ab.t, src->ab.v, "rotator trajectory", NULL, 0);
    if (!st && src->trk.n) st = fss_series_set(&trk, src->trk.n, src->trk.ncol, src->trk.t, src->trk.v, "track", NULL, 0);
    if (!st) st = fss_wind_gen_copy(dst->wind, src->wind);
    if (!st && (!dst->field) != (!src->field)) st = FSS_ERR_INVALID;
    if (st) {
        fss_series_free(&ws);
        fss_series_free(&ab);
        fss_series_free(&trk);
        return st;
    }
    fss_series_free(&dst->wind_series);
    fss_series_free(&dst->ab);
    fss_series_free(&dst->trk);
    dst->wind_series = ws, dst->ab = ab, dst->trk = trk;
    gsl_rng_memcpy(dst->rng, src->rng);
    gsl_rng_memcpy(dst->rng_imp, src->rng_imp);
    if (src->field && dst->field != src->field) { /* the immutable field: shared, not copied */
        atomic_fetch_add(&src->field->refs, 1);
        field_release(dst->field);
        dst->field = src->field;
        plant_set_wind_field(&dst->P, dst->field->f);
    }
    /* every plain value of the run, and the arena (pose history, delayed commands, lumped chains) */
    dst->st = src->st;
    memcpy(dst->arena, src->arena, src->arena_n * sizeof *src->arena);
    return FSS_OK;
}

int fss_sim_run(const fss_model *m, const fss_controller *controller, fss_sim_summary *summary,
                void (*on_step)(const fss_sim_record *rec, void *user), void *user, char *err, size_t errlen)
{
    fss_sim *s;
    int st = fss_sim_create(m, controller, &s, err, errlen);
    if (st) return st;
    while (fss_sim_step(s))
        if (on_step) on_step(&s->st.rec, user);
    if (summary) fss_sim_get_summary(s, summary);
    fss_sim_free(s);
    return FSS_OK;
}

/* ---- hooks for the linear analysis (sim_internal.h) ---- */
void fss_sim_own_controller_(fss_sim *s) { s->own_ctrl = 1; }

void fss_sim_set_ext_wrench_(fss_sim *s, const double W[6]) { memcpy(s->st.in.ext_wrench, W, sizeof s->st.in.ext_wrench); }

int fss_sim_set_wind_linear_(fss_sim *s, char *err, size_t errlen)
{
    if (!s->P.field_model) {
        double zero = 0.0, tz = 0.0;
        return fss_sim_set_wind_series(s, 1, &tz, &zero, 0, err, errlen);
    }
    plant_set_wind_field(&s->P, NULL); /* (the field stays owned: a copy shares it, evaluations ignore it) */
    s->st.in.wind_lin = 1;
    return FSS_OK;
}
