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
#define CM32(a) ((const double(*)[3][2])(a))

/* The legs in lanes: STAGE_W = 2 (three iterations of legs (0, 1), (2, 3), (4, 5)) or 4 (legs
 * (0..3), then (4, 5) with lanes 2, 3 repeating them, never stored). Per-leg quantities are kept
 * by component, a[c][leg] (cabin_stage). Sums over the legs are formed in the order of the
 * two-lane loop whatever the width: per lane pair ((0 + legs 0, 1) + legs 2, 3) + legs 4, 5, then
 * the two lanes added. */
#ifndef STAGE_W
#define STAGE_W 2
#endif
#if STAGE_W == 4
#include "math/vec3x4.h"
typedef f4 fw;
typedef v3x4 v3w;
#define VW(op) v3x4_##op
#define FW(op) f4_##op
#else
typedef f2 fw;
typedef v3x2 v3w;
#define VW(op) v3x2_##op
#define FW(op) f2_##op
#endif

/* lanes of legs i.. from a[6] (the repeated lanes of the last four-lane iteration: legs 4, 5) */
static inline fw ldw(const double *a, int i)
{
    fw v;
#if STAGE_W == 4
    if (i + STAGE_W <= 6) {
        memcpy(&v, a + i, sizeof v);
    } else {
        f2 h;
        memcpy(&h, a + i, sizeof h);
        v = f4_dup2(h);
    }
#else
    memcpy(&v, a + i, sizeof v);
#endif
    return v;
}
/* legs i.. (those that exist) to a[6] */
static inline void stw(double *a, int i, fw v)
{
#if STAGE_W == 4
    if (i + STAGE_W <= 6)
        memcpy(a + i, &v, sizeof v);
    else {
        f2 h = f4_lo(v);
        memcpy(a + i, &h, sizeof h);
    }
#else
    memcpy(a + i, &v, sizeof v);
#endif
}
static inline v3w ld3w(const double (*a)[6], int i) { return VW(make)(ldw(a[0], i), ldw(a[1], i), ldw(a[2], i)); }
static inline void st3w(double (*a)[6], int i, v3w v)
{
    stw(a[0], i, v.x);
    stw(a[1], i, v.y);
    stw(a[2], i, v.z);
}
/* acc += the lanes of legs i.. in the two-lane loop's order */
static inline f2 acc2(f2 acc, fw x, int i)
{
#if STAGE_W == 4
    if (i + 4 <= 6) return (acc + f4_lo(x)) + f4_hi(x);
    return acc + f4_lo(x);
#else
    (void)i;
    return acc + x;
#endif
}
static inline v3x2 acc32(v3x2 acc, v3w x, int i)
{
    return v3x2_make(acc2(acc.x, x.x, i), acc2(acc.y, x.y, i), acc2(acc.z, x.z, i));
}
/* one leg of the a[c][leg] arrays */
static inline v3 ld3(const double (*a)[6], int i) { return v3_make(a[0][i], a[1][i], a[2][i]); }
static inline void st3(double (*a)[6], int i, v3 v) { a[0][i] = v.x, a[1][i] = v.y, a[2][i] = v.z; }

/* A leg part symmetric about the leg axis (Ibody = diag(a, b, b)) with its mass centre on it. */
static int part_axial(const fss_body_def *b)
{
    const double(*J)[3] = b->inertia_kgm2;
    return b->com_m[1] == 0 && b->com_m[2] == 0 && J[0][1] == 0 && J[0][2] == 0 && J[1][0] == 0 && J[1][2] == 0 &&
           J[2][0] == 0 && J[2][1] == 0 && J[1][1] == J[2][2];
}

/* what the legs' equations read of the model alone (cabin_stage's cache): the base and platform
 * points by component; whether the leg parts are axial, and then their summed inertia terms */
static void legs_const(const fss_model *m, cabin_stage *st)
{
    const fss_body_def *lb = &m->def.sas.leg_base_side, *lp = &m->def.sas.leg_platform_side;
    for (int i = 0; i < 6; i++) {
        st3(st->c_b, i, v3_load(m->def.sas.base_points_m[i]));
        st3(st->c_p, i, v3_load(m->def.sas.platform_points_m[i]));
    }
    const double(*Jl)[3] = lb->inertia_kgm2, (*Ju)[3] = lp->inertia_kgm2;
    st->axial = part_axial(lb) && part_axial(lp);
    st->bI_kgm2 = Jl[1][1] + Ju[1][1];
    st->dI_kgm2 = (Jl[0][0] - Jl[1][1]) + (Ju[0][0] - Ju[1][1]);
    st->cL_m = lb->com_m[0];
    st->c_legs_m = m;
}

