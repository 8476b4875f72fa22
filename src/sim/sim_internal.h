/* The simulation's insides (fss/sim.h), shared by its files: sim.c (create, inputs, copy, summary),
 * step.c (one step: integrate, sense, control, actuate, record; with inputs.h, sensors.h,
 * actuator.h, record.h in its translation unit), loop.c (the sampled loop's state for the
 * stability analysis). Not part of the public API. */
#ifndef FSS_SIM_INTERNAL_H
#define FSS_SIM_INTERNAL_H

#include <gsl/gsl_rng.h>
#include <stdatomic.h>

#include "control/ctrl_ops.h"
#include "fss/cable.h"
#include "fss/sim.h"
#include "fss/wind.h"
#include "plant/plant.h"
#include "sim/series.h"
#include "sim/sim_hooks.h"
#include "sim/track.h"

/* Everything a run changes that is a plain value (no pointer): copied as one block by fss_sim_copy.
 * What a run changes beyond it lives in the arena (pose history, delayed commands, lumped chains),
 * the wind generator and the RNG, each copied whole. */
typedef struct {
    long n;                  /* steps taken */
    double y[PY_N];          /* the plant's rigid state (plant.h); the lumped chains' in the arena (yc) */
    plant_in in;             /* the plant's inputs at the last evaluation: rotator, frames, winches, gust */
    int locked;              /* the cabin is evaluated as locked (plant_lock: control none, constant rotator) */
    fss_builtin_ctx bctx;    /* the memory of a built-in law, run in the simulation's own copy */
    fss_sas_command cmd;     /* the controller's last command */
    fss_sas_command exec;    /* the command the SAS executes: cmd after the computation delay and the servo lag */
    /* sensors (sensors.h) */
    double acc_bias[6];      /* accelerometer and gyro biases (random walks) */
    double sens_filt[9];     /* anti-alias filter states: accelerometer, angular accelerometer, gyro */
    int sens_filt_started;
    long next_pose_k, next_accel_k;
    double v_prev[6];        /* platform {v; w} at the previous accelerometer sample (average sampling) */
    double t_prev;
    /* the truth's pose imperfections (sensors.h): the Gauss-Markov errors and the time of the last pose
     * sample, the dropout chain (1: in a burst of lost samples), the poses taken and not yet delivered
     * (the jitter's queue, in the arena), the counts of the run */
    double pose_gm[6], t_pose_prev;
    int pose_gm_started, pose_in_burst, pose_pending;
    long poses_sampled, poses_lost, poses_delivered;
    /* the truth's faults (docs/sim.md, "Faults"): the pose outage (sensors.h: 1 once a sample was lost to it; its
     * windows that happened, the samples lost to them) and the saturated leg (actuator.h: 1 while limited; the
     * steps limited, the entries into the limit) */
    int pose_outage_seen, leg_sat_on;
    long pose_outage_events, poses_lost_outage, leg_sat_steps, leg_sat_events;
    fss_measurement meas;
    /* inputs (inputs.h) */
    double wind_force;       /* the wind force of this step (N, along wind.direction) */
    int wind_is_speed;       /* the measured wind series is a speed */
    double ref[FSS_TRK_NCOL], ref_d[FSS_TRK_NCOL], ref_dd[FSS_TRK_NCOL]; /* the plan now, its rates (tracking) */
    /* evaluations and the record */
    eval_out ev, ev2;        /* the record's (each step's first) evaluation; the other stages' */
    fss_sim_record rec;
    int detail;              /* 1: compute the feedback force for every record */
    /* statistics (record.h) */
    double F0[6];
    long ns;
    double sum_e2, sum_exyz2[3], sum_p2, max_e, max_p, max_off, max_off_xyz[3], max_sas, max_F, max_dF;
    long slack_steps, limit_steps, limit_kind_steps[3];
    double first_limit_at[3];
    double max_winch_v, max_winch_a, min_T, max_T; /* the winches and cable tensions */
    int stopped, diverged, diverged_reason;
    double diverged_at;
} sim_state;

/* The 3-D wind field of a run (wind.model = field): generated once by fss_sim_create, immutable, shared by
 * the copies of a simulation (fss_sim_copy takes a reference) and freed with the last of them. */
typedef struct {
    fss_wind_field *f;
    atomic_int refs;
} sim_field;

struct fss_sim {
    /* set up at create, the same for every simulation of the model (not copied) */
    const fss_model *m;
    fss_plant P;             /* the equations of motion (src/plant/) */
    fss_controller ctrl;     /* (a built-in law's ctx: st.bctx) */
    const ctrl_ops *ctrl_ops; /* a library controller's services (ctrl_ops.h), else NULL */
    int own_ctrl;            /* fss_sim_free releases the controller (fss_model_sim_create's) */
    int hist_n;              /* pose history for the measurement latency: pose_latency_steps + 1 */
    int cmd_hist_n;          /* commands of the last control.delay_s and sas.transport_delay_s (ring; 1: no delay) */
    int pose_queue_n;        /* capacity of the jitter's queue of poses taken, not yet delivered (0: no jitter) */
    /* the truth's sensor and actuator imperfections, set up at create (sensors.h, actuator.h): the triads'
     * diag(scale) exp([theta]x)^T where one is not ideal, the channels' gains where one is not 1 */
    int triad_a, triad_g, act_gain;
    double Ma[3][3], Mg[3][3];
    /* owned objects, each copied whole */
    fss_wind_gen *wind;
    sim_field *field;        /* wind.model = field: the run's 3-D field (shared), else NULL */
    gsl_rng *rng;            /* sensor noise */
    gsl_rng *rng_imp;        /* the truth's pose imperfections (Gauss-Markov error, dropouts, jitter): a stream of
                                their own, so that rng draws the same noise whether they act or not */
    fss_series wind_series;  /* a measured wind replacing the generator (n = 0: none) */
    fss_series ab;           /* A-B rotator trajectory {thA, thA', thA'', thB, thB', thB''} (n = 0: constant) */
    fss_series trk;          /* the planned path (fss_sim_set_track, docs/tracking.md; n = 0: none) */
    /* the arena: one allocation of arena_n doubles, copied whole; the pointers into it */
    double *arena;
    size_t arena_n;
    double (*hist)[6];       /* [hist_n] the pose history (ring) */
    fss_sas_command *cmd_hist; /* [cmd_hist_n] the delayed commands (ring) */
    double (*pose_queue)[8];   /* [pose_queue_n] poses taken, not yet delivered: measurement step, delivery step,
                                  Gauss-Markov errors (6); the first pose_pending in use */
    /* lumped cables (P.lumped, P.nc doubles a chain state): their state yc, advanced by the same RK4
     * stages as y, the stage's state yct and the stages' derivatives kc. An evaluation reads yc_stage
     * and writes the chains' derivative to dyc_stage (set before each stage). NULL otherwise. */
    double *yc, *yct, *kc[4];
    const double *yc_stage;
    double *dyc_stage;
    /* the run's state */
    sim_state st;
};

/* The truth's saturated leg (saturated_leg.c): limits s->st.exec, the acceleration the SAS executes over this step,
 * where sas.leg_saturated's leg would pass its speed limit, and counts it. */
void sim_leg_saturate(fss_sim *s);

#endif
