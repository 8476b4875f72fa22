/* The plant of a model (plant.h): what is derived from the model once, the locked cabin, and the
 * plant's evaluation for the linearisation and the tests (fss_plant_eval). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fss/linear.h"
#include "plant/plant_eval.h"

static int plant_init_(fss_plant *P, const fss_model *m, int continuous, int linear_only, char *err, size_t errlen)
{
    memset(P, 0, sizeof *P);
    P->linear_only = linear_only;
    P->m = m;
    P->mc = *m;
    P->perturbation = m->def.cable.convention == FSS_CABLE_PERTURBATION;
    P->coupling_gravity = !P->perturbation || m->def.cable.perturbation_reaction == FSS_REACTION_MINUS_STATIC;
    if (!P->coupling_gravity) memset(P->mc.def.gravity_mps2, 0, sizeof P->mc.def.gravity_mps2);
    if (P->perturbation && P->coupling_gravity) {
        /* the cabin's reaction at the static initial state (its weight), subtracted at every stage */
        fss_cabin_motion mo0;
        fss_cabin_forces f0;
        fss_cabin_motion_initial(m, &mo0);
        int st0 = fss_cabin_inverse_dynamics(m, &mo0, &f0);
        if (st0) {
            if (err) snprintf(err, errlen, "the cabin's static reaction: %s", fss_status_string(st0));
            return st0;
        }
        memcpy(P->w_static, f0.cab_force_N, 3 * sizeof(double));
        memcpy(P->w_static + 3, f0.cab_moment_Nm, 3 * sizeof(double));
    }
    P->continuous = continuous;
    /* the cable platform alone: inertia about O_C (parallel axes) in {C} */
    const fss_body_def *pb = &m->def.cabin.platform;
    P->platform.mass_kg = pb->mass_kg;
    memcpy(P->platform.com_m, pb->com_m, sizeof P->platform.com_m);
    m3_store(m3_add(m3_load(pb->inertia_kgm2), m3_parallel_axis(pb->mass_kg, v3_load(pb->com_m))),
             P->platform.inertia_kgm2);
    P->platform_gravity = fss_cable_gravity_acts(m);
    m3_store(rot_exp(v3_load(m->def.cable.nominal_rotation_rad)), P->Rnom);
    P->Rnom_identity = 1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            if (P->Rnom[i][j] != (i == j ? 1.0 : 0.0)) P->Rnom_identity = 0;
    /* the platform's modal damping matrix; lumped cables with structural_damping_modes = system damp every mode of
     * the whole system instead (the chains' own, fss_lumped_damping) */
    int system_cs = m->def.cable.model == FSS_CABLE_LUMPED && m->def.cable.structural_damping_modes == FSS_DAMPING_SYSTEM;
    if (m->def.cable.structural_damping_ratio > 0 && !system_cs) {
        int st = fss_structural_damping(m, P->Cs, err, errlen);
        if (st) return st;
        P->has_cs = 1;
    }
    cable_soa_init(m, &P->cw_soa);
    if (m->def.cable.model == FSS_CABLE_LUMPED) {
        /* the chains' stiff axial modes are integrated by the simulation's RK4 step h: stable while
         * h omega_max <= 2.5 (RK4's limit is 2.8) */
        int st = fss_lumped_create(m, &P->lumped, err, errlen);
        if (st) return st;
        double h = m->def.sim.dt_s, hw = 0.5 * h * fss_lumped_substeps(P->lumped, 1.0); /* h omega_max */
        if (hw > 2.5 && !P->linear_only) {
            if (err)
                snprintf(err, errlen, "cable.lumped_elements=%d with sim.dt_s=%g: the chains' axial modes need h omega_max <= 2.5 "
                         "in the simulation's RK4 (here about %.2g); use fewer elements or sim.dt_s <= %.3g s",
                         m->def.cable.lumped_elements, h, hw, h * 2.5 / hw);
            return FSS_ERR_INVALID;
        }
        P->nc = fss_lumped_state_size(P->lumped);
        P->has_lcs = fss_lumped_has_system_damping(P->lumped);
    }
    if (m->def.wind.model == FSS_WIND_FIELD) {
        /* the field's points: the cabin's, and the lumped chains' nodes (their interior nodes and D_j) */
        int nodes = P->lumped ? m->def.cable.lumped_elements : 0;
        P->field_model = 1;
        P->npts = fss_wind_points_count(m, nodes);
        P->ncab = fss_wind_points_count(m, 0);
        P->wpts = malloc((size_t)P->npts * sizeof *P->wpts);
        P->wV = malloc(3 * (size_t)P->npts * sizeof *P->wV);
        if (!P->wpts || !P->wV) return FSS_ERR_NOMEM;
        fss_wind_points_fill(m, nodes, P->wpts, P->npts);
        /* the aerodynamic damping of the mean wind (ramp complete) at the nominal pose, at rest */
        double R[3][3], z3[3] = {0, 0, 0};
        fss_platform_rotation(m, z3, R);
        fss_wind_mean_velocity(m, P->wpts, P->npts, 1e30, P->wV);
        fss_wind_cabin_wrench_jacobian(m, P->wpts, P->npts, P->wV, CM33(R), z3, z3, P->Daero);
        if (P->lumped) fss_lumped_set_wind_velocities(P->lumped, NULL); /* until a field is set: still air */
    }
    return FSS_OK;
}

