/* Feed-cabin stack at the initial state and its composite mass properties
 * (Sect. 2, Sect. 5.1 Eqs. (13), (18), (19), App. A (A.1)-(A.5), (A.18)-(A.20), App. B).
 * Every part is placed at its stacked position by the cabin kinematics (rotator.c,
 * sas_kinematics.c) evaluated in {C} (platform at the origin, unrotated, at rest) and
 * summed about the cable-platform centre; nothing is typed in. */
#include <stdio.h>
#include <string.h>

#include "fss/model.h"
#include "math/vec3.h"

static void set_part(fss_cabin_part *p, const char *name, double mass, v3 com, m3 inertia)
{
    p->name = name;
    p->mass_kg = mass;
    v3_store(com, p->com_m);
    m3_store(inertia, p->inertia_kgm2);
}

int fss_cabin_init(fss_model *m, char *err, size_t errlen)
{
    static const char *const body_names[FSS_CABIN_NBODIES] = {
        "framework",          "sas_base",
        "leg1_base_side",     "leg1_platform_side", "leg2_base_side", "leg2_platform_side",
        "leg3_base_side",     "leg3_platform_side", "leg4_base_side", "leg4_platform_side",
        "leg5_base_side",     "leg5_platform_side", "leg6_base_side", "leg6_platform_side",
        "end_effector"};
    const fss_cabin_def *c = &m->def.cabin;
    fss_cabin_model *out = &m->cabin;
    memset(out, 0, sizeof *out);

    /* the initial state expressed in {C} */
    fss_cabin_motion in;
    fss_cabin_kin k;
    memset(&in, 0, sizeof in);
    for (int i = 0; i < 3; i++) in.RC[i][i] = 1.0;
    in.thA_rad = c->theta_a_rad;
    in.thB_rad = c->theta_b_rad;
    memcpy(in.tP_m, m->def.sas.nominal_position_m, sizeof in.tP_m);
    memcpy(in.angP_rad, m->def.sas.nominal_angles_rad, sizeof in.angP_rad);
    int st = fss_cabin_kinematics(m, &in, &k);
    if (st) {
        if (err) snprintf(err, errlen, "sas.platform_points_m: a leg has zero length at the nominal pose");
        return FSS_ERR_INVALID;
    }

    set_part(&out->part[0], "cable_platform", c->platform.mass_kg, v3_load(c->platform.com_m),
             m3_load(c->platform.inertia_kgm2));
    for (int j = 0; j < FSS_CABIN_NBODIES; j++) {
        const fss_cabin_body *b = &k.body[j];
        set_part(&out->part[1 + j], body_names[j], b->mass_kg, v3_load(b->com_m), m3_load(b->inertia_kgm2));
    }
    memcpy(out->terminal_m, k.tP_m, sizeof out->terminal_m);
    memcpy(out->leg_length0_m, k.L_m, sizeof out->leg_length0_m);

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
