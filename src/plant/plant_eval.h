/* The bodies of the plant's evaluations (plant.h): included by the simulation's step (sim/step.c)
 * and by plant.c, so that the step's calls into them stay inlinable (one translation unit, as
 * before the plant had a module of its own). Each function reads the plant P, its inputs in and the
 * state y; the arithmetic is the one the simulation has always done. */
#ifndef FSS_PLANT_PLANT_EVAL_H
#define FSS_PLANT_PLANT_EVAL_H

#include <math.h>
#include <string.h>

#include "fss/cable_analysis.h"
#include "math/rotation.h"
#include "math/rotation_inline.h"
#include "math/vec3x2.h"
#include "plant/plant.h"

#define CM66(a) ((const double(*)[6])(a))

static inline void platform_of(const double y[PY_N], fss_platform_state *p) { fss_platform_state_unpack(y, p); }

/* The cabin motion for platform state p (zero platform acceleration), SAS state sy (the layout's SAS
 * part: SAS_T, SAS_RHO, SAS_V, SAS_W) and the SAS's relative acceleration sas_acc. */
static inline void fill_motion(const fss_plant *P, const plant_in *in, const fss_platform_state *p, const double R[3][3],
                               const double *sy, const double sas_acc[6], fss_cabin_motion *mo, double BRP[3][3],
                               double Jsas[3][3])
{
    const fss_model *m = P->m;
    memset(mo->aC_mps2, 0, sizeof mo->aC_mps2); /* zero platform acceleration */
    memset(mo->eC_radps2, 0, sizeof mo->eC_radps2);
    memset(mo->angP_rad, 0, sizeof mo->angP_rad); /* unless set below */
    memcpy(mo->tC_m, p->t_m, sizeof mo->tC_m);
    memcpy(mo->vC_mps, p->v_mps, sizeof mo->vC_mps);
    memcpy(mo->RC, R, sizeof mo->RC);
    memcpy(mo->wC_radps, p->w_radps, sizeof mo->wC_radps);
    (void)m;
    mo->thA_rad = in->ab[0];
    mo->thA_radps = in->ab[1];
    mo->thA_radps2 = in->ab[2];
    mo->thB_rad = in->ab[3];
    mo->thB_radps = in->ab[4];
    mo->thB_radps2 = in->ab[5];
    memcpy(mo->tP_m, sy + SAS_T, 3 * sizeof(double));
    m3 Re, J; /* rot_exp and, for derivative(), rot_left_jacobian_inv of the rotation vector (the same values) */
    rot_exp_jlinv_inline(v3_load(sy + SAS_RHO), &Re, &J);
    m3_store(J, Jsas);
    /* exp(rho) RP0; with RP0 the identity (the presets' nominal SAS; a zero of either sign) the
     * product is exp(rho) itself, bit for bit (each entry x + (+-0) + (+-0) = x, as exp(rho) has no
     * -0 entry: 1 + ... on the diagonal, +0 + ... off it) */
    const double(*P0)[3] = in->comp.RP0.m;
    int id = 1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) id &= P0[i][j] == (i == j ? 1.0 : 0.0);
    m3 Rrel = id ? Re : m3_mul(Re, in->comp.RP0);
    m3_store(Rrel, BRP);
    if (P->continuous) rot_zyx_angles(Rrel, mo->angP_rad); /* the full inverse dynamics reads the angles */
    memcpy(mo->vP_mps, sy + SAS_V, 3 * sizeof(double));
    memcpy(mo->wP_radps, sy + SAS_W, 3 * sizeof(double));
    memcpy(mo->aP_mps2, sas_acc, 3 * sizeof(double));
    memcpy(mo->eP_radps2, sas_acc + 3, 3 * sizeof(double));
}

/* Platform mass matrix and velocity terms of the cable platform alone (Sect. 4, all terms):
 * fss_platform_mass_matrix's M, from the same rotated inertia as the velocity terms, added to the
 * cabin's reaction inertia Ac: A = Ac + M entry by entry (M's zero entries as + 0.0, the same
 * sums as adding the whole matrix). */
