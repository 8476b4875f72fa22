/* Feed-cabin kinematics and Newton-Euler inverse dynamics (Sect. 5, App. A), checked
 * against formulations written here independently of src/cabin:
 *  - statics by the Jacobian transpose (closed-form twist maps of every mass centre);
 *  - virtual work with position Jacobians by complex-step differentiation, fixed and
 *    moving base, on random smooth trajectories;
 *  - power balance d/dt(KE + PE) = actuator + drive + interface power;
 *  - invariances (constant base acceleration == changed gravity; rotated world);
 *  - kinematics against finite differences in time; forward vs inverse kinematics;
 *  - the cabin's wrench on the platform against a d'Alembert sum; its affine dependence
 *    on the platform acceleration; the reaction inertia against the composite. */
#include <complex.h>
#undef I /* complex.h's I would clash with inertia names; use CI */
#define CI _Complex_I
#include <stdint.h>
#include <string.h>

#include "cabin/cabin_eval.h"
#include "fss/fss.h"
#include "math/lin6.h"
#include "math/rotation.h"
#include "test.h"

/* m3_load of a non-const array (ISO C before C2X needs the cast) */
#define M3(a) m3_load((const double(*)[3])(a))

static int sanitized(void) { return getenv("FSS_SANITIZED") != NULL; }

/* ---- deterministic random numbers (splitmix64) ---- */
static uint64_t rng_state = 0x9e3779b97f4a7c15ULL;
static double urand(void) /* in [0, 1) */
{
    uint64_t z = (rng_state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return (double)(z >> 11) * 0x1.0p-53;
}
static double srand1(double a) { return a * (2.0 * urand() - 1.0); }
static v3 rand_unit(void)
{
    v3 u;
    do u = v3_make(srand1(1), srand1(1), srand1(1));
    while (v3_norm(u) < 0.1 || v3_norm(u) > 1);
    return v3_unit(u);
}

static fss_model make_model(const double *gravity)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    if (gravity) memcpy(d.gravity_mps2, gravity, sizeof d.gravity_mps2);
    fss_model m;
    char err[256];
    int st = fss_model_init(&m, &d, err, sizeof err);
    if (st) {
        fprintf(stderr, "model: %s\n", err);
        exit(1);
    }
    return m;
}

/* ---- smooth trajectories with exact derivatives ---- */
typedef struct { double c, a[2], w[2], p[2]; } sig; /* x(t) = c + sum a sin(w t + p) */
static void sig_eval(const sig *s, double t, double x[3])
{
    x[0] = s->c;
    x[1] = x[2] = 0;
    for (int j = 0; j < 2; j++) {
        double ph = s->w[j] * t + s->p[j];
        x[0] += s->a[j] * sin(ph);
        x[1] += s->a[j] * s->w[j] * cos(ph);
        x[2] -= s->a[j] * s->w[j] * s->w[j] * sin(ph);
    }
}
static sig sig_rand(double c, double amp)
{
    sig s = {c, {0, 0}, {0, 0}, {0, 0}};
    for (int j = 0; j < 2; j++) {
        s.a[j] = srand1(amp) / 2;
        s.w[j] = 2 * M_PI * (0.2 + 1.3 * urand());
        s.p[j] = srand1(M_PI);
    }
    return s;
}

/* R = Rot(u1, q1) Rot(u2, q2) Rot(u3, q3) (axes fixed in the parent) with angular velocity and
 * acceleration in the parent frame; th[k] = {angle, rate, acceleration}. */
static void chain3(const v3 ax[3], const double th[3][3], m3 *R, v3 *w, v3 *e)
{
    m3 R1 = rot_exp(v3_scale(ax[0], th[0][0])), R2 = rot_exp(v3_scale(ax[1], th[1][0]));
    m3 R3 = rot_exp(v3_scale(ax[2], th[2][0]));
    v3 u2 = m3_mulv(R1, ax[1]), u3 = m3_mulv(m3_mul(R1, R2), ax[2]);
    v3 w1 = v3_scale(ax[0], th[0][1]), w2 = v3_scale(u2, th[1][1]), w3 = v3_scale(u3, th[2][1]);
    v3 w12 = v3_add(w1, w2);
    *R = m3_mul(m3_mul(R1, R2), R3);
    *w = v3_add(w12, w3);
    *e = v3_add(v3_add(v3_scale(ax[0], th[0][2]), v3_scale(u2, th[1][2])),
                v3_add(v3_scale(u3, th[2][2]), v3_add(v3_cross(w1, w2), v3_cross(w12, w3))));
}

typedef struct {
    sig pos[3];  /* platform offset (global) */
    v3 rax[3];   /* platform rotation chain axes */
    sig rang[3]; /* and angles */
    sig thA, thB;
    sig tp[3];   /* SAS position in {B} */
    sig ang[3];  /* psi, theta, phi */
} traj;

/* moving_base: 0 = platform and rotator at rest (at random fixed angles), 1 = everything moves */
static traj traj_rand(const fss_model *m, int moving_base)
{
    traj T;
    double mb = moving_base ? 1.0 : 0.0;
    for (int j = 0; j < 3; j++) {
        T.pos[j] = sig_rand(srand1(0.2), 0.15 * mb);
        T.rax[j] = rand_unit();
        T.rang[j] = sig_rand(srand1(0.02), 0.02 * mb);
        T.tp[j] = sig_rand(m->def.sas.nominal_position_m[j] + srand1(0.07), 0.12);
        T.ang[j] = sig_rand(srand1(0.03), 0.08);
    }
    T.thA = sig_rand(srand1(0.3), 0.3 * mb);
    T.thB = sig_rand(srand1(0.3), 0.3 * mb);
    return T;
}

static void traj_motion(const fss_model *m, const traj *T, double t, fss_cabin_motion *in)
{
    double x[3], th[3][3];
    memset(in, 0, sizeof *in);
    for (int j = 0; j < 3; j++) {
        sig_eval(&T->pos[j], t, x);
        in->tC_m[j] = m->def.cable.nominal_position_m[j] + x[0];
        in->vC_mps[j] = x[1];
        in->aC_mps2[j] = x[2];
        sig_eval(&T->rang[j], t, th[j]);
    }
    m3 R;
    v3 w, e;
    chain3(T->rax, (const double(*)[3])th, &R, &w, &e);
    m3_store(m3_mul(R, rot_exp(v3_load(m->def.cable.nominal_rotation_rad))), in->RC);
    v3_store(w, in->wC_radps);
    v3_store(e, in->eC_radps2);
    sig_eval(&T->thA, t, x);
    in->thA_rad = x[0], in->thA_radps = x[1], in->thA_radps2 = x[2];
    sig_eval(&T->thB, t, x);
    in->thB_rad = x[0], in->thB_radps = x[1], in->thB_radps2 = x[2];
    for (int j = 0; j < 3; j++) {
        sig_eval(&T->tp[j], t, x);
        in->tP_m[j] = x[0], in->vP_mps[j] = x[1], in->aP_mps2[j] = x[2];
    }
    /* B R_P = Rz(phi) Ry(theta) Rx(psi): a chain about z, y, x with angles phi, theta, psi */
    const v3 zyx[3] = {{0, 0, 1}, {0, 1, 0}, {1, 0, 0}};
    for (int j = 0; j < 3; j++) {
        sig_eval(&T->ang[j], t, x);
        in->angP_rad[j] = x[0];
        memcpy(th[2 - j], x, sizeof x);
    }
    chain3(zyx, (const double(*)[3])th, &R, &w, &e);
    v3_store(w, in->wP_radps);
    v3_store(e, in->eP_radps2);
}

static void kin_at(const fss_model *m, const traj *T, double t, fss_cabin_kin *k, fss_cabin_forces *f)
{
    fss_cabin_motion in;
    traj_motion(m, T, t, &in);
    CHECK(fss_cabin_kinematics(m, &in, k) == FSS_OK);
    if (f) CHECK(fss_cabin_dynamics(m, k, f) == FSS_OK);
}

static double max_abs6(const double a[6])
{
    double r = 0;
    for (int i = 0; i < 6; i++) r = fmax(r, fabs(a[i]));
    return r;
}

