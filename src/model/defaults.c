/* The FAST prototype of Appendix B, and the two named presets.
 * Every value not given by the paper is marked "assumed" and explained in
 * docs/assumptions.md. */
#include <math.h>
#include <string.h>

#include "fss/def.h"

static const char *const preset_names[FSS_PRESET_COUNT] = {"paper", "physical", "fast"};

const char *fss_preset_name(int preset)
{
    return (preset >= 0 && preset < FSS_PRESET_COUNT) ? preset_names[preset] : NULL;
}

int fss_preset_from_name(const char *name)
{
    for (int i = 0; i < FSS_PRESET_COUNT; i++)
        if (name && strcmp(name, preset_names[i]) == 0) return i;
    return -1;
}

static void set3(double d[3], double a, double b, double c)
{
    d[0] = a;
    d[1] = b;
    d[2] = c;
}

static void diag3(double I[3][3], double a, double b, double c)
{
    memset(I, 0, 9 * sizeof(double));
    I[0][0] = a;
    I[1][1] = b;
    I[2][2] = c;
}

static fss_wind_def default_wind(void)
{
    fss_wind_def w;
    memset(&w, 0, sizeof w);
    w.v10_mps = 4.0;        /* Sect. 3.1: operational limit */
    w.ref_height_m = 10.0;  /* Eq. (2) */
    w.height_m = 145.0;     /* Sect. 3.1 */
    w.alpha = 0.16;         /* Sect. 3.1 */
    w.spectrum = FSS_SPECTRUM_DAVENPORT;
    w.spectrum_speed = FSS_SPEED_CABIN; /* the speed the Eq. (4) filter fits */
    w.kappa = 0.01;              /* Sect. 3.2 */
    w.davenport_length_m = 1200; /* Sect. 3.2 */
    w.kaimal_length_m = 340.2;   /* assumed: IEC 61400-1 ed. 3, 8.1 * 42 m */
    w.karman_length_m = 147.0;   /* assumed: IEC 61400-1 ed. 2, 3.5 * 42 m */
    w.generator = FSS_GEN_FILTER;
    w.noise = FSS_NOISE_PSD;
    /* Eq. (4) */
    w.filter_num[0] = 1.869;
    w.filter_num[1] = 1.147;
    w.filter_num[2] = 0.002927;
    w.filter_den[0] = 1.0;
    w.filter_den[1] = 1.646;
    w.filter_den[2] = 0.1057;
    w.filter_den[3] = 0.0008963;
    w.filter_scaling = FSS_FILTER_SCALING_SIMILARITY; /* exact Davenport similarity; r = 1 at v10 = 4 */
    w.filter_fit_speed_mps = 4.0 * pow(14.5, 0.16);   /* Sect. 3.2: v_m(145 m) at v10 = 4, 6.136 m/s */
    w.filter_initial = FSS_FILTER_START_STATIONARY;   /* assumed: a stationary gust from t = 0 */
    w.spectral_fmin_hz = 1e-4; /* the paper's fitting band, Sect. 3.2 */
    w.spectral_fmax_hz = 10.0;
    w.spectral_harmonics = 2000;
    w.air_density_kgpm3 = 1.225; /* Sect. 3.3 */
    w.area_m2 = 150.0;           /* Sect. 3.3 */
    set3(w.direction, 1, 0, 0);  /* Sect. 7: global X */
    set3(w.application_point_m, 0, 0, 0); /* Sect. 7: cable-platform centre */
    w.mean_ramp_s = 0.0;
    /* the 3-D turbulent wind field (docs/wind.md; sources in docs/assumptions.md) */
    w.coherence = FSS_COHERENCE_IEC;      /* IEC 61400-1 ed. 3, TurbSim's IEC model */
    w.coherence_vw = FSS_COHERENCE_VW_SAME;
    w.separation = FSS_SEPARATION_3D;
    w.coherence_length_m = 340.2;         /* IEC 61400-1 ed. 3: L_c = 8.1 Lambda_1, Lambda_1 = 42 m */
    w.davenport_decay = 7.7;              /* assumed: Davenport (1961), vertical separations */
    w.kaimal_length_v_m = 113.4;          /* IEC 61400-1 ed. 3: 2.7 Lambda_1 */
    w.kaimal_length_w_m = 27.72;          /* IEC 61400-1 ed. 3: 0.66 Lambda_1 */
    w.sigma_v_ratio = 0.0;                /* 0: IEC's ratio for the spectrum */
    w.sigma_w_ratio = 0.0;
    w.field_dt_s = 0.05;                  /* assumed: linear interpolation loses 0.29 dB at 2 Hz (docs/wind.md) */
    w.field_period_s = 0.0;               /* the run's duration */
    w.cabin_width_m = 13.0;               /* FAST's cabin diameter (Tang et al. 2014) */
    w.cabin_points_y = 9;                 /* assumed: the grid's admittance within 6 % of the continuous cabin's at
                                             0.36 Hz, 2 % at 0.2 Hz (docs/wind.md) */
    w.cabin_points_z = 9;
    w.cabin_admittance = FSS_ADMITTANCE_POINTS;
    return w;
}

