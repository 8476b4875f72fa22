/* The plant: the coupled equations of motion of the cable robot, the feed cabin (A-B rotator and
 * SAS) and the winches, as a function of (model, named state, inputs) -> derivative and outputs
 * (Sects. 4, 5, 7; docs/sim.md). The simulation integrates it, the linearisation differentiates it
 * (linearize.c), and neither needs the other. Library-private.
 *
 * At every evaluation the platform acceleration is solved together with the cabin's reaction, which
 * is affine in it (no one-step lag):
 *     (M_platform + A_cabin) [a; eps] = W_cables + W_wind + W_gravity + W_cabin(0) - bias.
 * The bodies of the evaluations are static inline functions in plant_eval.h, included by the
 * simulation's step (sim/step.c) and by plant.c, so the step's calls stay inlinable. */
#ifndef FSS_PLANT_PLANT_H
#define FSS_PLANT_PLANT_H

#include <stddef.h>

#include "cabin/cabin_eval.h"
#include "cable/cable_lanes.h"
#include "fss/cable.h"
#include "fss/control.h"
#include "fss/lumped.h"
#include "fss/model.h"
#include "fss/wind_field.h"
#include "math/lin6.h"
#include "plant/compensation.h"

/* The named state layout: y[PY_N] (SI; global frame unless stated), then, with lumped cables, the
 * chains' node states (fss_lumped_state_size values, fss/lumped.h: positions, then velocities). */
enum {
    PY_T = 0,           /* platform: G t_C, the origin of {C} (3, m) */
    PY_PHI = 3,         /* its rotation vector: G R_C = exp([phi]x) R_nom (3, rad) */
    PY_V = 6,           /* velocity of O_C (3, m/s) */
    PY_W = 9,           /* angular velocity (3, rad/s) */
    PY_SAS_T = 12,      /* SAS end effector relative to its base, in {B}: B t_P (3, m) */
    PY_SAS_RHO = 15,    /* its rotation vector: B R_P = exp([rho]x) R_P0 (3, rad) */
    PY_SAS_V = 18,      /* B t_P' (3, m/s) */
    PY_SAS_W = 21,      /* B w_P (3, rad/s) */
    PY_SAS_N = 12,      /* the SAS part's length (from PY_SAS_T; plant_lock, the record's SAS) */
    PY_WORK = 24,       /* work since t = 0 (4, J): wind, SAS actuators, cable dampers (loss), A-B drives */
    PY_WINCH = 28,      /* winches (tracking): the cables' unstretched lengths (6, m) */
    PY_WINCH_RATE = 34, /* their rates (6, m/s) */
    PY_N = 40,          /* the rigid part's length; the lumped chains' node states follow */
    PY_PLATFORM_N = 12, /* platform pose and twist (fss_platform_state_pack) */
    PY_MECH_N = 24      /* platform and SAS: the state of the linearised plant (fss/linear.h) */
};

/* The SAS part on its own (12 values from PY_SAS_T): its offsets. */
enum { SAS_T = PY_SAS_T - PY_SAS_T, SAS_RHO = PY_SAS_RHO - PY_SAS_T, SAS_V = PY_SAS_V - PY_SAS_T, SAS_W = PY_SAS_W - PY_SAS_T };

/* Everything one evaluation of the equations of motion produces. */
typedef struct {
    double R[3][3];
    double Jinv[3][3];      /* rot_left_jacobian_inv of the platform's rotation vector */
    fss_cable_forces cable;
    fss_cabin_motion mo;    /* angP_rad only with the continuous compensation */
    double BRP[3][3];       /* B R_P of the SAS state */
    double Jsas[3][3];      /* rot_left_jacobian_inv of the SAS's rotation vector (without the continuous compensation) */
    fss_cabin_kin kin;      /* without the continuous compensation only its rotator part, tP_m, RP, L_m, Ldot_mps,
                               Lddot_mps2 (cabin_stage_eval) */
    cabin_stage stage;      /* the cabin at zero platform acceleration (without the continuous compensation) */
    fss_cabin_forces cab;   /* with the platform acceleration set to zero */
    fss_cabin_forces cabf;  /* at the solved platform acceleration (leg forces, joint forces, torques); without the
                               continuous compensation only leg forces and torques, and only in the record's
                               evaluation or while the rotator turns (else TA, TB = 0, no leg forces) */
    fss_cabin_forces cabs;  /* the record's evaluation without the continuous compensation, the coupling without
                               gravity: leg forces and drive torques of the bodies at rest under gravity */
    cabin_hcache hc;        /* H of Eq. (29) for kin */
    double power[4];        /* wind, SAS actuators (sum F_i Ldot_i), cable damping loss, A-B drives (W) */
    double wind_wrench[6];
    double acc[6];          /* platform {a; eps} */
    double sas_acc[6];      /* SAS relative {B t_P''; B eps_P} actually used */
} eval_out;

