/* fss — the coupled FSS simulation under wind (Sects. 7 and 8).
 *
 * The cable platform (6 DOF, on its elastic cables, Sect. 4) carries the feed cabin:
 * framework and SAS base turned by the A-B rotator (prescribed angles), and the SAS
 * end effector moved relative to its base by the controller's command (Sect. 5).
 * At every Runge-Kutta stage the platform acceleration is solved together with the
 * cabin's reaction, which is affine in it (no one-step lag):
 *     (M_platform + A_cabin) [a; eps] = W_cables + W_wind + W_gravity + W_cabin(0) - bias.
 * In the perturbation convention gravity is excluded from the platform dynamics (it and
 * the tensions that balance it are implicit), so the cabin's reaction enters without
 * its weight, i.e. minus its value at the static initial state; leg forces are still
 * reported with gravity. See docs/sim.md.
 *
 * State: platform pose and twist, SAS end-effector pose and velocity relative to its
 * base (the commanded acceleration is held between control updates), sensor and
 * controller memory, the wind generator's RNG. fss_sim_step() never allocates. */
#ifndef FSS_SIM_H
#define FSS_SIM_H

#include "fss/cable.h"
#include "fss/control.h"
#include "fss/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* What happened at one time (the start of the step just taken). SI; global frame unless stated. */
typedef struct {
    double t_s;
    double platform_offset_m[3];   /* O_C minus its nominal position (tracking: minus its planned position) */
    double platform_phi_rad[3];    /* orientation offset (rotation vector; tracking: of G R_C R_planned^T) */
    double platform_a_mps2[3];     /* acceleration of O_C */
    double platform_e_radps2[3];   /* angular acceleration */
    double terminal_m[3];          /* origin of {P} */
    double terminal_error_m[3];    /* terminal minus target (tracking: the moving target, target_m) */
    double terminal_error_norm_m;
    double pointing_error_rad;     /* angle between actual and target end-effector z axes */
    double sas_disp_m[3];          /* B t_P minus its nominal value, in {B} */
    double sas_rot_rad[3];         /* end-effector orientation offset relative to the base (rotation vector, {B}) */
    double sas_cmd_a_mps2[3];      /* commanded relative acceleration, {B} */
    double leg_length_m[6];
    double leg_rate_mps[6];
    double leg_force_N[6];         /* leg drive forces with gravity, positive extending */
    double leg_force_coupling_N[6];/* the leg forces of the platform coupling (without gravity in the
                                      perturbation convention; equal to leg_force_N otherwise) */
    double cable_tension_N[6];     /* Eq. (11): perturbation tensions, or total tensions (pretensioned) */
    double cable_rate_mps[6];
    double feedback_force_N[3];    /* cabin reaction on the platform minus that with the SAS locked at
                                      nominal under the same platform motion (Figs. 18, 21) */
    double feedback_moment_Nm[3];  /* the same for the moment about O_C */
    double TA_Nm, TB_Nm;           /* A- and B-axis drive torques */
    double wind_force_N;           /* magnitude of the wind force along wind.direction */
    double wind_point_velocity_mps[3]; /* velocity of the wind's point of application */
    double work_J[4];              /* since t = 0: work of the wind, work of the SAS actuators (sum of
                                      F_i Ldot_i, coupling forces), energy lost in the cable dampers,
                                      work of the A-B drives (T_A thA' + T_B thB') */
    double target_m[3];            /* terminal target, global (moves with the rotator and the plan) */
    double theta_a_rad, theta_b_rad; /* A-B rotator angles */
    double cable_unstretched_m[6]; /* unstretched cable lengths: the winches' (tracking) or the model's */
    double winch_rate_mps[6];      /* their rates (0 without a track) */
    int slack_count;               /* cables slack at this time (pretensioned) */
    int limits;                    /* bit flags: 1 workspace sphere, 2 leg stroke, 4 leg force */
} fss_sim_record;

