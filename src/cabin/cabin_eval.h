/* Library-private entry points of the cabin for the simulation's inner loop (src/sim/sim.c):
 * the inverse dynamics re-using one kinematics for several platform accelerations, and the
 * locked cabin (SAS and rotator fixed relative to the platform) as linear maps. */
#ifndef FSS_CABIN_EVAL_H
#define FSS_CABIN_EVAL_H

#include "fss/cabin.h"
#include "math/lin6.h"

/* fss_cabin_kinematics with the end effector's orientation given as B R_P (in->angP_rad is not
 * read): no round trip through the Z-Y-X angles. */
int cabin_kinematics_rp(const fss_model *m, const fss_cabin_motion *in, const double BRP[3][3], fss_cabin_kin *k);

/* SAS leg i (0..5) from the end effector's pose and twist relative to the base, in {B} (a leg's length does not
 * depend on the base's motion): its length L = |B S_i| (A.5, A.6), sliding rate L' = s_i . B S_i' (A.8, A.10
 * without the base's terms) and the affine map of its acceleration from the relative acceleration
 * acc = [B t_P''; B eps_P]: L'' = J . acc + c (A.12, A.16 in {B}), J = [s_i; (B R_P p_i) x s_i] (unit in its first
 * three entries), c = (|B S_i'|^2 - L'^2) / L + s_i . (B w_P x (B w_P x B R_P p_i)). FSS_ERR_SINGULAR for a leg of
 * zero length. */
int cabin_sas_leg_rate(const fss_sas_def *sd, int i, const double tP_m[3], const double BRP[3][3], const double vP_mps[3],
                       const double wP_radps[3], double *L_m, double *Ldot_mps, double J[6], double *c_mps2);

/* How cabin_dynamics_ex reads the bodies' motion from the kinematics k. */
typedef struct {
    int statics;           /* 1: every body at rest (only gravity acts: a = w = eps = 0) */
    double aC_mps2[3];     /* else: platform acceleration added to the kinematics' (computed with */
    double eC_radps2[3];   /* aC = eC = 0): a += aC + eC x (com - tC), eps += eC, exactly affine */
} cabin_motion_shift;

/* H of Eq. (29) depends on the pose only: factorised once per kinematics. Set have = 0
 * whenever the kinematics change. */
typedef struct {
    int have;
    mat6_lu lu;
} cabin_hcache;

/* fss_cabin_dynamics with an optional motion shift (NULL: the kinematics as they are) and an
 * optional H cache (NULL: none). Same results as fss_cabin_dynamics on kinematics computed with
 * the shifted motion, up to the rounding of the shift's sums. */
int cabin_dynamics_ex(const fss_model *m, const fss_cabin_kin *k, const cabin_motion_shift *sh, cabin_hcache *hc,
                      fss_cabin_forces *out);

/* Each body's load, as the inverse dynamics uses it: f = m (g - a) and M = -(I eps + w x I w)
 * about its mass centre (gravity and d'Alembert terms). */
typedef struct {
    double f_N[FSS_CABIN_NBODIES][3];
    double M_Nm[FSS_CABIN_NBODIES][3];
} cabin_loads;
/* The loads of the kinematics k (statics: the bodies at rest, weights only). */
void cabin_kin_loads(const fss_model *m, const fss_cabin_kin *k, int statics, cabin_loads *L);
/* L0 with the platform acceleration {aC; eC} added (cabin_motion_shift); L may be L0. */
void cabin_loads_shift(const fss_cabin_kin *k, const cabin_loads *L0, const double aC_mps2[3], const double eC_radps2[3],
                       cabin_loads *L);
/* Eqs. (26)-(36) from the loads: joint forces, leg forces, drive torques, the wrench on the platform. */
int cabin_dynamics_loads(const fss_cabin_kin *k, const cabin_loads *L, cabin_hcache *hc, fss_cabin_forces *out);

/* The platform's view of the cabin from one kinematics and its loads: its reaction inertia A (as
 * fss_cabin_kin_reaction_inertia) and its wrench on the platform w0 (force; moment about O_C),
 * the sum of the bodies' loads: the cab_force_N, cab_moment_Nm of cabin_dynamics_loads without
 * the joint-by-joint chain. */
void cabin_kin_platform_terms(const fss_cabin_kin *k, const cabin_loads *L, double A[6][6], double w0[6]);

/* ---- one cabin evaluation of a simulation stage (src/cabin/stage.c) ----
 * The SAS part in the axes of the SAS base {B} (positions from O_C), fused with the bodies'
 * loads at zero platform acceleration; the framework's and SAS base's loads in {G}. */
