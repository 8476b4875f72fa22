/* fss — model definition: every parameter of the Feed Support System.
 *
 * A definition is a plain struct filled by fss_default_model_def(preset) and
 * then changed by a model file or command-line options.  All quantities are SI.
 * Each field names its source: a paper section / appendix, or "assumed" (then
 * the reason is in docs/assumptions.md).  The JSON name of every field is given
 * in src/model/model_fields.c (and documented in docs/model-file.md).
 */
#ifndef FSS_DEF_H
#define FSS_DEF_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fss_model fss_model; /* built, immutable model: fss/model.h */

/* Named presets: how the paper's open choices are resolved. */
typedef enum {
    FSS_PRESET_PAPER = 0,    /* the paper read as literally as its equations allow */
    FSS_PRESET_PHYSICAL = 1, /* pretensioned cables + gravity, Davenport-correct gusts: the engineer's design model */
    FSS_PRESET_FAST = 2      /* FAST as built, as far as published sources allow: the truth plant (lumped cables with
                                drive sides, measured damping on every mode, the 3-D wind on cabin and cables) */
} fss_preset;
enum { FSS_PRESET_COUNT = 3 };

typedef enum { FSS_SPECTRUM_DAVENPORT = 0, FSS_SPECTRUM_KAIMAL, FSS_SPECTRUM_KARMAN } fss_spectrum_kind;
typedef enum { FSS_SPEED_CABIN = 0, FSS_SPEED_V10 } fss_spectrum_speed;
typedef enum { FSS_GEN_FILTER = 0, FSS_GEN_SPECTRAL } fss_gust_generator;
typedef enum { FSS_NOISE_PSD = 0, FSS_NOISE_UNIT_VARIANCE } fss_noise_convention;
typedef enum { FSS_FILTER_SCALING_SIMILARITY = 0, FSS_FILTER_SCALING_NONE } fss_filter_scaling;
typedef enum { FSS_FILTER_START_STATIONARY = 0, FSS_FILTER_START_ZERO } fss_filter_start;
/* The 3-D turbulent wind field (fss/wind_field.h, docs/wind.md) */
typedef enum { FSS_COHERENCE_IEC = 0, FSS_COHERENCE_DAVENPORT, FSS_COHERENCE_FULL, FSS_COHERENCE_NONE } fss_coherence_model;
typedef enum { FSS_COHERENCE_VW_SAME = 0, FSS_COHERENCE_VW_NONE } fss_coherence_vw;
typedef enum { FSS_SEPARATION_3D = 0, FSS_SEPARATION_TRANSVERSE } fss_separation_kind;
typedef enum { FSS_ADMITTANCE_POINTS = 0, FSS_ADMITTANCE_VICKERY } fss_cabin_admittance;
/* The wind's loads in the simulation: Eq. (5) at one point with the gust generator's scalar gust, or the 3-D
 * field's drag on every cabin panel and lumped-cable node (fss/wind_field.h) */
typedef enum { FSS_WIND_SCALAR = 0, FSS_WIND_FIELD } fss_wind_load_model;
/* The modes the structural damping matrix is built from: the cabin on its quasi-static cables (6 modes, applied
 * on the platform) or the whole system of platform, lumped-cable nodes and drive sides (every mode) */
typedef enum { FSS_DAMPING_PLATFORM = 0, FSS_DAMPING_SYSTEM } fss_damping_modes;
typedef enum { FSS_CABLE_PERTURBATION = 0, FSS_CABLE_PRETENSIONED } fss_cable_convention;
typedef enum { FSS_EQ_COMPLETE = 0, FSS_EQ_PRINTED } fss_platform_equation;
typedef enum { FSS_CABLE_STRAIGHT = 0, FSS_CABLE_CATENARY, FSS_CABLE_LUMPED } fss_cable_kind;
typedef enum { FSS_START_REST = 0, FSS_START_EQUILIBRIUM } fss_start_kind;
typedef enum { FSS_CONTROL_NONE = 0, FSS_CONTROL_KINEMATIC, FSS_CONTROL_DYNAMIC, FSS_CONTROL_USER, FSS_CONTROL_LQG,
               FSS_CONTROL_ROBUST } fss_control_kind;
