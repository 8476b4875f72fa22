/* Library-private: what a simulation may ask of the library's own controllers beyond their update
 * (fss/control.h): copy a run's state, the memory the sampled-loop analysis perturbs, the command
 * limits' count, release. A library controller's init is ctrl_object_init and its context begins
 * with its ctrl_ops (a ctrl_object); a user's controller has neither, and is run as it is. */
#ifndef FSS_CONTROL_CTRL_OPS_H
#define FSS_CONTROL_CTRL_OPS_H

#include "fss/control.h"
#include "fss/lqg.h"

typedef struct {
    void (*init)(void *ctx, const fss_model *m);
    /* the run state of src into dst, two contexts of the same design (fss_sim_copy); FSS_OK or an error */
    int (*copy)(void *dst, const void *src);
    /* its memory as the sampled-loop analysis perturbs it (fss stability): size in doubles, and copy
     * in (set = 1: x into ctx) or out */
    int (*state_size)(const void *ctx);
    void (*state_io)(void *ctx, double *x, int set);
    /* steps of this run whose command its limits changed (saturation, workspace braking) */
    long (*saturated_steps)(const void *ctx);
    /* release ctx (fss_controller_free) */
    void (*free)(void *ctx);
    /* what its estimator did with the poses of this run (NULL: it has none); out is a fss_lqg_pose_stats */
    void (*pose_stats)(const void *ctx, fss_lqg_pose_stats *out);
    /* the loop analyses' controller from now on: its steady state, any start-up transient ended (lqg: the
     * initial alignment's time-varying filter); NULL: it has none */
    void (*steady)(void *ctx);
} ctrl_ops;

/* The first member of a library controller's context. */
typedef struct {
    const ctrl_ops *ops;
} ctrl_object;

/* The init of every library controller: its ops->init. */
void ctrl_object_init(void *ctx, const fss_model *m);

/* The ops of c when it is a library controller, else NULL. */
static inline const ctrl_ops *ctrl_ops_of(const fss_controller *c)
{
    return c && c->init == ctrl_object_init && c->ctx ? ((const ctrl_object *)c->ctx)->ops : NULL;
}

#endif
