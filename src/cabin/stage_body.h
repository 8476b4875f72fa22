/* One evaluation of the moving cabin for the simulation's RK4 stages: the SAS kinematics of
 * Appendix A fused with the bodies' loads and the inverse dynamics of Eqs. (26)-(36), in the
 * axes of the SAS base {B}.
 *
 * The equations are those of sas_kinematics.c and dynamics.c, expressed in {B} instead of {G}:
 * the base points are constant there, the end effector's relative motion is given there, and a
 * vector equation holds in any axes, so the leg vectors, their rates, the leg parts' and end
 * effector's accelerations, loads and the leg forces need no rotation by G R_B. Only what the
 * platform equation and the drive torques read is turned back to {G}: the cabin's reaction
 * inertia and wrench on the platform, and the SAS's moment about M. The framework and the SAS
 * base are in {B} too: with the rotator at rest relative to the platform fixed there (cached per
 * angle pair), otherwise turned into {B} from the rotator kinematics (rotator.c). The legs go
 * two at a time (math/vec3x2.h), each lane rounding as the scalar code.
 *
 * What the simulation does not read is not formed: the bodies' velocities, the leg frames of
 * leg parts symmetric about their axis with the mass centre on it (both presets; then the
 * parts' inertia is b 1 + (a - b) s s^T and T r_o = r_o,x s), the joint-by-joint chain behind
 * F_U, M_U. The drive torques come from the sums of the bodies' loads (the joint forces are
 * internal): F_A = -sum f, M_A = -sum (r - t_M) x f + M over the SAS base, legs and end effector,
 * M_B = M_A minus the framework's share; fss_cabin_dynamics's chain gives the same up to
 * rounding (tests/test_cabin.c compares them). */
/* The bodies of cabin_stage_eval and cabin_stage_forces, included once per instruction set by
 * stage.c (STAGE_FN(f) = f##_generic) and stage_avx2.c (f##_avx2, compiled for AVX2 without FMA):
 * the same source, the same operations in the same order, so both give the same bits. */
#ifndef STAGE_FN
#error "stage_body.h is included by stage.c and stage_avx2.c only"
#endif
#include <math.h>
#include <string.h>

#include "cabin/cabin_eval.h"
#include "cabin/cabin_internal.h"
#include "math/lin6_lu.h"
#include "math/vec3x2.h"

#define CM3(a) ((const double(*)[3])(a))
#define CM6(a) ((const double(*)[6])(a))

/* A leg part symmetric about the leg axis (Ibody = diag(a, b, b)) with its mass centre on it. */
static int part_axial(const fss_body_def *b)
{
    const double(*J)[3] = b->inertia_kgm2;
    return b->com_m[1] == 0 && b->com_m[2] == 0 && J[0][1] == 0 && J[0][2] == 0 && J[1][0] == 0 && J[1][2] == 0 &&
           J[2][0] == 0 && J[2][1] == 0 && J[1][1] == J[2][2];
}

/* (A.18) as in sas_kinematics.c (the frame is equivariant: the same columns in any axes). */
static m3 leg_frame_b(v3 s, v3 bi)
{
    v3 y = v3_cross(s, bi);
    if (!(v3_norm(y) > 1e-12 * (v3_norm(bi) + 1.0))) {
        v3 e = fabs(s.x) < 0.9 ? v3_make(1, 0, 0) : v3_make(0, 1, 0);
        y = v3_cross(s, e);
    }
    y = v3_unit(y);
    return m3_cols(s, y, v3_cross(s, y));
}

static int finite_all(const double *a, size_t n)
{
    f2 z = f2_set(0.0); /* x - x is 0 for a finite x, NaN otherwise */
    size_t i = 0;
    for (; i + 2 <= n; i += 2) {
        f2 x = f2_make(a[i], a[i + 1]);
        z += x - x;
    }
    double r = z[0] + z[1];
    for (; i < n; i++) r += a[i] - a[i];
    return r == 0;
}

/* R I R^T for a symmetric I: the upper triangle as m3_rotate_tensor forms it, the lower mirrored
 * (exactly symmetric). */
static inline m3 rotate_sym(m3 R, m3 I)
{
    m3 T = m3_mul(R, I), r;
    for (int i = 0; i < 3; i++)
        for (int j = i; j < 3; j++)
            r.m[i][j] = r.m[j][i] = T.m[i][0] * R.m[j][0] + T.m[i][1] * R.m[j][1] + T.m[i][2] * R.m[j][2];
    return r;
}

/* Symmetric sum S += m r r^T (S as its full 3x3). */
static void add_mrr(m3 *S, double m, v3 r)
{
    double x = m * r.x, y = m * r.y, z = m * r.z;
    S->m[0][0] += x * r.x, S->m[0][1] += x * r.y, S->m[0][2] += x * r.z;
    S->m[1][1] += y * r.y, S->m[1][2] += y * r.z, S->m[2][2] += z * r.z;
}