static int finite_all(const double *a, int n)
{
    fw z = FW(set)(0.0); /* x - x is 0 for a finite x, NaN otherwise (in any order) */
    int nw = n / STAGE_W;
    for (int i = 0; i < nw; i++) {
        fw x;
        memcpy(&x, a + STAGE_W * i, sizeof x);
        z += x - x;
    }
    double r = 0;
    for (int j = 0; j < STAGE_W; j++) r += z[j];
    for (int i = STAGE_W * nw; i < n; i++) r += a[i] - a[i];
    return r == 0;
}

/* R I R^T for a symmetric I: the upper triangle as m3_rotate_tensor forms it, the lower mirrored
 * (exactly symmetric). Two entries at a time in the lanes of f2, each as the scalar sum
 * (a0 b0 + a1 b1) + a2 b2: T = R I by rows (columns 0, 1 paired), then the pairs (00, 01),
 * (02, 11), (12, 22) of T R^T. */
static inline m3 rotate_sym(m3 R, m3 I)
{
    double T[3][3];
    f2 I0 = {I.m[0][0], I.m[0][1]}, I1 = {I.m[1][0], I.m[1][1]}, I2 = {I.m[2][0], I.m[2][1]};
    for (int i = 0; i < 3; i++) {
        f2 t = f2_set(R.m[i][0]) * I0 + f2_set(R.m[i][1]) * I1 + f2_set(R.m[i][2]) * I2;
        T[i][0] = t[0], T[i][1] = t[1];
        T[i][2] = R.m[i][0] * I.m[0][2] + R.m[i][1] * I.m[1][2] + R.m[i][2] * I.m[2][2];
    }
    f2 p[3];
    const int a[3][2] = {{0, 0}, {0, 1}, {1, 2}}, b[3][2] = {{0, 1}, {2, 1}, {2, 2}}; /* rows of T, of R */
    for (int q = 0; q < 3; q++) {
        const int i0 = a[q][0], i1 = a[q][1], j0 = b[q][0], j1 = b[q][1];
        p[q] = (f2){T[i0][0], T[i1][0]} * (f2){R.m[j0][0], R.m[j1][0]} + (f2){T[i0][1], T[i1][1]} * (f2){R.m[j0][1], R.m[j1][1]} +
               (f2){T[i0][2], T[i1][2]} * (f2){R.m[j0][2], R.m[j1][2]};
    }
    m3 r = {{{p[0][0], p[0][1], p[1][0]}, {p[0][1], p[1][1], p[2][0]}, {p[1][0], p[2][0], p[2][1]}}};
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
        for (int a = 0; a < 3; a++) { /* the same by lane (j) */
            st->c_rR2[a][j] = v3_get(r[j], a);
            for (int b = 0; b < 3; b++) st->c_IR2[a][b][j] = I[j].m[a][b];
        }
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
    if (!finite_all((const double *)in, (int)(sizeof *in / sizeof(double))) || !finite_all(&BRPa[0][0], 9)) return FSS_ERR_INVALID;
    const fss_sas_def *sd = &m->def.sas;
    const fss_body_def *lb = &sd->leg_base_side, *lp = &sd->leg_platform_side, *ee = &sd->end_effector;
    const int lite = st->lite; /* only A, w0 and the power's inputs */
    st->full = !lite;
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
        if (!e0) { /* with e0 no term reads eps_B or the platform's acceleration */
            eB = m3_tmulv(RB, v3_load(in->eC_radps2));
            aO = m3_tmulv(RB, v3_load(in->aC_mps2));
        } else
            eB = v3_zero();
        aB = e0 ? v3_cross(wB, v3_cross(wB, d)) : cabin_point_acc(aO, wB, eB, d); /* Eqs. (23), (24) */
        if (!lite) { /* for cabin_stage_forces */
            memcpy(st->rR_m, st->c_rR, sizeof st->rR_m);
            memcpy(st->IR_kgm2, st->c_IR, sizeof st->IR_kgm2);
            v3_store(v3_make(1, 0, 0), st->axA);                               /* x of {L_f} = x of {B} */
            v3_store(v3_make(st->c_CRB[1][0], st->c_CRB[1][1], st->c_CRB[1][2]), st->axB); /* y of {C} */
        }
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
    v3_store(bvP, st->vP_mps);
    v3_store(bwP, st->wP_radps);
    v3 wP = v3_add(wB, bwP);
    v3 eP = v3_add(beP, v3_cross(wB, bwP));
    if (!e0) eP = v3_add(eB, eP);
    v3 aPb = e0 ? v3_add(aB, v3_cross(wB, v3_cross(wB, btP))) : cabin_point_acc(aB, wB, eB, btP);
    v3 aP = v3_add(aPb, v3_add(baP, v3_scale(v3_cross(wB, bvP), 2.0)));
    if (!lite) {
        v3_store(v3_add(tC, m3_mulv(RB, v3_add(d, btP))), k->tP_m);
        v3 zP = m3_mulv(RB, m3_col(BRP, 2)); /* the terminal's axis, G R_P's third column */
        k->RP[0][2] = zP.x, k->RP[1][2] = zP.y, k->RP[2][2] = zP.z;
    }

    /* the {B} part of the reaction inertia and of the wrench at zero platform acceleration */
    double Msum = 0;
    v3 c = v3_zero(), fsum = v3_zero(), nsum = v3_zero();
    m3 Isum = m3_zero(), S = m3_zero();

    if (st->c_legs_m != m) legs_const(m, st);
    int axial = st->axial;
    double mlo = lb->mass_kg, mup = lp->mass_kg, bI = st->bI_kgm2, dI = st->dI_kgm2;
    const double(*Jl)[3] = lb->inertia_kgm2, (*Ju)[3] = lp->inertia_kgm2;
    if (axial) { /* STAGE_W legs at a time, the scalar loop's operations in each lane */
        v3w btP2 = VW(bcast)(btP), bvP2 = VW(bcast)(bvP), baP2 = VW(bcast)(baP), bwP2 = VW(bcast)(bwP);
        v3w beP2 = VW(bcast)(beP), wB2 = VW(bcast)(wB), eB2 = VW(bcast)(eB), aB2 = VW(bcast)(aB);
        v3w g2 = VW(bcast)(g), d2 = VW(bcast)(d);
        fw cL = FW(set)(lb->com_m[0]), cU = FW(set)(lp->com_m[0]), bI2 = FW(set)(bI), dI2 = FW(set)(dI);
        fw m_lo = FW(set)(mlo), m_up = FW(set)(mup), two = FW(set)(2.0), one = FW(set)(1.0);
        v3x2 zero2 = v3x2_bcast(v3_zero());
        v3x2 c2 = zero2, f2s = zero2, n2s = zero2;
        f2 S00 = f2_set(0), S01 = S00, S02 = S00, S11 = S00, S12 = S00, S22 = S00;
        f2 q00 = S00, q01 = S00, q02 = S00, q11 = S00, q12 = S00, q22 = S00; /* sum of s s^T */
#pragma GCC unroll 3
        for (int i = 0; i < 6; i += STAGE_W) {
            v3w bi = ld3w(CM6(st->c_b), i);
            v3w brp = VW(m3mulv)(BRP, ld3w(CM6(st->c_p), i));             /* B R_P p_i */
            v3w bS = VW(add)(VW(sub)(btP2, bi), brp);                    /* (A.4), (A.5) */
            fw L = FW(sqrt)(VW(dot)(bS, bS));                            /* (A.6) */
            for (int j = 0; j < STAGE_W && i + j < 6; j++)
                if (!(L[j] > 1e-9)) return FSS_ERR_SINGULAR;
            fw iL = one / L;
            v3w s = VW(scale)(bS, iL);                                   /* (A.7) */
            v3w rSd = VW(add)(bvP2, VW(cross)(bwP2, brp));               /* (A.8) */
            v3w Sd = VW(add)(VW(cross)(wB2, bS), rSd);
            fw Ld = VW(dot)(s, Sd);                                      /* (A.10) */
            v3w Wp = VW(scale)(VW(cross)(s, Sd), iL);                    /* (A.11) */
            fw spin = VW(dot)(wB2, s);
            v3w W = VW(axpy)(spin, s, Wp);
            v3w sdot = VW(cross)(Wp, s);
            v3w rSdd = VW(add)(baP2, VW(add)(VW(cross)(beP2, brp), VW(cross)(bwP2, VW(cross)(bwP2, brp)))); /* (A.13) */
            v3w Sdd = VW(cross)(wB2, VW(add)(Sd, rSd)); /* (A.12) */
            if (!e0) Sdd = VW(add)(VW(cross)(eB2, bS), Sdd);
            Sdd = VW(add)(Sdd, rSdd);
            fw Ldd = L * VW(dot)(Wp, Wp) + VW(dot)(s, Sdd);              /* (A.16) */
            v3w A = VW(scale)(VW(sub)(VW(cross)(s, Sdd), VW(scale)(Wp, two * Ld)), iL); /* (A.17) */
            fw sa = VW(dot)(wB2, sdot);
            if (!e0) sa = VW(dot)(eB2, s) + sa;
            A = VW(add)(A, VW(add)(VW(scale)(s, sa), VW(scale)(sdot, spin)));
            v3w aBi = e0 ? VW(add)(aB2, VW(cross)(wB2, VW(cross)(wB2, bi))) : VW(point_acc)(aB2, wB2, eB2, bi); /* (A.23) */
            v3w rBi = VW(add)(d2, bi);
            v3w cor = VW(add)(VW(scale)(s, Ldd), VW(scale)(sdot, two * Ld));
            fw lU = L + cU;
            v3w rL = VW(scale)(s, cL), rU = VW(scale)(s, lU);
            v3w q = VW(add)(VW(cross)(A, s), VW(cross)(W, sdot));
            v3w aL = VW(axpy)(cL, q, aBi);
            v3w aU = VW(add)(VW(axpy)(lU, q, aBi), cor);
            v3w Mleg = VW(neg)(VW(add)(VW(scale)(A, bI2), VW(scale)(VW(axpy)(VW(dot)(s, A), s, VW(scale)(sdot, spin)), dI2)));
            v3w fL = VW(scale)(VW(sub)(g2, aL), m_lo), fU = VW(scale)(VW(sub)(g2, aU), m_up);
            v3w pL = VW(add)(rBi, rL), pU = VW(add)(rBi, rU);
            st3w(st->s, i, s);
            st3w(st->brp_m, i, brp);
            st3w(st->rB_m, i, rBi);
            st3w(st->fL_N, i, fL);
            st3w(st->fU_N, i, fU);
            st3w(st->M_Nm, i, Mleg);
            stw(st->lU_m, i, lU);
            stw(st->L_m, i, L);
            stw(st->Ld_mps, i, Ld);
            if (!lite) stw(k->L_m, i, L), stw(k->Ldot_mps, i, Ld), stw(k->Lddot_mps2, i, Ldd);
            q00 = acc2(q00, s.x * s.x, i), q01 = acc2(q01, s.x * s.y, i), q02 = acc2(q02, s.x * s.z, i);
            q11 = acc2(q11, s.y * s.y, i), q12 = acc2(q12, s.y * s.z, i), q22 = acc2(q22, s.z * s.z, i);
            v3w mpL = VW(scale)(pL, m_lo), mpU = VW(scale)(pU, m_up);
            c2 = acc32(c2, VW(add)(mpL, mpU), i);
            S00 = acc2(S00, mpL.x * pL.x + mpU.x * pU.x, i), S01 = acc2(S01, mpL.x * pL.y + mpU.x * pU.y, i);
            S02 = acc2(S02, mpL.x * pL.z + mpU.x * pU.z, i), S11 = acc2(S11, mpL.y * pL.y + mpU.y * pU.y, i);
            S12 = acc2(S12, mpL.y * pL.z + mpU.y * pU.z, i), S22 = acc2(S22, mpL.z * pL.z + mpU.z * pU.z, i);
            f2s = acc32(f2s, VW(add)(fL, fU), i);
            n2s = acc32(n2s, VW(add)(VW(add)(VW(cross)(pL, fL), VW(cross)(pU, fU)), Mleg), i);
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
        double b6 = 6.0 * bI, zb = 0.0 * b6; /* m3_add(m3_scale(1, 6 bI), m3_scale(ss, dI)) written out */
        for (int r = 0; r < 3; r++)
            for (int q = 0; q < 3; q++) Isum.m[r][q] = (r == q ? b6 : zb) + ss.m[r][q] * dI;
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
            m3 T = cabin_leg_frame(s, bi);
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
        st3(st->s, i, s);
        st3(st->brp_m, i, brp);
        st3(st->rL_m, i, rL);
        st3(st->rU_m, i, rU);
        st3(st->rB_m, i, rBi);
        st3(st->fL_N, i, fL);
        st3(st->fU_N, i, fU);
        st3(st->M_Nm, i, Mleg);
        st->L_m[i] = L;
        st->Ld_mps[i] = Ld;
        if (!lite) k->L_m[i] = L, k->Ldot_mps[i] = Ld, k->Lddot_mps2[i] = Ldd;

        Msum += mlo + mup;
        c = v3_add(c, v3_add(v3_scale(pL, mlo), v3_scale(pU, mup)));
        add_mrr(&S, mlo, pL);
        add_mrr(&S, mup, pU);
        fsum = v3_add(fsum, v3_add(fL, fU));
        nsum = v3_add(nsum, v3_add(v3_add(v3_cross(pL, fL), v3_cross(pU, fU)), Mleg));
    }
    st->lu_have = 0; /* H and its LU: on first use (cabin_stage_forces) */

    /* end effector: e_P = B R_P e_Po (A.24), a = a_Pr + a_P (A.27, A.28), I_P (A.31) */
    v3 eo = m3_mulv(BRP, v3_load(ee->com_m));
    m3 IE = rotate_sym(BRP, m3_load(ee->inertia_kgm2));
    v3 aE = cabin_point_acc(aP, wP, eP, eo);
    v3 fE = v3_scale(v3_sub(g, aE), ee->mass_kg);
    v3 ME; /* -(I e + w x I w), I e and I w in the two lanes of one m3_mulv */
    {
        v3x2 ew = v3x2_make((f2){eP.x, wP.x}, (f2){eP.y, wP.y}, (f2){eP.z, wP.z}), Iv;
        Iv.x = f2_set(IE.m[0][0]) * ew.x + f2_set(IE.m[0][1]) * ew.y + f2_set(IE.m[0][2]) * ew.z;
        Iv.y = f2_set(IE.m[1][0]) * ew.x + f2_set(IE.m[1][1]) * ew.y + f2_set(IE.m[1][2]) * ew.z;
        Iv.z = f2_set(IE.m[2][0]) * ew.x + f2_set(IE.m[2][1]) * ew.y + f2_set(IE.m[2][2]) * ew.z;
        ME = v3_neg(v3_add(v3x2_lane(Iv, 0), v3_cross(wP, v3x2_lane(Iv, 1))));
    }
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
    if (rigid && e0) { /* the simulation's stage: both bodies in the two lanes, the loop's operations */
        v3x2 r = v3x2_make(f2_load(st->c_rR2[0]), f2_load(st->c_rR2[1]), f2_load(st->c_rR2[2]));
        v3x2 w = v3x2_bcast(wB), Iw;
        f2 mj = {m->def.cabin.framework.mass_kg, m->def.cabin.sas_base.mass_kg};
        v3x2 a = v3x2_cross(w, v3x2_cross(w, r));
        v3x2 fj = v3x2_scale(v3x2_sub(v3x2_bcast(g), a), mj);
        const double(*I2)[3][2] = CM32(st->c_IR2); /* m3_mulv(Ib, w) in each lane */
        Iw.x = f2_load(I2[0][0]) * w.x + f2_load(I2[0][1]) * w.y + f2_load(I2[0][2]) * w.z;
        Iw.y = f2_load(I2[1][0]) * w.x + f2_load(I2[1][1]) * w.y + f2_load(I2[1][2]) * w.z;
        Iw.z = f2_load(I2[2][0]) * w.x + f2_load(I2[2][1]) * w.y + f2_load(I2[2][2]) * w.z;
        v3x2 Mj = v3x2_neg(v3x2_cross(w, Iw));
        v3x2 nj = v3x2_add(v3x2_cross(r, fj), Mj);
        for (int j = 0; j < 2; j++) {
            if (!lite) v3_store(v3x2_lane(fj, j), st->fR_N[j]), v3_store(v3x2_lane(Mj, j), st->MR_Nm[j]);
            fsum = v3_add(fsum, v3x2_lane(fj, j));
            nsum = v3_add(nsum, v3x2_lane(nj, j));
        }
    } else
    for (int j = 0; j < 2; j++) {
        v3 r = v3_load(st->c_rR[j]), w, e, a; /* the resting rotator's (rigid), else below */
        m3 Ib = m3_load(CM3(st->c_IR[j]));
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
        if (!lite) v3_store(fj, st->fR_N[j]), v3_store(Mj, st->MR_Nm[j]);
        fsum = v3_add(fsum, fj);
        nsum = v3_add(nsum, v3_add(v3_cross(r, fj), Mj));
    }
    /* to {G} */
    S.m[1][0] = S.m[0][1], S.m[2][0] = S.m[0][2], S.m[2][1] = S.m[1][2];
    double trS = S.m[0][0] + S.m[1][1] + S.m[2][2], ztr = 0.0 * trS;
    m3 IO; /* about O_C: I + m (|r|^2 1 - r r^T), m3_add(I, m3_sub(m3_scale(1, trS), S)) written out */
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) IO.m[i][j] = Isum.m[i][j] + ((i == j ? trS : ztr) - S.m[i][j]);
    if (rigid) {
        Msum += st->c_M;
        c = v3_add(c, v3_load(st->c_c));
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++) IO.m[i][j] += st->c_I[i][j];
    }
    v3 cg = m3_mulv(RB, c);
    m3 IOg = rotate_sym(RB, IO);
    v3 f = m3_mulv(RB, fsum), n = m3_mulv(RB, nsum);
    /* spatial inertia about O_C: [[M 1, -[c]x], [[c]x, I_O]] (fss_cabin_kin_reaction_inertia); the
     * entries of M 1, -1 [c]x and [c]x written out (the same values: 1 M = M, -1 (-c) = c).
     * Stored two entries at a time (the reader copies the matrix in 16-byte pieces: each then comes
     * whole from one store). */
    double zM = 0.0 * Msum;
    const f2 Arow[6][3] = {
        {{Msum, zM}, {zM, -0.0}, {cg.z, -cg.y}},
        {{zM, Msum}, {zM, -cg.z}, {-0.0, cg.x}},
        {{zM, zM}, {Msum, cg.y}, {-cg.x, -0.0}},
        {{0.0, -cg.z}, {cg.y, IOg.m[0][0]}, {IOg.m[0][1], IOg.m[0][2]}},
        {{cg.z, 0.0}, {-cg.x, IOg.m[1][0]}, {IOg.m[1][1], IOg.m[1][2]}},
        {{-cg.y, cg.x}, {0.0, IOg.m[2][0]}, {IOg.m[2][1], IOg.m[2][2]}},
    };
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 3; j++) memcpy(&st->A[i][2 * j], &Arow[i][j], sizeof(f2));
    v3_store(f, st->w0);
    v3_store(n, st->w0 + 3);
    return FSS_OK;
}