int plant_init(fss_plant *P, const fss_model *m, int continuous, char *err, size_t errlen)
{
    return plant_init_(P, m, continuous, 0, err, errlen);
}

int plant_init_linear(fss_plant *P, const fss_model *m, char *err, size_t errlen)
{
    return plant_init_(P, m, 0, 1, err, errlen);
}

void plant_free(fss_plant *P)
{
    if (!P) return;
    fss_lumped_free(P->lumped);
    P->lumped = NULL;
    free(P->wpts);
    free(P->wV);
    P->wpts = NULL;
    P->wV = NULL;
}

void plant_set_wind_field(fss_plant *P, const fss_wind_field *f)
{
    P->field = P->field_model ? f : NULL; /* (the lumped chains read the velocities at every evaluation) */
}

void plant_aero_damping_wrench(const fss_plant *P, const double *y, double W[6])
{
    const double q[6] = {y[PY_V], y[PY_V + 1], y[PY_V + 2], y[PY_W], y[PY_W + 1], y[PY_W + 2]};
    for (int i = 0; i < 6; i++) {
        W[i] = 0;
        if (!P->field_model) continue;
        for (int j = 0; j < 6; j++) W[i] += P->Daero[i][j] * q[j];
    }
}

void plant_in_init(const fss_plant *P, plant_in *in)
{
    const fss_model *m = P->m;
    memset(in, 0, sizeof *in);
    fss_comp_frame_init(m, &in->comp);
    in->ab[0] = m->def.cabin.theta_a_rad;
    in->ab[3] = m->def.cabin.theta_b_rad;
}

void plant_state_nominal(const fss_plant *P, double y[PY_N])
{
    const fss_model *m = P->m;
    fss_platform_state p = fss_platform_nominal(m);
    memset(y, 0, PY_N * sizeof *y);
    fss_platform_state_pack(&p, y + PY_T);
    memcpy(y + PY_SAS_T, m->def.sas.nominal_position_m, 3 * sizeof(double));
}