static fss_cable_def default_cable(void)
{
    /* App. B: base points c_j (global) and platform points d_j (in {C}) */
    static const double c[6][3] = {{300, 0, 270},          {150, 259.8076, 270},   {-150, 259.8076, 270},
                                   {-300, 0, 270},         {-150, -259.8076, 270}, {150, -259.8076, 270}};
    static const double d[6][3] = {{5.6292, -3.25, 0}, {0, 6.5, 0},         {0, 6.5, 0},
                                   {-5.6292, -3.25, 0}, {-5.6292, -3.25, 0}, {5.6292, -3.25, 0}};
    fss_cable_def k;
    memset(&k, 0, sizeof k);
    memcpy(k.base_points_m, c, sizeof c);
    memcpy(k.platform_points_m, d, sizeof d);
    k.area_m2 = 8.04e-4;   /* Sect. 4 */
    k.modulus_pa = 1.6e11; /* Sect. 4 */
    k.damping_nspm = 200;  /* Sect. 4 */
    k.convention = FSS_CABLE_PERTURBATION;
    k.platform_equation = FSS_EQ_COMPLETE;
    set3(k.nominal_position_m, 0, 0, 150.3); /* Sect. 2 */
    set3(k.nominal_rotation_rad, 0, 0, 0);
    k.model = FSS_CABLE_STRAIGHT; /* the paper's massless cables, both presets */
    k.density_kgpm3 = 7850;       /* assumed: steel */
    k.drag_coefficient = 1.2;     /* assumed: circular cylinder, subcritical */
    k.diameter_m = 0;             /* 0: from area_m2, sqrt(4 A / pi) = 0.0320 m, the solid section (fss_cable_diameter) */
    k.lumped_elements = 8;        /* assumed: static tensions within 0.3 % of the catenary (test_lumped) */
    return k;
}