/* Solve A^T x = b for 6x6 A. */
static int solve_transposed(const double A[6][6], const double b[6], double x[6])
{
    mat6 At;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) At.a[j][i] = A[i][j];
    return mat6_solve(&At, b, x);
}

/* ==== 1. statics by the Jacobian transpose ==== */

/* The legs' mass centres lie on the leg axis: x = B_i + a s (base side), P_i + b s (platform side). */
static void leg_axis_offsets(const fss_model *m, double *a, double *b)
{
    const fss_sas_def *s = &m->def.sas;
    CHECK(s->leg_base_side.com_m[1] == 0 && s->leg_base_side.com_m[2] == 0);
    CHECK(s->leg_platform_side.com_m[1] == 0 && s->leg_platform_side.com_m[2] == 0);
    *a = s->leg_base_side.com_m[0];
    *b = s->leg_platform_side.com_m[0];
}

/* Leg forces of a static pose from virtual work over the end-effector twist (dt_o, dtheta):
 * dL_i = s_i . dP_i, dP_i = dt_o + dtheta x r_i; a mass centre at P_i + c s_i moves by
 * dP_i + (c / L)(1 - s s^T) dP_i, at B_i + c s_i by (c / L)(1 - s s^T) dP_i, the end
 * effector's by dt_o + dtheta x e. Sum F_i dL_i + sum m g . dx = 0 for every twist. */
static void statics_jacobian_transpose(const fss_model *m, const fss_cabin_kin *k, double F[6])
{
    v3 g = v3_load(m->def.gravity_mps2);
    double a, b;
    leg_axis_offsets(m, &a, &b);
    double J[6][6], Q[6];
    const fss_cabin_body *ee = &k->body[FSS_BODY_END_EFFECTOR];
    v3 o = v3_load(k->tP_m);
    v3 fe = v3_scale(g, ee->mass_kg);
    v3 qf = fe, qm = v3_cross(v3_sub(v3_load(ee->com_m), o), fe);
    for (int i = 0; i < 6; i++) {
        v3 S = v3_sub(v3_load(k->Pi_m[i]), v3_load(k->Bi_m[i]));
        double L = v3_norm(S);
        v3 s = v3_scale(S, 1 / L), r = v3_sub(v3_load(k->Pi_m[i]), o);
        v3 rs = v3_cross(r, s);
        double row[6] = {s.x, s.y, s.z, rs.x, rs.y, rs.z};
        memcpy(J[i], row, sizeof row);
        m3 Pn = m3_sub(m3_identity(), m3_outer(s, s)); /* symmetric */
        v3 gL = v3_scale(g, m->def.sas.leg_base_side.mass_kg), gU = v3_scale(g, m->def.sas.leg_platform_side.mass_kg);
        v3 f = v3_add(v3_scale(m3_mulv(Pn, gL), a / L), v3_add(gU, v3_scale(m3_mulv(Pn, gU), b / L)));
        qf = v3_add(qf, f);
        qm = v3_add(qm, v3_cross(r, f));
    }
    double rhs[6] = {-qf.x, -qf.y, -qf.z, -qm.x, -qm.y, -qm.z};
    for (int j = 0; j < 6; j++) Q[j] = rhs[j];
    CHECK(solve_transposed((const double(*)[6])J, Q, F) == 0);
}

/* the same pose at rest: every rate and acceleration zero */
static void freeze(fss_cabin_motion *in)
{
    double *rates[] = {in->vC_mps, in->aC_mps2, in->wC_radps, in->eC_radps2, in->vP_mps, in->aP_mps2, in->wP_radps, in->eP_radps2};
    for (size_t j = 0; j < sizeof rates / sizeof rates[0]; j++) memset(rates[j], 0, 3 * sizeof(double));
    in->thA_radps = in->thA_radps2 = in->thB_radps = in->thB_radps2 = 0;
}

static void test_statics(void)
{
    double worst = 0;
    for (int trial = 0; trial < 40; trial++) {
        int moving = trial % 2; /* odd trials: a rotated platform and rotator, at rest */
        fss_model m = make_model(NULL);
        traj T = traj_rand(&m, moving);
        fss_cabin_motion in;
        if (trial == 0) {
            fss_cabin_motion_initial(&m, &in);
        } else {
            traj_motion(&m, &T, 0.0, &in);
            freeze(&in);
        }
        fss_cabin_kin k;
        fss_cabin_forces f;
        CHECK(fss_cabin_kinematics(&m, &in, &k) == FSS_OK);
        CHECK(fss_cabin_dynamics(&m, &k, &f) == FSS_OK);
        double F[6];
        statics_jacobian_transpose(&m, &k, F);
        double scale = max_abs6(F);
        for (int i = 0; i < 6; i++) {
            NEAR(f.F_N[i], F[i], 1e-10 * scale);
            worst = fmax(worst, fabs(f.F_N[i] - F[i]) / scale);
        }
        if (trial == 0) {
            printf("static leg forces at the initial pose (paper preset), N:");
            for (int i = 0; i < 6; i++) printf(" %.3f", f.F_N[i]);
            printf("\n  (negative = tension; A drive %.3f N m, B drive %.3f N m)\n", f.TA_Nm, f.TB_Nm);
            /* hanging SAS: every leg is in tension */
            for (int i = 0; i < 6; i++) CHECK(f.F_N[i] < 0);
        }
    }
    printf("statics vs Jacobian transpose: max relative residual %.3g\n", worst);
}

/* ==== 2. virtual work with complex-step position Jacobians ==== */