typedef struct {
    double A[6][6];            /* the reaction inertia about O_C, global (fss_cabin_kin_reaction_inertia) */
    double w0[6];              /* the cabin's wrench on the platform at zero platform acceleration, global */
    double d_m[3], rM_m[3];    /* O_B and the rotator centre M, in {B} from O_C */
    /* per leg, by component: x[c][leg] */
    double s[3][6], brp_m[3][6], L_m[6]; /* unit leg vectors, B R_P p_i, leg lengths */
    double rB_m[3][6];         /* B_i in {B} from O_C */
    double rL_m[3][6], rU_m[3][6]; /* the leg parts' mass centres from B_i (A.19, A.20; not axial only) */
    double fL_N[3][6], fU_N[3][6], M_Nm[3][6]; /* their loads m (g - a); both parts' moment -(I A + W x I W) */
    double I_kgm2[6][3][3];    /* both parts' inertia, {B} axes (not axial only) */
    int axial;                 /* leg parts symmetric about the leg axis, mass centres on it: r_L = cL s, */
    double cL_m, lU_m[6];      /* r_U = lU s (lU = L + cU), inertia bI 1 + dI s s^T (both parts) */
    double bI_kgm2, dI_kgm2;
    mat6_lu lu;                /* H of Eq. (29), columns (s_i; B R_P p_i x s_i), and its LU once lu_have
                                  (both formed by cabin_stage_forces on first use) */
    int lu_have;
    int lite;                  /* set by the caller before cabin_stage_eval: 1 = only A, w0 and
                                  cabin_stage_power are read (k is not written; no cabin_stage_forces) */
    int full;                  /* the last evaluation was not lite */
    double Ld_mps[6];          /* leg rates */
    double vP_mps[3], wP_radps[3]; /* the end effector's motion relative to {B}: B t_P', B w_P */
    double eo_m[3], rE_m[3];   /* end effector: mass centre from t_P and from O_C */
    double fE_N[3], ME_Nm[3], IE_kgm2[3][3];
    double RB[3][3];           /* G R_B */
    double axA[3], axB[3];     /* the A and B axes in {B} */
    double rR_m[2][3];         /* framework, SAS base: mass centre in {B} from O_C */
    double IR_kgm2[2][3][3];   /* their inertia, {B} axes */
    double fR_N[2][3], MR_Nm[2][3]; /* their loads, {B} */
    /* with the rotator at rest relative to the platform, what depends on the model and its two
     * angles alone (recomputed when they change; zero the struct before its first use) */
    const fss_model *c_legs_m; /* the model's base and platform points by component */
    double c_b[3][6], c_p[3][6];
    const fss_model *c_m;
    double c_thA, c_thB;
    double c_CRB[3][3], c_d[3], c_rR[2][3], c_IR[2][3][3]; /* C R_B; O_B, the bodies in {B} */
    double c_rR2[3][2], c_IR2[3][3][2]; /* the same by body in the last index (the two lanes) */
    double c_M, c_c[3], c_I[3][3]; /* framework + SAS base: mass, first moment, inertia about O_C, {B} */
} cabin_stage;

/* The stage's kinematics and loads for the motion in with B R_P = BRP (the simulation passes
 * zero platform acceleration in->aC, eC and adds its own with cabin_stage_forces; then, with the
 * rotator at rest, no term in eps_B is formed). k receives only tP_m, RP's third column (the terminal's
 * axis), L_m, Ldot_mps, Lddot_mps2 (and,
 * while the rotator turns, its rotator part); nothing else of k is written. st must be zeroed
 * before its first use (its cache of the resting rotator is keyed by the model's address).
 * With st->lite set, only what A, w0 and cabin_stage_power read is formed (k is not written) and
 * cabin_stage_forces refuses (FSS_ERR_INVALID) until the next evaluation without it.
 * Returns FSS_OK, FSS_ERR_INVALID (non-finite input) or FSS_ERR_SINGULAR (a leg of zero length). */
int cabin_stage_eval(const fss_model *m, const fss_cabin_motion *in, const double BRP[3][3], fss_cabin_kin *k,
                     cabin_stage *st);
/* Leg forces (F_N) and drive torques (TA_Nm, TB_Nm) as cabin_dynamics_ex,
 * for up to two sets of loads in one pass over the legs (they share the pose, H and its LU):
 * acc != NULL: at the platform acceleration acc = {a; eps} (global) into out; g_static != NULL:
 * every body at rest under that gravity into out_static. The other fields are not written.
 * Returns FSS_OK or FSS_ERR_SINGULAR (H of Eq. 29 singular: its pivot ratio above
 * FSS_SAS_SINGULAR_PIVOT_RATIO). */