static fss_cabin_def default_cabin(void)
{
    fss_cabin_def c;
    memset(&c, 0, sizeof c);
    /* cable platform: m_C (App. B); mass centre at its geometric centre and the inertia of a
     * uniform flat disc of the attachment radius 6.5 m (assumed: not in the paper) */
    c.platform.mass_kg = 15687.42379;
    set3(c.platform.com_m, 0, 0, 0);
    {
        double R = 6.5, m = c.platform.mass_kg;
        diag3(c.platform.inertia_kgm2, m * R * R / 4, m * R * R / 4, m * R * R / 2);
    }
    set3(c.rotator_offset_m, 0, 0, -5.6); /* App. B: C t_M */
    /* framework (App. B) */
    c.framework.mass_kg = 7901.29622;
    set3(c.framework.com_m, 0.19136, 0, 0.42644);
    {
        static const double I[3][3] = {{1.1256e5, 1.476e2, -2.419e3}, {1.476e2, 1.2034e5, -2.6215e2}, {-2.419e3, -2.6215e2, 2.0123e5}};
        memcpy(c.framework.inertia_kgm2, I, sizeof I);
    }
    set3(c.framework_offset_m, 0, 0, -1.58457);
    /* SAS base (App. B) */
    c.sas_base.mass_kg = 5929.84427;
    set3(c.sas_base.com_m, -0.04748, 0.00033, 0.082894);
    {
        static const double I[3][3] = {{3.9620e4, 0, -4.2186e2}, {0, 7.1376e4, 0}, {-4.2186e2, 0, 8.6972e4}};
        memcpy(c.sas_base.inertia_kgm2, I, sizeof I);
    }
    /* assumed: App. B's |t_B| = 1.25 m with the SAS base below the rotator axes puts the terminal at
     * 140.15 m; 1.4 m makes the stack 5.6 + 1.4 + 3.3 = 10.3 m as Sect. 2 states */
    set3(c.sas_base_offset_m, 0, 0, -1.4);
    c.theta_a_rad = 0;
    c.theta_b_rad = 0;
    return c;
}

static fss_sas_def default_sas(void)
{
    static const double b[6][3] = {{2.8284, 2.8284, 0},   {1.0353, 3.8637, 0},   {-3.8637, 1.0353, 0},
                                   {-3.8637, -1.0353, 0}, {1.0353, -3.8637, 0},  {2.8284, -2.8284, 0}};
    static const double p[6][3] = {{2.4786, 0.3263, 0.5040},   {-0.9567, 2.3097, 0.5040},  {-1.5219, 1.9834, 0.5040},
                                   {-1.5219, -1.9834, 0.5040}, {-0.9567, -2.3097, 0.5040}, {2.4786, -0.3263, 0.5040}};
    fss_sas_def s;
    memset(&s, 0, sizeof s);
    memcpy(s.base_points_m, b, sizeof b);
    memcpy(s.platform_points_m, p, sizeof p);
    set3(s.nominal_position_m, 0, 0, -3.3); /* Sect. 2: 3.3 m; the SAS hangs below its base */
    set3(s.nominal_angles_rad, 0, 0, 0);
    /* leg parts, named by the joint they hang from (App. B labels resolved: see assumptions) */
    s.leg_base_side.mass_kg = 461.16613;
    set3(s.leg_base_side.com_m, 1.9909, 0, 0);
    diag3(s.leg_base_side.inertia_kgm2, 1.83e3, 0.67e3, 0.67e3);
    s.leg_platform_side.mass_kg = 44.10796;
    set3(s.leg_platform_side.com_m, -1.0, 0, 0);
    diag3(s.leg_platform_side.inertia_kgm2, 44.20, 58.86, 58.86);
    /* end effector (App. B) */
    s.end_effector.mass_kg = 3698.04273;
    set3(s.end_effector.com_m, -0.04369, -0.02018, -0.25225);
    {
        static const double I[3][3] = {{7.86e3, -1.21e2, -12.13}, {-1.21e2, 7.76e3, -18.88}, {-12.13, -18.88, 1.412e4}};
        memcpy(s.end_effector.inertia_kgm2, I, sizeof I);
    }
    s.workspace_radius_m = 0.25; /* Sect. 8.2 */
    s.leg_stroke_m = 0.35;       /* assumed: covers the 0.25 m workspace sphere */
    s.leg_force_max_n = 5.0e4;   /* assumed */
    /* the truth's actuator imperfections, off (docs/sim.md): unit gains, no transport delay */
    for (int k = 0; k < 6; k++) s.actuator_gain[k] = 1.0;
    s.transport_delay_s = 0.0;
    /* the truth's faults, off (docs/sim.md, "Faults"): no saturated leg */
    s.leg_saturated = 0;
    s.leg_saturation_speed_mps = 0.0;
    s.leg_saturation_response = FSS_LEG_SATURATION_NEAREST;
    return s;
}

