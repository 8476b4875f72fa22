/* The model-based controller control.kind = lqg (docs/lqg.md), for embedding in a real-time loop
 * as well as inside fss_sim: create it for a model, then call its fss_controller's update once per
 * control tick with the sensors' readings (fss_measurement); no allocation after fss_lqg_create.
 *
 * Design (once, by fss_lqg_create; fss_model_controller of fss/design.h for the model's own): the
 * coupled plant from fss_linearize (platform on its cables carrying the cabin, SAS commanded
 * relative acceleration as input, its reaction on the cabin included), sampled with a zero-order hold at sim.dt_s, extended by the SAS servo's first-order
 * lag, the computation delay and a slow wind-force state; an LQR on that sampled model from the
 * discrete Riccati equation (SLICOT SB02OD) with the weights control.lqg.*.
 * Estimator (every step): a Kalman filter on the sampled platform model with the wind force and
 * the accelerometer and gyro biases as random-walk states, fusing the accelerometer (specific
 * force with the tilt's gravity), the rate gyro and the pose measurement, which arrives
 * sensors.pose_latency_s late: the filter keeps its estimates, covariances and inputs of the last
 * latency and re-runs them from the measurement's time when a pose arrives (exact for the linear
 * filter). The SAS's own state comes from its encoders. Everything the controller assumes (step
 * counts of the latency and the delay, the servo lag, noise levels, limits) comes from the model it
 * was designed for, whatever the model of the simulation that runs it. */
#ifndef FSS_LQG_H
#define FSS_LQG_H

#include <stddef.h>

#include "fss/control.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct fss_lqg fss_lqg;

/* The weights of a model's model-based controller: control.robust for control.kind = robust, else
 * control.lqg (the one runtime designs either from its block). */
static inline const fss_lqg_def *fss_lqg_weights(const fss_model_def *d)
{
    return d->control.kind == FSS_CONTROL_ROBUST ? &d->control.robust : &d->control.lqg;
}

/* estimator state: platform 12, wind force 3, accel bias 3, gyro bias 3, previous v 3, the
 * accelerometer's and the gyro's anti-alias filter states 3 + 3 (then any cable modes of the design model) */
enum { FSS_LQG_NE = 30 };

/* Design the controller for m (linearise, sample, solve the Riccati equation) and allocate its
 * state. Returns FSS_OK or an error with a message naming the field. */
int fss_lqg_create(const fss_model *m, fss_lqg **out, char *err, size_t errlen);
void fss_lqg_free(fss_lqg *c);
/* Copy the run state of src into dst (both designed for the same model). */
int fss_lqg_copy(fss_lqg *dst, const fss_lqg *src);
/* The same between two designs of the same layout (estimate, covariances, command memory): a tracking run
 * hands its controller from one scheduled design to the next (the states are deviations in both). */
int fss_lqg_transfer(fss_lqg *dst, const fss_lqg *src);
/* The controller (its ctx is c). */
fss_controller fss_lqg_controller(fss_lqg *c);

/* The design: LQR state dimension nz, the gain K (6 x nz, row-major), and the closed loop
 * Phi - Gamma K of the sampled design model (nz x nz). Pointers into c. */
int fss_lqg_design(const fss_lqg *c, const double **K, const double **Phi, const double **Gamma);
/* The estimator's current state (FSS_LQG_NE values, see above; with a design model's cable modes kept,
 * control.*.design_cable_modes = K, then the K modes' amplitudes and the K rates: fss_lqg_estimate_size). */
const double *fss_lqg_estimate(const fss_lqg *c);
int fss_lqg_estimate_size(const fss_lqg *c);
/* Steps of this run whose command the limits (saturation, workspace braking) changed. */
long fss_lqg_saturated_steps(const fss_lqg *c);

/* What the estimator did with the poses of this run (docs/lqg.md, "Late and lost poses"). A pose is fused at
 * its measurement time (fss_measurement.pose_time_s, to the step) when that lies within the estimator's history
 * (the design's sensors.pose_latency_s plus control.lqg.latency_margin_s), in any order (the newer poses fused
 * already are fused again in the re-run from it); otherwise it is dropped, never silently. */
typedef struct {
    long received;           /* poses given to the controller (fss_measurement.pose_new) */
    long fused;              /* fused at their measurement time */
    long late;               /* of the fused, older than the design latency */
    long dropped;            /* not fused: older than the history (or a second pose of one step) */
    long before_start;       /* not fused: taken before the run's start (t < 0) */
    double fusion_lost_s;    /* time with the newest fused pose older than the history plus one pose period (a
                                pose the estimator could have fused did not come) */
    double fusion_gap_max_s; /* the largest age of the newest fused pose over the run (the run's start counts as
                                a fused pose: the filter starts on its prior) */
    /* the initial alignment (control.*.alignment_max_s; docs/lqg.md): the time it took (NAN: none, or not ended),
     * and the biases it found then */
    double alignment_s;
    double alignment_accel_bias_mps2[3], alignment_gyro_bias_radps[3];
    /* the leg monitor (control.*.leg_fault_detection; docs/lqg.md, "A stuck leg"): the SAS leg it declared limited
     * (1..6; 0: none), when (NAN: none), and that leg's speed limit as it measured it (NAN: none) */
    int leg_fault_detected;
    double leg_fault_detected_at_s;
    double leg_fault_limit_mps;
    double leg_shortfall_max_s; /* the longest net time a leg fell short (declared at leg_fault_persistence_s; NAN: off) */
} fss_lqg_pose_stats;
void fss_lqg_pose_stats_get(const fss_lqg *c, fss_lqg_pose_stats *out);

/* The controller's memory for the sampled-loop analysis (fss stability, fss margins): estimate, executed and
 * delayed commands, the newest L + 1 history slots' estimates, inputs and inertial samples (its covariances are
 * not state: they follow from the sampling pattern alone; the pose counts are statistics). The memory is that of
 * the design's timing (poses in order at the design latency: the marks of fused poses and the slots older than
 * the latency are then read by no coming pose). set = 1: x into c; 0: c into x. */
int fss_lqg_state_size(const fss_lqg *c);
void fss_lqg_state_io(fss_lqg *c, double *x, int set);

#ifdef __cplusplus
}
#endif
#endif