static inline void platform_terms(const fss_plant *P, const double R[3][3], const double w[3], const double Ac[6][6],
                                  mat6 *A, double bias[6])
{
    m3 Rm = m3_load(R);
    double mp = P->platform.mass_kg;
    v3 c = m3_mulv(Rm, v3_load(P->platform.com_m));
    m3 IO = m3_rotate_tensor(Rm, m3_load(P->platform.inertia_kgm2));
    m3 Is = m3_scale(m3_add(IO, m3_transpose(IO)), 0.5); /* exactly symmetric (body_global) */
    m3 mc = m3_scale(m3_skew(c), mp);
    int printed = P->m->def.cable.platform_equation == FSS_EQ_PRINTED;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            A->a[i][j] = Ac[i][j] + (i == j ? mp : 0.0);
            A->a[i][3 + j] = Ac[i][3 + j] + (printed ? 0.0 : -mc.m[i][j]); /* m eps x c = -m [c]x eps */
            A->a[3 + i][j] = Ac[3 + i][j] + mc.m[i][j];                    /* m c x a */
            A->a[3 + i][3 + j] = Ac[3 + i][3 + j] + Is.m[i][j];            /* I_O eps */
        }
    v3 wv = v3_load(w);
    v3 fb = v3_scale(v3_cross(wv, v3_cross(wv, c)), P->platform.mass_kg);
    if (printed) fb = v3_zero();
    v3 mb = v3_cross(wv, m3_mulv(IO, wv));
    v3_store(fb, bias);
    v3_store(mb, bias + 3);
}

/* Eq. (5) with the relative wind (wind.relative_velocity): the force F of the wind alone is turned
 * back into its speed v = sgn(F) sqrt(2 |F| / (rho A)) and the force recomputed from v - u, u the
 * velocity of the application point along the wind direction: aerodynamic damping. */
static inline double wind_force_relative(const fss_plant *P, double F, const fss_platform_state *p, const double R[3][3])
{
    const fss_model *m = P->m;
    const fss_wind_def *w = &m->def.wind;
    double rhoA = w->air_density_kgpm3 * w->area_m2;
    if (!w->relative_velocity || !(rhoA > 0)) return F;
    double v = (F >= 0 ? 1.0 : -1.0) * sqrt(2.0 * fabs(F) / rhoA);
    v3 vpt = v3_add(v3_load(p->v_mps), v3_cross(v3_load(p->w_radps), m3_mulv(m3_load(R), v3_load(w->application_point_m))));
    double vr = v - v3_dot(vpt, v3_load(m->wind.direction));
    return 0.5 * rhoA * fabs(vr) * vr;
}

/* The wind's wrench of wind.model = field at time t (about O_C, global) on the platform at state p, R: the
 * drag of every cabin panel from the field with the relative wind (fss_wind_cabin_wrench; the field's
 * velocities at every point into P->wV, the lumped chains read theirs from there; the mean wind's with
 * in->wind_mean), or without a field the aerodynamic damping about the mean wind (in->wind_lin) or none; its
 * power on the platform in *power. */
static inline void field_wind_wrench(const fss_plant *P, const plant_in *in, double t, const fss_platform_state *p,
                                     const double R[3][3], double W[6], double *power)
{
    if (in->wind_lin) {
        double y[PY_N] = {0};
        memcpy(y + PY_V, p->v_mps, 3 * sizeof(double));
        memcpy(y + PY_W, p->w_radps, 3 * sizeof(double));
        plant_aero_damping_wrench(P, y, W);
    } else if (in->wind_mean || P->field) {
        if (in->wind_mean)
            fss_wind_mean_velocity(P->m, P->wpts, P->npts, 1e30, P->wV); /* (ramp complete) */
        else
            fss_wind_field_velocity(P->field, t, P->wV);
        fss_wind_cabin_wrench(P->m, P->wpts, P->ncab, P->wV, R, p->v_mps, p->w_radps, W);
    } else {
        memset(W, 0, 6 * sizeof *W);
    }
    *power = W[0] * p->v_mps[0] + W[1] * p->v_mps[1] + W[2] * p->v_mps[2] + W[3] * p->w_radps[0] + W[4] * p->w_radps[1] +
             W[5] * p->w_radps[2];
}