/* The framework and the SAS base with the rotator at rest relative to the platform at angles
 * (thA, thB): fixed in {B}, whose pose in {C} is fixed too (Eqs. 13, 18, 19). */
static void rotator_const(const fss_model *m, double thA, double thB, cabin_stage *st)
{
    const fss_cabin_def *cd = &m->def.cabin;
    m3 CRf = m3_rot_y(thB), CRB = m3_mul(CRf, m3_rot_x(thA)), BRf = m3_mul(m3_transpose(CRB), CRf);
    v3 tM = m3_tmulv(CRB, v3_load(cd->rotator_offset_m)); /* M in {B} from O_C */
    v3 d = v3_add(tM, v3_load(cd->sas_base_offset_m));
    v3 r[2] = {v3_add(tM, m3_mulv(BRf, v3_add(v3_load(cd->framework_offset_m), v3_load(cd->framework.com_m)))),
               v3_add(d, v3_load(cd->sas_base.com_m))};
    m3 I[2] = {m3_rotate_tensor(BRf, m3_load(cd->framework.inertia_kgm2)), m3_load(cd->sas_base.inertia_kgm2)};
    double mass[2] = {cd->framework.mass_kg, cd->sas_base.mass_kg};
    m3_store(CRB, st->c_CRB);
    v3_store(d, st->c_d);
    st->c_M = 0;
    v3 c = v3_zero();
    m3 J = m3_zero();
    for (int j = 0; j < 2; j++) {
        v3_store(r[j], st->c_rR[j]);
        m3_store(I[j], st->c_IR[j]);
        st->c_M += mass[j];
        c = v3_axpy(mass[j], r[j], c);
        J = m3_add(J, m3_add(I[j], m3_parallel_axis(mass[j], r[j])));
    }
    v3_store(c, st->c_c);
    m3_store(J, st->c_I);
    st->c_m = m, st->c_thA = thA, st->c_thB = thB;
}