/* lqg and robust: the model-based controllers (one runtime, fss/lqg.h; their weights control.lqg, control.robust) */
static inline int fss_control_model_based(int kind) { return kind == FSS_CONTROL_LQG || kind == FSS_CONTROL_ROBUST; }
typedef enum { FSS_KIN_CYCLE = 0, FSS_KIN_CONTINUOUS, FSS_KIN_REST } fss_kinematic_mode;
typedef enum { FSS_ACCEL_AVERAGE = 0, FSS_ACCEL_INSTANT } fss_accel_sampling;
typedef enum { FSS_FRAME_MEASURED = 0, FSS_FRAME_NOMINAL } fss_control_frame;
typedef enum { FSS_DELAY_NONE = 0, FSS_DELAY_EXTRAPOLATE } fss_delay_compensation;
typedef enum { FSS_REACTION_INERTIAL = 0, FSS_REACTION_MINUS_STATIC } fss_perturbation_reaction;
typedef enum { FSS_LQG_TRACK_SCHEDULED = 0, FSS_LQG_TRACK_PLAN_MID, FSS_LQG_TRACK_NOMINAL } fss_lqg_track_design;
typedef enum {
    FSS_SPLIT_TENSION_CENTRE = 0,
    FSS_SPLIT_MAX_MIN_TENSION,
    FSS_SPLIT_MIN_ROTATOR,
    FSS_SPLIT_PROPORTIONAL,
    FSS_SPLIT_CABLE_FIRST,
    FSS_SPLIT_TENSION_CENTRE_2D,
    FSS_SPLIT_TENSION_CENTRE_ALL
} fss_tilt_split;

/* A rigid body's mass properties. The frame of com_m and inertia_kgm2 is
 * stated where the body is used. inertia_kgm2 is about the body's own mass centre. */
typedef struct {
    double mass_kg;
    double com_m[3];
    double inertia_kgm2[3][3];
} fss_body_def;