/* Structural damping: the wrench -C_s [v; w] of the modal damping matrix and its power loss. */
static inline void structural_damping(const fss_plant *P, const fss_platform_state *p, double W[6], double *loss_W)
{
    double q[6] = {p->v_mps[0], p->v_mps[1], p->v_mps[2], p->w_radps[0], p->w_radps[1], p->w_radps[2]};
    *loss_W = 0;
    for (int i = 0; i < 6; i++) {
        W[i] = 0;
        if (!P->has_cs) continue;
        for (int j = 0; j < 6; j++) W[i] -= P->Cs[i][j] * q[j];
        *loss_W -= W[i] * q[i];
    }
}

/* The cables' wrench (Eqs. 6-11) of every cable model but the lumped one, with each cable's damping
 * power in loss (may be NULL) where it counts (every cable with all_loss, else a taut one, F > 0;
 * +0 elsewhere): the straight cables several at a time (cable_wrench_lanes, the same bits as
 * fss_cable_wrench), the catenary by fss_cable_wrench. full = 0: unit vectors and lengths of the
 * straight cables are left as they were (what an RK4 stage after the first needs). */
static inline void cable_wrench_ex(const fss_model *m, const cable_soa *q, const double t_m[3], const double R_[3][3],
                                   const double v_mps[3], const double w_radps[3], int full, int all_loss, double loss[6],
                                   fss_cable_forces *out)
{
    const fss_cable_def *c = &m->def.cable;
    if (c->model != FSS_CABLE_STRAIGHT) {
        fss_cable_wrench(m, t_m, R_, v_mps, w_radps, out);
        if (loss)
            for (int i = 0; i < 6; i++)
                loss[i] = all_loss || out->tension_N[i] > 0 ? c->damping_nspm * out->rate_mps[i] * out->rate_mps[i] : 0.0;
        return;
    }
    cable_wrench_lanes(m, q, t_m, R_, v_mps, w_radps, full, all_loss, loss, out);
}

/* fss_platform_rotation with the nominal rotation kept (the product with an identity nominal
 * rotation is exact, so it is skipped). */
static inline void platform_rotation(const fss_plant *P, const double phi[3], double R[3][3])
{
    m3 Re = rot_exp(v3_load(phi));
    m3_store(P->Rnom_identity ? Re : m3_mul(Re, m3_load(CM33(P->Rnom))), R);
}

/* G R_C of the platform state: fss_platform_rotation with the nominal rotation kept (the
 * product with an identity nominal rotation is exact, so it is skipped). */
static inline void platform_R(const fss_plant *P, const double phi[3], eval_out *o)
{
    m3 Re, J;
    rot_exp_jlinv_inline(v3_load(phi), &Re, &J); /* rot_exp_jlinv, inline here */
    m3_store(P->Rnom_identity ? Re : m3_mul(Re, m3_load(CM33(P->Rnom))), o->R);
    m3_store(J, o->Jinv);
}

/* The locked cabin (at time t: the field's wind): the evaluation of the same equations with the cabin as one rigid body of
 * the platform, solved in {C} where its spatial inertia is constant (tests/test_sim.c compares
 * it with the full evaluation). Leg forces are left to record() (cabin_locked_forces). full = 0
 * (RK4 stages 2-4): the platform's acceleration, the powers and the cable wrench, tensions and
 * rates only (no cable unit vectors and lengths, no SAS acceleration: the record's). have_R: the
 * rotation and Jacobian of y are in o already (the step's first stage). */
