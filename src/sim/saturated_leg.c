/* The truth's saturated SAS leg, called by the actuator (actuator.h) after the servo: in a translation unit of its
 * own, a fault's path off the step's inlined code. */
#include <math.h>
#include <string.h>

#include "cabin/cabin_eval.h"
#include "math/lin6.h"
#include "math/rotation.h"
#include "sim/sim_internal.h"

/* The truth's saturated leg (sas.leg_saturated = i + 1, docs/sim.md "Faults"): its length rate L_i' cannot leave
 * [-v, v], v = sas.leg_saturation_speed_mps (0: stuck). With the executed acceleration acc = [B t_P''; B eps_P]
 * held over the step, the leg's rate at the step's end is about L_i' + h L_i'', L_i'' = J_i . acc + c_i (A.16 in
 * {B}, cabin_sas_leg_rate). Where that leaves [-v, v] (the command would push the rate past its limit), leg i
 * executes instead the acceleration that brings its rate to the limit at the step's end,
 * L_i''* = (+-v - L_i') / h (zero for a leg at its limit), d = L_i''* - L_i'', and the SAS
 * (sas.leg_saturation_response):
 * - nearest: the nearest such end-effector acceleration, the minimum-norm change in [m/s^2; rad/s^2] along J_i,
 *   acc += J_i d / |J_i|^2 (a SAS servo that knows the limit and redistributes the command over the other legs);
 * - legs: every other leg its own commanded acceleration (legs servoed each on its own, unaware of the limit;
 *   the six rows J_j form J, invertible away from the SAS's singularities): acc += J^-1 e_i d (at a singular J:
 *   as nearest).
 * A step so changed is a saturated step, an entry into saturation an event. No allocation. */
void sim_leg_saturate(fss_sim *s)
{
    const fss_sas_def *sd = &s->m->def.sas;
    int i = sd->leg_saturated - 1;
    if (i < 0 || s->st.locked || s->P.continuous) return;
    const double *y = s->st.y;
    double h = s->m->def.sim.dt_s, v = sd->leg_saturation_speed_mps;
    double BRP[3][3], J[6][6], L, Ld, c, acc[6];
    m3_store(m3_mul(rot_exp(v3_load(y + PY_SAS_RHO)), s->st.in.comp.RP0), BRP);
    if (cabin_sas_leg_rate(sd, i, y + PY_SAS_T, CM33(BRP), y + PY_SAS_V, y + PY_SAS_W, &L, &Ld, J[i], &c)) return;
    memcpy(acc, s->st.exec.a_mps2, 3 * sizeof(double));
    memcpy(acc + 3, s->st.exec.e_radps2, 3 * sizeof(double));
    double Ldd = c;
    for (int k = 0; k < 6; k++) Ldd += J[i][k] * acc[k];
    double next = Ld + h * Ldd;
    if (!(fabs(next) > v)) { /* within the limit (a NaN: left to the divergence check) */
        s->st.leg_sat_on = 0;
        return;
    }
    double d = (copysign(v, next) - Ld) / h - Ldd, dacc[6] = {0};
    int nearest = sd->leg_saturation_response == FSS_LEG_SATURATION_NEAREST;
    if (!nearest) {
        mat6 A;
        for (int j = 0; j < 6 && !nearest; j++) {
            double Lj, Ldj, cj;
            if (j != i) nearest = cabin_sas_leg_rate(sd, j, y + PY_SAS_T, CM33(BRP), y + PY_SAS_V, y + PY_SAS_W, &Lj, &Ldj, J[j], &cj) != 0;
            memcpy(A.a[j], J[j], sizeof A.a[j]);
        }
        double rhs[6] = {0};
        rhs[i] = d;
        if (!nearest && mat6_solve(&A, rhs, dacc)) nearest = 1;
    }
    if (nearest) {
        double n2 = 0;
        for (int k = 0; k < 6; k++) n2 += J[i][k] * J[i][k];
        for (int k = 0; k < 6; k++) dacc[k] = J[i][k] * d / n2;
    }
    for (int k = 0; k < 3; k++) {
        s->st.exec.a_mps2[k] += dacc[k];
        s->st.exec.e_radps2[k] += dacc[3 + k];
    }
    s->st.leg_sat_steps++;
    if (!s->st.leg_sat_on) s->st.leg_sat_events++;
    s->st.leg_sat_on = 1;
}
