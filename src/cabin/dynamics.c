/* Newton-Euler inverse dynamics of the feed cabin on the moving cable platform
 * (Sect. 5.2, Eqs. (26)-(36)), and the cabin's reaction inertia on the platform.
 *
 * Order as in the paper: legs (Euler about B_i, Eq. 30 -> 26), end effector (Newton 27,
 * Euler 28 about its origin o) -> H F_Leg = N (29), drive forces (31), universal joints
 * (32), SAS base (33, 34, about the rotator centre M), framework (35, 36).
 * Differences from the printed equations (docs/model.md): accelerations are absolute
 * (the platform's rotation included); Eq. (34) gains the universal joints' axial torques
 * M_Ui s_i; the drive force is extension-positive, F = -(F_Leg + U). */
#include <string.h>

#include "cabin/cabin_eval.h"
#include "cabin/cabin_internal.h"

/* d'Alembert moment of a body about its mass centre: -(I eps + w x I w). */
static v3 inertial_moment(m3 I, v3 w, v3 e) { return v3_neg(v3_add(m3_mulv(I, e), v3_cross(w, m3_mulv(I, w)))); }

void cabin_kin_loads(const fss_model *m, const fss_cabin_kin *k, int statics, cabin_loads *L)
{
    v3 g = v3_load(m->def.gravity_mps2);
    for (int j = 0; j < FSS_CABIN_NBODIES; j++) {
        const fss_cabin_body *b = &k->body[j];
        if (statics) { /* at rest: the weight alone */
            v3_store(v3_scale(g, b->mass_kg), L->f_N[j]);
            memset(L->M_Nm[j], 0, sizeof L->M_Nm[j]);
            continue;
        }
        /* m (g - a): gravity plus d'Alembert force */
        v3_store(v3_scale(v3_sub(g, v3_load(b->a_mps2)), b->mass_kg), L->f_N[j]);
        v3_store(inertial_moment(m3_load(b->inertia_kgm2), v3_load(b->w_radps), v3_load(b->e_radps2)), L->M_Nm[j]);
    }
}

void cabin_loads_shift(const fss_cabin_kin *k, const cabin_loads *L0, const double aC_mps2[3], const double eC_radps2[3],
                       cabin_loads *L)
{
    /* the accelerations are affine in the platform's {a; eps}: the rigid field about O_C,
     * a += aC + eC x (com - tC), eps += eC */
    v3 aC = v3_load(aC_mps2), eC = v3_load(eC_radps2), tC = v3_load(k->tC_m);
    for (int j = 0; j < FSS_CABIN_NBODIES; j++) {
        const fss_cabin_body *b = &k->body[j];
        v3 da = v3_add(aC, v3_cross(eC, v3_sub(v3_load(b->com_m), tC)));
        v3_store(v3_sub(v3_load(L0->f_N[j]), v3_scale(da, b->mass_kg)), L->f_N[j]);
        v3_store(v3_sub(v3_load(L0->M_Nm[j]), m3_mulv(m3_load(b->inertia_kgm2), eC)), L->M_Nm[j]);
    }
}

int fss_cabin_dynamics(const fss_model *m, const fss_cabin_kin *k, fss_cabin_forces *out)
{
    return cabin_dynamics_ex(m, k, NULL, NULL, out);
}

int cabin_dynamics_ex(const fss_model *m, const fss_cabin_kin *k, const cabin_motion_shift *sh, cabin_hcache *hc,
                      fss_cabin_forces *out)
{
    cabin_loads L;
    cabin_kin_loads(m, k, sh && sh->statics, &L);
    if (sh && !sh->statics) cabin_loads_shift(k, &L, sh->aC_mps2, sh->eC_radps2, &L);
    return cabin_dynamics_loads(k, &L, hc, out);
}