static inline int plant_eval_locked(const fss_plant *P, const plant_in *in, double t, const double y[PY_N], double F, int full,
                                    int have_R, eval_out *o)
{
    const fss_model *m = P->m;
    const double *tv = y + PY_T, *phi = y + PY_PHI, *v = y + PY_V, *w = y + PY_W;
    if (!have_R) platform_R(P, phi, o); /* have_R: o->R and o->Jinv are those of y already */
    double loss[6]; /* the cable dampers' power, cable by cable */
    cable_wrench_ex(m, &P->cw_soa, tv, CM33(o->R), v, w, full, P->perturbation, loss, &o->cable);
    double Ws[6] = {0}, Ps = 0; /* structural damping: zero without C_s (structural_damping's values) */
    if (m->def.wind.relative_velocity || P->has_cs) { /* the relative wind (Eq. 5), structural damping */
        fss_platform_state ps;
        platform_of(y, &ps);
        if (!P->field_model) F = wind_force_relative(P, F, &ps, CM33(o->R));
        structural_damping(P, &ps, Ws, &Ps);
    }
    double Fv[3] = {F * m->wind.direction[0], F * m->wind.direction[1], F * m->wind.direction[2]}, Pw = 0;
    m3 R = m3_load(CM33(o->R));
    v3 pw = m3_mulv(R, v3_load(m->def.wind.application_point_m)); /* fss_wrench_at_point */
    if (P->field_model) { /* the 3-D field's drag on the cabin's panels */
        fss_platform_state ps;
        platform_of(y, &ps);
        field_wind_wrench(P, in, t, &ps, CM33(o->R), o->wind_wrench, &Pw);
    } else {
        v3_store(v3_load(Fv), o->wind_wrench);
        v3_store(v3_cross(pw, v3_load(Fv)), o->wind_wrench + 3);
    }
    for (int i = 0; i < 6; i++) o->wind_wrench[i] += in->ext_wrench[i]; /* linear analysis only (0 otherwise) */
    double wg[6] = {0};
    if (P->platform_gravity) fss_platform_gravity_wrench(m, &P->platform, CM33(o->R), wg);
    /* external wrench: cables + wind + platform gravity - the static reaction subtracted */
    const double *cf = o->cable.force_N, *cm = o->cable.moment_Nm, *ww = o->wind_wrench, *ws = P->w_static;
    v3 fext = v3_make(cf[0] + ww[0] + wg[0] - ws[0] + Ws[0], cf[1] + ww[1] + wg[1] - ws[1] + Ws[1],
                      cf[2] + ww[2] + wg[2] - ws[2] + Ws[2]);
    v3 mext = v3_make(cm[0] + ww[3] + wg[3] - ws[3] + Ws[3], cm[1] + ww[4] + wg[4] - ws[4] + Ws[4],
                      cm[2] + ww[5] + wg[5] - ws[5] + Ws[5]);
    v3 wb = m3_tmulv(R, v3_load(w)), h = v3_load(P->lk_h);
    v3 fb = v3_sub(m3_tmulv(R, fext), v3_cross(wb, v3_cross(wb, h)));
    v3 mb = v3_sub(m3_tmulv(R, mext), v3_cross(wb, m3_mulv(m3_load(CM33(P->lk_I)), wb)));
    if (P->coupling_gravity) { /* the cabin's weight at its mass centre */
        v3 gb = m3_tmulv(R, v3_load(m->def.gravity_mps2)), hc = v3_load(P->lk.moment_kgm);
        fb = v3_add(fb, v3_scale(gb, P->lk.mass_kg));
        mb = v3_add(mb, v3_cross(hc, gb));
    }
    double rhs[6] = {fb.x, fb.y, fb.z, mb.x, mb.y, mb.z}, ab[6];
    { /* mat6_mulv(&P->lk_Minv, rhs, ab), rows two at a time: each row's sum over j in order */
        f2 a01 = f2_set(0.0), a23 = a01, a45 = a01;
        for (int j = 0; j < 6; j++) {
            f2 x = f2_set(rhs[j]);
            a01 += f2_load(P->lk_MinvT[j]) * x;
            a23 += f2_load(P->lk_MinvT[j] + 2) * x;
            a45 += f2_load(P->lk_MinvT[j] + 4) * x;
        }
        f2_store(ab, a01), f2_store(ab + 2, a23), f2_store(ab + 4, a45);
    }
    v3_store(m3_mulv(R, v3_load(ab)), o->acc);
    v3_store(m3_mulv(R, v3_load(ab + 3)), o->acc + 3);
    if (full) memset(o->sas_acc, 0, sizeof o->sas_acc);
    v3 vpt = v3_add(v3_load(v), v3_cross(v3_load(w), pw));
    o->power[0] = P->field_model ? Pw : v3_dot(v3_load(Fv), vpt);
    o->power[1] = 0; /* the legs do not move */
    /* structural damping, then the cable dampers in cable order (a cable that does not count adds
     * +0: the same sum, which is never -0) */
    double p2 = Ps;
    for (int i = 0; i < 6; i++) p2 += loss[i];
    o->power[2] = p2;
    o->power[3] = 0; /* nor the rotator */
    return FSS_OK;
}