#define CABIN_STAGE_FORCES_ARGS \
    const fss_model *m, cabin_stage *st, const double acc[6], const double *g_static, fss_cabin_forces *out, \
        fss_cabin_forces *out_static
int cabin_stage_forces(CABIN_STAGE_FORCES_ARGS);
/* The SAS actuators' power sum F_i Ldot_i (W) at the platform acceleration acc, the leg forces F_i
 * of cabin_stage_forces, by virtual work: sum FLeg_i Ldot_i = N . u with H FLeg = N (Eq. 29) and
 * Ldot = H^T u (u the end effector's motion relative to the base); no solve with H. The same
 * power as from the leg forces up to rounding; no check of H's pivot ratio. */
double cabin_stage_power(const fss_model *m, const cabin_stage *st, const double acc[6]);
/* The same functions for each instruction set (stage.c, stage_avx2.c): cabin_stage_eval,
 * cabin_stage_forces and cabin_stage_power call the AVX2 ones when cabin_stage_avx2() (built with FSS_HAVE_AVX2 and the
 * processor has it), the generic ones otherwise; both give the same bits (tests/test_cabin.c).
 * Without FSS_HAVE_AVX2 the _avx2 ones are the generic ones. */
int cabin_stage_avx2(void);
int cabin_stage_eval_generic(const fss_model *m, const fss_cabin_motion *in, const double BRP[3][3], fss_cabin_kin *k,
                             cabin_stage *st);
int cabin_stage_forces_generic(CABIN_STAGE_FORCES_ARGS);
double cabin_stage_power_generic(const fss_model *m, const cabin_stage *st, const double acc[6]);
int cabin_stage_eval_avx2(const fss_model *m, const fss_cabin_motion *in, const double BRP[3][3], fss_cabin_kin *k,
                          cabin_stage *st);
int cabin_stage_forces_avx2(CABIN_STAGE_FORCES_ARGS);
double cabin_stage_power_avx2(const fss_model *m, const cabin_stage *st, const double acc[6]);
/* The cabin's wrench on the platform (force; moment about O_C; global) at the platform
 * acceleration acc: w0 - A acc (the cab_force_N, cab_moment_Nm of fss_cabin_dynamics). */
void cabin_stage_wrench(const cabin_stage *st, const double acc[6], double w[6]);

/* ---- the locked cabin (src/cabin/locked.c) ----
 * With the SAS and the A-B rotator fixed relative to the cable platform the 15 moving bodies
 * are one rigid body attached to it. Expressed in {C} everything about them is constant, and
 * the inverse dynamics (Eqs. 26-36) is exactly linear in u = (a, eps, the six products of w,
 * g), all in {C}: a leg force is G u. The maps come from the full inverse dynamics at basis
 * inputs, so they carry the same equations; tests/test_sim.c compares them with it. */
enum { CABIN_LOCKED_NU = 15, CABIN_LOCKED_NOUT = 8 }; /* outputs: F_N[0..5], TA_Nm, TB_Nm */

typedef struct {
    double G[CABIN_LOCKED_NU][CABIN_LOCKED_NOUT]; /* column c of the map: G[c][r] (outputs r two at a time) */
    double mass_kg;            /* the 15 bodies: mass, first moment sum m r and inertia about O_C, in {C} */
    double moment_kgm[3];
    double inertia_kgm2[3][3];
    double reaction[6][6];     /* fss_cabin_kin_reaction_inertia in {C} */
    double terminal_m[3];      /* origin of {P} in {C} */
    double RP[3][3];           /* C R_P */
    double L_m[6];             /* leg lengths */
} cabin_locked;

/* The locked cabin of model m in the relative configuration rel (rel's platform pose is ignored:
 * {C} at the origin, unrotated; every rate must be zero). Allocates only temporarily; returns
 * FSS_OK or the status of the inverse dynamics. */
int cabin_locked_init(const fss_model *m, const fss_cabin_motion *rel, cabin_locked *L);

/* Leg forces (with the gravity g_mps2, global) and drive torques of the locked cabin on a
 * platform with orientation R, angular velocity w and acceleration acc = {a; eps} (global);
 * Fg_N: the leg forces' gravity part alone. */
void cabin_locked_forces(const cabin_locked *L, const double R[3][3], const double w_radps[3], const double acc[6],
                         const double g_mps2[3], double F_N[6], double *TA_Nm, double *TB_Nm, double Fg_N[6]);

#endif