int cabin_dynamics_loads(const fss_cabin_kin *k, const cabin_loads *L, cabin_hcache *hc, fss_cabin_forces *out)
{
    const fss_cabin_body *bd = k->body;
#define NET(j) v3_load(L->f_N[j])   /* m (g - a) of body j */
#define MOM(j) v3_load(L->M_Nm[j])  /* -(I eps + w x I w) of body j */
    const int EE = FSS_BODY_END_EFFECTOR;
    v3 tP = v3_load(k->tP_m), tM = v3_load(k->tM_m);
    v3 C[6], D[6];
    mat6 H;
    double N[6], FLeg[6];

    /* end effector: Newton (27) and Euler about o (28), as d'Alembert terms */
    v3 e = v3_sub(v3_load(bd[EE].com_m), tP);
    v3 fP = NET(EE);
    v3 mP = v3_add(v3_cross(e, fP), MOM(EE));
    v3 nf = fP, nm = mP;

    for (int i = 0; i < 6; i++) {
        const int lo = FSS_BODY_LEG + 2 * i, up = FSS_BODY_LEG + 2 * i + 1;
        v3 Bi = v3_load(k->Bi_m[i]), s = v3_load(k->s[i]);
        /* Eq. (30): D_i = sum m r x (a - g) + I A + W x I W over both parts, about B_i */
        v3 rL = v3_sub(v3_load(bd[lo].com_m), Bi), rU = v3_sub(v3_load(bd[up].com_m), Bi);
        D[i] = v3_neg(v3_add(v3_add(v3_cross(rL, NET(lo)), MOM(lo)), v3_add(v3_cross(rU, NET(up)), MOM(up))));
        /* Eq. (26): F_Si = C_i + F_Leg,i s_i with C_i = D_i x s_i / L_i */
        C[i] = v3_scale(v3_cross(D[i], s), 1.0 / k->L_m[i]);
        /* Eq. (29): H columns (s_i; rho_i), rho_i = (G R_P p_i) x s_i; N collects the rest */
        v3 rp = v3_sub(v3_load(k->Pi_m[i]), tP);
        v3 rho = v3_cross(rp, s);
        H.a[0][i] = s.x;
        H.a[1][i] = s.y;
        H.a[2][i] = s.z;
        H.a[3][i] = rho.x;
        H.a[4][i] = rho.y;
        H.a[5][i] = rho.z;
        nf = v3_sub(nf, C[i]);
        nm = v3_sub(nm, v3_cross(rp, C[i]));
    }
    N[0] = nf.x;
    N[1] = nf.y;
    N[2] = nf.z;
    N[3] = nm.x;
    N[4] = nm.y;
    N[5] = nm.z;
    /* H depends on the pose only: factorised once per kinematics when the caller keeps hc */
    cabin_hcache local;
    if (!hc) hc = &local, hc->have = 0;
    if (!hc->have) {
        mat6_lu_factor(&H, &hc->lu);
        hc->have = 1;
    }
    if (!hc->lu.ok || !(mat6_lu_pivot_ratio(&hc->lu) <= FSS_SAS_SINGULAR_PIVOT_RATIO)) return FSS_ERR_SINGULAR;
    mat6_lu_solve(&hc->lu, N, FLeg);

    /* legs: spherical-joint force, drive force (31), universal joint (32) */
    v3 sumFU = v3_zero(), sumMFU = v3_zero();
    for (int i = 0; i < 6; i++) {
        const int lo = FSS_BODY_LEG + 2 * i, up = FSS_BODY_LEG + 2 * i + 1;
        v3 s = v3_load(k->s[i]);
        v3 FS = v3_axpy(FLeg[i], s, C[i]);
        /* U_i = m_U s_i . (g - a_U): platform-side part's axial Newton equation */
        double U = v3_dot(s, NET(up));
        /* Eq. (32): F_Ui = m_L (a_L - g) + m_U (a_U - g) - F_Si */
        v3 FU = v3_neg(v3_add(v3_add(NET(lo), NET(up)), FS));
        double MU = v3_dot(s, D[i]); /* Eq. (30) along s_i */
        out->L_m[i] = k->L_m[i];
        out->Ldot_mps[i] = k->Ldot_mps[i];
        out->Lddot_mps2[i] = k->Lddot_mps2[i];
        out->F_N[i] = -(FLeg[i] + U); /* Eq. (31), extension-positive */
        v3_store(FS, out->FS_N[i]);
        v3_store(FU, out->FU_N[i]);
        out->MU_Nm[i] = MU;
        sumFU = v3_add(sumFU, FU);
        /* moment about M of the leg's reaction on the base: -(M t_bi x F_Ui) - M_Ui s_i */
        sumMFU = v3_add(sumMFU, v3_axpy(MU, s, v3_cross(v3_sub(v3_load(k->Bi_m[i]), tM), FU)));
    }

    /* SAS base: Eq. (33), Eq. (34) about M with the axial torques added */
    const int BASE = FSS_BODY_SAS_BASE, FW = FSS_BODY_FRAMEWORK;
    v3 kB = v3_sub(v3_load(bd[BASE].com_m), tM), kf = v3_sub(v3_load(bd[FW].com_m), tM);
    v3 FA = v3_sub(sumFU, NET(BASE));
    v3 MA = v3_sub(sumMFU, v3_add(v3_cross(kB, NET(BASE)), MOM(BASE)));
    /* framework: Eqs. (35), (36) */
    v3 FB = v3_sub(FA, NET(FW));
    v3 MB = v3_sub(MA, v3_add(v3_cross(kf, NET(FW)), MOM(FW)));
    v3_store(FA, out->FA_N);
    v3_store(MA, out->MA_Nm);
    v3_store(FB, out->FB_N);
    v3_store(MB, out->MB_Nm);
    out->TA_Nm = v3_dot(v3_load(k->axisA), MA);
    out->TB_Nm = v3_dot(v3_load(k->axisB), MB);
    /* the cabin's wrench on the platform: -(F_B, M_B) moved from M to O_C */
    v3 rM = v3_sub(tM, v3_load(k->tC_m));
    v3_store(v3_neg(FB), out->cab_force_N);
    v3_store(v3_neg(v3_add(MB, v3_cross(rM, FB))), out->cab_moment_Nm);
    return FSS_OK;
#undef NET
#undef MOM
}

