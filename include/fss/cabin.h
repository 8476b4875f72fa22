/* fss — the feed cabin: A-B rotator and SAS (Sect. 5, Appendix A).
 *
 * Frames (docs/model.md): {G} global, z up; {C} cable platform, origin O_C; {M} at the
 * rotator centre M, parallel to {G}; {L_f} framework frame at M, C R_f = R(Y, theta_B);
 * {B} SAS base, origin at M + G R_B t_B, C R_B = R(Y, theta_B) R(X, theta_A); {P} SAS end
 * effector, origin (the FSS terminal) at B t_P in {B}, B R_P = Rz(phi) Ry(theta) Rx(psi).
 *
 * Conventions: every vector is in the global frame unless its name says otherwise;
 * a positive leg force extends the leg (F_i * Ldot_i is the power actuator i delivers).
 * Every call takes caller-provided outputs, allocates nothing and prints nothing. */
#ifndef FSS_CABIN_H
#define FSS_CABIN_H

#include <stddef.h>

#include "fss/def.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { FSS_CABIN_NPARTS = 16 }; /* platform, framework, SAS base, 6 x 2 leg parts, end effector */

/* The moving bodies carried by the cable platform (everything except the platform). */
enum {
    FSS_BODY_FRAMEWORK = 0,
    FSS_BODY_SAS_BASE = 1,
    FSS_BODY_LEG = 2,           /* leg i (0..5): base-side part 2 + 2i, platform-side part 3 + 2i */
    FSS_BODY_END_EFFECTOR = 14,
    FSS_CABIN_NBODIES = 15
};

/* One rigid part of the cabin at the initial state, expressed in {C}. */
typedef struct {
    const char *name;        /* "cable_platform", "framework", "sas_base", "leg1_base_side", ... */
    double mass_kg;
    double com_m[3];         /* mass centre in {C}, from the cable-platform centre */
    double inertia_kgm2[3][3]; /* about its own mass centre, axes of {C} */
} fss_cabin_part;

/* Quantities derived once (part of the immutable fss_model). */
typedef struct {
    fss_cabin_part part[FSS_CABIN_NPARTS];
    double mass_kg;              /* composite mass of the whole feed cabin incl. cable platform */
    double com_m[3];             /* composite mass centre in {C} */
    double inertia_kgm2[3][3];   /* composite inertia about the cable-platform centre, axes of {C} */
    double terminal_m[3];        /* origin of {P} (FSS terminal) in {C} at the initial state */
    double leg_length0_m[6];     /* SAS leg lengths at the nominal pose */
} fss_cabin_model;

/* Derive fss_cabin_model for m (called by fss_model_init). */
int fss_cabin_init(fss_model *m, char *err, size_t errlen);

/* Everything that moves, as inputs of the kinematics and inverse dynamics. The caller
 * keeps the entries consistent (rates are the derivatives of the poses); nothing checks it. */
typedef struct {
    double tC_m[3], vC_mps[3], aC_mps2[3];      /* O_C: position (global, absolute), velocity, acceleration */
    double RC[3][3], wC_radps[3], eC_radps2[3]; /* G R_C (a rotation), angular velocity, acceleration (global) */
    double thA_rad, thA_radps, thA_radps2;      /* A-axis angle and its rates (Sect. 5.1) */
    double thB_rad, thB_radps, thB_radps2;      /* B-axis angle and its rates */
    double tP_m[3], vP_mps[3], aP_mps2[3];      /* B t_P and its first/second derivative in {B} */
    double angP_rad[3];                         /* psi, theta, phi: B R_P = Rz(phi) Ry(theta) Rx(psi) */
    double wP_radps[3], eP_radps2[3];           /* B w_P (angular velocity of {P} rel. {B}, in {B}) and its
                                                   derivative in {B}, B eps_P (A.25, A.26) */
} fss_cabin_motion;

/* Kinematic state of one rigid body: all global. */
typedef struct {
    double mass_kg;
    double com_m[3], v_mps[3], a_mps2[3]; /* mass centre: position, velocity, acceleration */
    double R[3][3];                       /* orientation, global <- body (leg parts: the leg frame T_i, A.18) */
    double w_radps[3], e_radps2[3];       /* angular velocity and acceleration */
    double inertia_kgm2[3][3];            /* about the mass centre, global axes (Eqs. 17, 25, A.29-A.31) */
} fss_cabin_body;

/* Kinematics of the whole cabin (Eqs. 13-25, A.1-A.31), all in the global frame. */
typedef struct {
    double tC_m[3];                               /* O_C (copied from the motion) */
    double tM_m[3], vM_mps[3], aM_mps2[3];        /* rotator centre M (Eq. 23: G t_M and its rates) */
    double Rf[3][3], wf_radps[3], ef_radps2[3];   /* framework G R_f, omega_f, eps_f (Eqs. 13-15) */
    double axisA[3], axisB[3];                    /* unit A axis (G R_f x) and B axis (G R_C y) */
    double tB_m[3], vB_mps[3], aB_mps2[3];        /* origin of {B} (Eqs. 18, 23, 24) */
    double RB[3][3], wB_radps[3], eB_radps2[3];   /* G R_B, omega_B, eps_B (Eqs. 18, 20, 21) */
    double tP_m[3], vP_mps[3], aP_mps2[3];        /* origin of {P}, the terminal (A.3, A.28) */
    double RP[3][3], wP_radps[3], eP_radps2[3];   /* G R_P, omega_P, eps_P (A.25, A.26, A.31) */
    double Bi_m[6][3], Pi_m[6][3];                /* joint centres B_i, P_i (A.1, A.2) */
    double aBi_mps2[6][3];                        /* acceleration of B_i, a_Lri (A.23) */
    double S_m[6][3], Sdot_mps[6][3], Sddot_mps2[6][3]; /* leg vectors and their rates (A.4, A.8, A.12) */
    double s[6][3];                               /* unit leg vectors (A.7) */
    double L_m[6], Ldot_mps[6], Lddot_mps2[6];    /* leg lengths and sliding rates (A.6, A.10, A.16) */
    double W_radps[6][3], A_radps2[6][3];         /* leg angular velocity/acceleration (A.11, A.17 + base spin) */
    double T[6][3][3];                            /* leg frames [x y z] (A.18) */
    fss_cabin_body body[FSS_CABIN_NBODIES];       /* indexed by FSS_BODY_* */
} fss_cabin_kin;

