/* The model-field table (see model_fields.h). */
#include "model/model_fields.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fss/model.h"
#include "fss/modelfile.h"
#include "text/number_text.h"

#define OFF(member) offsetof(fss_model_def, member)
/* Every numeric field has a closed physical range (lower and upper bound): a value outside it is
 * rejected with the field, the value and the range, so no parameter can silently overflow a
 * computation or size an allocation. The bounds are generous physical limits, not tuning. */
#define NUM(p, m, rg, a, b, u, s) {p, FT_NUM, OFF(m), 1, rg, a, b, NULL, u, s}
#define VEC(p, m, rg, a, b, u, s) {p, FT_VEC3, OFF(m), 3, rg, a, b, NULL, u, s}
#define MAT(p, m, a, b, u, s) {p, FT_MAT3, OFF(m), 9, BOUNDED, a, b, NULL, u, s}
#define PTS(p, m, a, b, u, s) {p, FT_PTS6, OFF(m), 18, BOUNDED, a, b, NULL, u, s}
#define ARR(p, m, n, a, b, u, s) {p, FT_ARR, OFF(m), n, BOUNDED, a, b, NULL, u, s}
#define ENUM(p, m, names, s) {p, FT_ENUM, OFF(m), 1, RG_ANY, 0, 0, names, "1", s}
#define INT(p, m, a, b, u, s) {p, FT_INT, OFF(m), 1, RG_LO | RG_HI, a, b, NULL, u, s}
#define BOOL(p, m, s) {p, FT_BOOL, OFF(m), 1, RG_LO | RG_HI, 0, 1, NULL, "1", s}
#define POS_TO (RG_LO_OPEN | RG_HI) /* (lo, hi] */
#define BOUNDED (RG_LO | RG_HI)     /* [lo, hi] */
/* a rigid body: up to 1e7 kg (the whole cabin is 3.6e4 kg), its mass centre within 100 m of its
 * frame, inertia entries up to 1e10 kg m^2 (positive definiteness is checked in fss_model_init) */
#define BODY(p, m, src_mass, src_com, src_inertia)                                          \
    NUM(p ".mass_kg", m.mass_kg, POS_TO, 0, 1e7, "kg", src_mass),                          \
    VEC(p ".com_m", m.com_m, BOUNDED, -100, 100, "m", src_com),                             \
    MAT(p ".inertia_kgm2", m.inertia_kgm2, -1e10, 1e10, "kg m^2", src_inertia)

/* the weights and estimator settings of one LQG-type controller (control.lqg, control.robust):
 * the same fields, with the sources that differ between the two given by the caller */
#define LQG_WEIGHTS(p, m, s_command, s_command_rad, s_velocity, s_accel_noise, s_angular_noise, s_integral, s_alignment, \
                    s_delay, s_leg_fault)                                                                            \
    NUM(p ".terminal_m", m.terminal_m, POS_TO, 0, 100, "m", "assumed: LQR terminal error scale (docs/lqg.md)"),          \
    NUM(p ".pointing_rad", m.pointing_rad, POS_TO, 0, M_PI, "rad", "assumed: LQR pointing error scale, 1 arcmin"),       \
    NUM(p ".sas_m", m.sas_m, POS_TO, 0, 100, "m", "assumed: LQR SAS displacement scale (the workspace radius)"),         \
    NUM(p ".sas_rad", m.sas_rad, POS_TO, 0, M_PI, "rad", "assumed: LQR SAS rotation scale"),                             \
    NUM(p ".command_mps2", m.command_mps2, POS_TO, 0, 1e4, "m/s^2", s_command),                                          \
    NUM(p ".command_radps2", m.command_radps2, POS_TO, 0, 1e4, "rad/s^2", s_command_rad),                                \
    NUM(p ".platform_velocity_mps", m.platform_velocity_mps, BOUNDED, 0, 100, "m/s", s_velocity),                       \
    NUM(p ".platform_angular_velocity_radps", m.platform_angular_velocity_radps, BOUNDED, 0, 100, "rad/s",               \
        "assumed: LQR platform angular velocity scale, damping of the cabin's rocking modes (0: none; docs/lqg.md)"),      \
    NUM(p ".wind_force_walk_n_per_rts", m.wind_force_walk_n_per_rts, POS_TO, 0, 1e9, "N/sqrt(s)",                        \
        "assumed: Kalman filter wind-force random walk"),                                                                \
    NUM(p ".wind_force_tau_s", m.wind_force_tau_s, POS_TO, 0, 1e6, "s", "assumed: wind-force correlation time"),         \
    NUM(p ".wind_force_walk_vertical", m.wind_force_walk_vertical, BOUNDED, 0, 1e3, "1",                                 \
        "assumed: the vertical wind force's walk / the horizontal's (1: the same on every axis)"),                       \
    VEC(p ".model_accel_noise_mps2_per_rthz", m.model_accel_noise_mps2_per_rthz, BOUNDED, 0, 1e3,                        \
        "m/s^2/sqrt(Hz)", s_accel_noise),                                                                                \
    VEC(p ".model_angular_accel_noise_radps2_per_rthz", m.model_angular_accel_noise_radps2_per_rthz,                     \
        BOUNDED, 0, 1e3, "rad/s^2/sqrt(Hz)", s_angular_noise),                                                           \
    NUM(p ".integral_time_s", m.integral_time_s, BOUNDED, 0, 1e6, "s", s_integral),                                      \
    NUM(p ".alignment_max_s", m.alignment_max_s, BOUNDED, 0, 1e5, "s", s_alignment),                                     \
    NUM(p ".alignment_accel_bias_prior_mps2", m.alignment_accel_bias_prior_mps2, POS_TO, 0, 10, "m/s^2",                 \
        "assumed: 0.02 (2 mg), the alignment's prior on each accelerometer bias"),                                       \
    NUM(p ".alignment_gyro_bias_prior_radps", m.alignment_gyro_bias_prior_radps, POS_TO, 0, 1, "rad/s",                  \
        "assumed: 1e-3, the alignment's prior on each gyro bias"),                                                       \
    NUM(p ".design_delay_s", m.design_delay_s, BOUNDED, 0, 0.1, "s", s_delay),                                           \
    ENUM(p ".track_design", m.track_design, track_design_names,                                                          \
         "assumed: scheduled (tracking: a design about the planned pose every track_interval_s; docs/tracking.md)"),     \
    NUM(p ".track_interval_s", m.track_interval_s, BOUNDED, 10, 1e5, "s",                                                \
        "assumed: 600 s of plan per design (the error grows 3-8x over 30 min from a design pose at 33-35 deg)"),         \
    NUM(p ".accel_max_mps2", m.accel_max_mps2, POS_TO, 0, 1e4, "m/s^2",                                                  \
        "assumed: command saturation (norm); 10 m/s^2 on the end effector is ~37 kN, one leg's ~40 kN margin"),          \
    NUM(p ".angular_accel_max_radps2", m.angular_accel_max_radps2, POS_TO, 0, 1e4, "rad/s^2",                            \
        "assumed: angular command saturation (norm)"),                                                                   \
    NUM(p ".workspace_fraction", m.workspace_fraction, POS_TO, 0, 100, "1",                                              \
        "assumed: the commanded SAS brakes to stay within this fraction of sas.workspace_radius_m (0.9)"),               \
    NUM(p ".latency_margin_s", m.latency_margin_s, BOUNDED, 0, 10, "s",                                                  \
        "assumed: 0.1 s, the estimator's history beyond sensors.pose_latency_s (a later pose is fused; older: dropped)"), \
    BOOL(p ".leg_fault_detection", m.leg_fault_detection, s_leg_fault),                                                   \
    INT(p ".design_cable_modes", m.design_cable_modes, 0, FSS_LQG_MAX_CABLE_MODES, "1",                                   \
        "assumed: 0, the lumped chains of a design model condensed; N: N of their modes kept (docs/lqg.md)"),              \
    NUM(p ".cable_mode_accel_noise_mps2_per_rthz", m.cable_mode_accel_noise_mps2_per_rthz, BOUNDED, 0, 1e3,               \
        "m/s^2/sqrt(Hz)", "assumed: the estimator's noise on each kept cable mode (the wind on the cables)"),              \
    NUM(p ".leg_fault_accel_mps2", m.leg_fault_accel_mps2, POS_TO, 0, 1e3, "m/s^2",                                      \
        "assumed: 2e-3, the smallest expected leg acceleration that is evidence (docs/lqg.md, \"A stuck leg\")"),          \
    NUM(p ".leg_fault_persistence_s", m.leg_fault_persistence_s, POS_TO, 0, 1e4, "s",                                    \
        "assumed: 0.5 s, the net time a leg must fall short before it is declared limited (docs/lqg.md, \"A stuck leg\")")

