/* fss — the coupled model linearised, and the stability of the sampled closed loop.
 *
 * fss_linearize: the continuous-time plant of fss_sim (cable platform on its cables carrying
 * the feed cabin, SAS ideally servoed) about its unloaded equilibrium (nominal pose, SAS at
 * nominal, at rest, rotator at the model's angles) as x' = A x + B u, y = C x + D u, by central
 * differences of the simulation's own derivative.
 *
 * fss_closed_loop_stability: the loop exactly as fss_simulate runs it (RK4 steps of sim.dt_s,
 * pose and accelerometer sampling with their averaging, hold and latency, the controller, the
 * command held between updates), as the linear map of its augmented state over one base period
 * (the shortest whole number of steps after which the sampling pattern repeats), obtained by
 * central differences of fss_sim_step on copies of one simulation with wind and noise off.
 * Its eigenvalues z map to continuous-equivalent growth rates ln|z| / T and frequencies
 * arg(z) / (2 pi T). Every mode counts except the integrators (eigenvalues within 1e-3 of
 * z = 1: the SAS's pose and velocity, which only accumulate the command), which count only when a
 * constant wrench on the platform excites them (puts more than 1e-3 of its one-period state change
 * into their left invariant subspace, from the ordered real Schur form): then the loop drifts and is
 * a loop not stable. See docs/stability.md. */
#ifndef FSS_LINEAR_H
#define FSS_LINEAR_H

#include <stddef.h>

#include "fss/control.h"
#include "fss/model.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { FSS_LIN_NX = 24, FSS_LIN_NU = 12, FSS_LIN_NY = 18 };
/* Where each part of x, u and y starts (3 values each but the inputs' 6 and the acceleration's 6). */
enum {
    FSS_LIN_X_T = 0, FSS_LIN_X_PHI = 3, FSS_LIN_X_V = 6, FSS_LIN_X_W = 9,             /* platform */
    FSS_LIN_X_SAS_T = 12, FSS_LIN_X_SAS_RHO = 15, FSS_LIN_X_SAS_V = 18, FSS_LIN_X_SAS_W = 21, /* SAS */
    FSS_LIN_U_WRENCH = 0, FSS_LIN_U_SAS = 6,                                          /* inputs */
    FSS_LIN_Y_TERMINAL = 0, FSS_LIN_Y_POINTING = 3, FSS_LIN_Y_ACCEL = 6, FSS_LIN_Y_POSE = 12 /* outputs */
};

/* x' = A x + B u, y = C x + D u; deviations from the equilibrium x0 (SI). Row-major.
 * x: platform offset x, y, z (m), rotation vector phi (rad), velocity (m/s), angular velocity
 *    (rad/s), all global; SAS B t_P offset (m), orientation offset rho (rad), B v_P, B w_P, in {B}.
 * u: external force (N) and moment (N m) at the wind's application point, global; SAS commanded
 *    relative acceleration (m/s^2) and angular acceleration (rad/s^2), {B}.
 * y: terminal error x, y, z (m); pointing error vector z_target x z (rad, small angles);
 *    platform acceleration {a; eps} (the accelerometer's signals); platform pose offset (the
 *    pose measurement). */
typedef struct {
    double A[FSS_LIN_NX][FSS_LIN_NX], B[FSS_LIN_NX][FSS_LIN_NU];
    double C[FSS_LIN_NY][FSS_LIN_NX], D[FSS_LIN_NY][FSS_LIN_NU];
    double x0[FSS_LIN_NX]; /* the equilibrium (absolute: platform position includes its nominal) */
} fss_linear_model;

extern const char *const fss_lin_state_names[FSS_LIN_NX];
extern const char *const fss_lin_input_names[FSS_LIN_NU];
extern const char *const fss_lin_output_names[FSS_LIN_NY];

/* Linearise m (its controller is ignored: the SAS command is an input). Returns FSS_OK or an
 * error (message in err); FSS_ERR_INVALID for cable.model = lumped (its chains are not states of
 * this fixed-size model: fss_linearize_system has them). */
int fss_linearize(const fss_model *m, fss_linear_model *out, char *err, size_t errlen);