/* Wind: Sect. 3, Eqs. (1)-(5). */
typedef struct {
    double v10_mps;             /* mean wind speed 10 m above ground (Sect. 3.1: 4 operational, 8 survival) */
    double ref_height_m;        /* reference height of v10, 10 m (Eq. 2) */
    double height_m;            /* height of the feed-cabin centre, 145 m (Sect. 3.1) */
    double alpha;               /* terrain exponent of the power law, 0.16 (Sect. 3.1) */
    int spectrum;               /* fss_spectrum_kind: davenport (Eq. 3) | kaimal | karman */
    int spectrum_speed;         /* fss_spectrum_speed: mean speed in the spectrum, cabin v_m(z) or v10 */
    double kappa;               /* Davenport surface drag coefficient, 0.01 (Sect. 3.2) */
    double davenport_length_m;  /* Davenport turbulence scale L_v, 1200 m (Sect. 3.2) */
    double kaimal_length_m;     /* Kaimal integral length L, assumed 340.2 m (IEC 61400-1 ed. 3) */
    double karman_length_m;     /* von Karman integral length, assumed 147 m (IEC 61400-1 ed. 2) */
    int generator;              /* fss_gust_generator: filter (Eq. 4) | spectral */
    int noise;                  /* fss_noise_convention of the filter's white noise: psd | unit-variance */
    double filter_num[3];       /* Eq. (4) numerator coefficients of s^2, s^1, s^0 */
    double filter_den[4];       /* Eq. (4) denominator coefficients of s^3, s^2, s^1, s^0 */
    int filter_scaling;         /* fss_filter_scaling: similarity (sqrt(r) TF(s/r), r = v / filter_fit_speed) | none */
    double filter_fit_speed_mps; /* mean speed Eq. (4) fits Davenport at: v_m(145 m) for v10 = 4, 6.136 m/s (Sect. 3.2) */
    int filter_initial;         /* fss_filter_start: filter state at t = 0 drawn from its stationary law | zero */
    double spectral_fmin_hz;    /* spectral method: lowest harmonic, assumed 1e-4 Hz (the paper's band) */
    double spectral_fmax_hz;    /* spectral method: highest harmonic, assumed 10 Hz (the paper's band) */
    int spectral_harmonics;     /* spectral method: number of harmonics (log-spaced), assumed 2000 */
    double air_density_kgpm3;   /* air density rho, 1.225 kg/m^3 (Sect. 3.3) */
    double area_m2;             /* effective area of the cabin shield, 150 m^2 (Sect. 3.3) */
    double direction[3];        /* direction of the wind force, global frame, default X (Sect. 7) */
    double application_point_m[3]; /* point where the force acts, in {C} (Sect. 7: platform centre) */
    double mean_ramp_s;         /* 0: mean wind switched on at t = 0; > 0: linear ramp of the mean over this time */
    int relative_velocity;      /* 1: Eq. (5) with the wind relative to the application point,
                                   F = 1/2 rho A |v - u| (v - u), u = its velocity along the wind (aerodynamic
                                   damping); 0: the paper's F = 1/2 rho A |v| v */
    /* The 3-D turbulent wind field (fss/wind_field.h; docs/wind.md, docs/assumptions.md). Used only
     * where a field is created (fss wind --field); the gust generators above are unchanged. */
    int coherence;              /* fss_coherence_model of u: iec (IEC 61400-1 ed. 3, TurbSim's IEC) | davenport
                                   (exp(-C f r / V), Davenport 1961) | full (one gust everywhere) | none */
    int coherence_vw;           /* fss_coherence_vw: v and w with u's coherence function (same) | incoherent
                                   between points (none, TurbSim's IEC models) */
    int separation;             /* fss_separation_kind: r in the coherence = 3-D distance | its part normal to
                                   the wind (TurbSim's y-z grid distance) */
    double coherence_length_m;  /* IEC coherence scale L_c = 8.1 Lambda_1 = 340.2 m (ed. 3, hub above 60 m) */
    double davenport_decay;     /* Davenport's decay constant C, assumed 7.7 */
    double kaimal_length_v_m;   /* Kaimal integral length of v, 2.7 Lambda_1 = 113.4 m (IEC ed. 3) */
    double kaimal_length_w_m;   /* Kaimal integral length of w, 0.66 Lambda_1 = 27.72 m (IEC ed. 3) */
    double sigma_v_ratio;       /* sigma_v / sigma_u; 0: IEC's (Kaimal and Davenport 0.8, von Karman 1) */
    double sigma_w_ratio;       /* sigma_w / sigma_u; 0: IEC's (Kaimal and Davenport 0.5, von Karman 1) */
    double field_dt_s;          /* the field's time step (series linearly interpolated in between), 0.05 s */
    double field_period_s;      /* shortest period of the field's series; 0: the run's duration */
    double cabin_width_m;       /* cabin width across the wind, 13 m (FAST's cabin diameter); its projected
                                   height is area_m2 / cabin_width_m */
    int cabin_points_y;         /* cabin grid points across the wind (y), 9 */
    int cabin_points_z;         /* cabin grid points in the vertical (z), 9 */
    int cabin_admittance;       /* fss_cabin_admittance: points (the grid's spatial average) | vickery (one
                                   point at the centre of pressure, filtered by Vickery's chi(f)) */
    int model;                  /* fss_wind_load_model of the simulation: scalar (Eq. 5 at application_point_m with
                                   the gust generator; the paper, physical) | field (the 3-D field above, generated
                                   once per run: drag per cabin panel at its point with the relative wind in every
                                   direction, and on every lumped-cable node; preset fast) */
} fss_wind_def;