static const char *const preset_names[] = {"paper", "physical", "fast", NULL};
static const char *const spectrum_names[] = {"davenport", "kaimal", "karman", NULL};
static const char *const speed_names[] = {"cabin", "v10", NULL};
static const char *const generator_names[] = {"filter", "spectral", NULL};
static const char *const noise_names[] = {"psd", "unit-variance", NULL};
static const char *const filter_scaling_names[] = {"similarity", "none", NULL};
static const char *const filter_start_names[] = {"stationary", "zero", NULL};
static const char *const coherence_names[] = {"iec", "davenport", "full", "none", NULL};
static const char *const coherence_vw_names[] = {"same", "none", NULL};
static const char *const separation_names[] = {"3d", "transverse", NULL};
static const char *const admittance_names[] = {"points", "vickery", NULL};
static const char *const wind_model_names[] = {"scalar", "field", NULL};
static const char *const damping_modes_names[] = {"platform", "system", NULL};
static const char *const convention_names[] = {"perturbation", "pretensioned", NULL};
static const char *const equation_names[] = {"complete", "printed", NULL};
static const char *const start_names[] = {"rest", "equilibrium", NULL};
static const char *const control_names[] = {"none", "kinematic", "dynamic", "user", "lqg", "robust", NULL};
static const char *const kinmode_names[] = {"cycle", "continuous", "rest", NULL};
static const char *const accel_sampling_names[] = {"average", "instant", NULL};
static const char *const frame_names[] = {"measured", "nominal", NULL};
static const char *const delay_names[] = {"none", "extrapolate", NULL};
static const char *const track_design_names[] = {"scheduled", "plan-mid", "nominal", NULL};
static const char *const reaction_names[] = {"inertial", "minus-static", NULL};
static const char *const cable_model_names[] = {"straight", "catenary", "lumped", NULL};
static const char *const leg_saturation_names[] = {"nearest", "legs", NULL};
static const char *const tilt_split_names[] = {"tension-centre", "max-min-tension", "min-rotator", "proportional", "cable-first", "tension-centre-2d", "tension-centre-all", NULL};