int fss_cabin_inverse_dynamics(const fss_model *m, const fss_cabin_motion *in, fss_cabin_forces *out)
{
    fss_cabin_kin k;
    int st = fss_cabin_kinematics(m, in, &k);
    return st ? st : fss_cabin_dynamics(m, &k, out);
}

void fss_cabin_kin_reaction_inertia(const fss_cabin_kin *k, double A[6][6])
{
    double M = 0;
    v3 c = v3_zero();
    m3 I = m3_zero();
    v3 tC = v3_load(k->tC_m);
    for (int j = 0; j < FSS_CABIN_NBODIES; j++) {
        const fss_cabin_body *b = &k->body[j];
        v3 r = v3_sub(v3_load(b->com_m), tC);
        M += b->mass_kg;
        c = v3_axpy(b->mass_kg, r, c);
        I = m3_add(I, m3_add(m3_load(b->inertia_kgm2), m3_parallel_axis(b->mass_kg, r)));
    }
    /* spatial inertia about O_C: [[M 1, -[c]x], [[c]x, I_O]] with c = sum m r */
    m3 blk[2][2] = {{m3_scale(m3_identity(), M), m3_scale(m3_skew(c), -1.0)}, {m3_skew(c), I}};
    for (int r = 0; r < 2; r++)
        for (int q = 0; q < 2; q++)
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) A[3 * r + i][3 * q + j] = blk[r][q].m[i][j];
}

void cabin_kin_platform_terms(const fss_cabin_kin *k, const cabin_loads *L, double A[6][6], double w0[6])
{
    fss_cabin_kin_reaction_inertia(k, A);
    /* the cabin's wrench on the platform is the sum of its bodies' gravity and d'Alembert
     * wrenches (the joint forces are internal): Eqs. (26)-(36) summed up */
    v3 tC = v3_load(k->tC_m), f = v3_zero(), n = v3_zero();
    for (int j = 0; j < FSS_CABIN_NBODIES; j++) {
        v3 fj = v3_load(L->f_N[j]);
        f = v3_add(f, fj);
        n = v3_add(n, v3_add(v3_cross(v3_sub(v3_load(k->body[j].com_m), tC), fj), v3_load(L->M_Nm[j])));
    }
    v3_store(f, w0);
    v3_store(n, w0 + 3);
}

int fss_cabin_reaction_inertia(const fss_model *m, const fss_cabin_motion *in, double A[6][6])
{
    fss_cabin_kin k;
    int st = fss_cabin_kinematics(m, in, &k);
    if (st) return st;
    fss_cabin_kin_reaction_inertia(&k, A);
    return FSS_OK;
}
