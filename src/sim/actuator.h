/* The SAS actuator (docs/sim.md): the computation delay control.delay_s, the truth's transport delay
 * sas.transport_delay_s and channel gains sas.actuator_gain, the servo's first-order lag
 * sas.servo_bandwidth_hz between the controller's command and the acceleration the SAS executes, and the
 * truth's saturated leg sas.leg_saturated.
 * Included by the step's translation unit (step.c) only, so its call there stays inline. */
#ifndef FSS_SIM_ACTUATOR_H
#define FSS_SIM_ACTUATOR_H

#include <string.h>

#include "sim/sim_internal.h"

/* The command the SAS executes over this step: the controller's, control.delay_s + sas.transport_delay_s
 * late (zero before), times the channels' gains, through the servo's first-order lag of corner
 * sas.servo_bandwidth_hz, discretised exactly for a command held over the step (the executed acceleration
 * is held over the step too). A delay of k + f steps (0 < f < 1) gives the mean over the step of the held
 * commands delayed by it, (1 - f) c_(n-k) + f c_(n-k-1): the linear interpolation between the two steps. */
static inline void actuate(fss_sim *s)
{
    const fss_model *m = s->m;
    fss_sas_command c = s->st.cmd;
    int L = s->cmd_hist_n;
    long n = s->st.n;
    if (L > 1) {
        s->cmd_hist[n % L] = s->st.cmd;
        double f = m->timing.transport_frac;
        if (!(f > 0)) { /* a whole number of steps, L - 1: the command of then */
            if (n >= L - 1)
                c = s->cmd_hist[(n + 1) % L];
            else
                memset(&c, 0, sizeof c);
        } else { /* k = L - 2 whole steps and the fraction f of one more */
            static const fss_sas_command zero;
            const fss_sas_command *a = n >= L - 2 ? &s->cmd_hist[(n + 2) % L] : &zero;
            const fss_sas_command *b = n >= L - 1 ? &s->cmd_hist[(n + 1) % L] : &zero;
            for (int i = 0; i < 3; i++) {
                c.a_mps2[i] = (1 - f) * a->a_mps2[i] + f * b->a_mps2[i];
                c.e_radps2[i] = (1 - f) * a->e_radps2[i] + f * b->e_radps2[i];
            }
        }
    }
    if (s->act_gain) {
        const double *g = m->def.sas.actuator_gain;
        for (int i = 0; i < 3; i++) {
            c.a_mps2[i] *= g[i];
            c.e_radps2[i] *= g[3 + i];
        }
    }
    double fc = m->def.sas.servo_bandwidth_hz;
    if (!(fc > 0)) {
        s->st.exec = c;
    } else {
        double a = m->timing.servo_alpha;
        for (int i = 0; i < 3; i++) {
            s->st.exec.a_mps2[i] += a * (c.a_mps2[i] - s->st.exec.a_mps2[i]);
            s->st.exec.e_radps2[i] += a * (c.e_radps2[i] - s->st.exec.e_radps2[i]);
        }
    }
    if (m->def.sas.leg_saturated) sim_leg_saturate(s); /* (the servo's lag continues from the acceleration executed) */
}

#endif
