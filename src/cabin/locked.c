/* The locked cabin as linear maps (see cabin/cabin_eval.h): SAS and A-B rotator fixed relative
 * to the cable platform, so the inverse dynamics of Sect. 5.2 is linear in the platform's
 * acceleration, the products of its angular velocity, and gravity, all in {C}. */
#include <stdlib.h>
#include <string.h>

#include "cabin/cabin_eval.h"
#include "cabin/cabin_internal.h"

static void outputs(const fss_cabin_forces *f, double y[CABIN_LOCKED_NOUT])
{
    memcpy(y, f->F_N, 6 * sizeof(double));
    y[6] = f->TA_Nm;
    y[7] = f->TB_Nm;
}

/* the six products of w: the inertial forces are w_i w_j Q_ij summed, Q symmetric */
static void w_products(v3 w, double q[6])
{
    q[0] = w.x * w.x;
    q[1] = w.y * w.y;
    q[2] = w.z * w.z;
    q[3] = w.x * w.y;
    q[4] = w.x * w.z;
    q[5] = w.y * w.z;
}

int cabin_locked_init(const fss_model *m, const fss_cabin_motion *rel, cabin_locked *L)
{
    memset(L, 0, sizeof *L);
    fss_model *m0 = malloc(sizeof *m0);
    if (!m0) return FSS_ERR_NOMEM;
    *m0 = *m;
    fss_cabin_motion mo = *rel;
    memset(mo.tC_m, 0, sizeof mo.tC_m);
    memset(mo.RC, 0, sizeof mo.RC);
    for (int i = 0; i < 3; i++) mo.RC[i][i] = 1.0;
    fss_cabin_kin k;
    fss_cabin_forces f;
    double y0[CABIN_LOCKED_NOUT], y[CABIN_LOCKED_NOUT];
    int st = fss_cabin_kinematics(m, &mo, &k);
    if (st) goto done;
    /* geometry and mass properties in {C} */
    memcpy(L->terminal_m, k.tP_m, sizeof L->terminal_m);
    memcpy(L->RP, k.RP, sizeof L->RP);
    memcpy(L->L_m, k.L_m, sizeof L->L_m);
    fss_cabin_kin_reaction_inertia(&k, L->reaction);
    L->mass_kg = L->reaction[0][0];
    L->moment_kgm[0] = L->reaction[5][1]; /* its block [c]x (moment rows, force columns): c = sum m r */
    L->moment_kgm[1] = L->reaction[3][2];
    L->moment_kgm[2] = L->reaction[4][0];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) L->inertia_kgm2[i][j] = L->reaction[3 + i][3 + j];
    /* the linear maps: inputs one at a time, gravity off except for the gravity columns */
    memset(m0->def.gravity_mps2, 0, sizeof m0->def.gravity_mps2);
    st = fss_cabin_inverse_dynamics(m0, &mo, &f); /* zero input: zero forces, up to rounding */
    if (st) goto done;
    outputs(&f, y0);
    for (int c = 0; c < CABIN_LOCKED_NU; c++) {
        fss_cabin_motion mc = mo;
        if (c < 3) {
            mc.aC_mps2[c] = 1.0;
        } else if (c < 6) {
            mc.eC_radps2[c - 3] = 1.0;
        } else if (c < 12) {
            static const int pair[6][2] = {{0, 0}, {1, 1}, {2, 2}, {0, 1}, {0, 2}, {1, 2}};
            mc.wC_radps[pair[c - 6][0]] = 1.0;
            mc.wC_radps[pair[c - 6][1]] = 1.0; /* (e_i + e_j): Q_ii + Q_jj + 2 Q_ij */
        } else {
            m0->def.gravity_mps2[c - 12] = 1.0;
        }
        st = fss_cabin_inverse_dynamics(m0, &mc, &f);
        memset(m0->def.gravity_mps2, 0, sizeof m0->def.gravity_mps2);
        if (st) goto done;
        outputs(&f, y);
        for (int r = 0; r < CABIN_LOCKED_NOUT; r++) L->G[c][r] = y[r] - y0[r];
    }
    /* off-diagonal products: Q_ij w_i w_j appears twice in the sum, and the (e_i + e_j) run holds Q_ii + Q_jj */
    for (int r = 0; r < CABIN_LOCKED_NOUT; r++) {
        double d[3] = {L->G[6][r], L->G[7][r], L->G[8][r]};
        L->G[9][r] -= d[0] + d[1];
        L->G[10][r] -= d[0] + d[2];
        L->G[11][r] -= d[1] + d[2];
    }
done:
    free(m0);
    return st;
}

typedef double f2 __attribute__((vector_size(16)));
static inline f2 ld2(const double *a) /* two consecutive doubles (unaligned) */
{
    f2 r;
    memcpy(&r, a, sizeof r);
    return r;
}

void cabin_locked_forces(const cabin_locked *L, const double R_[3][3], const double w_radps[3], const double acc[6],
                         const double g_mps2[3], double F_N[6], double *TA_Nm, double *TB_Nm, double Fg_N[6])
{
    m3 R = m3_load(R_);
    double u[CABIN_LOCKED_NU], y[CABIN_LOCKED_NOUT];
    v3_store(m3_tmulv(R, v3_load(acc)), u);
    v3_store(m3_tmulv(R, v3_load(acc + 3)), u + 3);
    w_products(m3_tmulv(R, v3_load(w_radps)), u + 6);
    v3_store(m3_tmulv(R, v3_load(g_mps2)), u + 12);
    /* y = G u and the gravity columns' part: each output's sum over c in order, two outputs at a
     * time (a lane per output: the same operations as a sum per output) */
    f2 y01 = {0, 0}, y23 = y01, y45 = y01, y67 = y01, g01 = y01, g23 = y01, g45 = y01;
    for (int c = 0; c < 12; c++) {
        f2 uc = {u[c], u[c]};
        y01 += ld2(L->G[c]) * uc, y23 += ld2(L->G[c] + 2) * uc, y45 += ld2(L->G[c] + 4) * uc, y67 += ld2(L->G[c] + 6) * uc;
    }
    for (int c = 12; c < CABIN_LOCKED_NU; c++) { /* the gravity columns, also summed alone */
        f2 uc = {u[c], u[c]}, c01 = ld2(L->G[c]) * uc, c23 = ld2(L->G[c] + 2) * uc, c45 = ld2(L->G[c] + 4) * uc;
        y01 += c01, y23 += c23, y45 += c45, y67 += ld2(L->G[c] + 6) * uc;
        g01 += c01, g23 += c23, g45 += c45;
    }
    f2 yv[4] = {y01, y23, y45, y67}, gv[3] = {g01, g23, g45};
    memcpy(y, yv, sizeof y);
    memcpy(F_N, y, 6 * sizeof(double));
    memcpy(Fg_N, gv, 6 * sizeof(double));
    *TA_Nm = y[6];
    *TB_Nm = y[7];
}
