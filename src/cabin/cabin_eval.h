/* Library-private entry points of the cabin for the simulation's inner loop (src/sim/sim.c):
 * the inverse dynamics re-using one kinematics for several platform accelerations, and the
 * locked cabin (SAS and rotator fixed relative to the platform) as linear maps. */
#ifndef FSS_CABIN_EVAL_H
#define FSS_CABIN_EVAL_H

#include "fss/cabin.h"
#include "math/lin6.h"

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

/* ---- the locked cabin (src/cabin/locked.c) ----
 * With the SAS and the A-B rotator fixed relative to the cable platform the 15 moving bodies
 * are one rigid body attached to it. Expressed in {C} everything about them is constant, and
 * the inverse dynamics (Eqs. 26-36) is exactly linear in u = (a, eps, the six products of w,
 * g), all in {C}: a leg force is G u. The maps come from the full inverse dynamics at basis
 * inputs, so they carry the same equations; tests/test_sim.c compares them with it. */
enum { CABIN_LOCKED_NU = 15, CABIN_LOCKED_NOUT = 8 }; /* outputs: F_N[0..5], TA_Nm, TB_Nm */

typedef struct {
    double G[CABIN_LOCKED_NOUT][CABIN_LOCKED_NU];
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