const model_field model_fields[] = {
    ENUM("preset", preset, preset_names, "the preset this model started from"),
    VEC("gravity_mps2", gravity_mps2, BOUNDED, -100, 100, "m/s^2", "App. B"),

    NUM("wind.v10_mps", wind.v10_mps, BOUNDED, 0, 100, "m/s", "Sect. 3.1 (4 operational, 8 survival)"),
    NUM("wind.ref_height_m", wind.ref_height_m, POS_TO, 0, 1e4, "m", "Eq. (2)"),
    NUM("wind.height_m", wind.height_m, POS_TO, 0, 1e4, "m", "Sect. 3.1"),
    NUM("wind.alpha", wind.alpha, BOUNDED, 0, 1, "1", "Sect. 3.1"),
    ENUM("wind.spectrum", wind.spectrum, spectrum_names, "Eq. (3); kaimal, karman: alternatives (assumed parameters)"),
    ENUM("wind.spectrum_speed", wind.spectrum_speed, speed_names, "Eq. (3): v_m at cabin height (the speed Eq. (4) fits)"),
    NUM("wind.kappa", wind.kappa, POS_TO, 0, 0.1, "1", "Sect. 3.2 (0.005 <= kappa <= 0.015)"),
    NUM("wind.davenport_length_m", wind.davenport_length_m, POS_TO, 0, 1e5, "m", "Sect. 3.2"),
    NUM("wind.kaimal_length_m", wind.kaimal_length_m, POS_TO, 0, 1e5, "m", "assumed: IEC 61400-1 ed. 3 (8.1 x 42 m)"),
    NUM("wind.karman_length_m", wind.karman_length_m, POS_TO, 0, 1e5, "m", "assumed: IEC 61400-1 ed. 2 (3.5 x 42 m)"),
    ENUM("wind.generator", wind.generator, generator_names, "Sect. 3.2 (filter); spectral representation added"),
    ENUM("wind.noise", wind.noise, noise_names, "Sect. 3.2: white noise convention of the filter input"),
    ARR("wind.filter_num", wind.filter_num, 3, -1e6, 1e6, "1", "Eq. (4) numerator, coefficients of s^2, s, 1"),
    ARR("wind.filter_den", wind.filter_den, 4, -1e6, 1e6, "1", "Eq. (4) denominator, coefficients of s^3, s^2, s, 1"),
    ENUM("wind.filter_scaling", wind.filter_scaling, filter_scaling_names,
         "assumed: similarity = sqrt(r) TF(s/r), r = v/filter_fit_speed (exact Davenport scaling); none = Eq. (4) at every speed"),
    NUM("wind.filter_fit_speed_mps", wind.filter_fit_speed_mps, POS_TO, 0, 100, "m/s", "Sect. 3.2: Eq. (4) fits Davenport at v_m(145 m) = 6.136 m/s"),
    ENUM("wind.filter_initial", wind.filter_initial, filter_start_names, "assumed: stationary = state drawn from its stationary law; zero"),
    NUM("wind.spectral_fmin_hz", wind.spectral_fmin_hz, POS_TO, 0, 1e3, "Hz", "assumed: the paper's band 1e-4..10 Hz"),
    NUM("wind.spectral_fmax_hz", wind.spectral_fmax_hz, POS_TO, 0, 1e3, "Hz", "assumed: the paper's band 1e-4..10 Hz"),
    INT("wind.spectral_harmonics", wind.spectral_harmonics, 16, 1000000, "1", "assumed: minimum number of FFT harmonics in the band"),
    NUM("wind.air_density_kgpm3", wind.air_density_kgpm3, POS_TO, 0, 10, "kg/m^3", "Sect. 3.3"),
    NUM("wind.area_m2", wind.area_m2, BOUNDED, 0, 1e5, "m^2", "Sect. 3.3"),
    VEC("wind.direction", wind.direction, BOUNDED, -1e6, 1e6, "1", "Sect. 7: global X (normalised on use)"),
    VEC("wind.application_point_m", wind.application_point_m, BOUNDED, -1e3, 1e3, "m", "Sect. 7: cable-platform centre, in {C}"),
    NUM("wind.mean_ramp_s", wind.mean_ramp_s, BOUNDED, 0, 1e6, "s", "assumed: 0 = switched on at t = 0"),
    BOOL("wind.relative_velocity", wind.relative_velocity,
         "Eq. (5) with the relative wind v - u (aerodynamic damping): false paper, true physical (docs/assumptions.md)"),
    ENUM("wind.coherence", wind.coherence, coherence_names,
         "3-D field: IEC 61400-1 ed. 3 exponential model (TurbSim IEC), Davenport 1961, full or none"),
    ENUM("wind.coherence_vw", wind.coherence_vw, coherence_vw_names,
         "assumed: same = v, w with u's coherence; none = incoherent (TurbSim's IEC models)"),
    ENUM("wind.separation", wind.separation, separation_names,
         "assumed: 3d distance; transverse = normal to the wind (TurbSim's grid)"),
    NUM("wind.coherence_length_m", wind.coherence_length_m, POS_TO, 0, 1e5, "m", "IEC 61400-1 ed. 3: L_c = 8.1 x 42 m"),
    NUM("wind.davenport_decay", wind.davenport_decay, POS_TO, 0, 1e3, "1", "assumed: 7.7, commonly quoted for Davenport 1961 (vertical)"),
    NUM("wind.kaimal_length_v_m", wind.kaimal_length_v_m, POS_TO, 0, 1e5, "m", "IEC 61400-1 ed. 3: 2.7 x 42 m"),
    NUM("wind.kaimal_length_w_m", wind.kaimal_length_w_m, POS_TO, 0, 1e5, "m", "IEC 61400-1 ed. 3: 0.66 x 42 m"),
    NUM("wind.sigma_v_ratio", wind.sigma_v_ratio, BOUNDED, 0, 10, "1", "IEC 61400-1: 0 = 0.8 (Kaimal, Davenport) or 1 (von Karman)"),
    NUM("wind.sigma_w_ratio", wind.sigma_w_ratio, BOUNDED, 0, 10, "1", "IEC 61400-1: 0 = 0.5 (Kaimal, Davenport) or 1 (von Karman)"),
    NUM("wind.field_dt_s", wind.field_dt_s, POS_TO, 0, 10, "s", "assumed: 0.05 s, linear interpolation (docs/wind.md)"),
    NUM("wind.field_period_s", wind.field_period_s, BOUNDED, 0, 1e6, "s", "assumed: 0 = the run's duration (TurbSim)"),
    NUM("wind.cabin_width_m", wind.cabin_width_m, POS_TO, 0, 1e3, "m", "FAST: cabin ~13 m in diameter (Tang et al. 2014)"),
    INT("wind.cabin_points_y", wind.cabin_points_y, 1, 64, "1", "assumed: 9 (admittance grid convergence, docs/wind.md)"),
    INT("wind.cabin_points_z", wind.cabin_points_z, 1, 64, "1", "assumed: 9 (admittance grid convergence, docs/wind.md)"),
    ENUM("wind.cabin_admittance", wind.cabin_admittance, admittance_names,
         "points = the grid's spatial average; vickery = Vickery 1965 chi^2 on one point"),
    ENUM("wind.model", wind.model, wind_model_names,
         "the simulation's wind loads: scalar = Eq. (5) at one point (paper, physical); field = the 3-D field's drag on "
         "every cabin panel and lumped-cable node, relative wind in every direction (fast; docs/wind.md)"),

    PTS("cable.base_points_m", cable.base_points_m, -1e4, 1e4, "m", "App. B: c_j, global frame"),
    PTS("cable.platform_points_m", cable.platform_points_m, -100, 100, "m", "App. B: d_j, in {C}"),
    NUM("cable.area_m2", cable.area_m2, POS_TO, 0, 1, "m^2", "Sect. 4"),
    NUM("cable.modulus_pa", cable.modulus_pa, POS_TO, 0, 1e13, "Pa", "Sect. 4"),
    NUM("cable.damping_nspm", cable.damping_nspm, BOUNDED, 0, 1e9, "N s/m", "Sect. 4"),
    ENUM("cable.convention", cable.convention, convention_names, "Eq. (11) as written | pretensioned (assumed)"),
    ENUM("cable.platform_equation", cable.platform_equation, equation_names, "Sect. 4: complete rigid body | as printed"),
    ENUM("cable.perturbation_reaction", cable.perturbation_reaction, reaction_names,
         "assumed: inertial (gravity wholly implicit in the perturbation model, docs/sim.md)"),
    VEC("cable.nominal_position_m", cable.nominal_position_m, BOUNDED, -1e4, 1e4, "m", "Sect. 2: G t_C at the initial state"),
    VEC("cable.nominal_rotation_rad", cable.nominal_rotation_rad, BOUNDED, -2 * M_PI, 2 * M_PI, "rad",
        "Sect. 2: rotation vector of G R_C"),
    ENUM("cable.model", cable.model, cable_model_names,
         "Sect. 4: straight massless springs | catenary (Irvine, quasi-static; assumed) | lumped masses (assumed)"),
    INT("cable.lumped_elements", cable.lumped_elements, 2, 200, "1", "assumed: elements per lumped cable (masses = elements - 1)"),
    NUM("cable.drag_coefficient", cable.drag_coefficient, BOUNDED, 0, 10, "1", "assumed: 1.2, circular cylinder (lumped cables; 0 = no drag)"),
    NUM("cable.diameter_m", cable.diameter_m, BOUNDED, 0, 10, "m",
        "aerodynamic diameter (lumped cables' drag); 0: from cable.area_m2, sqrt(4 A / pi) (the solid section)"),
    NUM("cable.density_kgpm3", cable.density_kgpm3, BOUNDED, 0, 1e5, "kg/m^3", "assumed: steel; mass per unstretched metre = density x area"),
    NUM("cable.structural_damping_ratio", cable.structural_damping_ratio, BOUNDED, 0, 0.5, "1",
        "assumed: 0 paper; 0.004 physical (FAST's measured lowest modes, Li et al., Universe 2024)"),
    ENUM("cable.structural_damping_modes", cable.structural_damping_modes, damping_modes_names,
         "platform = C_s from the cabin's 6 modes on quasi-static cables (physical); system = from every mode of "
         "platform + lumped nodes + drive sides (fast: the measured ratio on every mode, docs/cable.md)"),
    ARR("cable.drive_length_m", cable.drive_length_m, 6, 0, 1e4, "m",
        "drive side, tower top over the pulley to the capstan (doi 10.1155/2014/813752): 0 paper, physical; fast 100 m "
        "(towers ~100 m, FAST pages; capstans assumed at their foot)"),

    BODY("cabin.platform", cabin.platform, "App. B: m_C", "assumed: geometric centre, in {C}",
         "assumed: uniform disc of radius 6.5 m, about its com, in {C}"),
    VEC("cabin.rotator_offset_m", cabin.rotator_offset_m, BOUNDED, -100, 100, "m", "App. B: C t_M"),
    BODY("cabin.framework", cabin.framework, "App. B: m_F", "App. B: e_f in {L_S}", "App. B: I_fo in {L_S}"),
    VEC("cabin.framework_offset_m", cabin.framework_offset_m, BOUNDED, -100, 100, "m", "App. B: t_f, {L_S} in {L_f}"),
    BODY("cabin.sas_base", cabin.sas_base, "App. B: m_B", "App. B: e_B in {B}", "App. B: I_Bo in {B}"),
    VEC("cabin.sas_base_offset_m", cabin.sas_base_offset_m, BOUNDED, -100, 100, "m",
        "App. B t_B, sign and size assumed so the terminal is 10.3 m below the platform"),
    NUM("cabin.theta_a_rad", cabin.theta_a_rad, BOUNDED, -M_PI, M_PI, "rad", "Sect. 2: 0 at the initial state"),
    NUM("cabin.theta_b_rad", cabin.theta_b_rad, BOUNDED, -M_PI, M_PI, "rad", "Sect. 2: 0 at the initial state"),

    PTS("sas.base_points_m", sas.base_points_m, -100, 100, "m", "App. B: b_i in {B}"),
    PTS("sas.platform_points_m", sas.platform_points_m, -100, 100, "m", "App. B: p_i in {P}"),
    VEC("sas.nominal_position_m", sas.nominal_position_m, BOUNDED, -100, 100, "m", "Sect. 2: B t_P, 3.3 m below the base"),
    VEC("sas.nominal_angles_rad", sas.nominal_angles_rad, BOUNDED, -M_PI, M_PI, "rad", "App. A: psi, theta, phi (Z-Y-X)"),
    BODY("sas.leg_base_side", sas.leg_base_side, "App. B: m_L", "App. B (r_Uo = [1.9909,0,0]), leg frame from B_i",
         "App. B (I_Uo), leg frame"),
    BODY("sas.leg_platform_side", sas.leg_platform_side, "App. B: m_U", "App. B (r_Lo = [-1,0,0]), leg frame from P_i",
         "App. B (I_Lo), leg frame"),
    BODY("sas.end_effector", sas.end_effector, "App. B: m_P", "App. B: e_o in {P}", "App. B: I_Po in {P}"),
    NUM("sas.workspace_radius_m", sas.workspace_radius_m, POS_TO, 0, 100, "m", "Sect. 8.2"),
    NUM("sas.leg_stroke_m", sas.leg_stroke_m, POS_TO, 0, 100, "m", "assumed: +/- about the nominal leg length"),
    NUM("sas.leg_force_max_N", sas.leg_force_max_n, POS_TO, 0, 1e9, "N",
        "assumed (was sas.leg_force_max_n, still accepted)"),
    NUM("sas.servo_bandwidth_hz", sas.servo_bandwidth_hz, BOUNDED, 0, 1e4, "Hz", "assumed: 0 = ideal (paper); 5 Hz physical"),
    ARR("sas.actuator_gain", sas.actuator_gain, 6, 0, 10, "1",
        "truth only: gain of each command channel (a_x..a_z, eps_x..eps_z in {B}); 1 = ideal (both presets)"),
    NUM("sas.transport_delay_s", sas.transport_delay_s, BOUNDED, 0, 1, "s",
        "truth only: extra delay after control.delay_s, linearly interpolated between steps; 0 (both presets)"),
    INT("sas.leg_saturated", sas.leg_saturated, 0, 6, "1",
        "truth only: a leg (1..6) whose length rate is limited to sas.leg_saturation_speed_mps; 0 = none (both presets)"),
    NUM("sas.leg_saturation_speed_mps", sas.leg_saturation_speed_mps, BOUNDED, 0, 10, "m/s",
        "truth only: the saturated leg's speed limit; 0 = stuck at its length"),
    ENUM("sas.leg_saturation_response", sas.leg_saturation_response, leg_saturation_names,
         "truth only: at the limit, the nearest feasible end-effector acceleration (nearest) or the other legs as commanded (legs)"),

    NUM("sensors.pose_rate_hz", sensors.pose_rate_hz, POS_TO, 0, 1e6, "Hz", "Sect. 8.1"),
    NUM("sensors.pose_latency_s", sensors.pose_latency_s, BOUNDED, 0, 10, "s", "assumed: 0, as the paper"),
    NUM("sensors.pose_noise_m", sensors.pose_noise_m, BOUNDED, 0, 100, "m", "assumed: 0, as the paper"),
    NUM("sensors.pose_noise_rad", sensors.pose_noise_rad, BOUNDED, 0, M_PI, "rad", "assumed: 0, as the paper"),
    NUM("sensors.accel_rate_hz", sensors.accel_rate_hz, POS_TO, 0, 1e6, "Hz", "Sect. 8.2"),
    ENUM("sensors.accel_sampling", sensors.accel_sampling, accel_sampling_names,
         "assumed: average (ideal integrating accelerometer; avoids a sampling drift, docs/sim.md)"),
    NUM("sensors.accel_noise_mps2", sensors.accel_noise_mps2, BOUNDED, 0, 1e3, "m/s^2", "assumed: 0, as the paper"),
    NUM("sensors.accel_noise_radps2", sensors.accel_noise_radps2, BOUNDED, 0, 1e3, "rad/s^2", "assumed: 0, as the paper"),
    BOOL("sensors.accel_specific_force", sensors.accel_specific_force,
         "assumed: false paper (a, global, gravity excluded); true physical (a - g in {C}, as a real accelerometer)"),
    VEC("sensors.accel_bias_mps2", sensors.accel_bias_mps2, BOUNDED, -10, 10, "m/s^2", "assumed: 0 paper; 1e-4 physical"),
    NUM("sensors.accel_bias_walk_mps2_per_rts", sensors.accel_bias_walk_mps2_per_rts, BOUNDED, 0, 1, "m/s^2/sqrt(s)",
        "assumed: 0 paper; 1e-5 physical"),
    NUM("sensors.accel_bandwidth_hz", sensors.accel_bandwidth_hz, BOUNDED, 0, 1e4, "Hz", "assumed: 0 = none (paper); 30 physical"),
    NUM("sensors.gyro_noise_radps", sensors.gyro_noise_radps, BOUNDED, 0, 10, "rad/s", "assumed: 0 paper; 1e-5 physical"),
    VEC("sensors.gyro_bias_radps", sensors.gyro_bias_radps, BOUNDED, -1, 1, "rad/s", "assumed: 0 paper; 1e-6 physical"),
    NUM("sensors.gyro_bias_walk_radps_per_rts", sensors.gyro_bias_walk_radps_per_rts, BOUNDED, 0, 1, "rad/s/sqrt(s)",
        "assumed: 0 paper; 1e-7 physical"),
    VEC("sensors.accel_scale_factor", sensors.accel_scale_factor, BOUNDED, 0.5, 1.5, "1",
        "truth only: per axis of the accelerometer triad; 1 = ideal (both presets)"),
    VEC("sensors.accel_misalignment_rad", sensors.accel_misalignment_rad, BOUNDED, -0.1, 0.1, "rad",
        "truth only: rotation vector of the accelerometer triad (reading = diag(scale) exp([theta]x)^T a); 0"),
    VEC("sensors.gyro_scale_factor", sensors.gyro_scale_factor, BOUNDED, 0.5, 1.5, "1",
        "truth only: per axis of the gyro triad; 1 = ideal (both presets)"),
    VEC("sensors.gyro_misalignment_rad", sensors.gyro_misalignment_rad, BOUNDED, -0.1, 0.1, "rad",
        "truth only: rotation vector of the gyro triad; 0"),
    VEC("sensors.accel_bias_unmodelled_mps2", sensors.accel_bias_unmodelled_mps2, BOUNDED, -1, 1, "m/s^2",
        "truth only: initial bias on top of accel_bias_mps2 that no design's filter expects; 0"),
    VEC("sensors.gyro_bias_unmodelled_radps", sensors.gyro_bias_unmodelled_radps, BOUNDED, -0.1, 0.1, "rad/s",
        "truth only: initial gyro bias on top of gyro_bias_radps; 0"),
    VEC("sensors.pose_gm_sigma_m", sensors.pose_gm_sigma_m, BOUNDED, 0, 1, "m",
        "truth only: correlated pose error, first-order Gauss-Markov std per axis, on top of pose_noise_m; 0"),
    VEC("sensors.pose_gm_tau_s", sensors.pose_gm_tau_s, POS_TO, 0, 1e5, "s", "truth only: its correlation time; 10 (used with a std > 0)"),
    VEC("sensors.pose_gm_sigma_rad", sensors.pose_gm_sigma_rad, BOUNDED, 0, 0.1, "rad",
        "truth only: correlated orientation error (rotation vector), Gauss-Markov std per axis; 0"),
    VEC("sensors.pose_gm_tau_rot_s", sensors.pose_gm_tau_rot_s, POS_TO, 0, 1e5, "s", "truth only: its correlation time; 10"),
    NUM("sensors.pose_dropout_probability", sensors.pose_dropout_probability, BOUNDED, 0, 1, "1",
        "truth only: probability that a pose sample after a delivered one is lost (two-state Markov chain); 0"),
    NUM("sensors.pose_dropout_burst_samples", sensors.pose_dropout_burst_samples, BOUNDED, 1, 1e6, "1",
        "truth only: mean length of a burst of lost samples (geometric); 1"),
    NUM("sensors.pose_latency_jitter_s", sensors.pose_latency_jitter_s, BOUNDED, 0, 10, "s",
        "truth only: each pose delivered an extra U(0, jitter) late, carrying its true measurement time; 0"),
    NUM("sensors.pose_outage_start_s", sensors.pose_outage_start_s, BOUNDED, 0, 1e7, "s",
        "truth only: a pose outage (e.g. total stations in fog) starts here; 0"),
    NUM("sensors.pose_outage_duration_s", sensors.pose_outage_duration_s, BOUNDED, 0, 1e7, "s",
        "truth only: no pose delivered while t is in [start, start + duration); 0 = none"),

    ENUM("control.kind", control.kind, control_names, "Sect. 8"),
    NUM("control.gain", control.gain, BOUNDED, -100, 100, "1", "Sect. 8.2: lambda"),
    NUM("control.gain_rot", control.gain_rot, BOUNDED, -100, 100, "1", "Sect. 8.2: lambda (rotation)"),
    ENUM("control.kinematic_mode", control.kinematic_mode, kinmode_names, "Sect. 8.1 interpretation"),
    ENUM("control.frame", control.frame, frame_names, "Sect. 8.2: rotation of the dynamic law (measured as printed)"),
    ENUM("control.delay_compensation", control.delay_compensation, delay_names,
         "assumed: none, as the paper (extrapolate: a causal lead against the sample-and-hold lag)"),
    NUM("control.delay_s", control.delay_s, BOUNDED, 0, 10, "s", "assumed: 0 paper; 0.01 physical (one control cycle)"),
    LQG_WEIGHTS("control.lqg", control.lqg, "assumed: LQR command scale", "assumed: LQR angular command scale",
                "assumed: 0, the platform's velocity not weighed (the LQR scale of the cabin's velocity)",
                "assumed: the estimator's model error on the platform's acceleration (1e-4: linearisation)",
                "assumed: the same on the platform's angular acceleration (1e-5)",
                "assumed: integral action on the measured terminal position, its LQR scale terminal_m x this (0: none)",
                "assumed: 0, none (the steady-state filter from t = 0; docs/lqg.md, \"Initial alignment\")",
                "assumed: the computation delay the design assumes (0, or below control.delay_s: control.delay_s)",
                "assumed: false (lqg's results as they were; docs/lqg.md, \"A stuck leg\")"),
    LQG_WEIGHTS("control.robust", control.robust,
                "assumed: 0.3 (robust: a cheaper command than lqg's 1, for the input disk and delay margins; docs/lqg.md)",
                "assumed: 0.1 (robust: a cheaper angular command than lqg's 0.2, for the delay margin; docs/lqg.md)",
                "assumed: 0.03 (robust: the LQR damps the cabin's lightly damped modes, for the input disk margin; docs/lqg.md)",
                "assumed: [1e-2, 1e-2, 1e-4] (robust: the horizontal accelerations from the accelerometer, not the model: cable modes; docs/lqg.md)",
                "assumed: 1e-4 each (robust: as the translations, 10x lqg's; docs/lqg.md)",
                "assumed: 10 s (robust: integral action on the measured terminal position against a wrong model's offset; docs/lqg.md)",
                "assumed: 60 s (robust: initial alignment, the biases found at start; docs/lqg.md)",
                "assumed: 0.03 s (robust: designed for 30 ms of delay, a delay margin above 50 ms; docs/lqg.md)",
                "assumed: true (robust: a leg declared limited is held, the command on the other five; docs/lqg.md, \"A stuck leg\")"),

    NUM("sim.dt_s", sim.dt_s, BOUNDED, 1e-6, 1, "s", "Sect. 6: h = 0.01 s"),
    NUM("sim.duration_s", sim.duration_s, POS_TO, 0, 1e6, "s", "assumed: 600 s (at most 1e8 steps of sim.dt_s)"),
    {"sim.seed", FT_U64, OFF(sim.seed), 1, RG_ANY, 0, 0, NULL, "1", "RNG seed"},
    ENUM("sim.start", sim.start, start_names, "Sect. 8: rest"),
    NUM("sim.stats_from_s", sim.stats_from_s, BOUNDED, 0, 1e6, "s", "assumed: 0 (must be < sim.duration_s)"),
    NUM("sim.divergence_bound_m", sim.divergence_bound_m, POS_TO, 0, 1e4, "m", "assumed: 1 m"),
    NUM("sim.platform_offset_bound_m", sim.platform_offset_bound_m, POS_TO, 0, 1e4, "m", "assumed: 1 m"),
    BOOL("sim.stop_at_limits", sim.stop_at_limits,
         "assumed: true (leaving the SAS workspace or a leg stroke ends the run as diverged)"),
    NUM("winch.speed_max_mps", winch.speed_max_mps, POS_TO, 0, 100, "m/s",
        "assumed: 0.4 m/s (repositioning; sidereal tracking needs < 0.012 m/s), tracking only (fss simulate --path)"),
    NUM("winch.accel_max_mps2", winch.accel_max_mps2, POS_TO, 0, 100, "m/s^2", "assumed: 0.1 m/s^2, tracking only"),
    NUM("winch.time_constant_s", winch.time_constant_s, POS_TO, 0, 1e3, "s",
        "assumed: 0.1 s, the winch servo's position loop, tracking only"),

    NUM("site.reflector_radius_m", site.reflector_radius_m, POS_TO, 0, 1e4, "m", "FAST: 300 m (Nan et al. 2011)"),
    VEC("site.centre_m", site.centre_m, BOUNDED, -1e4, 1e4, "m", "FAST: [0,0,300], origin at the reflector's lowest point"),
    NUM("site.focal_radius_m", site.focal_radius_m, POS_TO, 0, 1e4, "m",
        "Sect. 2: 160 m = 300 - 140 (terminal [0,0,140]); FAST: focal length 140 m, f/R = 0.467 (docs/tracking.md)"),
    NUM("site.latitude_rad", site.latitude_rad, BOUNDED, -M_PI / 2, M_PI / 2, "rad", "FAST: 25.65 deg N"),
    NUM("site.x_azimuth_rad", site.x_azimuth_rad, BOUNDED, -2 * M_PI, 2 * M_PI, "rad",
        "assumed: 0 (+X north, +Y west, +Z up); azimuth from north towards east"),
    NUM("site.zenith_limit_rad", site.zenith_limit_rad, BOUNDED, 0, M_PI / 2, "rad", "FAST: 40 deg"),
    NUM("site.cable_tilt_max_rad", site.cable_tilt_max_rad, BOUNDED, 0, M_PI / 2, "rad",
        "Tang et al. 2014: cable robot 0..14 deg"),
    NUM("site.rotator_tilt_max_rad", site.rotator_tilt_max_rad, BOUNDED, 0, M_PI / 2, "rad",
        "Tang et al. 2014: A-B rotator 0..26.4 deg"),
    ENUM("site.tilt_split", site.tilt_split, tilt_split_names,
         "assumed: tension-centre-all (the platform tilt and yaw (and SAS tilt) maximising sum ln(T - T_min) + ln(T_max - T) + "
         "range terms, the max-min tension margin where no pose is inside; docs/tracking.md)"),
    NUM("site.tension_min_N", site.tension_min_N, BOUNDED, 0, 1e8, "N", "assumed: 5e4 N, a third of the nominal tension"),
    NUM("site.tension_max_N", site.tension_max_N, POS_TO, 0, 1e8, "N",
        "assumed: 5.4e5 N (1670 MPa x 8.04e-4 m^2 / 2.5)"),
    NUM("site.platform_yaw_max_rad", site.platform_yaw_max_rad, BOUNDED, 0, M_PI / 2, "rad",
        "assumed: 30 deg, the 6-3 cable geometry's own yaw limit (tension-centre-all; docs/assumptions.md)"),
    NUM("site.sas_tilt_max_rad", site.sas_tilt_max_rad, BOUNDED, 0, M_PI / 4, "rad",
        "assumed: 0, the SAS's stroke kept for the vibration compensation (tension-centre-all; docs/assumptions.md)"),
};
const int model_field_count = (int)(sizeof model_fields / sizeof model_fields[0]);

