/* Library-private: the lqg controller's runtime state (fss/lqg.h), shared by its runtime
 * (src/control/lqg.c: the Kalman filter with its delayed poses, the LQR, the command limits) and
 * its offline design (src/design/lqg_design.c: the plant linearised and sampled, the Riccati
 * equation, the estimator's model), which fills the matrices the runtime reads. */
#ifndef FSS_CONTROL_LQG_INTERNAL_H
#define FSS_CONTROL_LQG_INTERNAL_H

#include <math.h>
#include <string.h>

#include "control/ctrl_ops.h"
#include "fss/linear.h"
#include "fss/lqg.h"
#include "fss/model.h"

/* NE, NXM: the storage for the largest estimator and LQR plant state (c->ne, c->nx: this design's) */
enum { NX = FSS_LIN_NX, NM_MAX = FSS_LQG_MAX_CABLE_MODES, NE = FSS_LQG_NE + 2 * NM_MAX, NXM = NX + 2 * NM_MAX };
enum { NU = 6, NKNOWN = 18, MAX_DELAY_STEPS = 10 };
/* estimator state layout: the 30 of fss/lqg.h, then the design model's cable modes (c->nm) and their rates */
enum { E_POSE = 0, E_V = 6, E_W = 9, E_F = 12, E_BA = 15, E_BG = 18, E_VPREV = 21, E_FA = 24, E_FG = 27, E_CORE = 24,
       E_Q = FSS_LQG_NE };

typedef struct {
    double xh[NE], *P; /* posterior after this step's inertial samples (and earlier poses); P: ne x ne, the slot's
                          own block of its ring's pool (kf_slots_copy keeps it so) */
    double known[NKNOWN];      /* SAS state (12) and the acceleration it executed over this step (6) */
    double ya[3], yg[3];
    int accel_new;
    double yp[6];  /* the pose taken at this step, when one was fused here (pose_in) */
    int pose_in;
} kf_slot;

struct fss_lqg {
    const ctrl_ops *ops; /* first: a library controller (ctrl_ops.h) */
    const fss_model *m;
    const fss_lqg_def *w; /* its weights: control.lqg (kind lqg) or control.robust (kind robust) */
    double T;          /* sim.dt_s: the design and filter period */
    int nd;            /* computation delay in steps */
    double alpha;      /* servo lag per step: e <- e + alpha (c - e) */
    int L;             /* pose latency in steps (the design's) */
    int Lb;            /* the history's length in steps: the latency and control.lqg.latency_margin_s */
    int nz;            /* LQR state: plant nx, executed command 6, delayed commands 6 nd, wind force 3, and with
                          integral action (ni = 3) the integral of the measured terminal position 3 */
    int ni;            /* integral states: 3 (w->integral_time_s > 0) or 0 */
    int nm;            /* the design model's cable modes (w->design_cable_modes for lumped cables, else 0) */
    int nx;            /* the design model's states: 24 + 2 nm (the modes' amplitudes, then their rates) */
    int ne;            /* the estimator's states: FSS_LQG_NE + 2 nm */
    double Ct[3][NX];  /* the terminal position's rows of the linear model (over the platform and SAS poses) */
    double *K, *Phi, *Gam, *PhiCl; /* LQR gain (6 x nz), design model, closed loop */
    /* estimator model */
    double F[NE * NE], G[NE * NKNOWN], Q[NE * NE];
    int f_nzn[NE];                /* F's sparsity: the non-zero columns of each row (cov_predict) */
    unsigned char f_nz[NE][NE];
    double Ha[3][NE], Hg[3][NE];
    double ra, rg, rp[6];
    double g_add[3]; /* added to the specific force: +g (0 without specific force) */
    /* run state */
    long n;
    double xh[NE], P[NE * NE];
    double e_prev[NU], cbuf[MAX_DELAY_STEPS][NU];
    double xi[3];      /* the integral of the measured terminal position (m s) */
    double yp_held[6]; /* the newest pose fused (its value until the next: the integral's reading) */
    long align_max;    /* initial alignment: its longest, in steps (0: none) */
    int aligning;      /* 1 while the time-varying filter of the alignment runs */
    long align_steps;  /* the steps it took (-1: not ended) */
    double align_b[6]; /* the biases it found: accelerometer 3, gyro 3 */
    kf_slot *hist; /* Lb + 1 slots (a ring; the sampled-loop analysis sees the newest L + 1, the only ones
                      on-time poses reach) */
    kf_slot *hist0; /* the preconditioned history (covariances) a run starts from */
    double *histP, *hist0P; /* their covariances' pools: (Lb + 1) ne x ne each */
    double P0[NE * NE];
    /* the filter's periodic steady-state gains (6 scalar updates of NE each): forward steps by phase
     * of the pose period, the pose update, the re-run steps after it */
    int pose_steps, frozen, recording;
    long saturated; /* steps whose command the limits changed (since lqg_init) */
    /* the poses of this run (since lqg_init; fss_lqg_pose_stats): the measurement step of the newest fused
     * (-1: none), the counts, the steps its age reached the history plus a pose period, the largest age */
    long s_fused, n_received, n_fused, n_late, n_dropped, n_before, lost_steps, age_max;
    double t_resp;  /* the command's response time: one step, the delay, the servo's time constant */
    /* the leg monitor (w->leg_fault_detection; docs/lqg.md, "A stuck leg"): each SAS leg's length rate from the
     * encoders against what the executed command should give it; a leg declared limited is then held */
    int leg_mon;                 /* 1: on */
    double leg_RP0[3][3];        /* the design's nominal B R_P (sas.nominal_angles_rad) */
    int leg_have;                /* the previous step's rates and expected accelerations are set */
    double leg_ld[6];            /* each leg's length rate at the previous step (m/s) */
    double leg_a[6];             /* its length acceleration expected there from the command executed since (m/s^2) */
    double leg_e[NU];            /* the command executed over the coming step with the design model's own delay */
    int leg_d0;                  /* that delay in steps (m->timing.delay_steps; at most nd) */
    double leg_t[6];             /* how long it has fallen short (s; counts down while it does not) */
    double leg_vmax[6];          /* the largest |rate| while it fell short (m/s): its limit when declared */
    double leg_tmax;             /* the largest leg_t of the run (s): how near a declaration came */
    int leg_fault;               /* 0, or the leg declared limited (1..6) */
    long leg_fault_n;            /* the step it was declared at */
    double leg_limit_mps;        /* its speed limit as measured */
    double leg_J[6][6], leg_c[6], leg_L[6]; /* this step's maps J_i, c_i (design frame) and rates (scratch) */
    double *Kf, *Kp, *Kr;
    double tmp[NE * NE];
};