/* The 24-state model of a plant with lumped cables, their chains condensed (Guyan's reduction: the chains follow
 * the platform's pose quasi-statically, with their inertia added to the platform's; no cable modes): the model a
 * controller is designed on when its design model has lumped cables (docs/lqg.md). For straight and catenary
 * cables it is fss_linearize's. */
int fss_linearize_condensed(const fss_model *m, fss_linear_model *out, char *err, size_t errlen);

/* A linear system of any size: x' = A x + B u, y = C x + D u, row-major (A[i * nx + j]), SI. */
enum { FSS_LIN_NAME_LEN = 40 };
typedef struct {
    int nx, nu, ny;        /* nu = FSS_LIN_NU, ny = FSS_LIN_NY: fss_lin_input_names, fss_lin_output_names */
    double *A, *B, *C, *D; /* nx x nx, nx x nu, ny x nx, ny x nu */
    double *x0;            /* the equilibrium (nx values; zeros where the states are not physical, a reduced model's) */
    char (*state_names)[FSS_LIN_NAME_LEN]; /* nx names */
    int chain_nodes;       /* interior nodes per lumped cable (0: none); their states follow the 24 above */
} fss_linear_system;

/* The whole plant linearised as fss_linearize does it, for every cable model: the FSS_LIN_NX states
 * of fss_linear_model, then with cable.model = lumped the chains' node states (fss/lumped.h's
 * layout: the 6 (n - 1) interior nodes' positions, cable by cable from the anchor, then their
 * velocities; global, m and m/s, named cableJ_nodeI_x_m ... cableJ_nodeI_vz_mps), about their
 * static equilibrium with the platform at the nominal pose (as a simulation starts), in still air
 * (the chains' drag is quadratic in the relative velocity: no linear part there). For straight and
 * catenary cables A, B, C, D are fss_linearize's bit for bit. Allocates (fss_linear_system_free). */
int fss_linearize_system(const fss_model *m, fss_linear_system *out, char *err, size_t errlen);
/* Allocate a zero system (names empty, chain_nodes 0); FSS_OK or FSS_ERR_NOMEM. */
int fss_linear_system_alloc(fss_linear_system *s, int nx, int nu, int ny);
void fss_linear_system_free(fss_linear_system *s);
/* The lumped chains of s (fss_linearize_system's layout: the 24 states, then the chains' positions and velocities)
 * condensed into the 24-state model (fss_linearize_condensed). FSS_ERR_INVALID if s has no chains. */
int fss_linear_condense_chains(const fss_linear_system *s, fss_linear_model *out);
/* The same with K of the chains' fixed-interface modes kept (Craig-Bampton with the other modes' quasi-static
 * response, docs/lqg.md "Design model"): a system of 24 + 2K states, the 24 of fss_linear_model, then the modes'
 * amplitudes cable_modeJ_m (each shape scaled to a largest node displacement of 1 m) and their rates cable_modeJ_mps.
 * The K kept are those that most change the chains' static compliance seen by the platform, ordered by frequency
 * (freq_hz: K values, the platform held, or NULL). K = 0: fss_linear_condense_chains's model. Allocates
 * (fss_linear_system_free); FSS_ERR_INVALID if s has no chains or K is more than their degrees of freedom. */
int fss_linear_condense_chains_modes(const fss_linear_system *s, int K, fss_linear_system *out, double *freq_hz);
/* m linearised with its lumped chains condensed and K of their modes kept (fss_linear_condense_chains_modes); for
 * straight and catenary cables the 24-state model (K ignored). */
int fss_linearize_condensed_modes(const fss_model *m, int K, fss_linear_system *out, double *freq_hz, char *err,
                                  size_t errlen);

/* The frequency response G(j omega) = C (j omega I - A)^-1 B + D at omega (rad/s): ny x nu complex,
 * row-major, real and imaginary parts in re and im. Returns FSS_OK, FSS_ERR_SINGULAR (omega an
 * eigenvalue of A) or FSS_ERR_NOMEM. For many frequencies: fss_freqresp_create / _at reduce A to
 * Hessenberg form once (O(n^2) a frequency). */