/* Renamed fields: the old path is still accepted (docs/model-file.md lists it as deprecated). */
static const struct {
    const char *old_path, *new_path;
} renamed_fields[] = {
    {"sas.leg_force_max_n", "sas.leg_force_max_N"}, /* units in every name: N, not n */
};

const char *fss_model_field_renamed(const char *path)
{
    for (size_t i = 0; i < sizeof renamed_fields / sizeof renamed_fields[0]; i++)
        if (strcmp(renamed_fields[i].old_path, path) == 0) return renamed_fields[i].new_path;
    return NULL;
}

const model_field *model_field_find(const char *path)
{
    const char *renamed = fss_model_field_renamed(path);
    if (renamed) path = renamed;
    for (int i = 0; i < model_field_count; i++)
        if (strcmp(model_fields[i].path, path) == 0) return &model_fields[i];
    return NULL;
}

int model_edit_distance(const char *a, const char *b)
{
    int la = (int)strlen(a), lb = (int)strlen(b);
    if (la > 63 || lb > 63) return 99;
    int d[64][64];
    for (int i = 0; i <= la; i++) d[i][0] = i;
    for (int j = 0; j <= lb; j++) d[0][j] = j;
    for (int i = 1; i <= la; i++)
        for (int j = 1; j <= lb; j++) {
            int c = d[i - 1][j - 1] + (a[i - 1] != b[j - 1]);
            if (d[i - 1][j] + 1 < c) c = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < c) c = d[i][j - 1] + 1;
            d[i][j] = c;
        }
    return d[la][lb];
}