/* Cable-driven Stewart manipulator: Sect. 4, Eqs. (6)-(11), Appendix B. */
typedef struct {
    double base_points_m[6][3];     /* c_j, global frame (App. B) */
    double platform_points_m[6][3]; /* d_j, cable frame {C} (App. B) */
    double area_m2;                 /* cable cross-section A, 8.04e-4 m^2 (Sect. 4) */
    double modulus_pa;              /* cable elastic modulus E, 1.6e11 Pa (Sect. 4) */
    double damping_nspm;            /* cable damping zeta_j, 200 N s/m (Sect. 4) */
    int convention;                 /* fss_cable_convention: perturbation (Eq. 11) | pretensioned */
    int platform_equation;          /* fss_platform_equation: complete rigid body | printed (Sect. 4, as printed) */
    int perturbation_reaction;      /* fss_perturbation_reaction, perturbation convention only: the cabin's reaction
                                       on the platform is computed without gravity (inertial) | with gravity minus
                                       its value at the static initial state (minus-static) */
    double nominal_position_m[3];   /* G t_C at the initial state, [0, 0, 150.3] m (Sect. 2) */
    double nominal_rotation_rad[3]; /* G R_C at the initial state as a rotation vector, 0 (Sect. 2) */
    int model;                      /* fss_cable_kind: straight massless spring (Eq. 11, the paper) | catenary
                                       (Irvine's elastic catenary, quasi-static) | lumped (point masses) */
    double density_kgpm3;           /* cable material density, assumed steel 7850 kg/m^3: mass per unstretched
                                       metre = density x area (catenary, lumped) */
    int lumped_elements;            /* lumped: elements per cable (point masses between them: elements - 1),
                                       assumed 8: static tensions within 0.3 % of the catenary's */
    double drag_coefficient;        /* lumped: cross-flow drag coefficient of the cable, assumed 1.2 (circular
                                       cylinder, subcritical Reynolds number); 0 = no wind on the cables */
    double diameter_m;              /* lumped: aerodynamic diameter; 0 (default): derived from area_m2, sqrt(4 A / pi),
                                       the solid section (fss_cable_diameter) */
    double structural_damping_ratio; /* modal damping ratio added to every cable-platform mode by a modal damping
                                        matrix (wrench -C_s [v; w] on the platform); 0: none (the paper) */
    int structural_damping_modes;   /* fss_damping_modes: platform (C_s from the 6 modes of the cabin on quasi-static
                                       cables, on the platform) | system (lumped cables: C_s from every mode of
                                       platform + nodes + drive sides, on all of them) */
    double drive_length_m[6];       /* drive side of cable j: the cable's length from the tower top c_j over the
                                       pulley (frictionless: it transfers the tension) down to its capstan, m; elastic
                                       in series with the span (axial stiffness EA / (L_span + L_drive)) and, lumped,
                                       with its mass; 0: the cable ends rigidly at c_j (the paper) */
} fss_cable_def;

/* Feed cabin: cable platform, A-B rotator, SAS base (Sect. 5.1, App. B). */
typedef struct {
    fss_body_def platform;        /* cable platform m_C; com and inertia in {C} (inertia assumed) */
    double rotator_offset_m[3];   /* C t_M: rotator-axes intersection in {C}, [0,0,-5.6] (App. B) */
    fss_body_def framework;       /* m_F, e_f in {L_S}, I_fo about its com in {L_S} (App. B) */
    double framework_offset_m[3]; /* t_f: origin of {L_S} in {L_f}, [0,0,-1.58457] (App. B) */
    fss_body_def sas_base;        /* m_B, e_B in {B}, I_Bo about its com in {B} (App. B) */
    double sas_base_offset_m[3];  /* t_B: origin of {B} in {L_B}; assumed [0,0,-1.4] (see assumptions) */
    double theta_a_rad;           /* A-axis angle (default 0, Sect. 2) */
    double theta_b_rad;           /* B-axis angle (default 0, Sect. 2) */
} fss_cabin_def;

/* How the SAS executes a command that would drive its saturated leg past its speed limit (docs/sim.md,
 * "Faults"): the nearest feasible end-effector acceleration (the minimum-norm change), or every other leg its own
 * commanded acceleration (legs servoed each on its own, unaware of the limit). */
typedef enum { FSS_LEG_SATURATION_NEAREST = 0, FSS_LEG_SATURATION_LEGS } fss_leg_saturation_response;