/* Statistics over the window [sim.stats_from_s, end]. */
typedef struct {
    long steps;                         /* records in the window */
    double t_end_s;                     /* time reached */
    double terminal_error_rms_m;        /* RMS over time of |terminal error| (mean not removed) */
    double terminal_error_max_m;
    double terminal_error_rms_xyz_m[3];
    double pointing_error_rms_arcmin;
    double pointing_error_max_arcmin;
    double platform_offset_max_m;       /* max |O_C offset| */
    double platform_offset_max_xyz_m[3];/* max |offset| per axis */
    double sas_displacement_max_m;      /* max |B t_P - nominal| */
    double leg_force_max_N;             /* max |F_i| */
    double leg_force_deviation_max_N;   /* max |F_i - F_i(0)| */
    long cable_slack_steps;             /* steps with any slack cable */
    long workspace_violations;          /* steps with any limit exceeded */
    long limit_steps[3];                /* steps beyond each limit: SAS workspace sphere, leg stroke, leg force */
    double first_limit_at_s[3];         /* when each limit was first exceeded (NAN if never) */
    double winch_speed_max_mps;         /* max |dL0/dt| of the winches (0 without a track) */
    double winch_accel_max_mps2;        /* max |d2L0/dt2| */
    double cable_tension_min_N, cable_tension_max_N; /* over the six cables (NAN without statistics) */
    int tracking;                       /* 1: the run followed a planned path (fss_sim_set_track) */
    int diverged;                       /* the run stopped early: see diverged_reason */
    int diverged_reason;                /* fss_diverged_reason (FSS_DIVERGED_NONE if the run went to its end) */
    double diverged_at_s;               /* when (NAN if not) */
    long command_saturated_steps;       /* control.kind = lqg: steps (of the whole run) whose command its
                                           limits changed (saturation, workspace braking; docs/lqg.md) */
    /* The pose measurements of the whole run (docs/sim.md, "Sensors"; docs/lqg.md, "Late and lost poses"):
     * what the sensor did (every controller) ... */
    long poses_sampled;                 /* pose samples taken (sensors.pose_rate_hz) */
    long poses_lost;                    /* of them lost (sensors.pose_dropout_*): never delivered */
    long poses_delivered;               /* delivered to the controller (the rest still on their way at the end) */
    /* ... and what the controller's estimator did with them (lqg; pose_estimator = 0 and these 0 / NAN for a
     * controller without one) */
    int pose_estimator;
    long poses_fused;                   /* fused at their measurement time */
    long poses_late;                    /* of the fused, older than the design latency (still inside its history) */
    long poses_dropped;                 /* not fused: older than its history (design latency +
                                           control.lqg.latency_margin_s) */
    long poses_before_start;            /* not fused: taken before t = 0 (a latency at the run's start) */
    double pose_fusion_lost_s;          /* time during which the newest fused pose was older than the estimator's
                                           history plus one pose period (a pose it could have fused did not come) */
    double pose_fusion_gap_max_s;       /* the largest age of the newest fused pose (the longest without news) */
    double alignment_s;                 /* the controller's initial alignment: the time it took (NAN: none) */
    double alignment_accel_bias_mps2[3], alignment_gyro_bias_radps[3]; /* the biases it found (NAN: none) */
    /* The truth's faults of the whole run (docs/sim.md, "Faults"): the pose outage ... */
    long pose_outage_events;            /* outage windows (sensors.pose_outage_*) in which a pose was lost: 0 or 1 */
    long poses_lost_outage;             /* of poses_lost, lost to the outage */
    /* ... and the saturated leg (sas.leg_saturated) */
    long leg_saturated_steps;           /* steps whose executed SAS acceleration its speed limit changed */
    long leg_saturation_events;         /* entries into the limit (a step limited after one that was not) */
    /* ... and what the controller saw of it (lqg, robust: control.*.leg_fault_detection; docs/lqg.md, "A stuck leg") */
    int leg_fault_detected;             /* the SAS leg it declared limited (1..6), 0: none (or no leg monitor) */
    double leg_fault_detected_at_s;     /* when (NAN: none) */
    double leg_fault_limit_mps;         /* that leg's speed limit as the controller measured it (NAN: none) */
    double leg_shortfall_max_s;         /* the longest net time any leg fell short of its expected motion, how near a
                                           declaration came (at control.*.leg_fault_persistence_s; NAN: no monitor) */
} fss_sim_summary;

