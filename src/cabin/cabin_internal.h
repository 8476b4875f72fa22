/* Private helpers shared by the cabin sources (src/cabin/). */
#ifndef FSS_CABIN_INTERNAL_H
#define FSS_CABIN_INTERNAL_H

#include <math.h>

#include "fss/model.h"
#include "math/vec3.h"

/* Fill one body's kinematic record; I is its inertia about its mass centre in global axes. */
static inline void cabin_body_set_global(fss_cabin_body *b, double mass, v3 com, v3 v, v3 a, m3 R, v3 w, v3 e, m3 I)
{
    b->mass_kg = mass;
    v3_store(com, b->com_m);
    v3_store(v, b->v_mps);
    v3_store(a, b->a_mps2);
    m3_store(R, b->R);
    v3_store(w, b->w_radps);
    v3_store(e, b->e_radps2);
    m3_store(I, b->inertia_kgm2);
}

/* The same with the inertia Ibody in the body's axes: R Ibody R^T (Eqs. 17, 25, A.29-A.31). */
static inline void cabin_body_set(fss_cabin_body *b, double mass, v3 com, v3 v, v3 a, m3 R, v3 w, v3 e, m3 Ibody)
{
    cabin_body_set_global(b, mass, com, v, a, R, w, e, m3_rotate_tensor(R, Ibody));
}

/* R Ibody R^T for a body symmetric about the first axis of R (Ibody = diag(a, b, b), as a leg
 * part usually is): b 1 + (a - b) x x^T with x = R's first column, whatever the other two are;
 * otherwise the full product. */
static inline m3 cabin_axial_inertia(m3 R, m3 Ibody)
{
    double (*J)[3] = Ibody.m;
    if (J[0][1] != 0 || J[0][2] != 0 || J[1][0] != 0 || J[1][2] != 0 || J[2][0] != 0 || J[2][1] != 0 ||
        J[1][1] != J[2][2])
        return m3_rotate_tensor(R, Ibody);
    v3 x = m3_col(R, 0);
    return m3_add(m3_scale(m3_identity(), J[1][1]), m3_scale(m3_outer(x, x), J[0][0] - J[1][1]));
}

/* Velocity and acceleration of a point at r from a reference point (velocity v, acceleration a)
 * of a body with angular velocity w and acceleration e: v + w x r, a + e x r + w x (w x r). */
static inline v3 cabin_point_vel(v3 v, v3 w, v3 r) { return v3_add(v, v3_cross(w, r)); }
static inline v3 cabin_point_acc(v3 a, v3 w, v3 e, v3 r)
{
    return v3_add(a, v3_add(v3_cross(e, r), v3_cross(w, v3_cross(w, r))));
}

/* (A.18): the leg frame T_i = [s_i, y_i, s_i x y_i] with y_i = s_i x b_i / |s_i x b_i|; if the
 * leg is parallel to b_i (frame undefined in the paper) any unit vector normal to s_i is used.
 * Equivariant: the same columns in any axes (src/cabin/stage_body.h uses it in {B}). */
static inline m3 cabin_leg_frame(v3 s, v3 bi)
{
    v3 y = v3_cross(s, bi);
    if (!(v3_norm(y) > 1e-12 * (v3_norm(bi) + 1.0))) {
        v3 e = fabs(s.x) < 0.9 ? v3_make(1, 0, 0) : v3_make(0, 1, 0);
        y = v3_cross(s, e);
    }
    y = v3_unit(y);
    return m3_cols(s, y, v3_cross(s, y));
}

/* A-B rotator: M, framework, SAS base (src/cabin/rotator.c). */
void cabin_rotator_kinematics(const fss_model *m, const fss_cabin_motion *in, fss_cabin_kin *k);
/* SAS: end effector, legs, leg parts (src/cabin/sas_kinematics.c); needs the rotator part of k.
 * BRP = B R_P (in->angP_rad is not read). */
int cabin_sas_kinematics(const fss_model *m, const fss_cabin_motion *in, m3 BRP, fss_cabin_kin *k);

#endif