typedef struct fss_freqresp fss_freqresp;
int fss_freqresp_create(const fss_linear_system *s, fss_freqresp **out);
int fss_freqresp_at(fss_freqresp *f, double omega_radps, double *re, double *im);
void fss_freqresp_free(fss_freqresp *f);
/* The largest singular value of an ny x nu complex matrix (re, im row-major); -1 on failure. */
double fss_complex_norm2(int ny, int nu, const double *re, const double *im);

/* Eigenvalues of the n x n row-major matrix a (real and imaginary parts, sorted by frequency,
 * then real part). Returns n, or -1 when the QR iteration fails. Allocates GSL workspaces. */
int fss_linear_eigenvalues(const double *a, int n, double *re, double *im);

/* ---- a reduced-order model for controller design (src/design/reduce.c, docs/stability.md) ----
 * G = G_k + G_s: the states the rest never drives (their rows of A have zeros outside them: the
 * SAS's pose and velocity, integrators of the command) are kept whole, G_k; the rest, which must
 * be asymptotically stable, is decoupled from them exactly (a Sylvester equation) and reduced by
 * balanced truncation (SLICOT AB09AD, square-root) or the singular perturbation approximation
 * (AB09BD, which keeps the static gain), G_s -> G_sr, with the Hankel singular values' bound
 *     ||G - G_r||_inf = ||G_s - G_sr||_inf <= 2 (sum of the discarded Hankel singular values).
 * The reduction weighs the channels in the units of u_scale and y_scale (input j counted in units
 * of u_scale[j], output i in units of y_scale[i]); the errors are in those units, the reduced
 * model is returned in SI. */
typedef enum { FSS_REDUCE_BALANCED = 0, FSS_REDUCE_SPA = 1 } fss_reduce_method;
typedef struct {
    int order;                /* states of the reduced stable part G_sr (>= 0; at most the stable part's minimal order) */
    fss_reduce_method method;
    const double *u_scale;    /* nu positive scales (NULL: 1, SI) */
    const double *y_scale;    /* ny positive scales (NULL: 1, SI) */
    double band_hz[2];        /* the band of the reported frequency-response error (0.01, 10 Hz by default) */
    int band_points;          /* log-spaced frequencies in it (400) */
} fss_reduce_opts;

typedef struct {
    fss_linear_system sys;    /* the reduced model (SI): the n_kept states kept whole first (their own names and
                                 equilibrium), then the reduced stable part's order states ("reduced_K") */
    int n_kept, n_stable, order; /* kept whole; the full model's stable part; its reduced order */
    double *hsv;              /* n_stable Hankel singular values of the (scaled) stable part, decreasing */
    double error_bound;       /* 2 sum of hsv[order..]: ||G - G_r||_inf can be no larger (scaled) */
    double hinf_error;        /* ||G - G_r||_inf (scaled, every frequency; SLICOT AB13DD) */
    double hinf_error_hz;     /* where it peaks */
    double hinf_stable;       /* ||G_s||_inf of the full stable part (scaled): the error's reference */
    double band_error;        /* the largest singular value of G(j w) - G_r(j w) over the band's frequencies (scaled) */
    double band_error_hz;
    double band_full;         /* that of G_s(j w) over them (the stable part's gain, the reference in the band) */
} fss_reduced_model;

void fss_reduce_opts_init(fss_reduce_opts *o);
/* The engineering units the CLI weighs the channels in (docs/stability.md): inputs 1 kN, 1 kN m,
 * 1 m/s^2, 1 rad/s^2; outputs 1 mm, 1 mrad (terminal, pointing, pose), 1 m/s^2, 1 rad/s^2. */
void fss_reduce_scales_engineering(double u_scale[FSS_LIN_NU], double y_scale[FSS_LIN_NY]);
/* Reduce full (fss_linearize_system's; any system with nu, ny as its own). Allocates out
 * (fss_reduced_model_free). FSS_ERR_INVALID (with the message) when the part left is not stable or
 * an option is out of range, FSS_ERR_NOCONV when SLICOT fails. */