/* One set of the bodies' loads through Eqs. (26)-(30) and (33)-(36): the end effector's and the
 * legs' sums, two lanes (axial legs) or scalar. */
typedef struct {
    v3 nf, nm, MAs;          /* Newton/Euler sums of the end effector and legs; the SAS's loads about M */
    v3x2 nf2, nm2, MA2;      /* the legs' lanes (axial) */
    double sFU[6];           /* s_i . f_U,i */
} stage_chain;

/* the legs i.. with loads fL, fU, Mleg: Eq. (30) about B_i, Eq. (26) C_i = D_i x s_i / L_i */
static inline void chain_legs(stage_chain *c, int i, v3w s, v3w rB, v3w brp, fw iL, fw cL, fw lU, v3w rM2, v3w fL,
                              v3w fU, v3w Mleg, int torques)
{
    stw(c->sFU, i, VW(dot)(s, fU));
    v3w Dv = VW(neg)(VW(add)(VW(cross)(s, VW(add)(VW(scale)(fL, cL), VW(scale)(fU, lU))), Mleg));
    v3w Cv = VW(scale)(VW(cross)(Dv, s), iL);
    c->nf2 = acc32(c->nf2, VW(neg)(Cv), i);
    c->nm2 = acc32(c->nm2, VW(neg)(VW(cross)(brp, Cv)), i);
    if (torques) c->MA2 = acc32(c->MA2, VW(sub)(VW(cross)(VW(sub)(rB, rM2), VW(add)(fL, fU)), Dv), i);
}
static inline void chain_leg(stage_chain *c, int i, v3 s, v3 rL, v3 rU, v3 rB, v3 rp, double L, v3 rM, v3 fL, v3 fU,
                             v3 Mleg, int torques)
{
    c->sFU[i] = v3_dot(s, fU);
    v3 D = v3_neg(v3_add(v3_add(v3_cross(rL, fL), v3_cross(rU, fU)), Mleg));
    v3 C = v3_scale(v3_cross(D, s), 1.0 / L);
    c->nf = v3_sub(c->nf, C);
    c->nm = v3_sub(c->nm, v3_cross(rp, C));
    /* the leg's loads about M: (B_i - M) x (f_L + f_U) - D_i */
    if (torques) c->MAs = v3_add(c->MAs, v3_sub(v3_cross(v3_sub(rB, rM), v3_add(fL, fU)), D));
}
/* end effector: Newton (27), Euler about o (28); its loads about M (for M_A) */
static inline void chain_start(stage_chain *c, const cabin_stage *st, v3 rM, v3 fE, v3 ME, int torques)
{
    c->nf = fE;
    c->nm = v3_add(v3_cross(v3_load(st->eo_m), fE), ME);
    if (torques) c->MAs = v3_add(v3_cross(v3_sub(v3_load(st->rE_m), rM), fE), ME);
    c->nf2 = c->nm2 = c->MA2 = v3x2_bcast(v3_zero());
}
/* the legs' lanes added to the sums */
static inline void chain_sum(stage_chain *c, int axial, int torques)
{
    if (axial) {
        c->nf = v3_add(c->nf, v3_add(v3x2_lane(c->nf2, 0), v3x2_lane(c->nf2, 1)));
        c->nm = v3_add(c->nm, v3_add(v3x2_lane(c->nm2, 0), v3x2_lane(c->nm2, 1)));
        if (torques) c->MAs = v3_add(c->MAs, v3_add(v3x2_lane(c->MA2, 0), v3x2_lane(c->MA2, 1)));
    }
}
/* the leg forces from FLeg = H^-1 N (Eq. 31) and the drive torques (fj, Mj: the SAS base's and the
 * framework's loads) */