/* Why a run stopped early. A diverging simulation is a result, not an error. */
typedef enum {
    FSS_DIVERGED_NONE = 0,
    FSS_DIVERGED_NON_FINITE,       /* a state became NaN or infinite */
    FSS_DIVERGED_TERMINAL_ERROR,   /* |terminal error| > sim.divergence_bound_m */
    FSS_DIVERGED_PLATFORM_OFFSET,  /* |platform offset| > sim.platform_offset_bound_m */
    FSS_DIVERGED_SAS_WORKSPACE,    /* SAS displacement beyond sas.workspace_radius_m (sim.stop_at_limits = 1) */
    FSS_DIVERGED_LEG_STROKE,       /* a SAS leg beyond +/- sas.leg_stroke_m (sim.stop_at_limits = 1) */
    FSS_DIVERGED_SINGULAR          /* the equations could not be evaluated (singular pose) */
} fss_diverged_reason;

/* "none", "non_finite", "terminal_error", "platform_offset", "sas_workspace", "leg_stroke", "singular" */
const char *fss_diverged_reason_name(int reason);
/* "sas_workspace", "leg_stroke", "leg_force" for limit bit index 0, 1, 2 */
const char *fss_limit_name(int index);

typedef struct fss_sim fss_sim;

/* Create a simulation of m, the truth model (which must outlive it), running controller: designed on
 * any model (fss_model_controller, fss/design.h: the model's own; fss_lqg_controller; a built-in law;
 * the user's), copied, its ctx the caller's (a built-in law runs in the simulation's own copy of its
 * memory). The simulation never designs one: controller NULL runs the built-in law of m's
 * control.kind (none | kinematic | dynamic; user: none), and control.kind = lqg without a controller
 * is an error (FSS_ERR_INVALID; fss_model_sim_create designs it). Allocates the wind generator and all
 * scratch here; nothing is allocated later. The initial state follows sim.start. Returns FSS_OK or an
 * error with a message in err. */
int fss_sim_create(const fss_model *m, const fss_controller *controller, fss_sim **out, char *err, size_t errlen);
void fss_sim_free(fss_sim *s);

/* Replace the wind generator by a measured series: n samples (t_s ascending) of the force (N,
 * along wind.direction; is_speed = 0) or of the total wind speed (m/s; is_speed = 1, force by
 * Eq. 5), interpolated linearly onto the steps (held at the ends). Copies the data. */
int fss_sim_set_wind_series(fss_sim *s, int n, const double *t_s, const double *value, int is_speed, char *err,
                            size_t errlen);

/* Prescribe the A-B rotator (default: constant at cabin.theta_a_rad, cabin.theta_b_rad): n samples
 * at t_s (ascending) of {theta_A, its rate, its acceleration, theta_B, rate, acceleration} (rad,
 * rad/s, rad/s^2), each interpolated linearly (held at the ends); the caller keeps them consistent.
 * The terminal target follows the rotator: the terminal's position with the platform at its
 * nominal pose, the rotator at its present angles and the SAS at nominal. Copies the data. */
int fss_sim_set_rotator_trajectory(fss_sim *s, int n, const double *t_s, const double (*ab)[6], char *err,
                                   size_t errlen);

/* Tracking (docs/tracking.md): one planned pose of the path. */
typedef struct {
    double t_s;                    /* time of the sample; the run's t = 0 is the first sample's t_s */
    double platform_m[3];          /* planned G t_C (absolute, global) */
    double platform_phi_rad[3];    /* planned orientation: G R_C = exp([phi]x) R_nom (the state's convention) */
    double theta_a_rad, theta_b_rad; /* planned A-B rotator angles */
    double unstretched_m[6];       /* commanded unstretched cable lengths: the inverse statics at the planned pose
                                      (the cable model's own; lumped: the catenary's, shifted by the chains' offset
                                      from it at the nominal pose) */
} fss_track_point;