int STAGE_FN(cabin_stage_eval)(const fss_model *m, const fss_cabin_motion *in, const double BRPa[3][3], fss_cabin_kin *k,
                     cabin_stage *st)
{
    if (!finite_all((const double *)in, sizeof *in / sizeof(double)) || !finite_all(&BRPa[0][0], 9)) return FSS_ERR_INVALID;
    const fss_sas_def *sd = &m->def.sas;
    const fss_body_def *lb = &sd->leg_base_side, *lp = &sd->leg_platform_side, *ee = &sd->end_effector;
    m3 RC = m3_load(in->RC), BRP = m3_load(BRPa), RB;
    v3 tC = v3_load(in->tC_m), wB, eB, aB, d, g, aO = v3_zero();
    /* the base's motion and gravity in {B}; positions in {B} from O_C; the framework and the SAS
     * base in {B} */
    int rigid = in->thA_radps == 0 && in->thA_radps2 == 0 && in->thB_radps == 0 && in->thB_radps2 == 0;
    /* and the platform not accelerating (the stage's case): eps_B = 0, no terms in it (e0) */
    int e0 = rigid && v3_dot(v3_load(in->aC_mps2), v3_load(in->aC_mps2)) == 0 &&
             v3_dot(v3_load(in->eC_radps2), v3_load(in->eC_radps2)) == 0;
    if (rigid) { /* the rotator at rest relative to the platform: w_B = w_C, eps_B = eps_C (Eqs. 14-21) */
        if (st->c_m != m || st->c_thA != in->thA_rad || st->c_thB != in->thB_rad) rotator_const(m, in->thA_rad, in->thB_rad, st);
        RB = m3_mul(RC, m3_load(CM3(st->c_CRB)));
        d = v3_load(st->c_d);
        wB = m3_tmulv(RB, v3_load(in->wC_radps));
        eB = m3_tmulv(RB, v3_load(in->eC_radps2));
        aO = m3_tmulv(RB, v3_load(in->aC_mps2));
        aB = e0 ? v3_cross(wB, v3_cross(wB, d)) : cabin_point_acc(aO, wB, eB, d); /* Eqs. (23), (24) */
        memcpy(st->rR_m, st->c_rR, sizeof st->rR_m);
        memcpy(st->IR_kgm2, st->c_IR, sizeof st->IR_kgm2);
        v3_store(v3_make(1, 0, 0), st->axA);                               /* x of {L_f} = x of {B} */
        v3_store(v3_make(st->c_CRB[1][0], st->c_CRB[1][1], st->c_CRB[1][2]), st->axB); /* y of {C} */
    } else {
        cabin_rotator_kinematics(m, in, k);
        const fss_cabin_kin *kr = k; /* the rotator part, read-only */
        RB = m3_load(kr->RB);
        wB = m3_tmulv(RB, v3_load(kr->wB_radps));
        eB = m3_tmulv(RB, v3_load(kr->eB_radps2));
        aB = m3_tmulv(RB, v3_load(kr->aB_mps2));
        d = m3_tmulv(RB, v3_sub(v3_load(kr->tB_m), tC));
        v3_store(m3_tmulv(RB, v3_load(kr->axisA)), st->axA);
        v3_store(m3_tmulv(RB, v3_load(kr->axisB)), st->axB);
    }
    g = m3_tmulv(RB, v3_load(m->def.gravity_mps2));
    m3_store(RB, st->RB);
    v3_store(d, st->d_m);
    v3_store(v3_sub(d, v3_load(m->def.cabin.sas_base_offset_m)), st->rM_m); /* M = O_B - B t_B */

    /* end effector relative to the base (A.25, A.26, A.28), in {B} */
    v3 btP = v3_load(in->tP_m), bvP = v3_load(in->vP_mps), baP = v3_load(in->aP_mps2);
    v3 bwP = v3_load(in->wP_radps), beP = v3_load(in->eP_radps2);
    v3 wP = v3_add(wB, bwP);
    v3 eP = v3_add(beP, v3_cross(wB, bwP));
    if (!e0) eP = v3_add(eB, eP);
    v3 aPb = e0 ? v3_add(aB, v3_cross(wB, v3_cross(wB, btP))) : cabin_point_acc(aB, wB, eB, btP);
    v3 aP = v3_add(aPb, v3_add(baP, v3_scale(v3_cross(wB, bvP), 2.0)));
    v3_store(v3_add(tC, m3_mulv(RB, v3_add(d, btP))), k->tP_m);
    v3 zP = m3_mulv(RB, m3_col(BRP, 2)); /* the terminal's axis, G R_P's third column */
    k->RP[0][2] = zP.x, k->RP[1][2] = zP.y, k->RP[2][2] = zP.z;

    /* the {B} part of the reaction inertia and of the wrench at zero platform acceleration */
    double Msum = 0;
    v3 c = v3_zero(), fsum = v3_zero(), nsum = v3_zero();
    m3 Isum = m3_zero(), S = m3_zero();

    int axial = part_axial(lb) && part_axial(lp);
    double mlo = lb->mass_kg, mup = lp->mass_kg;
    const double(*Jl)[3] = lb->inertia_kgm2, (*Ju)[3] = lp->inertia_kgm2;
    double bI = Jl[1][1] + Ju[1][1], dI = (Jl[0][0] - Jl[1][1]) + (Ju[0][0] - Ju[1][1]); /* axial: summed parts */
    st->axial = axial, st->bI_kgm2 = bI, st->dI_kgm2 = dI, st->cL_m = lb->com_m[0];
    if (axial) { /* two legs at a time, the scalar loop's operations in each lane */
        v3x2 btP2 = v3x2_bcast(btP), bvP2 = v3x2_bcast(bvP), baP2 = v3x2_bcast(baP), bwP2 = v3x2_bcast(bwP);
        v3x2 beP2 = v3x2_bcast(beP), wB2 = v3x2_bcast(wB), eB2 = v3x2_bcast(eB), aB2 = v3x2_bcast(aB);
        v3x2 g2 = v3x2_bcast(g), d2 = v3x2_bcast(d);
        f2 cL = f2_set(lb->com_m[0]), cU = f2_set(lp->com_m[0]), bI2 = f2_set(bI), dI2 = f2_set(dI);
        f2 m_lo = f2_set(mlo), m_up = f2_set(mup), two = f2_set(2.0), one = f2_set(1.0);
        v3x2 zero2 = v3x2_bcast(v3_zero());
        v3x2 c2 = zero2, f2s = zero2, n2s = zero2;
        f2 S00 = f2_set(0), S01 = S00, S02 = S00, S11 = S00, S12 = S00, S22 = S00;
        f2 q00 = S00, q01 = S00, q02 = S00, q11 = S00, q12 = S00, q22 = S00; /* sum of s s^T */
        for (int i = 0; i < 6; i += 2) {
            v3x2 bi = v3x2_load2(sd->base_points_m, i);
            v3x2 brp = m3_mulv2(BRP, v3x2_load2(sd->platform_points_m, i)); /* B R_P p_i */
            v3x2 bS = v3x2_add(v3x2_sub(btP2, bi), brp);                    /* (A.4), (A.5) */
            f2 L = f2_sqrt(v3x2_dot(bS, bS));                                /* (A.6) */
            if (!(L[0] > 1e-9) || !(L[1] > 1e-9)) return FSS_ERR_SINGULAR;
            f2 iL = one / L;
            v3x2 s = v3x2_scale(bS, iL);                                     /* (A.7) */
            v3x2 rSd = v3x2_add(bvP2, v3x2_cross(bwP2, brp));                /* (A.8) */
            v3x2 Sd = v3x2_add(v3x2_cross(wB2, bS), rSd);
            f2 Ld = v3x2_dot(s, Sd);                                         /* (A.10) */
            v3x2 Wp = v3x2_scale(v3x2_cross(s, Sd), iL);                     /* (A.11) */
            f2 spin = v3x2_dot(wB2, s);
            v3x2 W = v3x2_axpy(spin, s, Wp);
            v3x2 sdot = v3x2_cross(Wp, s);
            v3x2 rSdd = v3x2_add(baP2, v3x2_add(v3x2_cross(beP2, brp), v3x2_cross(bwP2, v3x2_cross(bwP2, brp)))); /* (A.13) */
            v3x2 Sdd = v3x2_cross(wB2, v3x2_add(Sd, rSd)); /* (A.12) */
            if (!e0) Sdd = v3x2_add(v3x2_cross(eB2, bS), Sdd);
            Sdd = v3x2_add(Sdd, rSdd);
            f2 Ldd = L * v3x2_dot(Wp, Wp) + v3x2_dot(s, Sdd);                /* (A.16) */
            v3x2 A = v3x2_scale(v3x2_sub(v3x2_cross(s, Sdd), v3x2_scale(Wp, two * Ld)), iL); /* (A.17) */
            f2 sa = v3x2_dot(wB2, sdot);
            if (!e0) sa = v3x2_dot(eB2, s) + sa;
            A = v3x2_add(A, v3x2_add(v3x2_scale(s, sa), v3x2_scale(sdot, spin)));
            v3x2 aBi = e0 ? v3x2_add(aB2, v3x2_cross(wB2, v3x2_cross(wB2, bi))) : v3x2_point_acc(aB2, wB2, eB2, bi); /* (A.23) */
            v3x2 rBi = v3x2_add(d2, bi);
            v3x2 cor = v3x2_add(v3x2_scale(s, Ldd), v3x2_scale(sdot, two * Ld));
            f2 lU = L + cU;
            v3x2 rL = v3x2_scale(s, cL), rU = v3x2_scale(s, lU);
            v3x2 q = v3x2_add(v3x2_cross(A, s), v3x2_cross(W, sdot));
            v3x2 aL = v3x2_axpy(cL, q, aBi);
            v3x2 aU = v3x2_add(v3x2_axpy(lU, q, aBi), cor);
            v3x2 Mleg = v3x2_neg(v3x2_add(v3x2_scale(A, bI2), v3x2_scale(v3x2_axpy(v3x2_dot(s, A), s, v3x2_scale(sdot, spin)), dI2)));
            v3x2 fL = v3x2_scale(v3x2_sub(g2, aL), m_lo), fU = v3x2_scale(v3x2_sub(g2, aU), m_up);
            v3x2 pL = v3x2_add(rBi, rL), pU = v3x2_add(rBi, rU);
            v3x2_store2(s, st->s, i);
            v3x2_store2(brp, st->brp_m, i);
            v3x2_store2(rL, st->rL_m, i);
            v3x2_store2(rU, st->rU_m, i);
            v3x2_store2(rBi, st->rB_m, i);
            v3x2_store2(fL, st->fL_N, i);
            v3x2_store2(fU, st->fU_N, i);
            v3x2_store2(Mleg, st->M_Nm, i);
            for (int j = 0; j < 2; j++) {
                st->lU_m[i + j] = lU[j];
                st->L_m[i + j] = k->L_m[i + j] = L[j];
                k->Ldot_mps[i + j] = Ld[j];
                k->Lddot_mps2[i + j] = Ldd[j];
            }
            q00 += s.x * s.x, q01 += s.x * s.y, q02 += s.x * s.z, q11 += s.y * s.y, q12 += s.y * s.z, q22 += s.z * s.z;
            v3x2 mpL = v3x2_scale(pL, m_lo), mpU = v3x2_scale(pU, m_up);
            c2 = v3x2_add(c2, v3x2_add(mpL, mpU));
            S00 += mpL.x * pL.x + mpU.x * pU.x, S01 += mpL.x * pL.y + mpU.x * pU.y, S02 += mpL.x * pL.z + mpU.x * pU.z;
            S11 += mpL.y * pL.y + mpU.y * pU.y, S12 += mpL.y * pL.z + mpU.y * pU.z, S22 += mpL.z * pL.z + mpU.z * pU.z;
            f2s = v3x2_add(f2s, v3x2_add(fL, fU));
            n2s = v3x2_add(n2s, v3x2_add(v3x2_add(v3x2_cross(pL, fL), v3x2_cross(pU, fU)), Mleg));
        }
        Msum = 6.0 * (mlo + mup);
        c = v3_add(v3x2_lane(c2, 0), v3x2_lane(c2, 1));
        fsum = v3_add(v3x2_lane(f2s, 0), v3x2_lane(f2s, 1));
        nsum = v3_add(v3x2_lane(n2s, 0), v3x2_lane(n2s, 1));
        S.m[0][0] = S00[0] + S00[1], S.m[0][1] = S01[0] + S01[1], S.m[0][2] = S02[0] + S02[1];
        S.m[1][1] = S11[0] + S11[1], S.m[1][2] = S12[0] + S12[1], S.m[2][2] = S22[0] + S22[1];
        m3 ss = {{{q00[0] + q00[1], q01[0] + q01[1], q02[0] + q02[1]},
                  {q01[0] + q01[1], q11[0] + q11[1], q12[0] + q12[1]},
                  {q02[0] + q02[1], q12[0] + q12[1], q22[0] + q22[1]}}};
        Isum = m3_add(m3_scale(m3_identity(), 6.0 * bI), m3_scale(ss, dI));
    } else
    for (int i = 0; i < 6; i++) {
        v3 bi = v3_load(sd->base_points_m[i]);
        v3 brp = m3_mulv(BRP, v3_load(sd->platform_points_m[i])); /* B R_P p_i */
        v3 bS = v3_add(v3_sub(btP, bi), brp);                      /* (A.4), (A.5) */
        double L = v3_norm(bS);                                     /* (A.6) */
        if (!(L > 1e-9)) return FSS_ERR_SINGULAR;
        double iL = 1.0 / L;
        v3 s = v3_scale(bS, iL);                                    /* (A.7) */
        /* (A.8): S' = w_B x S + (t_P' + B w_P x B R_P p_i) */
        v3 rSd = v3_add(bvP, v3_cross(bwP, brp));
        v3 Sd = v3_add(v3_cross(wB, bS), rSd);
        double Ld = v3_dot(s, Sd);                                  /* (A.10) */
        v3 Wp = v3_scale(v3_cross(s, Sd), iL);                      /* (A.11) */
        double spin = v3_dot(wB, s);
        v3 W = v3_axpy(spin, s, Wp);
        v3 sdot = v3_cross(Wp, s);                                  /* s' = W x s */
        /* (A.13), (A.12): S'' = eps_B x S + w_B x (S' + rel. S') + rel. S'' */
        v3 rSdd = v3_add(baP, v3_add(v3_cross(beP, brp), v3_cross(bwP, v3_cross(bwP, brp))));
        v3 Sdd = v3_add(v3_add(v3_cross(eB, bS), v3_cross(wB, v3_add(Sd, rSd))), rSdd);
        double Ldd = L * v3_dot(Wp, Wp) + v3_dot(s, Sdd);           /* (A.16) */
        v3 A = v3_scale(v3_sub(v3_cross(s, Sdd), v3_scale(Wp, 2.0 * Ld)), iL); /* (A.17) + base spin */
        A = v3_add(A, v3_add(v3_scale(s, v3_dot(eB, s) + v3_dot(wB, sdot)), v3_scale(sdot, spin)));
        v3 aBi = cabin_point_acc(aB, wB, eB, bi);                   /* (A.23) */
        v3 rBi = v3_add(d, bi);

        /* leg parts: r_L = T r_o (A.19), r_U = S + T r_o (A.20), accelerations (A.21), (A.22),
         * loads, inertia of both parts (A.29, A.30) */
        v3 rL, rU, aL, aU, Mleg;
        v3 cor = v3_add(v3_scale(s, Ldd), v3_scale(sdot, 2.0 * Ld)); /* sliding: L'' s + 2 L' W x s */
        {
            m3 T = leg_frame_b(s, bi);
            rL = m3_mulv(T, v3_load(lb->com_m));
            rU = v3_add(bS, m3_mulv(T, v3_load(lp->com_m)));
            m3 I = m3_add(m3_rotate_tensor(T, m3_load(Jl)), m3_rotate_tensor(T, m3_load(Ju)));
            aL = cabin_point_acc(aBi, W, A, rL);
            aU = v3_add(cabin_point_acc(aBi, W, A, rU), cor);
            Mleg = v3_neg(v3_add(m3_mulv(I, A), v3_cross(W, m3_mulv(I, W)))); /* both parts: the same W, A */
            m3_store(I, st->I_kgm2[i]);
            Isum = m3_add(Isum, I);
        }
        v3 fL = v3_scale(v3_sub(g, aL), mlo), fU = v3_scale(v3_sub(g, aU), mup);
        v3 pL = v3_add(rBi, rL), pU = v3_add(rBi, rU);
        v3_store(s, st->s[i]);
        v3_store(brp, st->brp_m[i]);
        v3_store(rL, st->rL_m[i]);
        v3_store(rU, st->rU_m[i]);
        v3_store(rBi, st->rB_m[i]);
        v3_store(fL, st->fL_N[i]);
        v3_store(fU, st->fU_N[i]);
        v3_store(Mleg, st->M_Nm[i]);
        st->L_m[i] = L;
        k->L_m[i] = L;
        k->Ldot_mps[i] = Ld;
        k->Lddot_mps2[i] = Ldd;

        Msum += mlo + mup;
        c = v3_add(c, v3_add(v3_scale(pL, mlo), v3_scale(pU, mup)));
        add_mrr(&S, mlo, pL);
        add_mrr(&S, mup, pU);
        fsum = v3_add(fsum, v3_add(fL, fU));
        nsum = v3_add(nsum, v3_add(v3_add(v3_cross(pL, fL), v3_cross(pU, fU)), Mleg));
    }

    /* end effector: e_P = B R_P e_Po (A.24), a = a_Pr + a_P (A.27, A.28), I_P (A.31) */
    v3 eo = m3_mulv(BRP, v3_load(ee->com_m));
    m3 IE = rotate_sym(BRP, m3_load(ee->inertia_kgm2));
    v3 aE = cabin_point_acc(aP, wP, eP, eo);
    v3 fE = v3_scale(v3_sub(g, aE), ee->mass_kg);
    v3 ME = v3_neg(v3_add(m3_mulv(IE, eP), v3_cross(wP, m3_mulv(IE, wP))));
    v3 pE = v3_add(d, v3_add(btP, eo));
    v3_store(eo, st->eo_m);
    v3_store(pE, st->rE_m);
    v3_store(fE, st->fE_N);
    v3_store(ME, st->ME_Nm);
    m3_store(IE, st->IE_kgm2);
    Msum += ee->mass_kg;
    c = v3_axpy(ee->mass_kg, pE, c);
    Isum = m3_add(Isum, IE);
    add_mrr(&S, ee->mass_kg, pE);
    fsum = v3_add(fsum, fE);
    nsum = v3_add(nsum, v3_add(v3_cross(pE, fE), ME));

    /* the framework and the SAS base: loads (Eqs. 13-17, 19-25) and their share of the inertia */
    for (int j = 0; j < 2; j++) {
        v3 r = v3_load(st->rR_m[j]), w, e, a;
        m3 Ib = m3_load(CM3(st->IR_kgm2[j]));
        double mj = j ? m->def.cabin.sas_base.mass_kg : m->def.cabin.framework.mass_kg;
        if (rigid) {
            w = wB, e = eB;
            a = e0 ? v3_cross(wB, v3_cross(wB, r)) : cabin_point_acc(aO, wB, eB, r);
        } else {
            const fss_cabin_body *bd = &k->body[FSS_BODY_FRAMEWORK + j];
            w = m3_tmulv(RB, v3_load(bd->w_radps));
            e = m3_tmulv(RB, v3_load(bd->e_radps2));
            a = m3_tmulv(RB, v3_load(bd->a_mps2));
            r = m3_tmulv(RB, v3_sub(v3_load(bd->com_m), tC));
            Ib = m3_mul(m3_transpose(RB), m3_mul(m3_load(bd->inertia_kgm2), RB));
            v3_store(r, st->rR_m[j]);
            m3_store(Ib, st->IR_kgm2[j]);
            Msum += mj;
            c = v3_axpy(mj, r, c);
            Isum = m3_add(Isum, Ib);
            add_mrr(&S, mj, r);
        }
        v3 fj = v3_scale(v3_sub(g, a), mj);
        v3 wIw = v3_cross(w, m3_mulv(Ib, w));
        v3 Mj = v3_neg(e0 ? wIw : v3_add(m3_mulv(Ib, e), wIw));
        v3_store(fj, st->fR_N[j]);
        v3_store(Mj, st->MR_Nm[j]);
        fsum = v3_add(fsum, fj);
        nsum = v3_add(nsum, v3_add(v3_cross(r, fj), Mj));
    }
    /* to {G} */
    S.m[1][0] = S.m[0][1], S.m[2][0] = S.m[0][2], S.m[2][1] = S.m[1][2];
    double trS = S.m[0][0] + S.m[1][1] + S.m[2][2];
    m3 IO = m3_add(Isum, m3_sub(m3_scale(m3_identity(), trS), S)); /* about O_C: I + m (|r|^2 1 - r r^T) */
    if (rigid) {
        Msum += st->c_M;
        c = v3_add(c, v3_load(st->c_c));
        IO = m3_add(IO, m3_load(CM3(st->c_I)));
    }
    v3 cg = m3_mulv(RB, c);
    m3 IOg = rotate_sym(RB, IO);
    v3 f = m3_mulv(RB, fsum), n = m3_mulv(RB, nsum);
    /* spatial inertia about O_C: [[M 1, -[c]x], [[c]x, I_O]] (fss_cabin_kin_reaction_inertia) */
    m3 blk[2][2] = {{m3_scale(m3_identity(), Msum), m3_scale(m3_skew(cg), -1.0)}, {m3_skew(cg), IOg}};
    for (int r = 0; r < 2; r++)
        for (int q = 0; q < 2; q++)
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) st->A[3 * r + i][3 * q + j] = blk[r][q].m[i][j];
    v3_store(f, st->w0);
    v3_store(n, st->w0 + 3);
    return FSS_OK;
}