/* Rigid Stewart manipulator (SAS): App. A and B. */
typedef struct {
    double base_points_m[6][3];       /* b_i in {B} (App. B) */
    double platform_points_m[6][3];   /* p_i in {P} (App. B) */
    double nominal_position_m[3];     /* B t_P at the initial state: [0,0,-3.3] (Sect. 2: 3.3 m, SAS hangs down) */
    double nominal_angles_rad[3];     /* psi, theta, phi (Z-Y-X: R = Rz(phi) Ry(theta) Rx(psi)), 0 */
    fss_body_def leg_base_side;       /* leg part hanging from B_i: com in the leg frame from B_i */
    fss_body_def leg_platform_side;   /* leg part hanging from P_i: com in the leg frame from P_i */
    fss_body_def end_effector;        /* m_P, e_o in {P}, I_Po about its com in {P} (App. B) */
    double workspace_radius_m;        /* SAS workspace sphere radius, 0.25 m (Sect. 8.2) */
    double leg_stroke_m;              /* allowed leg length change from nominal, +/-, assumed 0.35 m */
    double leg_force_max_n;           /* actuator force limit, assumed 5e4 N */
    double servo_bandwidth_hz;        /* SAS servo: first-order lag (corner frequency) between the commanded and the
                                         executed relative acceleration; 0: ideal (the paper) */
    /* Imperfections of the truth only: no controller design reads them (docs/sim.md, "Controllers"); off in both
     * presets. */
    double actuator_gain[6];          /* gain of each command channel (a_x, a_y, a_z, eps_x, eps_y, eps_z in {B})
                                         between the command and the servo, 1 */
    double transport_delay_s;         /* an extra transport delay after control.delay_s, any length (between steps:
                                         the delayed held command's mean over the step, a linear interpolation), 0 */
    int leg_saturated;                /* a saturated leg (1..6; 0: none): its length rate cannot exceed
                                         leg_saturation_speed_mps in magnitude (docs/sim.md, "Faults") */
    double leg_saturation_speed_mps;  /* that leg's speed limit; 0: the leg is stuck at its length */
    int leg_saturation_response;      /* fss_leg_saturation_response: nearest | legs */
} fss_sas_def;

/* Sensors for the controllers (Sect. 8). */
typedef struct {
    double pose_rate_hz;        /* cable-platform pose measurement rate, 10 Hz (Sect. 8.1) */
    double pose_latency_s;      /* its latency, 0 (the paper) */
    double pose_noise_m;        /* its position noise std, 0 */
    double pose_noise_rad;      /* its orientation noise std, 0 */
    double accel_rate_hz;       /* platform accelerometer rate, 100 Hz (Sect. 8.2), sample and hold */
    int accel_sampling;         /* fss_accel_sampling: average (mean over the last sample period, i.e. the
                                   velocity increment / T) | instant (the acceleration at the sample time) */
    double accel_noise_mps2;    /* linear acceleration noise std, 0 */
    double accel_noise_radps2;  /* angular acceleration noise std, 0 */
    int accel_specific_force;   /* 1: the accelerometer measures the specific force a - g in the platform frame {C}
                                   (gravity seen through the tilt); 0: a in the global frame, gravity excluded */
    double accel_bias_mps2[3];  /* accelerometer bias at t = 0 (in its frame), 0 */
    double accel_bias_walk_mps2_per_rts; /* bias random walk: std of the bias change over 1 s, 0 */
    double accel_bandwidth_hz;  /* first-order anti-alias filter on the accelerometer and gyro samples; 0: none */
    double gyro_noise_radps;    /* rate gyro (platform angular velocity in {C}, at accel_rate_hz): noise std, 0 */
    double gyro_bias_radps[3];  /* rate gyro bias at t = 0, 0 */
    double gyro_bias_walk_radps_per_rts; /* its random walk: std of the change over 1 s, 0 */
    /* Imperfections of the truth only: no controller design reads them (docs/sim.md, "Sensors"); each is off
     * (identity) in both presets. */
    double accel_scale_factor[3];      /* accelerometer scale factor per axis of its triad, 1 */
    double accel_misalignment_rad[3];  /* rotation vector theta of the accelerometer's triad relative to the axes
                                          it reports in: reading = diag(scale) exp([theta]x)^T x_true, 0 */
    double gyro_scale_factor[3];       /* the same for the rate gyro, 1 */
    double gyro_misalignment_rad[3];   /* 0 */
    double accel_bias_unmodelled_mps2[3]; /* an initial accelerometer bias added to accel_bias_mps2 that no design
                                             expects (its filter's prior reads accel_bias_mps2 only), 0 */
    double gyro_bias_unmodelled_radps[3]; /* the same for the gyro, 0 */
    double pose_gm_sigma_m[3];         /* correlated pose error: first-order Gauss-Markov per axis of the position,
                                          stationary std, on top of pose_noise_m, 0 */
    double pose_gm_tau_s[3];           /* its correlation time, 10 s (used only where the std is > 0) */
    double pose_gm_sigma_rad[3];       /* the same for the orientation (rotation-vector components), 0 */
    double pose_gm_tau_rot_s[3];       /* its correlation time, 10 s */
    double pose_dropout_probability;   /* pose dropouts, a two-state Markov chain per pose sample: the probability
                                          that a sample after a delivered one is lost, 0 */
    double pose_dropout_burst_samples; /* the mean length of a burst of lost samples (geometric: a sample after a
                                          lost one is lost too with probability 1 - 1 / burst), 1 */
    double pose_latency_jitter_s;      /* latency jitter: each pose sample is delivered an extra U(0, jitter) late
                                          (rounded to whole steps); it carries its true measurement time, 0 */
    double pose_outage_start_s;        /* a pose outage (docs/sim.md, "Faults"): no pose is delivered while t is in
                                          [start, start + duration), 0 */
    double pose_outage_duration_s;     /* its duration; 0: none */
} fss_sensor_def;