static inline void chain_out(const stage_chain *c, const double FLeg[6], const cabin_stage *st, v3 rM, const v3 fj[2],
                             const v3 Mj[2], fss_cabin_forces *out)
{
    for (int i = 0; i < 6; i++) out->F_N[i] = -(FLeg[i] + c->sFU[i]); /* Eq. (31), extension-positive */
    /* drive torques from the sums of the loads, in {B}: M_A = -(SAS's and base's loads about M),
     * M_B adds the framework's (Eqs. 33-36 summed) */
    v3 MA = v3_neg(c->MAs);
    for (int j = 1; j >= 0; j--) { /* SAS base, then framework */
        v3 r = v3_load(st->rR_m[j]);
        MA = v3_sub(MA, v3_add(v3_cross(v3_sub(r, rM), fj[j]), Mj[j]));
        if (j == 1)
            out->TA_Nm = v3_dot(v3_load(st->axA), MA);
        else
            out->TB_Nm = v3_dot(v3_load(st->axB), MA); /* M_B */
    }
}
/* N (Eqs. 27, 28) of a chain */
static inline void chain_N(const stage_chain *c, double N[6])
{
    N[0] = c->nf.x, N[1] = c->nf.y, N[2] = c->nf.z, N[3] = c->nm.x, N[4] = c->nm.y, N[5] = c->nm.z;
}