int STAGE_FN(cabin_stage_forces)(const fss_model *m, const fss_cabin_kin *k, const cabin_stage *st, const double acc[6],
                       const double *g_statics, cabin_hcache *hc, fss_cabin_forces *out)
{
    const fss_sas_def *sd = &m->def.sas;
    const double mlo = sd->leg_base_side.mass_kg, mup = sd->leg_platform_side.mass_kg, mE = sd->end_effector.mass_kg;
    m3 RB = m3_load(CM3(st->RB));
    int statics = g_statics != NULL;
    v3 aC = statics ? v3_zero() : v3_load(acc), eC = statics ? v3_zero() : v3_load(acc + 3);
    v3 gb = statics ? m3_tmulv(RB, v3_load(g_statics)) : v3_zero();
    v3 aCb = m3_tmulv(RB, aC), eCb = m3_tmulv(RB, eC);
    v3 rM = v3_load(st->rM_m);
    double N[6], FLeg[6];
    v3 FU[6];

    /* the loads at the platform acceleration {aC; eC}: f -= m (aC + eC x r), M -= I eC
     * (cabin_loads_shift); at rest (statics): the weights alone */
    v3 fE, ME;
    if (statics) {
        fE = v3_scale(gb, mE);
        ME = v3_zero();
    } else {
        fE = v3_sub(v3_load(st->fE_N), v3_scale(v3_add(aCb, v3_cross(eCb, v3_load(st->rE_m))), mE));
        ME = v3_sub(v3_load(st->ME_Nm), m3_mulv(m3_load(st->IE_kgm2), eCb));
    }
    /* end effector: Newton (27), Euler about o (28) */
    v3 nf = fE, nm = v3_add(v3_cross(v3_load(st->eo_m), fE), ME);
    /* the SAS's loads about M (base excluded): for M_A */
    v3 MAs = v3_add(v3_cross(v3_sub(v3_load(st->rE_m), rM), fE), ME);
    if (st->axial) { /* two legs at a time, as the scalar loop below */
        v3x2 zero2 = v3x2_bcast(v3_zero()), nf2 = zero2, nm2 = zero2, MA2 = zero2;
        v3x2 gb2 = v3x2_bcast(gb), aCb2 = v3x2_bcast(aCb), eCb2 = v3x2_bcast(eCb), rM2 = v3x2_bcast(rM);
        f2 m_lo = f2_set(mlo), m_up = f2_set(mup), cL = f2_set(st->cL_m), bI2 = f2_set(st->bI_kgm2);
        f2 dI2 = f2_set(st->dI_kgm2), one = f2_set(1.0);
        for (int i = 0; i < 6; i += 2) {
            v3x2 s = v3x2_load2(st->s, i), rB = v3x2_load2(st->rB_m, i);
            f2 lU = f2_make(st->lU_m[i], st->lU_m[i + 1]), L = f2_make(st->L_m[i], st->L_m[i + 1]);
            v3x2 fL, fU, Mleg;
            if (statics) {
                fL = v3x2_scale(gb2, m_lo);
                fU = v3x2_scale(gb2, m_up);
                Mleg = zero2;
            } else {
                v3x2 eB = v3x2_cross(eCb2, rB), es = v3x2_cross(eCb2, s);
                fL = v3x2_sub(v3x2_load2(st->fL_N, i), v3x2_scale(v3x2_add(aCb2, v3x2_axpy(cL, es, eB)), m_lo));
                fU = v3x2_sub(v3x2_load2(st->fU_N, i), v3x2_scale(v3x2_add(aCb2, v3x2_axpy(lU, es, eB)), m_up));
                Mleg = v3x2_sub(v3x2_load2(st->M_Nm, i), v3x2_axpy(dI2 * v3x2_dot(s, eCb2), s, v3x2_scale(eCb2, bI2)));
            }
            FU[i] = v3x2_lane(fU, 0), FU[i + 1] = v3x2_lane(fU, 1);
            v3x2 Dv = v3x2_neg(v3x2_add(v3x2_cross(s, v3x2_add(v3x2_scale(fL, cL), v3x2_scale(fU, lU))), Mleg));
            v3x2 Cv = v3x2_scale(v3x2_cross(Dv, s), one / L);
            nf2 = v3x2_sub(nf2, Cv);
            nm2 = v3x2_sub(nm2, v3x2_cross(v3x2_load2(st->brp_m, i), Cv));
            MA2 = v3x2_add(MA2, v3x2_sub(v3x2_cross(v3x2_sub(rB, rM2), v3x2_add(fL, fU)), Dv));
        }
        nf = v3_add(nf, v3_add(v3x2_lane(nf2, 0), v3x2_lane(nf2, 1)));
        nm = v3_add(nm, v3_add(v3x2_lane(nm2, 0), v3x2_lane(nm2, 1)));
        MAs = v3_add(MAs, v3_add(v3x2_lane(MA2, 0), v3x2_lane(MA2, 1)));
    } else
    for (int i = 0; i < 6; i++) {
        v3 s = v3_load(st->s[i]), rL = v3_load(st->rL_m[i]), rU = v3_load(st->rU_m[i]), rB = v3_load(st->rB_m[i]);
        v3 fL, fU, Mleg;
        if (statics) {
            fL = v3_scale(gb, mlo);
            fU = v3_scale(gb, mup);
            Mleg = v3_zero();
        } else {
            fL = v3_sub(v3_load(st->fL_N[i]), v3_scale(v3_add(aCb, v3_cross(eCb, v3_add(rB, rL))), mlo));
            fU = v3_sub(v3_load(st->fU_N[i]), v3_scale(v3_add(aCb, v3_cross(eCb, v3_add(rB, rU))), mup));
            Mleg = v3_sub(v3_load(st->M_Nm[i]), m3_mulv(m3_load(st->I_kgm2[i]), eCb));
        }
        FU[i] = fU;
        /* Eq. (30) about B_i; Eq. (26): C_i = D_i x s_i / L_i */
        v3 D = v3_neg(v3_add(v3_add(v3_cross(rL, fL), v3_cross(rU, fU)), Mleg));
        v3 C = v3_scale(v3_cross(D, s), 1.0 / st->L_m[i]);
        v3 rp = v3_load(st->brp_m[i]);
        nf = v3_sub(nf, C);
        nm = v3_sub(nm, v3_cross(rp, C));
        /* the leg's loads about M: (B_i - M) x (f_L + f_U) - D_i */
        MAs = v3_add(MAs, v3_sub(v3_cross(v3_sub(rB, rM), v3_add(fL, fU)), D));
    }
    N[0] = nf.x, N[1] = nf.y, N[2] = nf.z, N[3] = nm.x, N[4] = nm.y, N[5] = nm.z;
    if (!hc->have) { /* mat6_lu_factor of H, inline (this file's instruction set) */
        double(*H)[6] = hc->lu.a; /* Eq. (29): columns (s_i; rho_i), rho_i = (B R_P p_i) x s_i; the pose's alone */
        for (int i = 0; i < 6; i++) {
            v3 s = v3_load(st->s[i]), rho = v3_cross(v3_load(st->brp_m[i]), s);
            H[0][i] = s.x, H[1][i] = s.y, H[2][i] = s.z;
            H[3][i] = rho.x, H[4][i] = rho.y, H[5][i] = rho.z;
        }
        hc->lu.ok = lu6(hc->lu.a, hc->lu.piv, &hc->lu.minpiv, &hc->lu.maxpiv) == 0;
        hc->have = 1;
    }
    if (!hc->lu.ok || !(hc->lu.maxpiv / hc->lu.minpiv <= FSS_SAS_SINGULAR_PIVOT_RATIO)) return FSS_ERR_SINGULAR;
    memcpy(FLeg, N, sizeof FLeg); /* mat6_lu_solve */
    lu6_solve(CM6(hc->lu.a), hc->lu.piv, FLeg);
    for (int i = 0; i < 6; i++) {
        out->L_m[i] = k->L_m[i];
        out->Ldot_mps[i] = k->Ldot_mps[i];
        out->Lddot_mps2[i] = k->Lddot_mps2[i];
        out->F_N[i] = -(FLeg[i] + v3_dot(v3_load(st->s[i]), FU[i])); /* Eq. (31), extension-positive */
    }

    /* drive torques from the sums of the loads, in {B}: M_A = -(SAS's and base's loads about M),
     * M_B adds the framework's (Eqs. 33-36 summed) */
    v3 MA = v3_neg(MAs);
    for (int j = 1; j >= 0; j--) { /* SAS base, then framework */
        v3 r = v3_load(st->rR_m[j]), fj, Mj;
        double mj = j ? m->def.cabin.sas_base.mass_kg : m->def.cabin.framework.mass_kg;
        if (statics) {
            fj = v3_scale(gb, mj);
            Mj = v3_zero();
        } else {
            fj = v3_sub(v3_load(st->fR_N[j]), v3_scale(v3_add(aCb, v3_cross(eCb, r)), mj));
            Mj = v3_sub(v3_load(st->MR_Nm[j]), m3_mulv(m3_load(CM3(st->IR_kgm2[j])), eCb));
        }
        MA = v3_sub(MA, v3_add(v3_cross(v3_sub(r, rM), fj), Mj));
        if (j == 1)
            out->TA_Nm = v3_dot(v3_load(st->axA), MA);
        else
            out->TB_Nm = v3_dot(v3_load(st->axB), MA); /* M_B */
    }
    return FSS_OK;
}