/* The most cable modes a model-based controller's design model keeps (fss_lqg_def.design_cable_modes). */
enum { FSS_LQG_MAX_CABLE_MODES = 36 };

/* The lqg controller's design weights (Bryson's rule: each a scale whose square's inverse is the
 * weight) and its estimator's wind model (docs/lqg.md). */
typedef struct {
    double terminal_m;               /* terminal error scale, 1 mm */
    double pointing_rad;             /* pointing error scale, 1 arcmin */
    double sas_m;                    /* SAS displacement scale (workspace-aware weight), 0.25 m */
    double sas_rad;                  /* SAS rotation scale, 0.05 rad */
    double command_mps2;             /* commanded SAS acceleration scale, 1 m/s^2 */
    double command_radps2;           /* commanded SAS angular acceleration scale, 0.2 rad/s^2 */
    double platform_velocity_mps;    /* the platform's (cabin's) velocity scale: the LQR damps the cabin's own lightly
                                        damped modes with the SAS's reaction, not only compensates them; 0: none */
    double platform_angular_velocity_radps; /* the same for the platform's angular velocity (its rocking modes); 0: none */
    double wind_force_walk_n_per_rts; /* estimator: wind force random walk, std of its change over 1 s, 300 N */
    double wind_force_tau_s;         /* wind force correlation time (first-order Gauss-Markov), 100 s */
    double wind_force_walk_vertical; /* the vertical wind force's walk as a fraction of the horizontal's: 1 (lqg) */
    double model_accel_noise_mps2_per_rthz[3];   /* the estimator's model error on the platform's acceleration
                                                    (white, density, global x y z): how far it trusts its own
                                                    dynamics, 1e-4 each */
    double model_angular_accel_noise_radps2_per_rthz[3]; /* the same on its angular acceleration, 1e-5 each */
    double integral_time_s;          /* integral action on the measured terminal position (the pose and the SAS's
                                        encoders): the LQR weighs its integral with the scale terminal_m x this; 0: none */
    double alignment_max_s;          /* initial alignment (docs/lqg.md): the run starts with the time-varying Kalman
                                        filter from a wide prior on the accelerometer's and gyro's biases, until its
                                        bias covariances come within 4x of the steady state's or for this long; then
                                        the steady-state gains. 0: none (the steady-state filter from t = 0) */
    double alignment_accel_bias_prior_mps2;  /* the alignment's prior std of each accelerometer bias, 0.02 (2 mg) */
    double alignment_gyro_bias_prior_radps;  /* the same for each gyro bias, 1e-3 (0.06 deg/s) */
    double design_delay_s;           /* the computation delay the design assumes (a pessimistic design model for delay
                                        robustness); 0, or below control.delay_s: control.delay_s */
    int track_design;                /* fss_lqg_track_design: tracking (fss_model_controller_track) designs about
                                        the planned pose every track_interval_s (scheduled), once about the plan's
                                        middle pose (plan-mid), or keeps the nominal design (nominal) */
    double track_interval_s;         /* scheduled: plan time per design, assumed 600 s */
    /* command limits (saturation with anti-windup, docs/lqg.md): the commanded acceleration's norm,
     * 10 m/s^2 and 0.5 rad/s^2, and the sphere (this fraction of sas.workspace_radius_m, 0.9) the
     * commanded SAS may not leave (it brakes at the acceleration limit before its boundary) */
    double accel_max_mps2;
    double angular_accel_max_radps2;
    double workspace_fraction;
    double latency_margin_s;         /* the estimator keeps its history for sensors.pose_latency_s plus this margin: a
                                        pose up to this much later than the design latency is still fused at its
                                        measurement time (older ones are counted as dropped), assumed 0.1 s */
    /* the leg monitor (docs/lqg.md, "A stuck leg"): each SAS leg's length acceleration from the encoders against
     * what the executed command should give it (A.16); a leg that executes less than half of it while that is
     * above leg_fault_accel_mps2, for leg_fault_persistence_s more than it executes it, is declared limited, and
     * the controller then commands only what the other five legs can execute with it held */
    int leg_fault_detection;         /* 1: on (robust), 0: off (lqg) */
    double leg_fault_accel_mps2;     /* the smallest expected leg acceleration that counts as evidence */
    double leg_fault_persistence_s;  /* the net time it must fall short */
    /* a design model with lumped cables (docs/lqg.md, "Design model"): the chains' fixed-interface modes kept in the
     * estimator and the LQR, the rest condensed (fss_linear_condense_chains_modes); 0: all condensed (Guyan) */
    int design_cable_modes;          /* how many, 0 .. FSS_LQG_MAX_CABLE_MODES; ignored for straight cables */
    double cable_mode_accel_noise_mps2_per_rthz; /* the estimator's process noise on each kept mode's acceleration
                                                    (the wind on the cables, which the design model leaves out) */
} fss_lqg_def;

