/* Cable kinematics and forces, Eqs. (6)-(11), and the wrenches acting on the cable
 * platform (cables, gravity, a force at a point). Global frame throughout. */
#include <string.h>

#include "fss/cable.h"
#include "fss/model.h"
#include "math/rotation.h"

void fss_cable_wrench(const fss_model *m, const double t_m[3], const double R_[3][3], const double v_mps[3],
                      const double w_radps[3], fss_cable_forces *out)
{
    const fss_cable_def *c = &m->def.cable;
    const fss_cable_model *k = &m->cable;
    const int pretensioned = c->convention == FSS_CABLE_PRETENSIONED;
    m3 R = m3_load(R_);
    v3 t = v3_load(t_m), v = v3_load(v_mps), w = v3_load(w_radps);
    v3 F = v3_zero(), N = v3_zero();
    out->slack_count = 0;
    for (int j = 0; j < 6; j++) {
        v3 r = m3_mulv(R, v3_load(c->platform_points_m[j]));       /* G R_C d_j */
        v3 S = v3_sub(v3_add(t, r), v3_load(c->base_points_m[j])); /* Eq. (6) */
        double L = v3_norm(S);                                     /* Eq. (7) */
        v3 s = v3_scale(S, 1.0 / L);                               /* Eq. (8) */
        v3 Sdot = v3_add(v, v3_cross(w, r));                       /* Eq. (9), with G R_C */
        double Ldot = v3_dot(s, Sdot);                             /* Eq. (10) */
        double Fj = k->stiffness_npm[j] * (L - k->unstretched_m[j]) + c->damping_nspm * Ldot; /* Eq. (11) */
        if (pretensioned && Fj < 0) { /* a cable cannot push */
            Fj = 0;
            out->slack_count++;
        }
        v3 f = v3_scale(s, -Fj); /* the cable pulls D_j towards c_j */
        F = v3_add(F, f);
        N = v3_add(N, v3_cross(r, f));
        out->length_m[j] = L;
        out->rate_mps[j] = Ldot;
        out->tension_N[j] = Fj;
        v3_store(s, out->unit[j]);
    }
    v3_store(F, out->force_N);
    v3_store(N, out->moment_Nm);
}

void fss_platform_rotation(const fss_model *m, const double phi_rad[3], double R[3][3])
{
    m3 Rn = rot_exp(v3_load(m->def.cable.nominal_rotation_rad));
    m3_store(m3_mul(rot_exp(v3_load(phi_rad)), Rn), R);
}

void fss_wrench_at_point(const double R[3][3], const double point_C_m[3], const double force_N[3], double wrench[6])
{
    v3 p = m3_mulv(m3_load(R), v3_load(point_C_m));
    v3 f = v3_load(force_N);
    v3 n = v3_cross(p, f);
    wrench[0] = f.x, wrench[1] = f.y, wrench[2] = f.z;
    wrench[3] = n.x, wrench[4] = n.y, wrench[5] = n.z;
}

fss_rigid_body fss_cabin_rigid_body(const fss_model *m)
{
    fss_rigid_body b;
    b.mass_kg = m->cabin.mass_kg;
    memcpy(b.com_m, m->cabin.com_m, sizeof b.com_m);
    memcpy(b.inertia_kgm2, m->cabin.inertia_kgm2, sizeof b.inertia_kgm2);
    return b;
}

int fss_cable_gravity_acts(const fss_model *m) { return m->def.cable.convention == FSS_CABLE_PRETENSIONED; }

void fss_platform_gravity_wrench(const fss_model *m, const fss_rigid_body *b, const double R[3][3], double wrench[6])
{
    double f[3] = {0, 0, 0};
    if (fss_cable_gravity_acts(m))
        for (int i = 0; i < 3; i++) f[i] = b->mass_kg * m->def.gravity_mps2[i];
    fss_wrench_at_point(R, b->com_m, f, wrench); /* the weight acts at the mass centre */
}

fss_platform_state fss_platform_nominal(const fss_model *m)
{
    fss_platform_state s;
    memset(&s, 0, sizeof s);
    memcpy(s.t_m, m->def.cable.nominal_position_m, sizeof s.t_m);
    return s;
}

void fss_platform_state_pack(const fss_platform_state *s, double y[12])
{
    memcpy(y, s->t_m, 3 * sizeof(double));
    memcpy(y + 3, s->phi_rad, 3 * sizeof(double));
    memcpy(y + 6, s->v_mps, 3 * sizeof(double));
    memcpy(y + 9, s->w_radps, 3 * sizeof(double));
}

void fss_platform_state_unpack(const double y[12], fss_platform_state *s)
{
    memcpy(s->t_m, y, 3 * sizeof(double));
    memcpy(s->phi_rad, y + 3, 3 * sizeof(double));
    memcpy(s->v_mps, y + 6, 3 * sizeof(double));
    memcpy(s->w_radps, y + 9, 3 * sizeof(double));
}
