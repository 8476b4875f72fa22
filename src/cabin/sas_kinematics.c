/* SAS kinematics on the moving SAS base (Appendix A, (A.1)-(A.31)).
 *
 * Leg angular velocity: the universal joint at B_i forbids spin about the leg axis
 * relative to the SAS base, so W_i = s_i x S_i'/L_i + (w_B . s_i) s_i; for a base that does
 * not rotate this is the paper's (A.11). Its derivative A_i adds the base-spin terms to
 * (A.17). Leg parts are named by the joint they hang from: the base-side part at
 * B_i + T_i r (sas.leg_base_side), the platform-side part at P_i + T_i r (sas.leg_platform_side). */
#include "cabin/cabin_eval.h"
#include "cabin/cabin_internal.h"
#include "math/rotation.h"

int cabin_sas_kinematics(const fss_model *m, const fss_cabin_motion *in, m3 BRP, fss_cabin_kin *k)
{
    const fss_sas_def *sd = &m->def.sas;
    const fss_cabin_kin *kr = k; /* the rotator part, read-only */
    m3 RB = m3_load(kr->RB);
    v3 wB = v3_load(k->wB_radps), eB = v3_load(k->eB_radps2);
    v3 tB = v3_load(k->tB_m), vB = v3_load(k->vB_mps), aB = v3_load(k->aB_mps2);

    /* end effector relative to the base, in {B} */
    v3 btP = v3_load(in->tP_m), bvP = v3_load(in->vP_mps), baP = v3_load(in->aP_mps2);
    v3 bwP = v3_load(in->wP_radps), beP = v3_load(in->eP_radps2);
    m3 RP = m3_mul(RB, BRP);
    v3 wPrel = m3_mulv(RB, bwP);
    v3 wP = v3_add(wB, wPrel);                                         /* (A.26) */
    v3 eP = v3_add(eB, v3_add(m3_mulv(RB, beP), v3_cross(wB, wPrel))); /* (A.25) */
    v3 gtP = m3_mulv(RB, btP), gvP = m3_mulv(RB, bvP);
    v3 tP = v3_add(tB, gtP);                                           /* (A.3) */
    v3 vP = v3_add(cabin_point_vel(vB, wB, gtP), gvP);
    /* (A.28): a_Pr = t_B'' + R_B t_P'' + eps_B x R_B t_P + w_B x (w_B x R_B t_P) + 2 w_B x R_B t_P' */
    v3 aP = v3_add(cabin_point_acc(aB, wB, eB, gtP), v3_add(m3_mulv(RB, baP), v3_scale(v3_cross(wB, gvP), 2.0)));
    v3_store(tP, k->tP_m);
    v3_store(vP, k->vP_mps);
    v3_store(aP, k->aP_mps2);
    m3_store(RP, k->RP);
    v3_store(wP, k->wP_radps);
    v3_store(eP, k->eP_radps2);

    const fss_body_def *lb = &sd->leg_base_side, *lp = &sd->leg_platform_side;
    for (int i = 0; i < 6; i++) {
        v3 bi = m3_mulv(RB, v3_load(sd->base_points_m[i]));
        v3 Bi = v3_add(tB, bi);                                   /* (A.1) */
        v3 brp = m3_mulv(BRP, v3_load(sd->platform_points_m[i])); /* B R_P p_i */
        v3 Pi = v3_add(tP, m3_mulv(RB, brp));                     /* (A.2) */
        v3 bS = v3_add(v3_sub(btP, v3_load(sd->base_points_m[i])), brp); /* (A.5) */
        v3 S = m3_mulv(RB, bS);                                   /* (A.4) */
        double L = v3_norm(S);                                    /* (A.6) */
        if (!(L > 1e-9)) return FSS_ERR_SINGULAR;
        v3 s = v3_scale(S, 1.0 / L);                              /* (A.7) */

        /* (A.8): S' = w_B x S + R_B (t_P' + B w_P x B R_P p_i) */
        v3 gbSd = m3_mulv(RB, v3_add(bvP, v3_cross(bwP, brp)));
        v3 Sd = v3_add(v3_cross(wB, S), gbSd);
        double Ld = v3_dot(s, Sd);                                /* (A.10) */
        v3 Wp = v3_scale(v3_cross(s, Sd), 1.0 / L);               /* (A.11): the part normal to s */
        double spin = v3_dot(wB, s);
        v3 W = v3_axpy(spin, s, Wp);                              /* + no spin relative to the base */
        v3 sdot = v3_cross(Wp, s);                                /* s' = W x s */

        /* (A.13) and (A.12) */
        v3 bSdd = v3_add(baP, v3_add(v3_cross(beP, brp), v3_cross(bwP, v3_cross(bwP, brp))));
        v3 Sdd = v3_add(v3_add(v3_cross(eB, S), v3_cross(wB, Sd)), v3_add(v3_cross(wB, gbSd), m3_mulv(RB, bSdd)));
        double Ldd = L * v3_dot(Wp, Wp) + v3_dot(s, Sdd);         /* (A.16) */
        /* (A.17) + d/dt[(w_B . s) s] */
        v3 A = v3_scale(v3_sub(v3_cross(s, Sdd), v3_scale(Wp, 2.0 * Ld)), 1.0 / L);
        A = v3_add(A, v3_add(v3_scale(s, v3_dot(eB, s) + v3_dot(wB, sdot)), v3_scale(sdot, spin)));

        m3 T = cabin_leg_frame(s, bi);                            /* (A.18) */
        m3 Ilb = cabin_axial_inertia(T, m3_load(lb->inertia_kgm2)); /* (A.29), (A.30) */
        m3 Ilp = cabin_axial_inertia(T, m3_load(lp->inertia_kgm2));
        v3 vBi = cabin_point_vel(vB, wB, bi);
        v3 aBi = cabin_point_acc(aB, wB, eB, bi);                 /* (A.23): a_Lri */

        v3_store(Bi, k->Bi_m[i]);
        v3_store(Pi, k->Pi_m[i]);
        v3_store(aBi, k->aBi_mps2[i]);
        v3_store(S, k->S_m[i]);
        v3_store(Sd, k->Sdot_mps[i]);
        v3_store(Sdd, k->Sddot_mps2[i]);
        v3_store(s, k->s[i]);
        k->L_m[i] = L;
        k->Ldot_mps[i] = Ld;
        k->Lddot_mps2[i] = Ldd;
        v3_store(W, k->W_radps[i]);
        v3_store(A, k->A_radps2[i]);
        m3_store(T, k->T[i]);

        /* base-side part: r_L = T r_o (A.19), a = a_Lri + A x r + W x (W x r) (A.21); I (A.29) */
        v3 rL = m3_mulv(T, v3_load(lb->com_m));
        cabin_body_set_global(&k->body[FSS_BODY_LEG + 2 * i], lb->mass_kg, v3_add(Bi, rL), cabin_point_vel(vBi, W, rL),
                              cabin_point_acc(aBi, W, A, rL), T, W, A, Ilb);
        /* platform-side part: r_U = S + T r_o (A.20), slides at L' along s (A.22); I (A.30) */
        v3 rU = v3_add(S, m3_mulv(T, v3_load(lp->com_m)));
        v3 vU = v3_axpy(Ld, s, cabin_point_vel(vBi, W, rU));
        v3 aU = v3_add(cabin_point_acc(aBi, W, A, rU), v3_add(v3_scale(s, Ldd), v3_scale(v3_cross(W, s), 2.0 * Ld)));
        cabin_body_set_global(&k->body[FSS_BODY_LEG + 2 * i + 1], lp->mass_kg, v3_add(Bi, rU), vU, aU, T, W, A, Ilp);
    }

    /* end effector: G e_P = G R_P e_Po (A.24), a = a_Pr + a_P (A.27, A.28), I_P (A.31) */
    v3 eo = m3_mulv(RP, v3_load(sd->end_effector.com_m));
    cabin_body_set(&k->body[FSS_BODY_END_EFFECTOR], sd->end_effector.mass_kg, v3_add(tP, eo),
                   cabin_point_vel(vP, wP, eo), cabin_point_acc(aP, wP, eP, eo), RP, wP, eP,
                   m3_load(sd->end_effector.inertia_kgm2));
    return FSS_OK;
}