/* Vibration controller (Sect. 8). */
typedef struct {
    int kind;            /* fss_control_kind: none | kinematic | dynamic */
    double gain;         /* lambda: translational acceleration gain (Sect. 8.2), 2.6 */
    double gain_rot;     /* rotational acceleration gain, 2.6 (the paper uses one lambda) */
    int kinematic_mode;  /* fss_kinematic_mode: cycle (one constant acceleration over the next cycle) |
                            continuous (ideal: exact, continuous measurement) | rest (two constant accelerations,
                            arriving at rest at the end of the cycle) */
    int frame;           /* fss_control_frame of the dynamic law's rotation (G R_C C R_B)^T: measured (the
                            platform's measured orientation, as printed) | nominal (the platform's nominal
                            orientation; both with the A-B rotator's actual angles) */
    int delay_compensation; /* fss_delay_compensation of the dynamic law: none (the sample as it is, Sect. 8.2) |
                               extrapolate (linear extrapolation of the last two accelerometer samples to the middle
                               of the coming hold: a_k + (a_k - a_k-1) d / T, d = T for average sampling, T/2 for
                               instant; cancels the sample-and-hold lag that destabilises the loop, docs/stability.md) */
    double delay_s;      /* digital computation delay: a command acts this long after the measurements it was
                            computed from (rounded to steps); 0 (the paper) */
    fss_lqg_def lqg;     /* control.kind = lqg: weights and estimator model */
    fss_lqg_def robust;  /* control.kind = robust: the same controller with its own weights (docs/lqg.md, "The robust
                            controller"): integral action, a 40 ms design delay, an estimator that trusts the
                            accelerometer over the model horizontally */
} fss_control_def;

/* Simulation settings. */
typedef struct {
    double dt_s;               /* RK4 step h, 0.01 s (Sect. 6) */
    double duration_s;         /* run length, assumed 600 s (10-min mean-wind averaging period) */
    uint64_t seed;             /* seed of the gust generator's RNG */
    int start;                 /* fss_start_kind: rest | equilibrium */
    double stats_from_s;       /* statistics window start, 0 */
    double divergence_bound_m; /* terminal error that stops a run as diverged, 1 m */
    double platform_offset_bound_m; /* platform offset that stops a run as diverged, assumed 1 m */
    int stop_at_limits;        /* 1: leaving the SAS workspace or a leg's stroke stops the run as diverged (the
                                  SAS cannot go there); 0: counted only */
} fss_sim_def;