/* The chains of Eqs. (26)-(30) for the loads at the platform acceleration acc (cd; acc != NULL)
 * and at rest under g_static (cs; g_static != NULL), summed; the loads' accelerations in {B}. */
/* always inline: each caller's constant flags select its parts (power: one set, no torques) */
__attribute__((always_inline)) static inline void stage_chains(const fss_model *m, const cabin_stage *st, const double acc[6], int torques,
                                const double *g_static, stage_chain *cd, stage_chain *cs, v3 *aCb_, v3 *eCb_, v3 *gb_)
{
    const fss_sas_def *sd = &m->def.sas;
    const double mlo = sd->leg_base_side.mass_kg, mup = sd->leg_platform_side.mass_kg, mE = sd->end_effector.mass_kg;
    m3 RB = m3_load(CM3(st->RB));
    int dyn = acc != NULL, sta = g_static != NULL;
    v3 rM = v3_load(st->rM_m);
    v3 aCb = v3_zero(), eCb = v3_zero(), gb = v3_zero();

    /* the loads at the platform acceleration {aC; eC}: f -= m (aC + eC x r), M -= I eC
     * (cabin_loads_shift); at rest (statics): the weights alone */
    if (dyn) {
        aCb = m3_tmulv(RB, v3_load(acc)), eCb = m3_tmulv(RB, v3_load(acc + 3));
        v3 fE = v3_sub(v3_load(st->fE_N), v3_scale(v3_add(aCb, v3_cross(eCb, v3_load(st->rE_m))), mE));
        v3 ME = v3_sub(v3_load(st->ME_Nm), m3_mulv(m3_load(st->IE_kgm2), eCb));
        chain_start(cd, st, rM, fE, ME, torques);
    }
    if (sta) {
        gb = m3_tmulv(RB, v3_load(g_static));
        chain_start(cs, st, rM, v3_scale(gb, mE), v3_zero(), 1);
    }
    if (st->axial) { /* STAGE_W legs at a time, as the scalar loop below */
        v3w gb2 = VW(bcast)(gb), aCb2 = VW(bcast)(aCb), eCb2 = VW(bcast)(eCb), rM2 = VW(bcast)(rM);
        fw m_lo = FW(set)(mlo), m_up = FW(set)(mup), cL = FW(set)(st->cL_m), bI2 = FW(set)(st->bI_kgm2);
        fw dI2 = FW(set)(st->dI_kgm2), one = FW(set)(1.0);
#pragma GCC unroll 3
        for (int i = 0; i < 6; i += STAGE_W) {
            v3w s = ld3w(CM6(st->s), i), rB = ld3w(CM6(st->rB_m), i), brp = ld3w(CM6(st->brp_m), i);
            fw lU = ldw(st->lU_m, i), iL = one / ldw(st->L_m, i);
            if (dyn) {
                v3w eB = VW(cross)(eCb2, rB), es = VW(cross)(eCb2, s);
                v3w fL = VW(sub)(ld3w(CM6(st->fL_N), i), VW(scale)(VW(add)(aCb2, VW(axpy)(cL, es, eB)), m_lo));
                v3w fU = VW(sub)(ld3w(CM6(st->fU_N), i), VW(scale)(VW(add)(aCb2, VW(axpy)(lU, es, eB)), m_up));
                v3w Mleg = VW(sub)(ld3w(CM6(st->M_Nm), i), VW(axpy)(dI2 * VW(dot)(s, eCb2), s, VW(scale)(eCb2, bI2)));
                chain_legs(cd, i, s, rB, brp, iL, cL, lU, rM2, fL, fU, Mleg, torques);
            }
            if (sta)
                chain_legs(cs, i, s, rB, brp, iL, cL, lU, rM2, VW(scale)(gb2, m_lo), VW(scale)(gb2, m_up),
                           VW(bcast)(v3_zero()), 1);
        }
    } else
    for (int i = 0; i < 6; i++) {
        v3 s = ld3(CM6(st->s), i), rL = ld3(CM6(st->rL_m), i), rU = ld3(CM6(st->rU_m), i), rB = ld3(CM6(st->rB_m), i);
        v3 rp = ld3(CM6(st->brp_m), i);
        if (dyn) {
            v3 fL = v3_sub(ld3(CM6(st->fL_N), i), v3_scale(v3_add(aCb, v3_cross(eCb, v3_add(rB, rL))), mlo));
            v3 fU = v3_sub(ld3(CM6(st->fU_N), i), v3_scale(v3_add(aCb, v3_cross(eCb, v3_add(rB, rU))), mup));
            v3 Mleg = v3_sub(ld3(CM6(st->M_Nm), i), m3_mulv(m3_load(st->I_kgm2[i]), eCb));
            chain_leg(cd, i, s, rL, rU, rB, rp, st->L_m[i], rM, fL, fU, Mleg, torques);
        }
        if (sta) chain_leg(cs, i, s, rL, rU, rB, rp, st->L_m[i], rM, v3_scale(gb, mlo), v3_scale(gb, mup), v3_zero(), 1);
    }
    if (dyn) chain_sum(cd, st->axial, torques);
    if (sta) chain_sum(cs, st->axial, 1);
    *aCb_ = aCb, *eCb_ = eCb, *gb_ = gb;
}