const char *model_field_suggest(const char *path)
{
    /* a field whose path starts with the given one ("wind.v10" -> "wind.v10_mps": the unit
     * suffix was left out), else the nearest path by edit distance (at most 3 edits) */
    size_t n = strlen(path);
    const char *best = NULL;
    int bestd = 4;
    for (int i = 0; i < model_field_count; i++) {
        const char *f = model_fields[i].path;
        if (n > 0 && strncmp(f, path, n) == 0 && f[n] == '_') return f;
        int d = model_edit_distance(path, f);
        if (d < bestd) bestd = d, best = f;
    }
    return best;
}

int model_field_ndoubles(const model_field *f)
{
    switch (f->type) {
    case FT_NUM: return 1;
    case FT_VEC3: return 3;
    case FT_MAT3: return 9;
    case FT_PTS6: return 18;
    case FT_ARR: return f->n;
    default: return 0;
    }
}

void model_field_range_text(const model_field *f, char *buf, size_t n)
{
    if (f->type == FT_ENUM) {
        size_t k = 0;
        buf[0] = 0;
        for (int i = 0; f->names[i]; i++)
            k += (size_t)snprintf(buf + k, k < n ? n - k : 0, "%s%s", i ? "|" : "", f->names[i]);
        return;
    }
    if (f->type == FT_U64) {
        snprintf(buf, n, "integer >= 0");
        return;
    }
    if (f->type == FT_BOOL) {
        snprintf(buf, n, "true|false");
        return;
    }
    int lo = f->range & (RG_LO | RG_LO_OPEN), hi = f->range & (RG_HI | RG_HI_OPEN);
    if (lo && hi)
        snprintf(buf, n, "%s%g, %g%s", (f->range & RG_LO_OPEN) ? "(" : "[", f->lo, f->hi,
                 (f->range & RG_HI_OPEN) ? ")" : "]");
    else if (lo)
        snprintf(buf, n, "%s %g", (f->range & RG_LO_OPEN) ? ">" : ">=", f->lo);
    else if (hi)
        snprintf(buf, n, "%s %g", (f->range & RG_HI_OPEN) ? "<" : "<=", f->hi);
    else
        snprintf(buf, n, "any finite number");
    if (f->type == FT_INT) {
        size_t k = strlen(buf);
        snprintf(buf + k, n - k, " (integer)");
    }
}