/* The cable robot's winches (tracking; docs/tracking.md): each cable's unstretched length
 * is driven toward its commanded length by a servo with these limits (used by fss_sim_set_track). */
typedef struct {
    double speed_max_mps;   /* cable paying-out speed limit, assumed 0.4 m/s (repositioning; sidereal tracking
                               needs <= 0.012 m/s: 160 m x 15 deg/h) */
    double accel_max_mps2;  /* cable acceleration limit, assumed 0.1 m/s^2 */
    double time_constant_s; /* position loop of the winch servo: v = v_cmd + (L_cmd - L) / tau, assumed 0.1 s */
} fss_winch_def;
/* The telescope site and the path plan's operating limits (docs/tracking.md; the
 * paper has none of them: sources in docs/assumptions.md). Same defaults in both presets. */
typedef struct {
    double reflector_radius_m;   /* spherical reflector's radius of curvature, 300 m (FAST) */
    double centre_m[3];          /* its centre of curvature, global: [0, 0, 300] m (origin at the lowest point) */
    double focal_radius_m;       /* focal sphere's radius about the centre, 160 m (the paper's target [0,0,140]) */
    double latitude_rad;         /* site latitude, 25.65 deg N (FAST) */
    double x_azimuth_rad;        /* azimuth of global +X from north towards east, 0 (+X north, +Y west, +Z up) */
    double zenith_limit_rad;     /* largest observable zenith angle, 40 deg (FAST) */
    double cable_tilt_max_rad;   /* cable platform's tilt range 0..14 deg (Tang et al. 2014) */
    double rotator_tilt_max_rad; /* A-B rotator's tilt range 0..26.4 deg (Tang et al. 2014) */
    int tilt_split;              /* fss_tilt_split of the feed's tilt between the cable platform and the rotator:
                                    tension-centre | max-min-tension | min-rotator | proportional | cable-first |
                                    tension-centre-2d | tension-centre-all (fss/plan.h) */
    double tension_min_N;        /* smallest planned cable tension, assumed 5e4 N (docs/assumptions.md) */
    double tension_max_N;        /* largest planned cable tension, assumed 5.4e5 N (1.34 MN break / 2.5) */
    double platform_yaw_max_rad; /* tension-centre-all: the cable platform's yaw range +-, assumed 30 deg (the
                                    6-3 cable geometry's own limit, docs/assumptions.md) */
    double sas_tilt_max_rad;     /* tension-centre-all: the SAS's tilt the plan may use, assumed 0 (its stroke is
                                    the vibration compensation's; fss simulate --path holds the SAS at nominal) */
} fss_site_def;

typedef struct {
    int preset;                 /* fss_preset this definition started from */
    double gravity_mps2[3];     /* g, [0, 0, -9.80664] (App. B) */
    fss_wind_def wind;
    fss_cable_def cable;
    fss_cabin_def cabin;
    fss_sas_def sas;
    fss_sensor_def sensors;
    fss_control_def control;
    fss_sim_def sim;
    fss_winch_def winch;
    fss_site_def site;
} fss_model_def;

/* The FAST prototype of Appendix B with the preset's choices. */
fss_model_def fss_default_model_def(fss_preset preset);
/* Robust's weights for a design model that is right (examples/robust-right-model.json, which sets the same values:
 * tests/test_robust.c compares them): set in w, the other fields left as they are (robust's defaults). Physical
 * designed on itself, fast designed on fast with 12 of its cable modes (docs/lqg.md, "With fast's cable modes"). */
void fss_robust_right_model_weights(fss_lqg_def *w);

/* Name <-> enum helpers for presets and other named choices; NULL / -1 when unknown. */
const char *fss_preset_name(int preset);
int fss_preset_from_name(const char *name);

#ifdef __cplusplus
}
#endif
#endif
