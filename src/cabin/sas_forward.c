/* SAS forward kinematics (leg lengths -> pose, Newton-Raphson) and the workspace check
 * (the 250 mm sphere of Sect. 8.2 and the legs' stroke limits). Pose = (B t_P, psi, theta,
 * phi), relative to the SAS base, as in Appendix A. */
#include <stdio.h>

#include "fss/model.h"
#include "math/lin6.h"
#include "math/rotation.h"

/* Leg lengths and their Jacobian w.r.t. (t_P, psi, theta, phi): row i =
 * [s_i^T, ((R p_i) x s_i)^T E], E the Z-Y-X rate matrix (angular velocity = E * angle rates). */
static void legs_and_jacobian(const fss_sas_def *sd, v3 t, const double ang[3], double L[6], mat6 *J)
{
    m3 R = rot_zyx(ang[0], ang[1], ang[2]);
    m3 E = rot_zyx_rate_matrix(ang[0], ang[1], ang[2]);
    for (int i = 0; i < 6; i++) {
        v3 rp = m3_mulv(R, v3_load(sd->platform_points_m[i]));
        v3 S = v3_add(v3_sub(t, v3_load(sd->base_points_m[i])), rp); /* (A.5) */
        L[i] = v3_norm(S);
        v3 s = v3_scale(S, 1.0 / L[i]);
        v3 ja = m3_tmulv(E, v3_cross(rp, s));
        double row[6] = {s.x, s.y, s.z, ja.x, ja.y, ja.z};
        for (int j = 0; j < 6; j++) J->a[i][j] = row[j];
    }
}

int fss_sas_forward_kinematics(const fss_model *m, const double L_m[6], const double guess_tP_m[3],
                               const double guess_ang_rad[3], double tP_m[3], double ang_rad[3], int *iterations)
{
    const fss_sas_def *sd = &m->def.sas;
    for (int i = 0; i < 6; i++)
        if (!(isfinite(L_m[i]) && L_m[i] > 0)) return FSS_ERR_INVALID;
    const double *g0 = guess_tP_m ? guess_tP_m : sd->nominal_position_m;
    const double *a0 = guess_ang_rad ? guess_ang_rad : sd->nominal_angles_rad;
    double q[6] = {g0[0], g0[1], g0[2], a0[0], a0[1], a0[2]};
    if (iterations) *iterations = 0;
    for (int it = 0; it <= FSS_SAS_FK_MAXITER; it++) {
        double L[6], r[6], dq[6], worst = 0;
        mat6 J;
        legs_and_jacobian(sd, v3_make(q[0], q[1], q[2]), q + 3, L, &J);
        for (int i = 0; i < 6; i++) {
            r[i] = L_m[i] - L[i];
            worst = fmax(worst, fabs(r[i]));
        }
        if (!isfinite(worst)) return FSS_ERR_NOCONV;
        if (worst <= 1e-12) {
            for (int j = 0; j < 3; j++) {
                tP_m[j] = q[j];
                ang_rad[j] = q[3 + j];
            }
            if (iterations) *iterations = it;
            return FSS_OK;
        }
        if (it == FSS_SAS_FK_MAXITER) break;
        if (mat6_solve(&J, r, dq) || !(mat6_pivot_ratio(&J) <= FSS_SAS_SINGULAR_PIVOT_RATIO)) return FSS_ERR_SINGULAR;
        for (int j = 0; j < 6; j++) q[j] += dq[j];
    }
    if (iterations) *iterations = FSS_SAS_FK_MAXITER;
    return FSS_ERR_NOCONV;
}

int fss_sas_workspace_check(const fss_model *m, const double tP_m[3], const double ang_rad[3], char *msg,
                            size_t msglen)
{
    const fss_sas_def *sd = &m->def.sas;
    double L[6];
    if (msg && msglen) msg[0] = 0;
    if (fss_sas_inverse_kinematics(m, tP_m, ang_rad, L)) {
        if (msg) snprintf(msg, msglen, "non-finite end-effector pose");
        return FSS_ERR_INVALID;
    }
    double off = v3_norm(v3_sub(v3_load(tP_m), v3_load(sd->nominal_position_m)));
    if (off > sd->workspace_radius_m) {
        if (msg)
            snprintf(msg, msglen, "end effector %.6g m from its nominal position: beyond sas.workspace_radius_m=%g m", off,
                     sd->workspace_radius_m);
        return FSS_ERR_WORKSPACE;
    }
    for (int i = 0; i < 6; i++) {
        double d = L[i] - m->cabin.leg_length0_m[i];
        if (fabs(d) > sd->leg_stroke_m) {
            if (msg)
                snprintf(msg, msglen, "leg %d length %.6g m is %+.6g m from nominal %.6g m: beyond sas.leg_stroke_m=%g m",
                         i + 1, L[i], d, m->cabin.leg_length0_m[i], sd->leg_stroke_m);
            return FSS_ERR_WORKSPACE;
        }
    }
    return FSS_OK;
}