int cabin_sas_leg_rate(const fss_sas_def *sd, int i, const double tP_m[3], const double BRP[3][3], const double vP_mps[3],
                       const double wP_radps[3], double *L_m, double *Ldot_mps, double J[6], double *c_mps2)
{
    v3 brp = m3_mulv(m3_load(BRP), v3_load(sd->platform_points_m[i]));  /* B R_P p_i */
    v3 bS = v3_add(v3_sub(v3_load(tP_m), v3_load(sd->base_points_m[i])), brp); /* (A.5) */
    double L = v3_norm(bS);                                                /* (A.6) */
    if (!(L > 1e-9)) return FSS_ERR_SINGULAR;
    v3 s = v3_scale(bS, 1.0 / L);                                          /* (A.7) */
    v3 w = v3_load(wP_radps);
    v3 bSd = v3_add(v3_load(vP_mps), v3_cross(w, brp));                   /* (A.8) in {B} */
    double Ld = v3_dot(s, bSd);                                            /* (A.10) */
    /* (A.16) with (A.12) in {B}: L'' = (|S'|^2 - L'^2) / L + s . (t_P'' + eps x r + w x (w x r)) */
    v3 rs = v3_cross(brp, s); /* s . (eps x r) = eps . (r x s) */
    J[0] = s.x, J[1] = s.y, J[2] = s.z, J[3] = rs.x, J[4] = rs.y, J[5] = rs.z;
    *c_mps2 = (v3_dot(bSd, bSd) - Ld * Ld) / L + v3_dot(s, v3_cross(w, v3_cross(w, brp)));
    *L_m = L;
    *Ldot_mps = Ld;
    return FSS_OK;
}

int fss_sas_inverse_kinematics(const fss_model *m, const double tP_m[3], const double ang_rad[3], double L_m[6])
{
    const fss_sas_def *sd = &m->def.sas;
    m3 R = rot_zyx(ang_rad[0], ang_rad[1], ang_rad[2]);
    v3 t = v3_load(tP_m);
    if (!isfinite(v3_dot(t, t)) || !isfinite(ang_rad[0] + ang_rad[1] + ang_rad[2])) return FSS_ERR_INVALID;
    for (int i = 0; i < 6; i++) {
        /* (A.5), (A.6): in {B}, |B S_i| = |G S_i| */
        v3 S = v3_add(v3_sub(t, v3_load(sd->base_points_m[i])), m3_mulv(R, v3_load(sd->platform_points_m[i])));
        L_m[i] = v3_norm(S);
    }
    return FSS_OK;
}