int model_field_check(const model_field *f, const char *name, double v, char *err, size_t errlen)
{
    char range[96];
    int ok = isfinite(v);
    if (ok && (f->range & RG_LO) && v < f->lo) ok = 0;
    if (ok && (f->range & RG_LO_OPEN) && v <= f->lo) ok = 0;
    if (ok && (f->range & RG_HI) && v > f->hi) ok = 0;
    if (ok && (f->range & RG_HI_OPEN) && v >= f->hi) ok = 0;
    if (ok) return FSS_OK;
    model_field_range_text(f, range, sizeof range);
    char val[40];
    snprintf(val, sizeof val, "%g", v);
    double back;
    if (fss_number_parse_str(val, &back) || back != v) snprintf(val, sizeof val, "%.17g", v); /* %g only where it is exact */
    if (err) snprintf(err, errlen, "%s=%s: must be %s%s (%s)", name, val, range[0] == '[' || range[0] == '(' ? "in " : "", range, f->unit);
    return FSS_ERR_INVALID;
}

int fss_model_field_count(void) { return model_field_count; }

int fss_model_field_info(int index, fss_field_info *info)
{
    static const char *const tnames[] = {"number", "vec3", "mat3", "points6x3", "array", "enum", "integer", "integer", "boolean"};
    static char ranges[sizeof model_fields / sizeof model_fields[0]][96];
    if (index < 0 || index >= model_field_count) return FSS_ERR_INVALID;
    const model_field *f = &model_fields[index];
    model_field_range_text(f, ranges[index], sizeof ranges[index]);
    info->path = f->path;
    info->type = tnames[f->type];
    info->unit = f->unit;
    info->range = ranges[index];
    info->source = f->source;
    return FSS_OK;
}