/* The plant's inputs besides the state: what the simulation (or the linearisation) sets before an
 * evaluation. Plain values: a simulation's copy carries them. */
typedef struct {
    double ab[6];           /* A-B rotator {thA, thA', thA'', thB, thB', thB''} (rad, rad/s, rad/s^2) */
    fss_comp_frame comp;    /* the compensation's frames and the terminal's target at those angles (and plan) */
    double winch_a[6];      /* the winches' accelerations (m/s^2; tracking) */
    double gust_mps;        /* the wind's gust speed: the wind on lumped cables */
    int wind_lin;           /* wind.model = field without a field: the cabin's wind is its aerodynamic damping about
                               the mean wind, D_aero [v; w] (the linear analyses; no mean force) */
    double ext_wrench[6];   /* an external wrench (force, moment about O_C; global) added to the wind's */
    int tracking;           /* the winches' lengths PY_WINCH.. are the cables' (else the model's) */
    int still_air;          /* no wind on the lumped chains either (the linear analyses: unloaded, in still air) */
    int wind_mean;          /* wind.model = field: the mean wind at every point (ramp complete), no turbulence, on the
                               cabin and the chains (a start's static equilibrium; the scalar model's mean: F and t
                               given so) */
    int full_kin;           /* every output of the cabin's kinematics (the linearisation reads them) */
} plant_in;

/* The plant of a model: what is derived from it once (the coupling's model and static reaction, the
 * platform's inertia about O_C, the locked cabin, the structural damping), and the lumped chains'
 * scratch, which an evaluation writes. */
typedef struct {
    const fss_model *m;
    fss_model mc;            /* model of the platform coupling: gravity 0 in the perturbation convention */
    int perturbation;
    int coupling_gravity;    /* gravity acts in the coupling's cabin dynamics (mc) */
    double w_static[6];      /* subtracted from the cabin's reaction (perturbation, minus-static) */
    int continuous;          /* the ideal kinematic compensation: the SAS pose follows the platform exactly */
    int linear_only;         /* made for a linearisation (plant_init_linear): never stepped */
    fss_rigid_body platform; /* the cable platform alone, about O_C in {C} */
    int platform_gravity;    /* gravity acts on the platform (fss_cable_gravity_acts) */
    double Rnom[3][3];       /* exp(cable.nominal_rotation_rad) */
    int Rnom_identity;
    int has_cs;              /* structural damping: the modal damping matrix C_s (about O_C, global) */
    double Cs[6][6];
    cable_soa cw_soa;        /* the straight cables' points for the wrench in lanes */
    /* the locked cabin (plant_lock: SAS and rotator fixed relative to the platform): platform + cabin is
     * one rigid body */
    int lock_ready;          /* plant_lock has set up the following */
    double lock_sas[PY_SAS_N]; /* the SAS state it is locked in */
    cabin_locked lk;
    mat6 lk_Minv;            /* inverse of its spatial inertia about O_C in {C} (the platform's as in Sect. 4) */
    double lk_MinvT[6][6];   /* its transpose: column j of lk_Minv in row j (two rows of the product at a time) */
    double lk_h[3];          /* first moment in the velocity terms (the platform's omitted when printed) */
    double lk_I[3][3];       /* inertia about O_C in {C} */
    /* lumped cables (cable.model = lumped; src/cable/lumped.c), else NULL */
    fss_lumped *lumped;
    size_t nc;               /* the chains' state length (0 without) */
    int has_lcs;             /* the lumped system's structural damping of every mode (fss_lumped_damping) */
    /* the 3-D wind (wind.model = field, fss/wind_field.h): its standard points (the cabin's, then with lumped
     * cables each chain's nodes), the field (shared and immutable: plant_set_wind_field; NULL: no turbulence,
     * the linear analyses), the velocities at the points (an evaluation's scratch), and the cabin's aerodynamic
     * damping about the mean wind at the nominal pose (D_aero = dW/d[v; w], negative semi-definite) */
    int field_model;
    fss_wind_point *wpts;
    int npts, ncab;
    const fss_wind_field *field;
    double *wV;
    double Daero[6][6];
    /* scratch of an evaluation */
    fss_cabin_motion mo2;
    fss_cabin_forces cab2;
} fss_plant;