/* One evaluation of the coupled equations of motion at time t, state y (and with lumped cables the
 * chains' node state yc, their derivative into dyc), SAS command cmd and wind force F (N along
 * wind.direction). rec: the record's evaluation (every output the record reads: cable lengths and
 * unit vectors, leg forces, the static gravity part of the leg forces). Returns FSS_OK or an error
 * status (singular pose). */
static inline int plant_eval(fss_plant *P, const plant_in *in, double t, const double y[PY_N], const double *yc,
                             double *dyc, const fss_sas_command *cmd, double F, int rec, eval_out *o)
{
    const fss_model *m = P->m;
    fss_platform_state p;
    platform_of(y, &p);
    platform_R(P, p.phi_rad, o);
    double loss[6]; /* straight cables without a track: each cable's damper power, +0 where it does not count */
    int have_loss = 0;
    double Wf[6], Pw = 0; /* wind.model = field: the field's wrench on the cabin (first: the chains read its velocities) */
    if (P->field_model) field_wind_wrench(P, in, t, &p, CM33(o->R), Wf, &Pw);
    double Wl[6] = {0}, Pl = 0; /* the lumped system's structural damping */
    if (P->lumped) { /* the chains' forces at their present node state (and their derivative), wind on them */
        if (in->tracking) fss_lumped_set_lengths(P->lumped, y + PY_WINCH); /* the winches rescale the chains */
        /* (in still air as before t = 0, when fss_wind_mean_at has no mean wind yet) */
        if (!P->field_model)
            fss_lumped_set_wind(P->lumped, in->still_air ? -1.0 : t, in->still_air ? 0.0 : in->gust_mps);
        else /* the field's velocities at the nodes (just computed), or still air */
            fss_lumped_set_wind_velocities(P->lumped, (in->wind_mean || P->field) && !in->wind_lin && !in->still_air
                                                          ? P->wV + 3 * (size_t)P->ncab : NULL);
        fss_lumped_forces(P->lumped, &p, yc, dyc, &o->cable);
        if (P->has_lcs) fss_lumped_damping(P->lumped, &p, yc, dyc, Wl, &Pl);
    } else if (in->tracking)
        fss_cable_wrench_winch(m, y + PY_WINCH, y + PY_WINCH_RATE, p.t_m, CM33(o->R), p.v_mps, p.w_radps, &o->cable);
    else { /* as the locked path: every output in the record's evaluation (lengths and unit vectors
            * nowhere else), and each cable's damper power (loss) from the lanes */
        cable_wrench_ex(m, &P->cw_soa, p.t_m, CM33(o->R), p.v_mps, p.w_radps, rec, P->perturbation, loss, &o->cable);
        have_loss = 1;
    }
    double Ws[6] = {0}, Ps = 0; /* structural damping: zero without C_s (structural_damping's values) */
    if (m->def.wind.relative_velocity || P->has_cs) {
        if (!P->field_model) F = wind_force_relative(P, F, &p, CM33(o->R));
        structural_damping(P, &p, Ws, &Ps);
    }
    if (P->has_lcs) {
        for (int i = 0; i < 6; i++) Ws[i] += Wl[i];
        Ps += Pl;
    }
    double Fv[3] = {F * m->wind.direction[0], F * m->wind.direction[1], F * m->wind.direction[2]};
    v3 pw = m3_mulv(m3_load(CM33(o->R)), v3_load(m->def.wind.application_point_m)); /* fss_wrench_at_point */
    if (P->field_model) {
        memcpy(o->wind_wrench, Wf, sizeof Wf);
    } else {
        v3_store(v3_load(Fv), o->wind_wrench);
        v3_store(v3_cross(pw, v3_load(Fv)), o->wind_wrench + 3);
    }
    for (int i = 0; i < 6; i++) o->wind_wrench[i] += in->ext_wrench[i]; /* linear analysis only (0 otherwise) */
    double wg[6] = {0};
    if (P->platform_gravity) fss_platform_gravity_wrench(m, &P->platform, CM33(o->R), wg);
    double bias[6];

    double sy[PY_SAS_N], zero6[6] = {0};
    memcpy(sy, y + PY_SAS_T, sizeof sy);
    if (P->continuous) {
        double ap[3], ep[3];
        fss_compensation_motion(&in->comp, m, &p, zero6, sy + SAS_T, sy + SAS_V, ap, sy + SAS_RHO, sy + SAS_W, ep);
        memcpy(o->sas_acc, ap, sizeof ap);
        memcpy(o->sas_acc + 3, ep, sizeof ep);
    } else {
        memcpy(o->sas_acc, cmd->a_mps2, 3 * sizeof(double));
        memcpy(o->sas_acc + 3, cmd->e_radps2, 3 * sizeof(double));
    }
    fill_motion(P, in, &p, CM33(o->R), sy, o->sas_acc, &o->mo, o->BRP, o->Jsas);
    o->hc.have = 0;
    /* leg forces and drive torques where they are read: the record's evaluation and while the rotator
     * turns (its drives' power); otherwise only the SAS actuators' power (by virtual work) */
    const int forces = rec || in->ab[1] != 0 || in->ab[4] != 0;
    int st = 0, vw = 0; /* vw: the SAS actuators' power Psas by virtual work (cabf's leg forces not formed) */
    double Psas = 0;
    mat6 A, Ac; /* A: the platform's and the cabin's (Ac, or o->stage.A) */
    const double(*Acab)[6] = CM66(Ac.a);
    if (!P->continuous) {
        /* the reaction inertia and the cabin's wrench at zero platform acceleration (src/cabin/stage.c) */
        o->stage.lite = !forces && !in->full_kin; /* then o->kin is not written */
        st = cabin_stage_eval(&P->mc, &o->mo, CM33(o->BRP), &o->kin, &o->stage);
        if (st) return st;
        Acab = CM66(o->stage.A);
        memcpy(o->cab.cab_force_N, o->stage.w0, 3 * sizeof(double));
        memcpy(o->cab.cab_moment_Nm, o->stage.w0 + 3, 3 * sizeof(double));
    } else {
        st = cabin_kinematics_rp(&P->mc, &o->mo, CM33(o->BRP), &o->kin);
        if (st) return st;
        st = cabin_dynamics_ex(&P->mc, &o->kin, NULL, &o->hc, &o->cab);
        if (st) return st;
        /* the SAS's relative acceleration depends on the platform's: the cabin reaction is still
         * affine in {a; eps}; its columns by six exact evaluations */
        for (int k = 0; k < 6; k++) {
            double e[6] = {0}, ap[3], ep[3], d3[3];
            fss_platform_state pk = p;
            e[k] = 1.0;
            fss_compensation_motion(&in->comp, m, &pk, e, d3, d3, ap, d3, d3, ep);
            P->mo2 = o->mo;
            memcpy(P->mo2.aC_mps2, e, 3 * sizeof(double));
            memcpy(P->mo2.eC_radps2, e + 3, 3 * sizeof(double));
            memcpy(P->mo2.aP_mps2, ap, sizeof ap);
            memcpy(P->mo2.eP_radps2, ep, sizeof ep);
            st = fss_cabin_inverse_dynamics(&P->mc, &P->mo2, &P->cab2);
            if (st) return st;
            for (int i = 0; i < 3; i++) {
                Ac.a[i][k] = o->cab.cab_force_N[i] - P->cab2.cab_force_N[i];
                Ac.a[i + 3][k] = o->cab.cab_moment_Nm[i] - P->cab2.cab_moment_Nm[i];
            }
        }
    }
    platform_terms(P, CM33(o->R), p.w_radps, Acab, &A, bias);
    /* (M_platform + A_cabin) [a; eps] = W_cables + W_wind + W_gravity + W_cabin(0) - bias */
    double rhs[6];
    for (int i = 0; i < 3; i++) {
        rhs[i] = o->cable.force_N[i] + o->wind_wrench[i] + wg[i] + o->cab.cab_force_N[i] - P->w_static[i] - bias[i] + Ws[i];
        rhs[i + 3] = o->cable.moment_Nm[i] + o->wind_wrench[i + 3] + wg[i + 3] + o->cab.cab_moment_Nm[i] -
                     P->w_static[i + 3] - bias[i + 3] + Ws[i + 3];
    }
    /* symmetric positive definite unless the platform's printed equation drops its moment coupling;
     * without the continuous compensation a rigid body's spatial inertia (platform + cabin) */
    int printed = P->m->def.cable.platform_equation == FSS_EQ_PRINTED;
    if ((printed || (P->continuous ? mat6_spd_solve(&A, rhs, o->acc) : mat6_spatial_solve(&A, rhs, o->acc))) &&
        mat6_solve(&A, rhs, o->acc))
        return FSS_ERR_SINGULAR;
    if (P->continuous) {
        double d3[3], ap[3], ep[3];
        fss_compensation_motion(&in->comp, m, &p, o->acc, d3, d3, ap, d3, d3, ep);
        memcpy(o->sas_acc, ap, sizeof ap);
        memcpy(o->sas_acc + 3, ep, sizeof ep);
        /* the cabin's forces at the solved platform and SAS accelerations */
        P->mo2 = o->mo;
        memcpy(P->mo2.aC_mps2, o->acc, 3 * sizeof(double));
        memcpy(P->mo2.eC_radps2, o->acc + 3, 3 * sizeof(double));
        memcpy(P->mo2.aP_mps2, o->sas_acc, 3 * sizeof(double));
        memcpy(P->mo2.eP_radps2, o->sas_acc + 3, 3 * sizeof(double));
        st = fss_cabin_inverse_dynamics(&P->mc, &P->mo2, &o->cabf);
    } else {
        /* the cabin's forces at the solved platform acceleration: the same kinematics with the
         * platform's rigid acceleration field added (the SAS's relative motion is the command).
         * Leg forces and drive torques where they are read: the record's evaluation (rec), with
         * the record's static-gravity part in the same pass over the legs (P->mc's masses are
         * P->m's), and the A-B drives' power while the rotator turns. Otherwise only the SAS
         * actuators' power is read, sum F_i Ldot_i: by virtual work, without solving for the
         * forces (and TA * 0 + TB * 0 adds nothing to the drives' work). */
        if (forces) {
            const double *gs = rec && !P->coupling_gravity ? m->def.gravity_mps2 : NULL;
            st = cabin_stage_forces(&P->mc, &o->stage, o->acc, gs, &o->cabf, &o->cabs);
        } else {
            Psas = cabin_stage_power(&P->mc, &o->stage, o->acc);
            o->cabf.TA_Nm = o->cabf.TB_Nm = 0;
            vw = 1;
        }
    }
    if (st) return st;
    /* power flows: wind at its point, the SAS actuators, the cable dampers */
    v3 vpt = v3_add(v3_load(p.v_mps), v3_cross(v3_load(p.w_radps), pw));
    o->power[0] = P->field_model ? Pw : v3_dot(v3_load(Fv), vpt);
    o->power[1] = vw ? Psas : 0;
    o->power[3] = o->cabf.TA_Nm * in->ab[1] + o->cabf.TB_Nm * in->ab[4];
    if (!vw)
        for (int i = 0; i < 6; i++) o->power[1] += o->cabf.F_N[i] * o->kin.Ldot_mps[i];
    /* structural damping, then the cable dampers in cable order (from the lanes: a cable that does
     * not count adds +0, the same sum, which is never -0) */
    double p2 = Ps;
    if (have_loss)
        for (int i = 0; i < 6; i++) p2 += loss[i];
    else
        for (int i = 0; i < 6; i++) {
            double zeta = m->def.cable.damping_nspm;
            int taut = P->perturbation || o->cable.tension_N[i] > 0;
            double sr = o->cable.rate_mps[i] - (in->tracking ? y[PY_WINCH_RATE + i] : 0.0); /* stretch rate */
            if (taut) p2 += zeta * sr * sr;
        }
    o->power[2] = p2;
    return FSS_OK;
}