/* Results of the inverse dynamics (Eqs. 26-36), global frame, SI. */
typedef struct {
    double L_m[6], Ldot_mps[6], Lddot_mps2[6]; /* leg lengths and rates */
    double F_N[6];        /* leg drive forces, positive = extending the leg */
    double FS_N[6][3];    /* spherical-joint force of the end effector on leg i, at P_i (Eq. 26) */
    double FU_N[6][3];    /* universal-joint force of the SAS base on leg i, at B_i (Eq. 32) */
    double MU_Nm[6];      /* axial universal-joint torque on leg i, along s_i (Eq. 30) */
    double FA_N[3], MA_Nm[3]; /* framework on SAS base: force, moment about M (Eqs. 33, 34) */
    double FB_N[3], MB_Nm[3]; /* cable platform on framework: force, moment about M (Eqs. 35, 36) */
    double TA_Nm, TB_Nm;  /* A drive torque on the SAS base about the A axis; B drive on the framework */
    double cab_force_N[3], cab_moment_Nm[3]; /* wrench the whole cabin (all FSS_CABIN_NBODIES bodies) exerts
                                                ON the cable platform; moment about O_C */
} fss_cabin_forces;

/* The initial state: platform at its nominal pose, rotator at cabin.theta_a/b_rad, SAS at its
 * nominal pose, all rates zero. */
void fss_cabin_motion_initial(const fss_model *m, fss_cabin_motion *in);

/* Platform pose from offsets: tC = cable.nominal_position_m + offset_m, RC = exp([rotvec]x) R_nom with
 * R_nom = exp(cable.nominal_rotation_rad). */
void fss_cabin_platform_pose(const fss_model *m, const double offset_m[3], const double rotvec_rad[3],
                             double tC_m[3], double RC[3][3]);

/* Kinematics of every body. Returns FSS_OK, FSS_ERR_INVALID (a non-finite input) or
 * FSS_ERR_SINGULAR (a leg of zero length). */
int fss_cabin_kinematics(const fss_model *m, const fss_cabin_motion *in, fss_cabin_kin *k);

/* Newton-Euler inverse dynamics from precomputed kinematics. Returns FSS_OK or FSS_ERR_SINGULAR
 * (singular SAS pose: H of Eq. (29) not invertible). */
int fss_cabin_dynamics(const fss_model *m, const fss_cabin_kin *k, fss_cabin_forces *out);

/* Kinematics then dynamics. */
int fss_cabin_inverse_dynamics(const fss_model *m, const fss_cabin_motion *in, fss_cabin_forces *out);

/* 6x6 inertia of the FSS_CABIN_NBODIES bodies about O_C, global axes, rows/cols (force, moment) x
 * (aC, eC): cab_wrench(aC, eC) = cab_wrench(0, 0) - A [aC; eC] exactly, the rest of the motion fixed. */
void fss_cabin_kin_reaction_inertia(const fss_cabin_kin *k, double A[6][6]);
int fss_cabin_reaction_inertia(const fss_model *m, const fss_cabin_motion *in, double A[6][6]);

/* SAS inverse kinematics: leg lengths for the pose (B t_P, angles psi, theta, phi), (A.1)-(A.6). */
int fss_sas_inverse_kinematics(const fss_model *m, const double tP_m[3], const double ang_rad[3], double L_m[6]);

/* SAS forward kinematics by Newton-Raphson: the pose with leg lengths L_m, starting from the guess
 * (NULL: the nominal pose). Converged when every leg length matches within 1e-12 m (at most
 * FSS_SAS_FK_MAXITER iterations). Returns FSS_OK, FSS_ERR_INVALID (non-finite or non-positive
 * input), FSS_ERR_SINGULAR (singular Jacobian) or FSS_ERR_NOCONV; iterations may be NULL. */
enum { FSS_SAS_FK_MAXITER = 50 };
int fss_sas_forward_kinematics(const fss_model *m, const double L_m[6], const double guess_tP_m[3],
                               const double guess_ang_rad[3], double tP_m[3], double ang_rad[3], int *iterations);

/* Workspace check of a pose: |B t_P - sas.nominal_position_m| <= sas.workspace_radius_m and every
 * |L_i - L_i0| <= sas.leg_stroke_m. Returns FSS_OK or FSS_ERR_WORKSPACE with the reason in msg
 * (may be NULL). */
int fss_sas_workspace_check(const fss_model *m, const double tP_m[3], const double ang_rad[3], char *msg,
                            size_t msglen);

/* Largest accepted pivot ratio of H (Eq. 29); beyond it the pose counts as singular. */
#define FSS_SAS_SINGULAR_PIVOT_RATIO 1e10

#ifdef __cplusplus
}
#endif
#endif
