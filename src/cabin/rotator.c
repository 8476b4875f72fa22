/* A-B rotator kinematics on the moving cable platform (Sect. 5.1, Eqs. (13)-(25)),
 * and the entry point of the whole cabin kinematics.
 *
 * Unlike the printed Eqs. (14), (15), (20), (21), the cable platform's own angular
 * velocity w_C and acceleration eps_C are included: the framework turns with the
 * platform plus theta_B about the B axis, the SAS base with the framework plus theta_A
 * about the A axis. All vectors are global. */
#include <string.h>

#include "cabin/cabin_eval.h"
#include "cabin/cabin_internal.h"
#include "math/rotation.h"

void fss_cabin_platform_pose(const fss_model *m, const double offset_m[3], const double rotvec_rad[3],
                             double tC_m[3], double RC[3][3])
{
    const fss_cable_def *c = &m->def.cable;
    v3_store(v3_add(v3_load(c->nominal_position_m), v3_load(offset_m)), tC_m);
    m3 Rnom = rot_exp(v3_load(c->nominal_rotation_rad));
    m3_store(m3_mul(rot_exp(v3_load(rotvec_rad)), Rnom), RC);
}

void fss_cabin_motion_initial(const fss_model *m, fss_cabin_motion *in)
{
    static const double zero[3] = {0, 0, 0};
    memset(in, 0, sizeof *in);
    fss_cabin_platform_pose(m, zero, zero, in->tC_m, in->RC);
    in->thA_rad = m->def.cabin.theta_a_rad;
    in->thB_rad = m->def.cabin.theta_b_rad;
    memcpy(in->tP_m, m->def.sas.nominal_position_m, sizeof in->tP_m);
    memcpy(in->angP_rad, m->def.sas.nominal_angles_rad, sizeof in->angP_rad);
}

void cabin_rotator_kinematics(const fss_model *m, const fss_cabin_motion *in, fss_cabin_kin *k)
{
    const fss_cabin_def *c = &m->def.cabin;
    m3 RC = m3_load(in->RC);
    v3 wC = v3_load(in->wC_radps), eC = v3_load(in->eC_radps2);

    /* rotator centre M: G t_M = G t_C + G R_C C t_M and its rates (Eq. 23's G t_M'') */
    v3 rM = m3_mulv(RC, v3_load(c->rotator_offset_m));
    v3 tM = v3_add(v3_load(in->tC_m), rM);
    v3 vM = cabin_point_vel(v3_load(in->vC_mps), wC, rM);
    v3 aM = cabin_point_acc(v3_load(in->aC_mps2), wC, eC, rM);

    /* framework: G R_f = G R_C C R_f, C R_f = R(Y, theta_B) (Eq. 13) */
    m3 Rf = m3_mul(RC, m3_rot_y(in->thB_rad));
    v3 axB = m3_col(RC, 1);                 /* B axis: y of {C} (= y of {L_f}) */
    v3 wBrel = v3_scale(axB, in->thB_radps); /* G R_C xi_B' */
    /* Eq. (14) + platform: w_f = w_C + G R_C xi_B' */
    v3 wf = v3_add(wC, wBrel);
    /* Eq. (15) + platform: eps_f = eps_C + G R_C xi_B'' + w_C x (G R_C xi_B') */
    v3 ef = v3_add(eC, v3_add(v3_scale(axB, in->thB_radps2), v3_cross(wC, wBrel)));

    /* SAS base: G R_B = G R_C R(Y, theta_B) R(X, theta_A) (Eq. 18) */
    m3 RB = m3_mul(Rf, m3_rot_x(in->thA_rad));
    v3 axA = m3_col(Rf, 0);                 /* A axis: x of {L_f} */
    v3 wArel = v3_scale(axA, in->thA_radps); /* G R_C C R_f xi_A' */
    /* Eq. (20) + platform: w_B = w_f + G R_f xi_A' */
    v3 wB = v3_add(wf, wArel);
    /* Eq. (21) + platform: eps_B = eps_f + G R_f xi_A'' + w_f x (G R_f xi_A') */
    v3 eB = v3_add(ef, v3_add(v3_scale(axA, in->thA_radps2), v3_cross(wf, wArel)));

    /* Eq. (18): M t_B = G R_B t_B; Eqs. (23), (24): its velocity and acceleration */
    v3 mtB = m3_mulv(RB, v3_load(c->sas_base_offset_m));
    v3 tB = v3_add(tM, mtB);
    v3 vB = cabin_point_vel(vM, wB, mtB);
    v3 aB = cabin_point_acc(aM, wB, eB, mtB);

    v3_store(v3_load(in->tC_m), k->tC_m);
    v3_store(tM, k->tM_m);
    v3_store(vM, k->vM_mps);
    v3_store(aM, k->aM_mps2);
    m3_store(Rf, k->Rf);
    v3_store(wf, k->wf_radps);
    v3_store(ef, k->ef_radps2);
    v3_store(axA, k->axisA);
    v3_store(axB, k->axisB);
    v3_store(tB, k->tB_m);
    v3_store(vB, k->vB_mps);
    v3_store(aB, k->aB_mps2);
    m3_store(RB, k->RB);
    v3_store(wB, k->wB_radps);
    v3_store(eB, k->eB_radps2);

    /* Eq. (13): M kappa_f = G R_f (t_f + e_f); Eq. (16): its rates; Eq. (17): I_f */
    v3 kf = m3_mulv(Rf, v3_add(v3_load(c->framework_offset_m), v3_load(c->framework.com_m)));
    cabin_body_set(&k->body[FSS_BODY_FRAMEWORK], c->framework.mass_kg, v3_add(tM, kf), cabin_point_vel(vM, wf, kf),
                   cabin_point_acc(aM, wf, ef, kf), Rf, wf, ef, m3_load(c->framework.inertia_kgm2));
    /* Eq. (19): M kappa_B = G R_B (t_B + e_B); Eq. (22): its rates; Eq. (25): I_B */
    v3 kB = m3_mulv(RB, v3_add(v3_load(c->sas_base_offset_m), v3_load(c->sas_base.com_m)));
    cabin_body_set(&k->body[FSS_BODY_SAS_BASE], c->sas_base.mass_kg, v3_add(tM, kB), cabin_point_vel(vM, wB, kB),
                   cabin_point_acc(aM, wB, eB, kB), RB, wB, eB, m3_load(c->sas_base.inertia_kgm2));
}

static int all_finite(const double *a, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(a[i])) return 0;
    return 1;
}

int fss_cabin_kinematics(const fss_model *m, const fss_cabin_motion *in, fss_cabin_kin *k)
{
    /* fss_cabin_motion holds only doubles */
    if (!all_finite((const double *)in, sizeof *in / sizeof(double))) return FSS_ERR_INVALID;
    cabin_rotator_kinematics(m, in, k);
    return cabin_sas_kinematics(m, in, rot_zyx(in->angP_rad[0], in->angP_rad[1], in->angP_rad[2]), k);
}

int cabin_kinematics_rp(const fss_model *m, const fss_cabin_motion *in, const double BRP[3][3], fss_cabin_kin *k)
{
    if (!all_finite((const double *)in, sizeof *in / sizeof(double)) || !all_finite(&BRP[0][0], 9)) return FSS_ERR_INVALID;
    cabin_rotator_kinematics(m, in, k);
    return cabin_sas_kinematics(m, in, m3_load(BRP), k);
}
