/* The cables at a static equilibrium: end tensions, sag and shapes (fss cables). */
#include <string.h>

#include "cable/cable_internal.h"
#include "fss/cable_analysis.h"
#include "fss/cable_statics.h"

/* chord S of cable j at the pose, and the attachment point */
static v3 chord(const fss_model *m, const fss_platform_state *p, int j, v3 *attach)
{
    double R[3][3];
    fss_platform_rotation(m, p->phi_rad, R);
    v3 r = m3_mulv(m3_load(CM33(R)), v3_load(m->def.cable.platform_points_m[j]));
    *attach = v3_add(v3_load(p->t_m), r);
    return v3_sub(*attach, v3_load(m->def.cable.base_points_m[j]));
}

void fss_cable_statics_at(const fss_model *m, const fss_platform_state *pose, fss_cable_statics *out)
{
    const fss_cable_def *c = &m->def.cable;
    double EA = c->area_m2 * c->modulus_pa, w = fss_cable_weight_npm(m);
    v3 up = fss_cable_up(m);
    out->weight_npm = w;
    out->axial_stiffness_N = EA;
    out->pose = *pose;
    for (int j = 0; j < 6; j++) {
        fss_cable_static *o = &out->cable[j];
        memset(o, 0, sizeof *o);
        v3 D, S = chord(m, pose, j, &D);
        double L0 = m->cable.unstretched_m[j], h = v3_dot(S, up), l = v3_norm(v3_axpy(-h, up, S));
        memcpy(o->anchor_m, c->base_points_m[j], sizeof o->anchor_m);
        v3_store(D, o->attach_m);
        o->unstretched_length_m = L0;
        o->chord_length_m = v3_norm(S);
        fss_cable_end e;
        fss_cable_end_eval(m, j, S, v3_zero(), 0, &e);
        o->slack = e.slack;
        if (e.slack) continue;
        if (c->model == FSS_CABLE_STRAIGHT) {
            o->horizontal_tension_N = e.F * l / e.L;
            o->vertical_tension_anchor_N = e.F * h / e.L;
            o->tension_anchor_N = o->tension_attach_N = e.F;
        } else {
            o->horizontal_tension_N = e.cat.H_N;
            o->vertical_tension_anchor_N = e.cat.VA_N;
            o->tension_anchor_N = e.cat.tension_A_N;
            o->tension_attach_N = e.cat.tension_B_N;
            o->sag_m = fss_catenary_sag(&e.cat, l, h, L0, w, EA);
        }
    }
}

int fss_cable_statics_compute(const fss_model *m, fss_cable_statics *out, char *err, size_t errlen)
{
    fss_rigid_body b = fss_cabin_rigid_body(m);
    fss_platform_state s;
    int it = 0, st = fss_cable_equilibrium(m, &b, NULL, &s, NULL, &it, err, errlen);
    if (st) return st;
    fss_cable_statics_at(m, &s, out);
    out->iterations = it;
    return FSS_OK;
}

void fss_cable_shape(const fss_model *m, const fss_platform_state *pose, int j, int n, double (*points_m)[3])
{
    const fss_cable_def *c = &m->def.cable;
    v3 D, S = chord(m, pose, j, &D), A = v3_load(c->base_points_m[j]), up = fss_cable_up(m);
    double L0 = m->cable.unstretched_m[j], h = v3_dot(S, up);
    v3 Sh = v3_axpy(-h, up, S);
    double l = v3_norm(Sh);
    v3 eh = l > 0 ? v3_scale(Sh, 1.0 / l) : v3_zero();
    fss_cable_end e;
    int straight = c->model == FSS_CABLE_STRAIGHT;
    if (!straight) fss_cable_catenary_end(m, S, L0, 0, &e);
    for (int i = 0; i < n; i++) {
        double u = (double)i / (n - 1);
        v3 p;
        if (straight || e.slack) {
            p = v3_axpy(u, S, A);
        } else {
            double x, z;
            fss_catenary_point(&e.cat, L0, fss_cable_weight_npm(m), c->area_m2 * c->modulus_pa, u * L0, &x, &z);
            p = v3_add(A, v3_add(v3_scale(eh, x), v3_scale(up, z)));
        }
        v3_store(p, points_m[i]);
    }
}
