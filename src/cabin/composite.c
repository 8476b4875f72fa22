/* Feed-cabin stack at the initial state and its composite mass properties
 * (Sect. 2, Sect. 5.1 Eqs. (13), (18), (19), App. A (A.1)-(A.5), (A.18)-(A.20), App. B).
 * Every part is placed at its stacked position and summed about the cable-platform
 * centre; nothing is typed in. Frames: everything here is expressed in {C}. */
#include <stdio.h>
#include <string.h>

#include "fss/model.h"
#include "math/rotation.h"

static void set_part(fss_cabin_part *p, const char *name, double mass, v3 com, m3 inertia)
{
    p->name = name;
    p->mass_kg = mass;
    v3_store(com, p->com_m);
    m3_store(inertia, p->inertia_kgm2);
}

int fss_cabin_init(fss_model *m, char *err, size_t errlen)
{
    static const char *const leg_names[12] = {
        "leg1_base_side", "leg1_platform_side", "leg2_base_side", "leg2_platform_side",
        "leg3_base_side", "leg3_platform_side", "leg4_base_side", "leg4_platform_side",
        "leg5_base_side", "leg5_platform_side", "leg6_base_side", "leg6_platform_side"};
    const fss_cabin_def *c = &m->def.cabin;
    const fss_sas_def *s = &m->def.sas;
    fss_cabin_model *out = &m->cabin;
    memset(out, 0, sizeof *out);

    /* A-B rotator: C R_f = R(Y, theta_B) (Eq. 13), C R_B = R(Y, theta_B) R(X, theta_A) (Eq. 18) */
    v3 tM = v3_load(c->rotator_offset_m);
    m3 Rf = m3_rot_y(c->theta_b_rad);
    m3 RB = m3_mul(Rf, m3_rot_x(c->theta_a_rad));
    /* SAS end-effector orientation relative to the base, Z-Y-X (App. A) */
    m3 RP = m3_mul(RB, rot_zyx(s->nominal_angles_rad[0], s->nominal_angles_rad[1], s->nominal_angles_rad[2]));

    int k = 0;
    set_part(&out->part[k++], "cable_platform", c->platform.mass_kg, v3_load(c->platform.com_m),
             m3_load(c->platform.inertia_kgm2));
    /* Eq. (13): framework centroid = t_M + R_f (t_f + e_f) */
    v3 kf = v3_add(tM, m3_mulv(Rf, v3_add(v3_load(c->framework_offset_m), v3_load(c->framework.com_m))));
    set_part(&out->part[k++], "framework", c->framework.mass_kg, kf,
             m3_rotate_tensor(Rf, m3_load(c->framework.inertia_kgm2)));
    /* Eqs. (18), (19): SAS base frame origin t_M + R_B t_B, centroid + R_B e_B */
    v3 oB = v3_add(tM, m3_mulv(RB, v3_load(c->sas_base_offset_m)));
    set_part(&out->part[k++], "sas_base", c->sas_base.mass_kg, v3_add(oB, m3_mulv(RB, v3_load(c->sas_base.com_m))),
             m3_rotate_tensor(RB, m3_load(c->sas_base.inertia_kgm2)));
    /* (A.3): end-effector origin */
    v3 oP = v3_add(oB, m3_mulv(RB, v3_load(s->nominal_position_m)));
    for (int i = 0; i < 6; i++) {
        v3 bi = m3_mulv(RB, v3_load(s->base_points_m[i]));
        v3 Bi = v3_add(oB, bi);                                     /* (A.1) */
        v3 Pi = v3_add(oP, m3_mulv(RP, v3_load(s->platform_points_m[i]))); /* (A.2) */
        v3 S = v3_sub(Pi, Bi);                                      /* (A.4) */
        double L = v3_norm(S);                                      /* (A.6) */
        if (!(L > 1e-9)) {
            if (err) snprintf(err, errlen, "sas.platform_points_m[%d]: leg %d has zero length at the nominal pose", i, i + 1);
            return FSS_ERR_INVALID;
        }
        out->leg_length0_m[i] = L;
        v3 x = v3_scale(S, 1.0 / L);                                /* (A.7) */
        v3 y = v3_cross(x, bi);                                     /* (A.18) */
        if (!(v3_norm(y) > 1e-9)) {
            if (err) snprintf(err, errlen, "sas.base_points_m[%d]: leg %d is parallel to its base point vector (leg frame undefined)", i, i + 1);
            return FSS_ERR_INVALID;
        }
        y = v3_unit(y);
        m3 T = m3_cols(x, y, v3_cross(x, y));
        /* (A.19), (A.20): base-side part from B_i, platform-side part from P_i */
        set_part(&out->part[k++], leg_names[2 * i], s->leg_base_side.mass_kg,
                 v3_add(Bi, m3_mulv(T, v3_load(s->leg_base_side.com_m))),
                 m3_rotate_tensor(T, m3_load(s->leg_base_side.inertia_kgm2)));
        set_part(&out->part[k++], leg_names[2 * i + 1], s->leg_platform_side.mass_kg,
                 v3_add(Pi, m3_mulv(T, v3_load(s->leg_platform_side.com_m))),
                 m3_rotate_tensor(T, m3_load(s->leg_platform_side.inertia_kgm2)));
    }
    /* (A.24): end-effector mass centre */
    set_part(&out->part[k++], "end_effector", s->end_effector.mass_kg,
             v3_add(oP, m3_mulv(RP, v3_load(s->end_effector.com_m))),
             m3_rotate_tensor(RP, m3_load(s->end_effector.inertia_kgm2)));
    v3_store(oP, out->terminal_m);

    /* Composite: mass, mass centre, inertia about the cable-platform centre (parallel axes) */
    double M = 0;
    v3 mc = v3_zero();
    m3 I = m3_zero();
    for (int j = 0; j < FSS_CABIN_NPARTS; j++) {
        const fss_cabin_part *p = &out->part[j];
        v3 r = v3_load(p->com_m);
        M += p->mass_kg;
        mc = v3_axpy(p->mass_kg, r, mc);
        I = m3_add(I, m3_add(m3_load(p->inertia_kgm2), m3_parallel_axis(p->mass_kg, r)));
    }
    out->mass_kg = M;
    v3_store(v3_scale(mc, 1.0 / M), out->com_m);
    m3_store(I, out->inertia_kgm2);
    return FSS_OK;
}
