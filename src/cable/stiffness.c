/* Linearisation of the cable platform about a pose: the analytic 6x6 stiffness
 * (Jacobian of the restoring wrench of Eqs. 6-11 and gravity) and damping matrices.
 *
 * For cable j with r = R d_j, S = t + r - c_j, F = K (L - L_u), f = -F s:
 *   dS = dx - [r]x dtheta, dL = s.dS, ds = (1 - s s^T) dS / L, dr = -[r]x dtheta,
 *   df = -Kc dS with Kc = K s s^T + F/L (1 - s s^T)      (elastic + geometric),
 *   dn = dr x f + r x df = -[r]x Kc dx + ([r]x Kc [r]x + [f]x [r]x) dtheta,
 * so with K = -dW/dq:  K_xx = Kc, K_xt = -Kc [r]x, K_tx = [r]x Kc, K_tt = -[r]x Kc [r]x - [f]x [r]x.
 * Gravity m g at c = R com adds K_tt = -m [g]x [c]x (the pendulum term).
 * Catenary cables: Kc = -df/dS from the catenary's analytic stiffness d(H, V)/d(l, h) in the
 * cable's vertical plane plus H/l across it (cable_forces.c); the blocks are the same. */
#include <string.h>

#include "cable/cable_internal.h"
#include "fss/cable_analysis.h"
#include "math/lin6.h"
#include "math/rotation.h"

/* The four blocks of a point spring of 3x3 stiffness Kc attached at r (global, from O_C). */
static void add_point_spring(double A[6][6], m3 Kc, v3 r)
{
    m3 rx = m3_skew(r);
    m3 blk[2][2] = {{Kc, m3_scale(m3_mul(Kc, rx), -1.0)}, {m3_mul(rx, Kc), m3_scale(m3_mul(m3_mul(rx, Kc), rx), -1.0)}};
    for (int br = 0; br < 2; br++)
        for (int bc = 0; bc < 2; bc++)
            for (int i = 0; i < 3; i++)
                for (int j = 0; j < 3; j++) A[3 * br + i][3 * bc + j] += blk[br][bc].m[i][j];
}

static void add_block(double A[6][6], int br, int bc, m3 blk)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) A[3 * br + i][3 * bc + j] += blk.m[i][j];
}

void fss_cable_stiffness(const fss_model *m, const fss_rigid_body *b, const double t_m[3], const double R_[3][3],
                         double K[6][6])
{
    const fss_cable_def *c = &m->def.cable;
    m3 R = m3_load(R_);
    v3 t = v3_load(t_m);
    memset(K, 0, 36 * sizeof(double));
    for (int j = 0; j < 6; j++) {
        v3 r = m3_mulv(R, v3_load(c->platform_points_m[j]));
        v3 S = v3_sub(v3_add(t, r), v3_load(c->base_points_m[j])); /* Eq. (6) */
        fss_cable_end e; /* static tension and its 3x3 stiffness Kc (straight or catenary) */
        fss_cable_end_eval(m, j, S, v3_zero(), 1, &e);
        if (e.slack) continue; /* slack: no force nearby, no stiffness */
        add_point_spring(K, e.Kc, r);
        add_block(K, 1, 1, m3_scale(m3_mul(m3_skew(e.f), m3_skew(r)), -1.0)); /* -[f]x [r]x */
    }
    if (fss_cable_gravity_acts(m)) {
        v3 cg = m3_mulv(R, v3_load(b->com_m));
        v3 g = v3_load(m->def.gravity_mps2);
        add_block(K, 1, 1, m3_scale(m3_mul(m3_skew(g), m3_skew(cg)), -b->mass_kg));
    }
}

void fss_cable_damping(const fss_model *m, const double t_m[3], const double R_[3][3], double C[6][6])
{
    static const double zero[3] = {0, 0, 0};
    const fss_cable_def *c = &m->def.cable;
    fss_cable_forces cf;
    fss_cable_wrench(m, t_m, R_, zero, zero, &cf);
    m3 R = m3_load(R_);
    memset(C, 0, 36 * sizeof(double));
    for (int j = 0; j < 6; j++) {
        if (c->convention == FSS_CABLE_PRETENSIONED && !(cf.tension_N[j] > 0)) continue;
        v3 s = v3_load(cf.unit[j]);
        /* Eqs. (10), (11): dF = zeta s . (v + w x r) */
        add_point_spring(C, m3_scale(m3_outer(s, s), c->damping_nspm), m3_mulv(R, v3_load(c->platform_points_m[j])));
    }
}