/* The rows of dy/dt every cabin has: platform and work; all that RK4 advances for the locked cabin. */
static inline void plant_derivative_platform(const double y[PY_N], const eval_out *o, double dy[PY_N])
{
    m3 Jp = m3_load(CM33(o->Jinv)); /* from the evaluation at the same y */
    v3 dphi = m3_mulv(Jp, v3_make(y[PY_W], y[PY_W + 1], y[PY_W + 2])); /* phi' = J_l(phi)^-1 w */
    for (int i = 0; i < 3; i++) {
        dy[PY_T + i] = y[PY_V + i];
        dy[PY_V + i] = o->acc[i];
        dy[PY_W + i] = o->acc[3 + i];
    }
    v3_store(dphi, dy + PY_PHI);
    for (int i = 0; i < 4; i++) dy[PY_WORK + i] = o->power[i];
}

/* dy/dt of the rigid part from an evaluation at y. locked: the SAS rests at its pose (plant_lock). */
static inline void plant_derivative(const fss_plant *P, const plant_in *in, int locked, const double y[PY_N],
                                    const eval_out *o, double dy[PY_N])
{
    plant_derivative_platform(y, o, dy);
    for (int i = 0; i < 6; i++) { /* the winches: constant acceleration over the step (zero without a track) */
        dy[PY_WINCH + i] = y[PY_WINCH_RATE + i];
        dy[PY_WINCH_RATE + i] = in->winch_a[i];
    }
    /* the SAS pose follows the platform (continuous) or rests at its initial pose (locked): not integrated */
    if (P->continuous || locked) {
        memset(dy + PY_SAS_T, 0, 12 * sizeof(double));
        return;
    }
    m3 Jr = m3_load(CM33(o->Jsas)); /* rot_left_jacobian_inv(rho), from the evaluation at the same y */
    v3 drho = m3_mulv(Jr, v3_make(y[PY_SAS_W], y[PY_SAS_W + 1], y[PY_SAS_W + 2]));
    for (int i = 0; i < 3; i++) {
        dy[PY_SAS_T + i] = y[PY_SAS_V + i];
        dy[PY_SAS_V + i] = o->sas_acc[i];
        dy[PY_SAS_W + i] = o->sas_acc[3 + i];
    }
    v3_store(drho, dy + PY_SAS_RHO);
}

#endif