int STAGE_FN(cabin_stage_forces)(CABIN_STAGE_FORCES_ARGS)
{
    const double mR[2] = {m->def.cabin.framework.mass_kg, m->def.cabin.sas_base.mass_kg};
    int dyn = acc != NULL, sta = g_static != NULL;
    v3 rM = v3_load(st->rM_m), aCb, eCb, gb;
    stage_chain cd = {0}, cs = {0}; /* (zeroed for the compiler: a set not asked for is not read) at the platform acceleration acc; at rest under g_static */
    stage_chains(m, st, acc, 1, g_static, &cd, &cs, &aCb, &eCb, &gb);
    if (!st->full) return FSS_ERR_INVALID; /* a lite evaluation did not form the forces' inputs */
    mat6_lu *lu = &st->lu; /* H, formed and factorised on first use (mat6_lu_factor, inline) */
    if (!st->lu_have) {
        double(*H)[6] = lu->a; /* Eq. (29): columns (s_i; rho_i), rho_i = (B R_P p_i) x s_i */
        for (int i = 0; i < 6; i++) {
            v3 s = ld3(CM6(st->s), i), rho = v3_cross(ld3(CM6(st->brp_m), i), s);
            H[0][i] = s.x, H[1][i] = s.y, H[2][i] = s.z;
            H[3][i] = rho.x, H[4][i] = rho.y, H[5][i] = rho.z;
        }
        lu->ok = lu6(lu->a, lu->piv, &lu->minpiv, &lu->maxpiv) == 0;
        st->lu_have = 1;
    }
    if (!lu->ok || !(lu->maxpiv / lu->minpiv <= FSS_SAS_SINGULAR_PIVOT_RATIO)) return FSS_ERR_SINGULAR;
    /* FLeg = H^-1 N (mat6_lu_solve), both sets in the two lanes of one substitution */
    double Fd[6], Fs[6];
    if (dyn) chain_N(&cd, Fd);
    if (sta) chain_N(&cs, Fs);
    if (dyn && sta)
        lu6_solve2(CM6(lu->a), lu->piv, Fd, Fs);
    else
        lu6_solve(CM6(lu->a), lu->piv, dyn ? Fd : Fs);
    v3 fj[2], Mj[2];
    if (dyn) {
        for (int j = 0; j < 2; j++) {
            v3 r = v3_load(st->rR_m[j]);
            fj[j] = v3_sub(v3_load(st->fR_N[j]), v3_scale(v3_add(aCb, v3_cross(eCb, r)), mR[j]));
            Mj[j] = v3_sub(v3_load(st->MR_Nm[j]), m3_mulv(m3_load(CM3(st->IR_kgm2[j])), eCb));
        }
        chain_out(&cd, Fd, st, rM, fj, Mj, out);
    }
    if (sta) {
        for (int j = 0; j < 2; j++) fj[j] = v3_scale(gb, mR[j]), Mj[j] = v3_zero();
        chain_out(&cs, Fs, st, rM, fj, Mj, out_static);
    }
    return FSS_OK;
}

double STAGE_FN(cabin_stage_power)(const fss_model *m, const cabin_stage *st, const double acc[6])
{
    /* sum F_i Ldot_i with F_i = -(FLeg_i + s_i . f_U,i) (Eq. 31), H FLeg = N (Eq. 29) and
     * Ldot = H^T u, u = {B t_P'; B w_P} (A.10: Ldot_i = s_i . (t_P' + w_P x B R_P p_i), the base's
     * spin w_B x S_i having no component along s_i): sum FLeg_i Ldot_i = N . u */
    stage_chain cd;
    if (!acc) return 0.0; /* (acc is required; this tells the compiler the chain is formed) */
    v3 aCb, eCb, gb;
    stage_chains(m, st, acc, 0, NULL, &cd, NULL, &aCb, &eCb, &gb);
    double P = v3_dot(cd.nf, v3_load(st->vP_mps)) + v3_dot(cd.nm, v3_load(st->wP_radps));
    for (int i = 0; i < 6; i++) P += cd.sFU[i] * st->Ld_mps[i];
    return -P;
}