int fss_reduce(const fss_linear_system *full, const fss_reduce_opts *opts, fss_reduced_model *out, char *err,
               size_t errlen);
void fss_reduced_model_free(fss_reduced_model *r);

/* The reduced model's modes: each eigenvalue of red's A with a positive imaginary part, matched to
 * the nearest eigenvalue of full's A, which is labelled as fss_modes / fss_lumped_modes label it
 * (lumped cables: "cable J in-plane", ..., "platform b"; otherwise "platform"). cable = 1 for a
 * cable mode. Returns the number of modes written (<= max), or a negative status. */
typedef struct {
    double frequency_hz, damping_ratio; /* of the reduced model's mode */
    double full_frequency_hz;           /* of the full model's nearest */
    double full_damping_ratio;
    int cable;
    char label[40];
} fss_reduced_mode;
int fss_reduced_modes(const fss_model *m, const fss_linear_system *full, const fss_linear_system *red, int max,
                      fss_reduced_mode *modes, char *err, size_t errlen);

/* One eigenvalue of the sampled loop's one-period map. */
typedef struct {
    double z_re, z_im;         /* eigenvalue of the map */
    double growth_rate_per_s;  /* ln|z| / T (0 for an integrator) */
    double frequency_hz;       /* |arg z| / (2 pi T) */
    double damping_ratio;      /* -sigma / sqrt(sigma^2 + omega^2); 1 for z = 0, 0 for an integrator */
    int excited;               /* counts for stability: every mode but an unexcited integrator */
    int integrator;            /* |z - 1| < 1e-3: an integrator (growth reported 0 if |z - 1| < 1e-6) */
} fss_loop_mode;

typedef struct {
    int stable;                    /* every excited mode decays and no excited integrator */
    double max_growth_rate_per_s;  /* largest growth rate of an excited mode (1/s) */
    double critical_frequency_hz;  /* its frequency */
    double critical_damping_ratio; /* its damping ratio */
    double efold_s;                /* 1 / |max_growth_rate_per_s|: e-folding time of growth (unstable) or decay */
    double period_s;               /* the map's base period T */
    int steps_per_period;
    int n;                         /* dimension of the augmented loop state (number of modes) */
    int n_excited;                 /* modes that count */
    int excited_integrators;       /* of which integrators (then the loop is not stable: it drifts) */
    double integrator_excitation;  /* largest share of a platform wrench's state change in the integrators */
    fss_loop_mode *modes;          /* n modes: the excited ones first, each group by growth rate, descending */
} fss_stability;

/* The stability of m's sampled closed loop (control.kind none | kinematic | dynamic | lqg) about the
 * unloaded equilibrium in still air (with cable.model = lumped the chains' node states are part of
 * the loop state, after the plant's 24). Allocates out->modes (free with fss_stability_free).
 * Returns FSS_OK, FSS_ERR_INVALID (sampling rates without a common period within 1e4 steps;
 * control.kind = user: see fss_loop_stability), or an error. */
int fss_closed_loop_stability(const fss_model *m, fss_stability *out, char *err, size_t errlen);
/* The same for the loop of the truth model's plant, sensors and actuator with the controller c,
 * designed on another model (fss_model_controller of a design model, fss_lqg_controller) or the user's:
 * a controller that is not a built-in law needs the state callbacks of fss/control.h (else
 * FSS_ERR_INVALID naming it). The truth's sensor noise is off (the controller, designed already, keeps
 * what it assumed). c is run (its memory changed) and must not be running elsewhere meanwhile. */
int fss_loop_stability(const fss_model *truth, const fss_controller *c, fss_stability *out, char *err, size_t errlen);
/* The loop of truth with the controller designed on design (fss_model_controller): design NULL, truth
 * itself or a model of the same hash give fss_closed_loop_stability(truth) (the same bits), any other
 * fss_loop_stability with design's own controller. */
int fss_design_stability(const fss_model *truth, const fss_model *design, fss_stability *out, char *err, size_t errlen);
void fss_stability_free(fss_stability *st);

#ifdef __cplusplus
}
#endif
#endif
