/* Static equilibrium of the cable platform under a constant wrench: Newton iteration
 * on the pose offset with the analytic stiffness (src/cable/stiffness.c). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fss/cable_analysis.h"
#include "math/lin6.h"
#include "math/rotation.h"

/* Residual: the total static wrench (cables + gravity + ext) at pose (t, R). */
static void residual(const fss_model *m, const fss_rigid_body *b, const double ext[6], const double t[3],
                     const double R[3][3], double W[6], fss_cable_forces *cf)
{
    static const double zero[3] = {0, 0, 0};
    double wg[6];
    fss_cable_wrench(m, t, R, zero, zero, cf);
    fss_platform_gravity_wrench(m, b, R, wg);
    for (int i = 0; i < 3; i++) {
        W[i] = cf->force_N[i] + wg[i] + (ext ? ext[i] : 0.0);
        W[3 + i] = cf->moment_Nm[i] + wg[3 + i] + (ext ? ext[3 + i] : 0.0);
    }
}

/* Merit: squared residual with the moments scaled by a reference length of 10 m. */
static double merit(const double W[6])
{
    double s = 0;
    for (int i = 0; i < 6; i++) s += (i < 3 ? 1.0 : 0.01) * W[i] * W[i];
    return s;
}

int fss_cable_equilibrium(const fss_model *m, const fss_rigid_body *b, const double ext[6], fss_platform_state *s,
                          fss_cable_forces *cf, int *iterations, char *err, size_t errlen)
{
    fss_cable_forces local;
    if (!cf) cf = &local;
    m3 Rn = rot_exp(v3_load(m->def.cable.nominal_rotation_rad));
    v3 t = v3_load(m->def.cable.nominal_position_m);
    m3 R = Rn;
    double W[6], Rd[3][3], td[3];
    m3_store(R, Rd);
    v3_store(t, td);
    residual(m, b, ext, td, (const double(*)[3])Rd, W, cf);
    double f = merit(W);
    int it;
    for (it = 0; it < 60; it++) {
        double K[6][6], dq[6];
        fss_cable_stiffness(m, b, td, (const double(*)[3])Rd, K);
        mat6 A;
        memcpy(A.a, K, sizeof A.a);
        if (mat6_solve(&A, W, dq)) { /* K dq = W: the offset that cancels the residual */
            if (err)
                snprintf(err, errlen, "static equilibrium: singular stiffness after %d Newton steps (%d slack cables)", it,
                         cf->slack_count);
            return FSS_ERR_SINGULAR;
        }
        double step = fabs(dq[0]) + fabs(dq[1]) + fabs(dq[2]) + 10.0 * (fabs(dq[3]) + fabs(dq[4]) + fabs(dq[5]));
        /* backtracking on the merit function */
        double lam = 1.0, fn = f, Wn[6];
        v3 tn = t;
        m3 Rnew = R;
        for (int k = 0; k < 30; k++) {
            tn = v3_add(t, v3_scale(v3_make(dq[0], dq[1], dq[2]), lam));
            Rnew = m3_mul(rot_exp(v3_scale(v3_make(dq[3], dq[4], dq[5]), lam)), R);
            double Rt[3][3], tt[3];
            m3_store(Rnew, Rt);
            v3_store(tn, tt);
            residual(m, b, ext, tt, (const double(*)[3])Rt, Wn, cf);
            fn = merit(Wn);
            if (fn <= f || lam * step < 1e-14) break;
            lam *= 0.5;
        }
        t = tn;
        R = rot_orthonormalize(Rnew);
        m3_store(R, Rd);
        v3_store(t, td);
        residual(m, b, ext, td, (const double(*)[3])Rd, W, cf);
        f = fn;
        if (lam * step < 1e-13) {
            it++;
            break;
        }
    }
    if (iterations) *iterations = it;
    double scale = b->mass_kg * 10.0;
    if (ext) scale += fabs(ext[0]) + fabs(ext[1]) + fabs(ext[2]) + 0.1 * (fabs(ext[3]) + fabs(ext[4]) + fabs(ext[5]));
    if (!(sqrt(f) < 1e-9 * scale)) {
        if (err) snprintf(err, errlen, "static equilibrium: Newton iteration did not converge (residual %g N)", sqrt(f));
        return FSS_ERR_NOCONV;
    }
    memset(s, 0, sizeof *s);
    v3_store(t, s->t_m);
    v3_store(rot_log(m3_mul(R, m3_transpose(Rn))), s->phi_rad);
    return FSS_OK;
}