/* The plant of m (which must outlive it). continuous: the ideal kinematic compensation (the SAS pose
 * follows the platform; the simulation's control.kinematic_mode = continuous). Allocates the lumped
 * chains' scratch. Returns FSS_OK or an error with a message in err. */
int plant_init(fss_plant *P, const fss_model *m, int continuous, char *err, size_t errlen);
/* The same for a linearisation (fss_linearize_system): no simulation step integrates it, so the lumped chains' axial
 * modes are not checked against the RK4 step (a tracking design about a pose whose short cables a simulation
 * integrates in sub-steps, src/sim/step.c). */
int plant_init_linear(fss_plant *P, const fss_model *m, char *err, size_t errlen);
void plant_free(fss_plant *P);
/* The field the plant's wind comes from (wind.model = field): generated for the plant's points P->wpts (not
 * owned: it must outlive the plant's evaluations). */
void plant_set_wind_field(fss_plant *P, const fss_wind_field *f);
/* The cabin's aerodynamic damping wrench about the mean wind, D_aero [v; w], at the twist of the platform
 * part of y (PY_V, PY_W); zero unless wind.model = field. */
void plant_aero_damping_wrench(const fss_plant *P, const double *y, double W[6]);
/* Lock the cabin (the SAS at sas, the layout's 12 SAS values, and the rotator at in's angles, both
 * fixed relative to the platform): plant_eval_locked then evaluates it as one rigid body. */
int plant_lock(fss_plant *P, const plant_in *in, const double sas[PY_SAS_N]);
/* The inputs of an unloaded plant at the model's rotator angles: no winch motion, no gust, no
 * external wrench. */
void plant_in_init(const fss_plant *P, plant_in *in);
/* The nominal state: the platform at its nominal pose at rest, the SAS at nominal, no work done. */
void plant_state_nominal(const fss_plant *P, double y[PY_N]);

/* The whole plant as one function of (model, state, inputs): dx/dt at time t and state x (the rigid
 * part's PY_N values, then the lumped chains' P->nc) with the SAS's relative acceleration cmd (not
 * read with the ideal compensation) and the wind force F (N, along wind.direction), the full cabin
 * (never locked). o: the evaluation's outputs and scratch (its stage zeroed before its first use).
 * For the linearisation and a real-time server; the simulation's step calls the same bodies. */
int fss_plant_derivative(fss_plant *P, const plant_in *in, double t, const double *x, const fss_sas_command *cmd, double F,
                         double *dx, eval_out *o);

/* The derivative dy of the platform, the SAS and the lumped chains at y (PY_MECH_N + P->nc values
 * each: platform and SAS in the layout's order, then the chains' node state, fss/lumped.h) with the
 * SAS's relative acceleration sas_acc (6, {B}) and the wrench W (force, moment about O_C; global) in
 * place of the wind (no wind on the chains either: in->still_air is implied), the full cabin (never
 * locked); out (may be NULL): the FSS_LIN_NY outputs of fss/linear.h (terminal error, pointing error
 * vector, platform {a; eps}, pose offset). */
int fss_plant_eval(fss_plant *P, const plant_in *in, const double *y, const double sas_acc[6], const double W[6],
                   double *dy, double *out);

#endif