/* Follow a planned path (before the first step): n >= 2 samples, times strictly increasing. The run
 * then starts with the winches at the first sample's lengths, the rotator at its angles and the SAS at
 * nominal, the platform at rest on the first pose (sim.start = rest) or at the static equilibrium under the
 * mean wind with those lengths (sim.start = equilibrium; with lumped cables the chains and drive sides with
 * it; an error naming sim.start when there is none); the winches drive the unstretched
 * lengths toward the plan's (winch.*), the rotator follows the planned angles; all are interpolated by cubic
 * Hermite segments (rates and accelerations are the interpolant's derivatives, held at rest after the last
 * sample). The terminal target and the pointing reference move with the plan; the controllers see the pose
 * as a deviation from the plan and its motion as feedforward (fss_measurement.ref_*). Requires the
 * pretensioned cable convention (the perturbation convention linearises about the nominal pose), not the
 * continuous kinematic mode, no rotator trajectory. Copies the data. The controller is
 * the simulation's as created: lqg designed along the plan comes from fss_model_controller_track
 * (fss/design.h; fss_model_sim_create_track does both). */
int fss_sim_set_track(fss_sim *s, int n, const fss_track_point *p, char *err, size_t errlen);

/* The commanded unstretched lengths for planned pose p (platform_m, platform_phi_rad, rotator angles; t_s
 * unused): the cable robot's inverse statics (the cabin's weight carried at rest there, SAS at nominal) with
 * the model's cable law; fills p->unstretched_m and (may be NULL) the platform-end tensions. Needs the
 * pretensioned convention. Returns FSS_OK or an error (message in err). */
int fss_track_point_lengths(const fss_model *m, fss_track_point *p, double tension_N[6], char *err, size_t errlen);

/* Advance one step of sim.dt_s. Returns 1 when a step was taken (the record of its start time
 * is then in fss_sim_last), 0 when the run has stopped: duration reached, or diverged (see
 * fss_sim_summary; the record then shows the state that exceeded the bound). Never allocates. */
int fss_sim_step(fss_sim *s);

/* The record of the last step taken (valid after the first fss_sim_step). */
const fss_sim_record *fss_sim_last(const fss_sim *s);
/* Statistics so far. */
void fss_sim_get_summary(const fss_sim *s, fss_sim_summary *out);
/* Energy flows since t = 0 at the current time (J), integrated by the same RK4 as the state:
 * work of the wind, work of the SAS actuators, energy dissipated in the cable dampers, work of
 * the A-B drives. */
void fss_sim_work(const fss_sim *s, double work_J[4]);
/* Current time and platform state. */
double fss_sim_time(const fss_sim *s);
void fss_sim_platform(const fss_sim *s, fss_platform_state *out);
/* Lumped cables (cable.model = lumped): the chains' interior nodes now (global, m; cable j's node i,
 * i = 0 next to the anchor, at 3 (j n + i)) into xyz_m (18 n doubles; NULL: only the count); returns
 * n, the interior nodes per cable, or 0 for other cable models. Called before fss_sim_step, it gives
 * the nodes at the time of the record that step makes (as fss_sim_platform gives the platform). */
int fss_sim_cable_nodes(const fss_sim *s, double *xyz_m);
/* SAS state relative to its base, in {B}: position, orientation offset, velocity, angular velocity. */
void fss_sim_sas(const fss_sim *s, double tP_m[3], double rho_rad[3], double vP_mps[3], double wP_radps[3]);
/* Number of steps of the whole run: round(sim.duration_s / sim.dt_s). */
long fss_sim_total_steps(const fss_sim *s);

/* 1 (default): every record has the SAS feedback force (two more inverse-dynamics calls a step);
 * 0: skip it (gain sweeps). */
void fss_sim_set_detail(fss_sim *s, int detail);

/* Copy the complete state of src (same model, a controller of the same kind) into dst, RNG included:
 * both then continue identically. The controller's memory comes along when it is a built-in law or a
 * library controller (lqg, its schedule: copied by the controller into dst's own); a user's controller
 * is not copied (each simulation keeps the context it was created with). */
int fss_sim_copy(fss_sim *dst, const fss_sim *src);

/* Run to the end; summary may be NULL. on_step (may be NULL) sees every record. */
int fss_sim_run(const fss_model *m, const fss_controller *controller, fss_sim_summary *summary,
                void (*on_step)(const fss_sim_record *rec, void *user), void *user, char *err, size_t errlen);

#ifdef __cplusplus
}
#endif
#endif