/* The locked cabin's maps and the composite's spatial inertia in {C}. */
int plant_lock(fss_plant *P, const plant_in *in, const double sas[PY_SAS_N])
{
    const fss_model *m = P->m;
    memcpy(P->lock_sas, sas, sizeof P->lock_sas);
    fss_platform_state p0;
    memset(&p0, 0, sizeof p0);
    double I3[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, zero6[6] = {0};
    fss_cabin_motion rel;
    double BRP[3][3], J[3][3];
    fill_motion(P, in, &p0, CM33(I3), sas, zero6, &rel, BRP, J);
    rot_zyx_angles(m3_load(CM33(BRP)), rel.angP_rad);
    int st = cabin_locked_init(m, &rel, &P->lk);
    if (st) return st;
    mat6 M;
    fss_platform_mass_matrix(m, &P->platform, CM33(I3), M.a);
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) M.a[i][j] += P->lk.reaction[i][j];
    if (mat6_inverse(&M, &P->lk_Minv)) return FSS_ERR_SINGULAR;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) P->lk_MinvT[j][i] = P->lk_Minv.a[i][j];
    int printed = m->def.cable.platform_equation == FSS_EQ_PRINTED;
    v3 hp = printed ? v3_zero() : v3_scale(v3_load(P->platform.com_m), P->platform.mass_kg);
    v3_store(v3_add(hp, v3_load(P->lk.moment_kgm)), P->lk_h);
    m3_store(m3_add(m3_load(CM33(P->platform.inertia_kgm2)), m3_load(CM33(P->lk.inertia_kgm2))), P->lk_I);
    P->lock_ready = 1;
    return FSS_OK;
}

int fss_plant_derivative(fss_plant *P, const plant_in *in, double t, const double *x, const fss_sas_command *cmd, double F,
                         double *dx, eval_out *o)
{
    int st = plant_eval(P, in, t, x, P->nc ? x + PY_N : NULL, P->nc ? dx + PY_N : NULL, cmd, F, 0, o);
    if (!st) plant_derivative(P, in, 0, x, o, dx); /* the SAS rows are integrated too */
    return st;
}

int fss_plant_eval(fss_plant *P, const plant_in *in0, const double *y, const double sas_acc[6], const double W[6],
                   double *dy, double *out)
{
    /* any SAS state and acceleration: the full cabin, with every output of its kinematics (read below) */
    plant_in in = *in0;
    memcpy(in.ext_wrench, W, sizeof in.ext_wrench);
    in.full_kin = 1;
    in.still_air = 1;
    /* the rigid part's layout (PY_N), then the chains' node state: on the stack without chains */
    double yy_rigid[PY_N] = {0}, d_rigid[PY_N];
    double *yy = yy_rigid, *d = d_rigid, *buf = NULL;
    if (P->nc) {
        if (!(buf = calloc(2 * (PY_N + P->nc), sizeof *buf))) return FSS_ERR_NOMEM;
        yy = buf;
        d = buf + PY_N + P->nc;
        memcpy(yy + PY_N, y + PY_MECH_N, P->nc * sizeof(double));
    }
    memcpy(yy, y, PY_MECH_N * sizeof(double));
    fss_sas_command c;
    memcpy(c.a_mps2, sas_acc, sizeof c.a_mps2);
    memcpy(c.e_radps2, sas_acc + 3, sizeof c.e_radps2);
    eval_out *o = malloc(sizeof *o);
    if (!o) {
        free(buf);
        return FSS_ERR_NOMEM;
    }
    memset(&o->stage, 0, sizeof o->stage); /* (its cache of the resting rotator starts empty) */
    int st = fss_plant_derivative(P, &in, 0.0, yy, &c, 0.0, d, o);
    if (!st) {
        memcpy(dy, d, PY_MECH_N * sizeof(double));
        if (P->nc) memcpy(dy + PY_MECH_N, d + PY_N, P->nc * sizeof(double));
    }
    if (!st && out) {
        const fss_model *m = P->m;
        for (int i = 0; i < 3; i++) out[FSS_LIN_Y_TERMINAL + i] = o->kin.tP_m[i] - v3_get(in.comp.target, i);
        v3 z = m3_col(m3_load(CM33(o->kin.RP)), 2), z0 = m3_col(in.comp.RP_target, 2);
        v3_store(v3_cross(z0, z), out + FSS_LIN_Y_POINTING);
        memcpy(out + FSS_LIN_Y_ACCEL, o->acc, 6 * sizeof(double));
        for (int i = 0; i < 3; i++) out[FSS_LIN_Y_POSE + i] = y[PY_T + i] - m->def.cable.nominal_position_m[i];
        memcpy(out + FSS_LIN_Y_POSE + 3, y + PY_PHI, 3 * sizeof(double));
    }
    free(o);
    free(buf);
    return st;
}