/* n slots of src into dst, each with its covariance (ne x ne) copied into dst's own block */
static inline void kf_slots_copy(kf_slot *dst, const kf_slot *src, int n, int ne)
{
    for (int k = 0; k < n; k++) {
        double *P = dst[k].P;
        dst[k] = src[k];
        dst[k].P = P;
        memcpy(P, src[k].P, sizeof(double) * (size_t)ne * (size_t)ne);
    }
}
/* n slots zeroed, their covariances too */
static inline void kf_slots_clear(kf_slot *h, int n, int ne)
{
    for (int k = 0; k < n; k++) {
        double *P = h[k].P;
        memset(&h[k], 0, sizeof h[k]);
        h[k].P = P;
        memset(P, 0, sizeof(double) * (size_t)ne * (size_t)ne);
    }
}

/* The weights of the model's model-based controller (fss_lqg_weights of fss/lqg.h). */
static inline const fss_lqg_def *lqg_weights_of(const fss_model_def *d) { return fss_lqg_weights(d); }
/* The computation delay its design assumes, in steps: control.delay_s's, or the longer w->design_delay_s. */
static inline int lqg_design_delay_steps(const fss_model *m, const fss_lqg_def *w)
{
    int n = (int)floor(w->design_delay_s / m->def.sim.dt_s + 0.5);
    return n > m->timing.delay_steps ? n : m->timing.delay_steps;
}

/* Run the filter's covariance to its periodic steady state (the last step of the design): the
 * update on zero data with the sampling pattern of the run, for a whole number of pose periods and
 * history lengths; the run then starts with these covariances and gains (lqg.c). */
void lqg_precondition(fss_lqg *c);
/* The pose counts of a fresh run (no pose fused yet). */
void lqg_pose_stats_reset(fss_lqg *c);
/* The minimum-norm change of u (6: [m/s^2; rad/s^2]) along J that makes J . u = want: u += J (want - J . u) / |J|^2
 * (the leg monitor's reconfiguration, docs/lqg.md "A stuck leg"; J = 0: u unchanged). */
void lqg_leg_project(const double J[6], double want, double u[6]);
/* Its services to a simulation (set as c->ops by the design). */
extern const ctrl_ops lqg_ctrl_ops;

#endif