typedef struct { double complex x, y, z; } c3;
typedef struct { double complex m[3][3]; } cm3;
static c3 c3_make(double complex x, double complex y, double complex z) { c3 r = {x, y, z}; return r; }
static c3 c3_real(v3 a) { return c3_make(a.x, a.y, a.z); }
static c3 c3_add(c3 a, c3 b) { return c3_make(a.x + b.x, a.y + b.y, a.z + b.z); }
static c3 c3_sub(c3 a, c3 b) { return c3_make(a.x - b.x, a.y - b.y, a.z - b.z); }
static c3 c3_scale(c3 a, double complex s) { return c3_make(s * a.x, s * a.y, s * a.z); }
static double complex c3_dot(c3 a, c3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static v3 c3_imag(c3 a, double h) { return v3_make(cimag(a.x) / h, cimag(a.y) / h, cimag(a.z) / h); }
static c3 cm3_mulv(cm3 A, c3 v)
{
    return c3_make(A.m[0][0] * v.x + A.m[0][1] * v.y + A.m[0][2] * v.z, A.m[1][0] * v.x + A.m[1][1] * v.y + A.m[1][2] * v.z,
                   A.m[2][0] * v.x + A.m[2][1] * v.y + A.m[2][2] * v.z);
}
static cm3 cm3_mul(cm3 A, cm3 B)
{
    cm3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.m[i][j] = A.m[i][0] * B.m[0][j] + A.m[i][1] * B.m[1][j] + A.m[i][2] * B.m[2][j];
    return r;
}
static cm3 cm3_real(m3 A)
{
    cm3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.m[i][j] = A.m[i][j];
    return r;
}
/* Rz(phi) Ry(theta) Rx(psi), written out (App. A, with the entry (2,2) corrected) */
static cm3 c_zyx(double complex psi, double complex th, double complex ph)
{
    double complex cf = ccos(ph), sf = csin(ph), ct = ccos(th), st = csin(th), cp = ccos(psi), sp = csin(psi);
    cm3 r = {{{cf * ct, cf * st * sp - sf * cp, cf * st * cp + sf * sp},
              {sf * ct, sf * st * sp + cf * cp, sf * st * cp - cf * sp},
              {-st, ct * sp, ct * cp}}};
    return r;
}

/* Positions as functions of q = (B t_P, psi, theta, phi) with the base frozen: leg lengths,
 * leg axes, mass centres of the leg parts and the end effector, and G R_P. */
typedef struct { double complex L[6]; c3 s[6], x[FSS_CABIN_NBODIES]; cm3 RP; } cpose;
static void complex_pose(const fss_model *m, const fss_cabin_kin *k, const double complex q[6], cpose *o)
{
    const fss_sas_def *sd = &m->def.sas;
    double a, b;
    leg_axis_offsets(m, &a, &b);
    cm3 RB = cm3_real(m3_load(k->RB));
    c3 tB = c3_real(v3_load(k->tB_m));
    cm3 BRP = c_zyx(q[3], q[4], q[5]);
    o->RP = cm3_mul(RB, BRP);
    c3 tP = c3_add(tB, cm3_mulv(RB, c3_make(q[0], q[1], q[2])));
    for (int i = 0; i < 6; i++) {
        c3 Bi = c3_add(tB, cm3_mulv(RB, c3_real(v3_load(sd->base_points_m[i]))));
        c3 Pi = c3_add(tP, cm3_mulv(o->RP, c3_real(v3_load(sd->platform_points_m[i]))));
        c3 S = c3_sub(Pi, Bi);
        o->L[i] = csqrt(c3_dot(S, S));
        o->s[i] = c3_scale(S, 1.0 / o->L[i]);
        o->x[FSS_BODY_LEG + 2 * i] = c3_add(Bi, c3_scale(o->s[i], a));
        o->x[FSS_BODY_LEG + 2 * i + 1] = c3_add(Pi, c3_scale(o->s[i], b));
    }
    o->x[FSS_BODY_END_EFFECTOR] = c3_add(tP, cm3_mulv(o->RP, c3_real(v3_load(sd->end_effector.com_m))));
}

/* Leg forces by virtual work: sum_i F_i dL_i/dq_j + sum_k [m_k (g - a_k) . dx_k/dq_j
 * - (I_k eps_k + w_k x I_k w_k) . dtheta_k/dq_j] = 0, j = 1..6, with the accelerations of
 * the bodies from the kinematics (checked against finite differences in test_kinematics_fd). */
static void virtual_work_forces(const fss_model *m, const fss_cabin_kin *k, const fss_cabin_motion *in, double F[6])
{
    const double h = 1e-30;
    v3 g = v3_load(m->def.gravity_mps2);
    double JL[6][6], Q[6];
    for (int j = 0; j < 6; j++) {
        double complex q[6] = {in->tP_m[0], in->tP_m[1], in->tP_m[2], in->angP_rad[0], in->angP_rad[1], in->angP_rad[2]};
        cpose p;
        q[j] += CI * h;
        complex_pose(m, k, q, &p);
        for (int i = 0; i < 6; i++) JL[i][j] = cimag(p.L[i]) / h;
        Q[j] = 0;
        for (int b = FSS_BODY_LEG; b < FSS_CABIN_NBODIES; b++) {
            const fss_cabin_body *bd = &k->body[b];
            v3 dx = c3_imag(p.x[b], h), dth;
            if (b == FSS_BODY_END_EFFECTOR) {
                /* [dtheta]x = dR/dq R^T */
                m3 dR, R;
                for (int r = 0; r < 3; r++)
                    for (int c = 0; c < 3; c++) dR.m[r][c] = cimag(p.RP.m[r][c]) / h, R.m[r][c] = creal(p.RP.m[r][c]);
                m3 W = m3_mul(dR, m3_transpose(R));
                dth = v3_make(W.m[2][1], W.m[0][2], W.m[1][0]);
            } else {
                /* a leg turns normal to its axis only (no spin relative to the frozen base) */
                int i = (b - FSS_BODY_LEG) / 2;
                v3 s = v3_make(creal(p.s[i].x), creal(p.s[i].y), creal(p.s[i].z));
                dth = v3_cross(s, c3_imag(p.s[i], h));
            }
            m3 Ib = m3_load(bd->inertia_kgm2);
            v3 w = v3_load(bd->w_radps);
            v3 f = v3_scale(v3_sub(g, v3_load(bd->a_mps2)), bd->mass_kg);
            v3 tau = v3_neg(v3_add(m3_mulv(Ib, v3_load(bd->e_radps2)), v3_cross(w, m3_mulv(Ib, w))));
            Q[j] -= v3_dot(f, dx) + v3_dot(tau, dth);
        }
    }
    CHECK(solve_transposed((const double(*)[6])JL, Q, F) == 0);
}

static void test_virtual_work(void)
{
    int n = sanitized() ? 10 : 60;
    for (int moving = 0; moving < 2; moving++) {
        double worst = 0;
        for (int trial = 0; trial < n; trial++) {
            fss_model m = make_model(NULL);
            traj T = traj_rand(&m, moving);
            double t = 10 * urand();
            fss_cabin_motion in;
            fss_cabin_kin k;
            fss_cabin_forces f;
            traj_motion(&m, &T, t, &in);
            CHECK(fss_cabin_kinematics(&m, &in, &k) == FSS_OK);
            CHECK(fss_cabin_dynamics(&m, &k, &f) == FSS_OK);
            double F[6];
            virtual_work_forces(&m, &k, &in, F);
            double scale = max_abs6(F);
            for (int i = 0; i < 6; i++) {
                NEAR(f.F_N[i], F[i], 1e-10 * scale);
                worst = fmax(worst, fabs(f.F_N[i] - F[i]) / scale);
            }
        }
        printf("Newton-Euler vs virtual work (%s base, %d random states): max relative residual %.3g\n",
               moving ? "moving" : "fixed", n, worst);
    }
}

/* ==== 3. power balance ==== */

static double energy(const fss_model *m, const fss_cabin_kin *k)
{
    v3 g = v3_load(m->def.gravity_mps2);
    double E = 0;
    for (int b = 0; b < FSS_CABIN_NBODIES; b++) {
        const fss_cabin_body *bd = &k->body[b];
        v3 v = v3_load(bd->v_mps), w = v3_load(bd->w_radps);
        E += 0.5 * bd->mass_kg * v3_dot(v, v) + 0.5 * v3_dot(w, m3_mulv(m3_load(bd->inertia_kgm2), w));
        E -= bd->mass_kg * v3_dot(g, v3_load(bd->com_m));
    }
    return E;
}

/* d/dt of the energy (4-point central difference) against the power delivered to the cabin:
 * actuators sum F_i L_i', drives T_A thA' + T_B thB', and the platform through the interface
 * -(cab_force . v_C + cab_moment . w_C). Fixed base: only the actuators. */
static void test_power_balance(void)
{
    int n = sanitized() ? 4 : 20;
    for (int moving = 0; moving < 2; moving++) {
        double worst = 0;
        for (int trial = 0; trial < n; trial++) {
            fss_model m = make_model(NULL);
            traj T = traj_rand(&m, moving);
            double t = 10 * urand(), h = 1e-3, E[4];
            const double dt[4] = {-2 * h, -h, h, 2 * h};
            fss_cabin_kin k;
            fss_cabin_forces f;
            fss_cabin_motion in;
            for (int j = 0; j < 4; j++) {
                kin_at(&m, &T, t + dt[j], &k, NULL);
                E[j] = energy(&m, &k);
            }
            double dE = (8 * (E[2] - E[1]) - (E[3] - E[0])) / (12 * h);
            traj_motion(&m, &T, t, &in);
            kin_at(&m, &T, t, &k, &f);
            double P = 0, Pact = 0;
            for (int i = 0; i < 6; i++) Pact += f.F_N[i] * f.Ldot_mps[i];
            P = Pact + f.TA_Nm * in.thA_radps + f.TB_Nm * in.thB_radps -
                v3_dot(v3_load(f.cab_force_N), v3_load(in.vC_mps)) - v3_dot(v3_load(f.cab_moment_Nm), v3_load(in.wC_radps));
            if (!moving) NEAR(P, Pact, 1e-12 * fabs(Pact));
            /* scale: the largest single power term */
            double scale = fabs(Pact) + fabs(f.TA_Nm * in.thA_radps) + fabs(f.TB_Nm * in.thB_radps) +
                           fabs(v3_dot(v3_load(f.cab_force_N), v3_load(in.vC_mps))) +
                           fabs(v3_dot(v3_load(f.cab_moment_Nm), v3_load(in.wC_radps)));
            NEAR(dE, P, 1e-6 * scale);
            worst = fmax(worst, fabs(dE - P) / scale);
        }
        printf("power balance (%s base): max |dE/dt - P| / P_scale = %.3g\n", moving ? "moving" : "fixed", worst);
    }
}

/* ==== 4. invariances ==== */

static void compare_forces(const fss_cabin_forces *a, const fss_cabin_forces *b, m3 Q, double *worst)
{
    double sF = max_abs6(a->F_N);
    for (int i = 0; i < 6; i++) {
        NEAR(a->F_N[i], b->F_N[i], 1e-10 * sF);
        *worst = fmax(*worst, fabs(a->F_N[i] - b->F_N[i]) / sF);
    }
    double sT = fmax(fmax(fabs(a->TA_Nm), fabs(a->TB_Nm)), 1.0);
    NEAR(a->TA_Nm, b->TA_Nm, 1e-9 * sT);
    NEAR(a->TB_Nm, b->TB_Nm, 1e-9 * sT);
    v3 fa = m3_mulv(Q, v3_load(a->cab_force_N)), ma = m3_mulv(Q, v3_load(a->cab_moment_Nm));
    double sc = v3_norm(fa), sm = v3_norm(ma);
    for (int j = 0; j < 3; j++) {
        NEAR(v3_get(fa, j), b->cab_force_N[j], 1e-10 * sc);
        NEAR(v3_get(ma, j), b->cab_moment_Nm[j], 1e-9 * sm);
    }
}

static void test_invariances(void)
{
    int n = sanitized() ? 5 : 30;
    double worst_acc = 0, worst_rot = 0;
    for (int trial = 0; trial < n; trial++) {
        fss_model m = make_model(NULL);
        traj T = traj_rand(&m, 1);
        fss_cabin_motion in;
        fss_cabin_forces f0, f1;
        traj_motion(&m, &T, 10 * urand(), &in);

        /* (a) a platform translating with constant acceleration a0 (no rotation) == gravity g - a0 */
        v3 a0 = v3_make(srand1(3), srand1(3), srand1(3));
        fss_cabin_motion ina = in, ing = in;
        memset(ina.wC_radps, 0, sizeof ina.wC_radps);
        memset(ina.eC_radps2, 0, sizeof ina.eC_radps2);
        ing = ina;
        v3_store(a0, ina.aC_mps2);
        memset(ing.aC_mps2, 0, sizeof ing.aC_mps2);
        double g2[3];
        v3_store(v3_sub(v3_load(m.def.gravity_mps2), a0), g2);
        fss_model mg = make_model(g2);
        CHECK(fss_cabin_inverse_dynamics(&m, &ina, &f0) == FSS_OK);
        CHECK(fss_cabin_inverse_dynamics(&mg, &ing, &f1) == FSS_OK);
        compare_forces(&f0, &f1, m3_identity(), &worst_acc);

        /* (b) the whole world rotated by Q (gravity included): leg forces unchanged, wrench rotated */
        m3 Q = rot_exp(v3_scale(rand_unit(), srand1(M_PI)));
        fss_cabin_motion inr = in;
        double gq[3];
        v3_store(m3_mulv(Q, v3_load(m.def.gravity_mps2)), gq);
        fss_model mq = make_model(gq);
        double *vecs[6][2] = {{in.tC_m, inr.tC_m},         {in.vC_mps, inr.vC_mps},   {in.aC_mps2, inr.aC_mps2},
                              {in.wC_radps, inr.wC_radps}, {in.eC_radps2, inr.eC_radps2}, {NULL, NULL}};
        for (int j = 0; vecs[j][0]; j++) v3_store(m3_mulv(Q, v3_load(vecs[j][0])), vecs[j][1]);
        m3_store(m3_mul(Q, M3(in.RC)), inr.RC);
        CHECK(fss_cabin_inverse_dynamics(&m, &in, &f0) == FSS_OK);
        CHECK(fss_cabin_inverse_dynamics(&mq, &inr, &f1) == FSS_OK);
        compare_forces(&f0, &f1, Q, &worst_rot);
    }
    printf("invariance: constant base acceleration vs gravity %.3g, rotated world %.3g (max relative leg-force diff)\n",
           worst_acc, worst_rot);
}

/* ==== 5. kinematics against finite differences in time ==== */

/* 4-point central derivative of f(t) at t from samples f(t-2h), f(t-h), f(t+h), f(t+2h). */
static double d4(const double f[4], double h) { return (8 * (f[2] - f[1]) - (f[3] - f[0])) / (12 * h); }

/* vee(R' R^T) from samples of R */
static v3 omega_fd(const m3 R[4], m3 R0, double h)
{
    m3 dR;
    for (int r = 0; r < 3; r++)
        for (int c = 0; c < 3; c++) {
            double f[4] = {R[0].m[r][c], R[1].m[r][c], R[2].m[r][c], R[3].m[r][c]};
            dR.m[r][c] = d4(f, h);
        }
    m3 W = m3_mul(dR, m3_transpose(R0));
    return v3_make(0.5 * (W.m[2][1] - W.m[1][2]), 0.5 * (W.m[0][2] - W.m[2][0]), 0.5 * (W.m[1][0] - W.m[0][1]));
}

/* check d/dt of a 3-vector field (pointer offset into fss_cabin_kin) against its rate */
static double check_rate3(const fss_cabin_kin ks[4], const fss_cabin_kin *k0, size_t off_x, size_t off_v, double h,
                          double tol)
{
    double worst = 0;
    const double *v = (const double *)((const char *)k0 + off_v);
    double scale = fmax(1.0, v3_norm(v3_load(v)));
    for (int j = 0; j < 3; j++) {
        double f[4];
        for (int s = 0; s < 4; s++) f[s] = ((const double *)((const char *)&ks[s] + off_x))[j];
        double d = d4(f, h);
        NEAR(d, v[j], tol * scale);
        worst = fmax(worst, fabs(d - v[j]) / scale);
    }
    return worst;
}

#define OFF(field) offsetof(fss_cabin_kin, field)

static void test_kinematics_fd(void)
{
    int n = sanitized() ? 3 : 12;
    double worst = 0;
    const double h = 1e-4, tol = 1e-7;
    for (int trial = 0; trial < n; trial++) {
        fss_model m = make_model(NULL);
        traj T = traj_rand(&m, 1);
        double t = 10 * urand();
        fss_cabin_kin ks[4], k0;
        const double dt[4] = {-2 * h, -h, h, 2 * h};
        for (int s = 0; s < 4; s++) kin_at(&m, &T, t + dt[s], &ks[s], NULL);
        kin_at(&m, &T, t, &k0, NULL);
        /* frames and reference points */
        size_t pairs[][2] = {{OFF(tM_m), OFF(vM_mps)}, {OFF(vM_mps), OFF(aM_mps2)}, {OFF(tB_m), OFF(vB_mps)},
                             {OFF(vB_mps), OFF(aB_mps2)}, {OFF(tP_m), OFF(vP_mps)}, {OFF(vP_mps), OFF(aP_mps2)},
                             {OFF(wf_radps), OFF(ef_radps2)}, {OFF(wB_radps), OFF(eB_radps2)},
                             {OFF(wP_radps), OFF(eP_radps2)}};
        for (size_t p = 0; p < sizeof pairs / sizeof pairs[0]; p++)
            worst = fmax(worst, check_rate3(ks, &k0, pairs[p][0], pairs[p][1], h, tol));
        /* legs */
        for (int i = 0; i < 6; i++) {
            size_t o3 = (size_t)i * 3 * sizeof(double);
            worst = fmax(worst, check_rate3(ks, &k0, OFF(S_m) + o3, OFF(Sdot_mps) + o3, h, tol));
            worst = fmax(worst, check_rate3(ks, &k0, OFF(Sdot_mps) + o3, OFF(Sddot_mps2) + o3, h, tol));
            worst = fmax(worst, check_rate3(ks, &k0, OFF(W_radps) + o3, OFF(A_radps2) + o3, h, tol));
            double fL[4], fLd[4];
            for (int s = 0; s < 4; s++) fL[s] = ks[s].L_m[i], fLd[s] = ks[s].Ldot_mps[i];
            NEAR(d4(fL, h), k0.Ldot_mps[i], tol);
            NEAR(d4(fLd, h), k0.Lddot_mps2[i], tol * fmax(1, fabs(k0.Lddot_mps2[i])));
            /* s' = W x s */
            v3 sdot;
            for (int j = 0; j < 3; j++) {
                double f[4];
                for (int s = 0; s < 4; s++) f[s] = ks[s].s[i][j];
                double d = d4(f, h);
                sdot = j == 0 ? v3_make(d, 0, 0) : (j == 1 ? v3_make(sdot.x, d, 0) : v3_make(sdot.x, sdot.y, d));
            }
            v3 ws = v3_cross(v3_load(k0.W_radps[i]), v3_load(k0.s[i]));
            for (int j = 0; j < 3; j++) NEAR(v3_get(sdot, j), v3_get(ws, j), tol);
            /* no spin relative to the base */
            NEAR(v3_dot(v3_load(k0.W_radps[i]), v3_load(k0.s[i])), v3_dot(v3_load(k0.wB_radps), v3_load(k0.s[i])), 1e-14);
        }
        /* every body: com velocity and acceleration, angular velocity (from R for the rigid frames) and acceleration */
        for (int b = 0; b < FSS_CABIN_NBODIES; b++) {
            size_t ob = OFF(body) + (size_t)b * sizeof(fss_cabin_body);
            worst = fmax(worst, check_rate3(ks, &k0, ob + offsetof(fss_cabin_body, com_m), ob + offsetof(fss_cabin_body, v_mps), h, tol));
            worst = fmax(worst, check_rate3(ks, &k0, ob + offsetof(fss_cabin_body, v_mps), ob + offsetof(fss_cabin_body, a_mps2), h, tol));
            worst = fmax(worst, check_rate3(ks, &k0, ob + offsetof(fss_cabin_body, w_radps), ob + offsetof(fss_cabin_body, e_radps2), h, tol));
            if (b == FSS_BODY_FRAMEWORK || b == FSS_BODY_SAS_BASE || b == FSS_BODY_END_EFFECTOR) {
                m3 R[4];
                for (int s = 0; s < 4; s++) R[s] = M3(ks[s].body[b].R);
                v3 w = omega_fd(R, M3(k0.body[b].R), h);
                for (int j = 0; j < 3; j++) NEAR(v3_get(w, j), k0.body[b].w_radps[j], tol);
            }
        }
    }
    printf("kinematics vs finite differences (h = %g s, 4-point): max relative residual %.3g\n", h, worst);
}

/* ==== 6. forward kinematics inverts inverse kinematics ==== */

static void test_forward_kinematics(void)
{
    fss_model m = make_model(NULL);
    const fss_sas_def *sd = &m.def.sas;
    int n = sanitized() ? 200 : 2000, inside = 0, maxit = 0;
    double worst_t = 0, worst_a = 0;
    for (int trial = 0; trial < n; trial++) {
        double tP[3], ang[3], L[6], t2[3], a2[3];
        v3 d;
        do d = v3_make(srand1(1), srand1(1), srand1(1));
        while (v3_norm(d) > 1);
        for (int j = 0; j < 3; j++) {
            tP[j] = sd->nominal_position_m[j] + sd->workspace_radius_m * v3_get(d, j);
            ang[j] = srand1(0.1);
        }
        if (fss_sas_workspace_check(&m, tP, ang, NULL, 0) != FSS_OK) continue;
        inside++;
        CHECK(fss_sas_inverse_kinematics(&m, tP, ang, L) == FSS_OK);
        int it;
        int st = fss_sas_forward_kinematics(&m, L, NULL, NULL, t2, a2, &it);
        CHECK_MSG(st == FSS_OK, "status %d", st);
        maxit = it > maxit ? it : maxit;
        for (int j = 0; j < 3; j++) {
            NEAR(t2[j], tP[j], 1e-10);
            NEAR(a2[j], ang[j], 1e-10);
            worst_t = fmax(worst_t, fabs(t2[j] - tP[j]));
            worst_a = fmax(worst_a, fabs(a2[j] - ang[j]));
        }
    }
    CHECK(inside > n / 2);
    printf("forward kinematics over %d workspace poses: max error %.3g m, %.3g rad, at most %d Newton iterations\n",
           inside, worst_t, worst_a, maxit);
    /* clear failures */
    double tP[3], ang[3];
    double bad[6] = {100, 100, 100, 1, 1, 1}, nan6[6] = {3, 3, 3, 3, 3, NAN};
    CHECK(fss_sas_forward_kinematics(&m, bad, NULL, NULL, tP, ang, NULL) != FSS_OK);
    CHECK(fss_sas_forward_kinematics(&m, nan6, NULL, NULL, tP, ang, NULL) == FSS_ERR_INVALID);
}

/* ==== 7. the cabin's wrench on the platform = d'Alembert sum over the bodies ==== */

static void test_dalembert(void)
{
    int n = sanitized() ? 10 : 50;
    double worst = 0;
    for (int trial = 0; trial < n; trial++) {
        fss_model m = make_model(NULL);
        traj T = traj_rand(&m, 1);
        fss_cabin_kin k;
        fss_cabin_forces f;
        kin_at(&m, &T, 10 * urand(), &k, &f);
        v3 g = v3_load(m.def.gravity_mps2), F = v3_zero(), M = v3_zero();
        for (int b = 0; b < FSS_CABIN_NBODIES; b++) {
            const fss_cabin_body *bd = &k.body[b];
            v3 r = v3_sub(v3_load(bd->com_m), v3_load(k.tC_m)), w = v3_load(bd->w_radps);
            m3 Ib = m3_load(bd->inertia_kgm2);
            v3 fb = v3_scale(v3_sub(g, v3_load(bd->a_mps2)), bd->mass_kg);
            F = v3_add(F, fb);
            M = v3_add(M, v3_sub(v3_cross(r, fb), v3_add(m3_mulv(Ib, v3_load(bd->e_radps2)), v3_cross(w, m3_mulv(Ib, w)))));
        }
        for (int j = 0; j < 3; j++) {
            NEAR(f.cab_force_N[j], v3_get(F, j), 1e-10 * v3_norm(F));
            NEAR(f.cab_moment_Nm[j], v3_get(M, j), 1e-10 * v3_norm(M) + 1e-6);
            worst = fmax(worst, fabs(f.cab_force_N[j] - v3_get(F, j)) / v3_norm(F));
            worst = fmax(worst, fabs(f.cab_moment_Nm[j] - v3_get(M, j)) / v3_norm(M));
        }
    }
    printf("cabin wrench on the platform vs d'Alembert sum: max relative residual %.3g\n", worst);
}

/* ==== 8. affine in the platform acceleration; reaction inertia ==== */

static void test_reaction_inertia(void)
{
    int n = sanitized() ? 10 : 50;
    double worst = 0;
    for (int trial = 0; trial < n; trial++) {
        fss_model m = make_model(NULL);
        traj T = traj_rand(&m, 1);
        fss_cabin_motion in, in0;
        traj_motion(&m, &T, 10 * urand(), &in);
        in0 = in;
        memset(in0.aC_mps2, 0, sizeof in0.aC_mps2);
        memset(in0.eC_radps2, 0, sizeof in0.eC_radps2);
        fss_cabin_forces f, f0;
        double A[6][6];
        CHECK(fss_cabin_inverse_dynamics(&m, &in, &f) == FSS_OK);
        CHECK(fss_cabin_inverse_dynamics(&m, &in0, &f0) == FSS_OK);
        CHECK(fss_cabin_reaction_inertia(&m, &in, A) == FSS_OK);
        double acc[6] = {in.aC_mps2[0], in.aC_mps2[1], in.aC_mps2[2], in.eC_radps2[0], in.eC_radps2[1], in.eC_radps2[2]};
        double w[6] = {f.cab_force_N[0], f.cab_force_N[1], f.cab_force_N[2], f.cab_moment_Nm[0], f.cab_moment_Nm[1], f.cab_moment_Nm[2]};
        double w0[6] = {f0.cab_force_N[0], f0.cab_force_N[1], f0.cab_force_N[2], f0.cab_moment_Nm[0], f0.cab_moment_Nm[1], f0.cab_moment_Nm[2]};
        double sF = fmax(v3_norm(v3_load(w)), v3_norm(v3_load(w0))), sM = fmax(v3_norm(v3_load(w + 3)), v3_norm(v3_load(w0 + 3)));
        for (int r = 0; r < 6; r++) {
            double pred = w0[r];
            for (int c = 0; c < 6; c++) pred -= A[r][c] * acc[c];
            double sc = r < 3 ? sF : sM;
            NEAR(w[r], pred, 1e-10 * sc);
            worst = fmax(worst, fabs(w[r] - pred) / sc);
            for (int c = 0; c < 6; c++) NEAR(A[r][c], A[c][r], 1e-9 * A[5][5]); /* symmetric */
        }
    }
    printf("affine decomposition wrench(a) = wrench(0) - A a: max relative residual %.3g\n", worst);

    /* locked SAS, rotator at rest, platform at its nominal pose: A = composite minus the platform */
    fss_model m = make_model(NULL);
    fss_cabin_motion in;
    fss_cabin_motion_initial(&m, &in);
    double A[6][6];
    CHECK(fss_cabin_reaction_inertia(&m, &in, A) == FSS_OK);
    const fss_cabin_part *pc = &m.cabin.part[0];
    double M = m.cabin.mass_kg - pc->mass_kg;
    v3 c = v3_sub(v3_scale(v3_load(m.cabin.com_m), m.cabin.mass_kg), v3_scale(v3_load(pc->com_m), pc->mass_kg));
    m3 I = m3_sub(M3(m.cabin.inertia_kgm2), m3_add(m3_load(pc->inertia_kgm2), m3_parallel_axis(pc->mass_kg, v3_load(pc->com_m))));
    m3 Rn = rot_exp(v3_load(m.def.cable.nominal_rotation_rad));
    c = m3_mulv(Rn, c);
    I = m3_rotate_tensor(Rn, I);
    m3 blk[2][2];
    blk[0][0] = m3_scale(m3_identity(), M);
    blk[0][1] = m3_scale(m3_skew(c), -1);
    blk[1][0] = m3_skew(c);
    blk[1][1] = I;
    double worst_c = 0;
    for (int r = 0; r < 6; r++)
        for (int q = 0; q < 6; q++) {
            double e = blk[r / 3][q / 3].m[r % 3][q % 3];
            NEAR(A[r][q], e, 1e-9 * I.m[0][0]);
            worst_c = fmax(worst_c, fabs(A[r][q] - e) / I.m[0][0]);
        }
    printf("reaction inertia (locked SAS) vs composite minus platform: max residual %.3g (relative to I_xx %.6g kg m^2)\n",
           worst_c, I.m[0][0]);
}

/* ==== 9. details: axial universal-joint torque, workspace, bad input ==== */

static void test_details(void)
{
    fss_model m = make_model(NULL);
    traj T = traj_rand(&m, 1);
    fss_cabin_kin k;
    fss_cabin_forces f;
    kin_at(&m, &T, 1.234, &k, &f);
    /* legs with axisymmetric parts and mass centres on the axis: M_U = I_axial (s . A) */
    double Iax = m.def.sas.leg_base_side.inertia_kgm2[0][0] + m.def.sas.leg_platform_side.inertia_kgm2[0][0];
    for (int i = 0; i < 6; i++) {
        double expect = Iax * v3_dot(v3_load(k.s[i]), v3_load(k.A_radps2[i]));
        NEAR(f.MU_Nm[i], expect, 1e-9 * (fabs(expect) + 1));
        CHECK(fabs(expect) > 1e-3); /* the moving base does spin the legs */
    }
    /* the leg forces do not depend on where the A/B drive reaction is taken: TA is the axial part of M_A */
    NEAR(f.TA_Nm, v3_dot(v3_load(f.MA_Nm), v3_load(k.axisA)), 1e-9 * (fabs(f.TA_Nm) + 1));

    /* workspace */
    char msg[256];
    double tP[3], ang[3] = {0, 0, 0};
    memcpy(tP, m.def.sas.nominal_position_m, sizeof tP);
    CHECK(fss_sas_workspace_check(&m, tP, ang, msg, sizeof msg) == FSS_OK);
    tP[0] += 0.26;
    CHECK(fss_sas_workspace_check(&m, tP, ang, msg, sizeof msg) == FSS_ERR_WORKSPACE);
    CHECK_MSG(strstr(msg, "sas.workspace_radius_m") != NULL, "%s", msg);
    tP[0] -= 0.26;
    ang[2] = 0.5; /* a large twist stretches the legs beyond their stroke */
    CHECK(fss_sas_workspace_check(&m, tP, ang, msg, sizeof msg) == FSS_ERR_WORKSPACE);
    CHECK_MSG(strstr(msg, "sas.leg_stroke_m") != NULL, "%s", msg);

    /* bad input */
    fss_cabin_motion in;
    fss_cabin_motion_initial(&m, &in);
    in.vP_mps[1] = NAN;
    CHECK(fss_cabin_inverse_dynamics(&m, &in, &f) == FSS_ERR_INVALID);
    /* a singular SAS: all platform points at the centre (H has no moment rows) */
    fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
    memset(d.sas.platform_points_m, 0, sizeof d.sas.platform_points_m);
    fss_model ms;
    CHECK(fss_model_init(&ms, &d, msg, sizeof msg) == FSS_OK);
    fss_cabin_motion_initial(&ms, &in);
    CHECK(fss_cabin_inverse_dynamics(&ms, &in, &f) == FSS_ERR_SINGULAR);

    /* the composite puts the terminal 10.3 m below the platform, [0, 0, 140] m globally */
    fss_cabin_motion_initial(&m, &in);
    CHECK(fss_cabin_kinematics(&m, &in, &k) == FSS_OK);
    NEAR(k.tP_m[2], 140.0, 1e-12);
    NEAR(k.tP_m[0], 0.0, 1e-12);
}

/* ==== 10. the simulation's stage evaluation (src/cabin/stage.c) against the full cabin ==== */

/* Every output of cabin_stage_eval/forces against fss_cabin_kinematics + cabin_dynamics_ex on
 * random motions (everything moving), for the presets' axisymmetric leg parts and for leg parts
 * with an off-axis mass centre and a full inertia tensor (the general path); and the statics. */
static void test_stage(void)
{
    int n = sanitized() ? 10 : 60;
    double worst[6] = {0}; /* A, w0, F, T, wrench at acc, SAS power */
    for (int general = 0; general < 2; general++) {
        fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
        if (general) {
            d.sas.leg_base_side.com_m[1] = 0.05, d.sas.leg_base_side.com_m[2] = -0.03;
            d.sas.leg_platform_side.com_m[2] = 0.02;
            double J[3][3] = {{1830, 40, -25}, {40, 690, 12}, {-25, 12, 650}};
            memcpy(d.sas.leg_base_side.inertia_kgm2, J, sizeof J);
        }
        fss_model m;
        char err[256];
        CHECK_MSG(fss_model_init(&m, &d, err, sizeof err) == FSS_OK, "%s", err);
        cabin_stage st = {0}; /* one per model: its cache of the resting rotator follows the angles */
        for (int trial = 0; trial < n; trial++) {
            traj T = traj_rand(&m, 1);
            fss_cabin_motion in;
            traj_motion(&m, &T, 10 * urand(), &in);
            if (trial % 2) /* the rotator at rest relative to the platform (its own path in the stage) */
                in.thA_radps = in.thA_radps2 = in.thB_radps = in.thB_radps2 = 0;
            if (trial % 4 == 3) in.thA_rad = in.thB_rad = 0.25; /* the same angles twice: the cache kept */
            double acc[6];
            memcpy(acc, in.aC_mps2, sizeof in.aC_mps2);
            memcpy(acc + 3, in.eC_radps2, sizeof in.eC_radps2);
            fss_cabin_motion in0 = in; /* the stage is evaluated at zero platform acceleration */
            memset(in0.aC_mps2, 0, sizeof in0.aC_mps2);
            memset(in0.eC_radps2, 0, sizeof in0.eC_radps2);
            fss_cabin_kin k, k0, ks;
            fss_cabin_forces f, f0, fst, gs, gst;
            double A[6][6];
            CHECK(fss_cabin_kinematics(&m, &in, &k) == FSS_OK);
            CHECK(fss_cabin_dynamics(&m, &k, &f) == FSS_OK);
            CHECK(fss_cabin_kinematics(&m, &in0, &k0) == FSS_OK);
            CHECK(fss_cabin_dynamics(&m, &k0, &f0) == FSS_OK);
            fss_cabin_kin_reaction_inertia(&k0, A);
            cabin_motion_shift rest = {.statics = 1};
            CHECK(cabin_dynamics_ex(&m, &k0, &rest, NULL, &gs) == FSS_OK);

            m3 BRP = rot_zyx(in.angP_rad[0], in.angP_rad[1], in.angP_rad[2]);
            double BRPa[3][3];
            m3_store(BRP, BRPa);
            CHECK(cabin_stage_eval(&m, &in0, (const double(*)[3])BRPa, &ks, &st) == FSS_OK);
            CHECK(cabin_stage_forces(&m, &st, acc, NULL, &fst, NULL) == FSS_OK);
            CHECK(cabin_stage_forces(&m, &st, NULL, m.def.gravity_mps2, NULL, &gst) == FSS_OK);
            /* both sets in one pass: the same bits as one at a time */
            fss_cabin_forces fb, gb;
            memset(&fb, 0, sizeof fb);
            memset(&gb, 0, sizeof gb);
            CHECK(cabin_stage_forces(&m, &st, acc, m.def.gravity_mps2, &fb, &gb) == FSS_OK);
            for (int i = 0; i < 6; i++) {
                CHECK(memcmp(&fb.F_N[i], &fst.F_N[i], sizeof(double)) == 0);
                CHECK(memcmp(&gb.F_N[i], &gst.F_N[i], sizeof(double)) == 0);
            }
            CHECK(memcmp(&gb.TA_Nm, &gst.TA_Nm, sizeof(double)) == 0 && memcmp(&gb.TB_Nm, &gst.TB_Nm, sizeof(double)) == 0);
            CHECK(memcmp(&fb.TA_Nm, &fst.TA_Nm, sizeof(double)) == 0 && memcmp(&fb.TB_Nm, &fst.TB_Nm, sizeof(double)) == 0);

            { /* lite (RK4 stages 2-4): the same A, w0 and SAS power, no forces */
                cabin_stage sl = st; /* last evaluated at another motion: nothing stale may be read */
                fss_cabin_kin kl;
                fss_cabin_motion other = in0;
                for (int i = 0; i < 3; i++) other.tP_m[i] += 0.01, other.vP_mps[i] += 0.02, other.wP_radps[i] -= 0.01;
                CHECK(cabin_stage_eval(&m, &other, (const double(*)[3])BRPa, &kl, &sl) == FSS_OK);
                sl.lite = 1;
                CHECK(cabin_stage_eval(&m, &in0, (const double(*)[3])BRPa, &kl, &sl) == FSS_OK);
                CHECK(memcmp(sl.A, st.A, sizeof st.A) == 0 && memcmp(sl.w0, st.w0, sizeof st.w0) == 0);
                double Pl = cabin_stage_power(&m, &sl, acc), Pst = cabin_stage_power(&m, &st, acc);
                CHECK(memcmp(&Pl, &Pst, sizeof Pl) == 0);
                CHECK(cabin_stage_forces(&m, &sl, acc, NULL, &fb, NULL) == FSS_ERR_INVALID);
            }
            /* the platform's acceleration given in the motion instead (the stage's general form) */
            cabin_stage st2 = st;
            fss_cabin_kin ks2;
            fss_cabin_forces fst2;
            static const double zero6[6] = {0};
            CHECK(cabin_stage_eval(&m, &in, (const double(*)[3])BRPa, &ks2, &st2) == FSS_OK);
            CHECK(cabin_stage_forces(&m, &st2, zero6, NULL, &fst2, NULL) == FSS_OK);
            double wst[6];
            cabin_stage_wrench(&st, acc, wst);
            double sA = fabs(A[5][5]), sF = 0, sT = fabs(f.TA_Nm) + fabs(f.TB_Nm) + 1, sW = 0;
            for (int i = 0; i < 6; i++) sF = fmax(sF, fabs(f.F_N[i]));
            for (int i = 0; i < 3; i++) sW = fmax(sW, fmax(fabs(f0.cab_force_N[i]), fabs(f0.cab_moment_Nm[i])));
            for (int r = 0; r < 6; r++)
                for (int c = 0; c < 6; c++) worst[0] = fmax(worst[0], fabs(st.A[r][c] - A[r][c]) / sA);
            for (int i = 0; i < 3; i++) {
                worst[1] = fmax(worst[1], fabs(st.w0[i] - f0.cab_force_N[i]) / sW);
                worst[1] = fmax(worst[1], fabs(st.w0[3 + i] - f0.cab_moment_Nm[i]) / sW);
                worst[4] = fmax(worst[4], fabs(wst[i] - f.cab_force_N[i]) / sW);
                worst[4] = fmax(worst[4], fabs(wst[3 + i] - f.cab_moment_Nm[i]) / sW);
                NEAR(ks.tP_m[i], k.tP_m[i], 1e-12 * 200);
                NEAR(ks.RP[i][2], k.RP[i][2], 1e-14); /* the terminal axis */
            }
            for (int i = 0; i < 6; i++) {
                worst[2] = fmax(worst[2], fabs(fst.F_N[i] - f.F_N[i]) / sF);
                worst[2] = fmax(worst[2], fabs(gst.F_N[i] - gs.F_N[i]) / sF);
                worst[2] = fmax(worst[2], fabs(fst2.F_N[i] - f.F_N[i]) / sF);
                NEAR(ks.L_m[i], k.L_m[i], 1e-13);
                NEAR(ks.Ldot_mps[i], k.Ldot_mps[i], 1e-12 * (fabs(k.Ldot_mps[i]) + 1));
                NEAR(ks.Lddot_mps2[i], k.Lddot_mps2[i], 1e-11 * (fabs(k.Lddot_mps2[i]) + 1));
            }
            /* the SAS actuators' power by virtual work against sum F_i Ldot_i of the full cabin
             * (its own kinematics and forces) and of the stage's forces */
            double P = cabin_stage_power(&m, &st, acc), Pf = 0, Ps = 0, sP = 0;
            for (int i = 0; i < 6; i++) {
                Pf += f.F_N[i] * k.Ldot_mps[i];
                Ps += fst.F_N[i] * ks.Ldot_mps[i];
                sP += fabs(f.F_N[i] * k.Ldot_mps[i]);
            }
            worst[5] = fmax(worst[5], fmax(fabs(P - Pf), fabs(P - Ps)) / sP);
            worst[3] = fmax(worst[3], (fabs(fst.TA_Nm - f.TA_Nm) + fabs(fst.TB_Nm - f.TB_Nm)) / sT);
            worst[3] = fmax(worst[3], (fabs(fst2.TA_Nm - f.TA_Nm) + fabs(fst2.TB_Nm - f.TB_Nm)) / sT);
            worst[3] = fmax(worst[3], (fabs(gst.TA_Nm - gs.TA_Nm) + fabs(gst.TB_Nm - gs.TB_Nm)) / (fabs(gs.TA_Nm) + fabs(gs.TB_Nm) + 1));
        }
    }
    for (int i = 0; i < 6; i++) CHECK_MSG(worst[i] < 1e-10, "stage output %d: relative difference %.3g", i, worst[i]);
    printf("stage evaluation vs the full cabin: relative differences A %.2g, w0 %.2g, leg forces %.2g, torques %.2g, "
           "wrench %.2g, SAS power (virtual work) %.2g\n", worst[0], worst[1], worst[2], worst[3], worst[4], worst[5]);
}

/* ==== 10b. the stage's two instruction-set builds (stage.c, stage_avx2.c) give the same bits ====
 * Random motions as above, both presets' legs and general legs, rotator moving or at rest, the
 * platform acceleration zero (the simulation's case) or not, forces at an acceleration, at rest
 * or both, the SAS power: every output of the
 * generic and the AVX2 pair compared with memcmp. Reports (and passes) when the processor has no
 * AVX2 (the generic pair is then the only one). */
static void test_stage_isa(void)
{
    if (!cabin_stage_avx2()) {
        printf("stage AVX2 build: not available on this processor/build (generic only)\n");
        return;
    }
    int n = sanitized() ? 20 : 200, compared = 0;
    for (int variant = 0; variant < 3; variant++) {
        fss_model_def d = fss_default_model_def(variant == 1 ? FSS_PRESET_PHYSICAL : FSS_PRESET_PAPER);
        if (variant == 2) {
            d.sas.leg_base_side.com_m[1] = 0.05, d.sas.leg_base_side.com_m[2] = -0.03;
            double J[3][3] = {{1830, 40, -25}, {40, 690, 12}, {-25, 12, 650}};
            memcpy(d.sas.leg_base_side.inertia_kgm2, J, sizeof J);
        }
        fss_model m;
        char err[256];
        CHECK_MSG(fss_model_init(&m, &d, err, sizeof err) == FSS_OK, "%s", err);
        cabin_stage sg, sv;
        memset(&sg, 0, sizeof sg);
        memset(&sv, 0, sizeof sv);
        for (int trial = 0; trial < n; trial++) {
            traj T = traj_rand(&m, 1);
            fss_cabin_motion in;
            traj_motion(&m, &T, 10 * urand(), &in);
            if (trial % 2) in.thA_radps = in.thA_radps2 = in.thB_radps = in.thB_radps2 = 0;
            if (trial % 3) { /* the simulation's stage: zero platform acceleration */
                memset(in.aC_mps2, 0, sizeof in.aC_mps2);
                memset(in.eC_radps2, 0, sizeof in.eC_radps2);
            }
            double acc[6];
            for (int i = 0; i < 6; i++) acc[i] = srand1(0.5);
            m3 BRP = rot_zyx(in.angP_rad[0], in.angP_rad[1], in.angP_rad[2]);
            double BRPa[3][3];
            m3_store(BRP, BRPa);
            fss_cabin_kin kg, kv;
            memset(&kg, 0, sizeof kg);
            memset(&kv, 0, sizeof kv);
            CHECK(cabin_stage_eval_generic(&m, &in, (const double(*)[3])BRPa, &kg, &sg) == FSS_OK);
            CHECK(cabin_stage_eval_avx2(&m, &in, (const double(*)[3])BRPa, &kv, &sv) == FSS_OK);
            CHECK_MSG(memcmp(&sg, &sv, sizeof sg) == 0, "stage state differs (variant %d, trial %d)", variant, trial);
            CHECK_MSG(memcmp(&kg, &kv, sizeof kg) == 0, "stage kinematics differ (variant %d, trial %d)", variant, trial);
            for (int sets = 1; sets < 4; sets++) { /* at acc, at rest, both */
                fss_cabin_forces fg[2], fv[2];
                memset(fg, 0, sizeof fg);
                memset(fv, 0, sizeof fv);
                const double *a = sets & 1 ? acc : NULL, *g = sets & 2 ? m.def.gravity_mps2 : NULL;
                CHECK(cabin_stage_forces_generic(&m, &sg, a, g, &fg[0], &fg[1]) == FSS_OK);
                CHECK(cabin_stage_forces_avx2(&m, &sv, a, g, &fv[0], &fv[1]) == FSS_OK);
                CHECK_MSG(memcmp(fg, fv, sizeof fg) == 0, "stage forces differ (variant %d, trial %d)", variant, trial);
                CHECK_MSG(memcmp(&sg, &sv, sizeof sg) == 0, "H's LU differs (variant %d, trial %d)", variant, trial);
                compared++;
            }
            double Pg = cabin_stage_power_generic(&m, &sg, acc), Pv = cabin_stage_power_avx2(&m, &sv, acc);
            CHECK_MSG(memcmp(&Pg, &Pv, sizeof Pg) == 0, "SAS power differs (variant %d, trial %d)", variant, trial);
            /* lite (the simulation's RK4 stages 2-4): A, w0 and the power the same bits as the full
             * evaluation's, in both builds; k untouched; no forces */
            cabin_stage lg = sg, lv = sv; /* last evaluated at another motion: nothing stale may be read */
            fss_cabin_kin kl;
            fss_cabin_motion other = in;
            for (int i = 0; i < 3; i++) other.tP_m[i] += 0.01, other.vP_mps[i] += 0.02, other.wP_radps[i] -= 0.01;
            CHECK(cabin_stage_eval_generic(&m, &other, (const double(*)[3])BRPa, &kl, &lg) == FSS_OK);
            CHECK(cabin_stage_eval_avx2(&m, &other, (const double(*)[3])BRPa, &kl, &lv) == FSS_OK);
            memset(&kl, 0x5a, sizeof kl);
            lg.lite = lv.lite = 1;
            CHECK(cabin_stage_eval_generic(&m, &in, (const double(*)[3])BRPa, &kl, &lg) == FSS_OK);
            CHECK(cabin_stage_eval_avx2(&m, &in, (const double(*)[3])BRPa, &kl, &lv) == FSS_OK);
            int untouched = 1;
            for (size_t b = 0; b < sizeof kl; b++) untouched &= ((unsigned char *)&kl)[b] == 0x5a;
            CHECK_MSG(untouched || (in.thA_radps || in.thA_radps2 || in.thB_radps || in.thB_radps2),
                      "a lite evaluation with the rotator at rest wrote k (variant %d, trial %d)", variant, trial);
            CHECK_MSG(memcmp(&lg, &lv, sizeof lg) == 0, "lite stage state differs (variant %d, trial %d)", variant, trial);
            CHECK(memcmp(lg.A, sg.A, sizeof lg.A) == 0 && memcmp(lg.w0, sg.w0, sizeof lg.w0) == 0);
            double Plg = cabin_stage_power_generic(&m, &lg, acc), Plv = cabin_stage_power_avx2(&m, &lv, acc);
            CHECK(memcmp(&Plg, &Pg, sizeof Pg) == 0 && memcmp(&Plv, &Pg, sizeof Pg) == 0);
            fss_cabin_forces fl;
            CHECK(cabin_stage_forces_generic(&m, &lg, acc, NULL, &fl, NULL) == FSS_ERR_INVALID);
            CHECK(cabin_stage_forces_avx2(&m, &lv, acc, NULL, &fl, NULL) == FSS_ERR_INVALID);
        }
    }
    printf("stage AVX2 build vs generic: %d evaluations, the same bits\n", compared);
}

/* ==== 11. the spatial-inertia solve (math/lin6.c) against the general LU ==== */
static void test_spatial_solve(void)
{
    double worst = 0;
    for (int trial = 0; trial < 200; trial++) {
        double M = 1000 + 5e4 * urand();
        v3 r = v3_make(srand1(2), srand1(2), srand1(12)), c = v3_scale(r, M);
        m3 Ic = m3_zero(); /* a random inertia about the mass centre: Q diag Q^T */
        m3 Q = rot_exp(v3_make(srand1(3), srand1(3), srand1(3)));
        Ic = m3_rotate_tensor(Q, m3_diag(1e4 * (1 + urand()), 1e4 * (1 + urand()), 2e4 * (1 + urand())));
        m3 IO = m3_add(Ic, m3_parallel_axis(M, r));
        mat6 A;
        m3 blk[2][2] = {{m3_scale(m3_identity(), M), m3_scale(m3_skew(c), -1.0)}, {m3_skew(c), IO}};
        for (int i = 0; i < 6; i++)
            for (int j = 0; j < 6; j++) A.a[i][j] = blk[i / 3][j / 3].m[i % 3][j % 3];
        double b[6], x1[6], x2[6];
        for (int i = 0; i < 6; i++) b[i] = srand1(1e5);
        CHECK(mat6_spatial_solve(&A, b, x1) == 0);
        CHECK(mat6_solve(&A, b, x2) == 0);
        double sc = 0;
        for (int i = 0; i < 6; i++) sc = fmax(sc, fabs(x2[i]));
        for (int i = 0; i < 6; i++) worst = fmax(worst, fabs(x1[i] - x2[i]) / sc);
    }
    CHECK_MSG(worst < 1e-11, "spatial solve vs LU: %.3g", worst);
    printf("spatial-inertia solve vs 6x6 LU: max relative difference %.2g\n", worst);
}

int main(void)
{
    test_statics();
    test_virtual_work();
    test_power_balance();
    test_invariances();
    test_kinematics_fd();
    test_forward_kinematics();
    test_dalembert();
    test_reaction_inertia();
    test_details();
    test_stage();
    test_stage_isa();
    test_spatial_solve();
    return test_report("test_cabin");
}