int fss_model_def_validate(const fss_model_def *def, char *err, size_t errlen)
{
    const char *base = (const char *)def;
    for (int i = 0; i < model_field_count; i++) {
        const model_field *f = &model_fields[i];
        const char *p = base + f->offset;
        if (f->type == FT_ENUM) {
            int v = *(const int *)p, n = 0;
            while (f->names[n]) n++;
            if (v < 0 || v >= n) {
                char range[96];
                model_field_range_text(f, range, sizeof range);
                if (err) snprintf(err, errlen, "%s=%d: must be one of %s", f->path, v, range);
                return FSS_ERR_INVALID;
            }
            continue;
        }
        if (f->type == FT_INT || f->type == FT_BOOL) {
            int v = *(const int *)p;
            if (v < f->lo || v > f->hi) {
                if (err) snprintf(err, errlen, "%s=%d: must be an integer in [%g, %g]", f->path, v, f->lo, f->hi);
                return FSS_ERR_INVALID;
            }
            continue;
        }
        if (f->type == FT_U64) continue;
        const double *d = (const double *)p;
        int nd = model_field_ndoubles(f);
        for (int k = 0; k < nd; k++) {
            char name[128];
            if (nd == 1)
                snprintf(name, sizeof name, "%s", f->path);
            else if (f->type == FT_MAT3 || f->type == FT_PTS6)
                snprintf(name, sizeof name, "%s[%d][%d]", f->path, k / 3, k % 3);
            else
                snprintf(name, sizeof name, "%s[%d]", f->path, k);
            int st = model_field_check(f, name, d[k], err, errlen);
            if (st) return st;
        }
    }
    return FSS_OK;
}