void fss_robust_right_model_weights(fss_lqg_def *w)
{
    /* docs/lqg.md, "On physical alone" and "With fast's cable modes"; docs/assumptions.md */
    w->command_mps2 = 0.35;
    w->command_radps2 = 0.09;
    w->design_delay_s = 0.03;
    w->terminal_m = 0.001;
    w->integral_time_s = 0; /* a right model leaves no offset; the integral takes in the pose's noise */
    set3(w->model_accel_noise_mps2_per_rthz, 9e-4, 9e-4, 1e-3); /* the model's accelerations trusted */
    set3(w->model_angular_accel_noise_radps2_per_rthz, 4e-5, 4e-5, 4e-5);
    w->wind_force_walk_n_per_rts = 500;
    w->wind_force_walk_vertical = 0.005; /* the vertical wind force on the cabin is small */
    w->platform_velocity_mps = 0.045;    /* the cabin's modes damped: the input disk margin */
    w->platform_angular_velocity_radps = 0.0065;
    w->design_cable_modes = 12; /* a lumped design model's cable modes below 2 Hz that couple most */
    w->cable_mode_accel_noise_mps2_per_rthz = 0.1; /* the wind on the cables */
}

fss_model_def fss_default_model_def(fss_preset preset)
{
    fss_model_def d;
    memset(&d, 0, sizeof d);
    d.preset = preset;
    set3(d.gravity_mps2, 0, 0, -9.80664); /* App. B */
    d.wind = default_wind();
    d.cable = default_cable();
    d.cabin = default_cabin();
    d.sas = default_sas();
    d.sensors.pose_rate_hz = 10.0;   /* Sect. 8.1 */
    d.sensors.accel_rate_hz = 100.0; /* Sect. 8.2 */
    /* the truth's sensor imperfections, off in both presets (docs/sim.md): ideal triads, no correlated pose
     * error (its correlation time 10 s, used only with a std), no dropouts (bursts of one), no jitter */
    set3(d.sensors.accel_scale_factor, 1, 1, 1);
    set3(d.sensors.gyro_scale_factor, 1, 1, 1);
    set3(d.sensors.pose_gm_tau_s, 10, 10, 10);
    set3(d.sensors.pose_gm_tau_rot_s, 10, 10, 10);
    d.sensors.pose_dropout_burst_samples = 1.0;
    d.sensors.pose_outage_start_s = 0.0; /* no pose outage (docs/sim.md, "Faults") */
    d.sensors.pose_outage_duration_s = 0.0;
    d.control.kind = FSS_CONTROL_NONE;
    d.control.gain = 2.6;     /* Sect. 8.2 */
    d.control.gain_rot = 2.6; /* Sect. 8.2: one lambda for both */
    d.control.kinematic_mode = FSS_KIN_CYCLE;
    /* lqg (docs/lqg.md): Bryson scales and the estimator's wind model, both presets */
    d.control.lqg.terminal_m = 0.001;
    d.control.lqg.pointing_rad = 2.9e-4; /* 1 arcmin */
    d.control.lqg.sas_m = 0.25;          /* Sect. 8.2 workspace radius */
    d.control.lqg.sas_rad = 0.05;
    d.control.lqg.command_mps2 = 1.0;
    d.control.lqg.command_radps2 = 0.2;
    d.control.lqg.platform_velocity_mps = 0.0; /* the cabin's velocity not weighed */
    d.control.lqg.platform_angular_velocity_radps = 0.0; /* nor its angular velocity */
    d.control.lqg.design_cable_modes = 0; /* a lumped design model's chains condensed whole (Guyan) */
    d.control.lqg.cable_mode_accel_noise_mps2_per_rthz = 1e-3; /* (with modes kept) the wind on the cables */
    d.control.lqg.wind_force_walk_n_per_rts = 300.0;
    d.control.lqg.wind_force_tau_s = 100.0;
    d.control.lqg.wind_force_walk_vertical = 1.0; /* the same walk on every axis */
    set3(d.control.lqg.model_accel_noise_mps2_per_rthz, 1e-4, 1e-4, 1e-4); /* linearisation, cabin flexibility */
    set3(d.control.lqg.model_angular_accel_noise_radps2_per_rthz, 1e-5, 1e-5, 1e-5);
    d.control.lqg.integral_time_s = 0.0;          /* no integral action */
    d.control.lqg.design_delay_s = 0.0;           /* the model's control.delay_s */
    d.control.lqg.alignment_max_s = 0.0;          /* no initial alignment */
    d.control.lqg.alignment_accel_bias_prior_mps2 = 0.02; /* 2 mg: a navigation-grade accelerometer's turn-on bias x10 */
    d.control.lqg.alignment_gyro_bias_prior_radps = 1e-3;
    d.control.lqg.track_design = FSS_LQG_TRACK_SCHEDULED; /* tracking: re-designed along the plan (docs/tracking.md) */
    d.control.lqg.track_interval_s = 600.0;
    /* command limits: 10 m/s^2 on the 3.7 t end effector is ~37 kN, what one leg's margin
     * (sas.leg_force_max_N 50 kN against ~10.5 kN static) carries alone, 60x the largest lqg
     * command at v10 = 4 (2 m/s^2 let a saturated run at v10 = 10 swing up); the braking sphere 0.9
     * of the workspace leaves room for the servo lag and the delay */
    d.control.lqg.accel_max_mps2 = 10.0;
    d.control.lqg.angular_accel_max_radps2 = 0.5;
    d.control.lqg.workspace_fraction = 0.9;
    /* assumed: a pose up to one 10 Hz measurement cycle later than the design latency is still fused at its
     * time (docs/lqg.md, "Late and lost poses") */
    d.control.lqg.latency_margin_s = 0.1;
    /* the leg monitor (docs/lqg.md, "A stuck leg"): off for lqg (its published results as they were) */
    d.control.lqg.leg_fault_detection = 0;
    d.control.lqg.leg_fault_accel_mps2 = 2e-3;
    d.control.lqg.leg_fault_persistence_s = 0.5;
    /* robust (docs/lqg.md, "The robust controller"): lqg's structure, designed for a plant it does not know exactly */
    d.control.robust = d.control.lqg;
    d.control.robust.integral_time_s = 10.0; /* the offset of a wrong model's statics, removed within ~a minute */
    d.control.robust.design_delay_s = 0.03;  /* with the two below: a delay margin above 50 ms */
    d.control.robust.alignment_max_s = 60.0; /* the biases found at start (fast's statistics begin at 300 s) */
    d.control.robust.command_mps2 = 0.3;     /* a cheaper command than lqg's, for the margins */
    d.control.robust.command_radps2 = 0.1;   /* a cheaper angular command: the delay margin */
    /* the cabin's velocity at 3 cm/s weighed: the LQR adds damping to the cabin's 0.36-0.95 Hz modes (damping
     * ratio ~0.005), whose resonances set the input disk margin (docs/lqg.md, "Margins") */
    d.control.robust.platform_velocity_mps = 0.03;
    d.control.robust.leg_fault_detection = 1; /* a robust controller survives a stuck leg */
    set3(d.control.robust.model_accel_noise_mps2_per_rthz, 1e-2, 1e-2, 1e-4); /* horizontal: cable modes */
    set3(d.control.robust.model_angular_accel_noise_radps2_per_rthz, 1e-4, 1e-4, 1e-4);
    /* assumed: the rotation of the dynamic law at the nominal state; the measured rotation adds a
     * rectified second-order term that walks the SAS out of its workspace (docs/sim.md) */
    d.control.frame = FSS_FRAME_NOMINAL;
    d.sim.dt_s = 0.01;        /* Sect. 6 */
    d.sim.duration_s = 600.0; /* assumed: the 10-min mean-wind averaging period */
    d.sim.seed = 1;
    d.sim.start = FSS_START_REST; /* Sect. 8: at rest when the wind starts */
    d.sim.stats_from_s = 0.0;
    d.sim.divergence_bound_m = 1.0;
    d.sim.platform_offset_bound_m = 1.0; /* assumed: 30x the uncontrolled operational offset */
    d.sim.stop_at_limits = 1;            /* assumed: a run past the SAS's limits has no physical meaning */
    /* the winches (tracking, docs/tracking.md): repositioning speed, a gentle acceleration, a stiff servo */
    d.winch.speed_max_mps = 0.4;
    d.winch.accel_max_mps2 = 0.1;
    d.winch.time_constant_s = 0.1;

    /* the site and the path plan's limits (docs/tracking.md, docs/assumptions.md), both presets */
    const double deg = M_PI / 180.0;
    d.site.reflector_radius_m = 300.0;        /* FAST: spherical reflector, R = 300 m (Nan et al. 2011) */
    set3(d.site.centre_m, 0, 0, 300.0);       /* the paper's frame: origin at the reflector's lowest point */
    d.site.focal_radius_m = 160.0;            /* R - 140 m: the paper's terminal [0, 0, 140] m (Sect. 2) */
    d.site.latitude_rad = 25.65 * deg;        /* FAST, 25 deg 39 min N */
    d.site.x_azimuth_rad = 0.0;               /* +X north, +Y west, +Z up */
    d.site.zenith_limit_rad = 40.0 * deg;     /* FAST's sky coverage: zenith angles up to 40 deg */
    d.site.cable_tilt_max_rad = 14.0 * deg;   /* Tang et al. 2014 (doi 10.1155/2014/209167) */
    d.site.rotator_tilt_max_rad = 26.4 * deg; /* same */
    d.site.tilt_split = FSS_SPLIT_TENSION_CENTRE_ALL; /* assumed: every free DOF, the smallest margin largest */
    d.site.tension_min_N = 5e4;  /* assumed: a third of the nominal ~1.5e5 N (docs/assumptions.md) */
    d.site.tension_max_N = 5.4e5; /* assumed: 1670 MPa wire on 8.04e-4 m^2 = 1.34 MN, safety factor 2.5 */
    /* assumed (no published range): at 30 deg of yaw one cable of each pair passes through the
     * platform's axis (the 6-3 geometry of App. B), beyond it no positive tensions hold the yaw */
    d.site.platform_yaw_max_rad = 30.0 * deg;
    d.site.sas_tilt_max_rad = 0.0; /* assumed: the SAS's stroke is kept for the vibration compensation */

    if (preset == FSS_PRESET_PAPER) {
        /* the paper read literally: white noise of unit standard deviation per sample (Sect. 3.2),
         * Eq. (11) without pretension or gravity */
        d.wind.noise = FSS_NOISE_UNIT_VARIANCE;
        d.cable.convention = FSS_CABLE_PERTURBATION;
    } else {
        /* physical: gusts with the Davenport PSD, pretensioned cables carrying the weight */
        d.wind.noise = FSS_NOISE_PSD;
        d.wind.generator = FSS_GEN_SPECTRAL; /* exact Davenport at any mean speed */
        d.cable.convention = FSS_CABLE_PRETENSIONED;
        /* Davenport's spectrum in its standard form, with the 10 m speed (Davenport 1961) */
        d.wind.spectrum_speed = FSS_SPEED_V10;
        /* realistic operation (sources in docs/assumptions.md) */
        d.wind.relative_velocity = 1;             /* aerodynamic damping, Eq. (5) with v - u */
        d.cable.structural_damping_ratio = 0.004; /* FAST's lowest modes: >= 0.004 (Li et al., Universe 2024) */
        d.sas.servo_bandwidth_hz = 5.0;           /* assumed: hydraulic/electric Stewart servo */
        d.control.delay_s = 0.01;                 /* assumed: one control cycle of computation */
        d.sensors.pose_latency_s = 0.24;          /* FAST total stations (Zhu, Nan, Zhai, SPIE 6723, 2008) */
        d.sensors.pose_noise_m = 0.002;           /* assumed: a few mm in operation */
        d.sensors.pose_noise_rad = 1.75e-4;       /* assumed: 0.01 deg */
        d.sensors.accel_specific_force = 1;       /* a real accelerometer senses gravity through the tilt */
        d.sensors.accel_noise_mps2 = 1e-4;        /* assumed: servo accelerometer, 1e-5 m/s^2/sqrt(Hz) at 100 Hz */
        d.sensors.accel_noise_radps2 = 1e-5;
        set3(d.sensors.accel_bias_mps2, 1e-4, -1e-4, 1e-4);
        d.sensors.accel_bias_walk_mps2_per_rts = 1e-5;
        d.sensors.accel_bandwidth_hz = 30.0;
        d.sensors.gyro_noise_radps = 1e-5;
        set3(d.sensors.gyro_bias_radps, 1e-6, -1e-6, 1e-6);
        d.sensors.gyro_bias_walk_radps_per_rts = 1e-7;
    }
    if (preset == FSS_PRESET_FAST) {
        /* FAST as built, as far as published sources allow (docs/assumptions.md, "Preset fast"): the physical
         * preset's sensors, actuator and wind spectrum, and */
        /* the cabin's total mass, about 30 t (doi 10.1155/2014/813752, 10.1155/2014/716097); App. B's distribution
         * over the parts (the only one published) kept: every part's mass and inertia scaled alike */
        fss_body_def *parts[] = {&d.cabin.platform, &d.cabin.framework, &d.cabin.sas_base,
                                 &d.sas.leg_base_side, &d.sas.leg_platform_side, &d.sas.end_effector};
        double total = 0;
        for (int i = 0; i < 6; i++) total += parts[i]->mass_kg * (i == 3 || i == 4 ? 6.0 : 1.0); /* six legs */
        double k = 30000.0 / total;
        for (int i = 0; i < 6; i++) {
            parts[i]->mass_kg *= k;
            for (int a = 0; a < 3; a++)
                for (int b = 0; b < 3; b++) parts[i]->inertia_kgm2[a][b] *= k;
        }
        /* cables with mass and drag (lumped: their own modes are in the loop) */
        d.cable.model = FSS_CABLE_LUMPED;
        /* each cable runs over its tower to a motor-driven capstan (doi 10.1155/2014/813752): the drive side from
         * the tower top down to the capstan, assumed at the tower's foot: the towers are about 100 m tall (FAST
         * project pages; "more than 100 m", doi 10.1155/2014/716097) */
        for (int j = 0; j < 6; j++) d.cable.drive_length_m[j] = 100.0;
        /* the measured damping, >= 0.004 (Li et al., Universe 2024), on every mode of the whole system */
        d.cable.structural_damping_modes = FSS_DAMPING_SYSTEM;
        /* the 3-D turbulent wind on the cabin's panels and the cables; Davenport's coherence, whose cabin
         * average is close to the admittance measured on bluff bodies (Vickery's; docs/wind.md) */
        d.wind.model = FSS_WIND_FIELD;
        d.wind.coherence = FSS_COHERENCE_DAVENPORT;
        /* from the mean-wind equilibrium; statistics over the 10-min averaging period after the start-up */
        d.sim.start = FSS_START_EQUILIBRIUM;
        d.sim.stats_from_s = 300.0;
        d.sim.duration_s = 900.0;
    }
    return d;
}
