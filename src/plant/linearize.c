/* The coupled plant linearised about its unloaded equilibrium (fss/linear.h): central differences of
 * the plant's derivative (plant.h), no simulation. */
#include <gsl/gsl_eigen.h>
#include <gsl/gsl_linalg.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fss/linear.h"
#include "fss/lumped.h"
#include "math/vec3.h"
#include "plant/plant.h"

const char *const fss_lin_state_names[FSS_LIN_NX] = {
    "platform_x_m",    "platform_y_m",    "platform_z_m",    "platform_phix_rad", "platform_phiy_rad", "platform_phiz_rad",
    "platform_vx_mps", "platform_vy_mps", "platform_vz_mps", "platform_wx_radps", "platform_wy_radps", "platform_wz_radps",
    "sas_x_m",         "sas_y_m",         "sas_z_m",         "sas_rhox_rad",      "sas_rhoy_rad",      "sas_rhoz_rad",
    "sas_vx_mps",      "sas_vy_mps",      "sas_vz_mps",      "sas_wx_radps",      "sas_wy_radps",      "sas_wz_radps"};
const char *const fss_lin_input_names[FSS_LIN_NU] = {
    "wind_fx_N",      "wind_fy_N",      "wind_fz_N",      "wind_mx_Nm",        "wind_my_Nm",        "wind_mz_Nm",
    "sas_cmd_ax_mps2", "sas_cmd_ay_mps2", "sas_cmd_az_mps2", "sas_cmd_ex_radps2", "sas_cmd_ey_radps2", "sas_cmd_ez_radps2"};
const char *const fss_lin_output_names[FSS_LIN_NY] = {
    "terminal_error_x_m", "terminal_error_y_m", "terminal_error_z_m", "pointing_error_x_rad", "pointing_error_y_rad",
    "pointing_error_z_rad", "accel_x_mps2",     "accel_y_mps2",       "accel_z_mps2",         "accel_ex_radps2",
    "accel_ey_radps2",      "accel_ez_radps2",  "pose_x_m",           "pose_y_m",             "pose_z_m",
    "pose_phix_rad",        "pose_phiy_rad",    "pose_phiz_rad"};

/* Wrench at O_C of force f and moment mo applied at the wind's application point (global). */
static void wrench_of(const fss_model *m, const double R[3][3], const double u[6], double W[6])
{
    double r[3];
    for (int i = 0; i < 3; i++)
        r[i] = R[i][0] * m->def.wind.application_point_m[0] + R[i][1] * m->def.wind.application_point_m[1] +
               R[i][2] * m->def.wind.application_point_m[2];
    W[0] = u[0];
    W[1] = u[1];
    W[2] = u[2];
    W[3] = u[3] + r[1] * u[2] - r[2] * u[1];
    W[4] = u[4] + r[2] * u[0] - r[0] * u[2];
    W[5] = u[5] + r[0] * u[1] - r[1] * u[0];
}

/* FSS_OK when fss_linearize can linearise m's plant, else its message */
static int linearize_supported(const fss_model *m, char *err, size_t errlen)
{
    if (m->def.cable.model == FSS_CABLE_LUMPED) {
        if (err) snprintf(err, errlen, "cable.model=lumped: the chains' node states are not states of the 24-state "
                                       "linear model (straight | catenary are; fss_linearize_system has them)");
        return FSS_ERR_INVALID;
    }
    return FSS_OK;
}

/* the linearised state is the plant's platform and SAS, in the plant's layout, then the chains' */
_Static_assert((int)FSS_LIN_NX == (int)PY_MECH_N && (int)FSS_LIN_X_PHI == (int)PY_PHI && (int)FSS_LIN_X_V == (int)PY_V &&
                   (int)FSS_LIN_X_W == (int)PY_W && (int)FSS_LIN_X_SAS_T == (int)PY_SAS_T &&
                   (int)FSS_LIN_X_SAS_RHO == (int)PY_SAS_RHO && (int)FSS_LIN_X_SAS_V == (int)PY_SAS_V &&
                   (int)FSS_LIN_X_SAS_W == (int)PY_SAS_W,
               "the linearised state is the plant's platform and SAS");

void fss_linear_system_free(fss_linear_system *s)
{
    if (!s) return;
    free(s->A);
    free(s->B);
    free(s->C);
    free(s->D);
    free(s->x0);
    free(s->state_names);
    memset(s, 0, sizeof *s);
}

int fss_linear_system_alloc(fss_linear_system *s, int nx, int nu, int ny)
{
    memset(s, 0, sizeof *s);
    s->nx = nx, s->nu = nu, s->ny = ny;
    size_t n = (size_t)nx;
    s->A = calloc(n * n + 1, sizeof(double));
    s->B = calloc(n * (size_t)nu + 1, sizeof(double));
    s->C = calloc((size_t)ny * n + 1, sizeof(double));
    s->D = calloc((size_t)ny * (size_t)nu + 1, sizeof(double));
    s->x0 = calloc(n + 1, sizeof(double));
    s->state_names = calloc(n + 1, sizeof *s->state_names);
    if (!s->A || !s->B || !s->C || !s->D || !s->x0 || !s->state_names) {
        fss_linear_system_free(s);
        return FSS_ERR_NOMEM;
    }
    return FSS_OK;
}

/* The names of the chains' node states (fss/lumped.h's layout: positions, then velocities; node
 * (j, i) of cable j = 1..6, interior node i = 1..nn from the anchor). */
static void chain_state_name(int k, int nn, char *buf, size_t len)
{
    int half = 18 * nn, vel = k >= half, q = k % half, node = q / 3, c = q % 3;
    static const char *const ax[3] = {"x", "y", "z"};
    snprintf(buf, len, "cable%d_node%d_%s%s_%s", node / nn + 1, node % nn + 1, vel ? "v" : "", ax[c], vel ? "mps" : "m");
}

int fss_linearize_system(const fss_model *m0, fss_linear_system *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    /* the plant (without the ideal compensation: the SAS as its state and input), unloaded, in still
     * air, at the model's rotator angles, about the nominal state at rest (the lumped chains in their
     * static equilibrium with the platform there, as a simulation starts) */
    fss_plant *P = malloc(sizeof *P);
    if (!P) return FSS_ERR_NOMEM;
    int st = plant_init_linear(P, m0, err, errlen); /* (never stepped: no RK4 check of the chains' axial modes) */
    if (st) {
        plant_free(P);
        free(P);
        return st;
    }
    const int nx = FSS_LIN_NX + (int)P->nc;
    st = fss_linear_system_alloc(out, nx, FSS_LIN_NU, FSS_LIN_NY);
    double *x = NULL, *fp = NULL, *fm = NULL;
    int have_msg = 0; /* err holds the message already */
    if (!st) {
        x = malloc((size_t)nx * sizeof *x);
        fp = malloc((size_t)nx * sizeof *fp);
        fm = malloc((size_t)nx * sizeof *fm);
        if (!x || !fp || !fm) st = FSS_ERR_NOMEM;
    }
    plant_in in;
    plant_in_init(P, &in);
    double y0[PY_N], R[3][3];
    plant_state_nominal(P, y0);
    double *x0 = out->x0;
    if (!st) {
        memcpy(x0, y0, FSS_LIN_NX * sizeof(double)); /* platform and SAS: the first FSS_LIN_NX = PY_MECH_N of the layout */
        fss_platform_rotation(m0, y0 + PY_PHI, R);
        for (int i = 0; i < FSS_LIN_NX; i++) snprintf(out->state_names[i], sizeof out->state_names[i], "%s", fss_lin_state_names[i]);
    }
    if (!st && P->nc) {
        fss_platform_state p;
        fss_platform_state_unpack(y0 + PY_T, &p);
        st = fss_lumped_static(P->lumped, &p, x0 + FSS_LIN_NX, err, errlen);
        have_msg = st != 0;
        out->chain_nodes = fss_lumped_nodes(P->lumped);
        for (int k = 0; k < (int)P->nc; k++)
            chain_state_name(k, out->chain_nodes, out->state_names[FSS_LIN_NX + k], sizeof out->state_names[0]);
    }

    double zero6[6] = {0}, yp[FSS_LIN_NY], ym[FSS_LIN_NY];
    double *A = out->A, *B = out->B, *C = out->C, *D = out->D;
    const int nu = FSS_LIN_NU;
    /* state columns: central differences, step 1e-6 in SI units (the map is smooth; roundoff on
     * the 150 m platform height is 1e-14 m, truncation O(h^2)) */
    const double h = 1e-6;
    /* wind.model = field: the mean wind's aerodynamic damping in every direction, the wrench D_aero [v; w]
     * (fss_wind_cabin_wrench_jacobian at the mean wind, plant.h) at each column's state; zero otherwise
     * (the lumped chains are linearised in still air: plant_in.still_air) */
    double Wa[6];
    for (int j = 0; j < nx && !st; j++) {
        memcpy(x, x0, (size_t)nx * sizeof *x);
        x[j] = x0[j] + h;
        plant_aero_damping_wrench(P, x, Wa);
        st = fss_plant_eval(P, &in, x, zero6, Wa, fp, yp);
        x[j] = x0[j] - h;
        plant_aero_damping_wrench(P, x, Wa);
        if (!st) st = fss_plant_eval(P, &in, x, zero6, Wa, fm, ym);
        for (int i = 0; i < nx; i++) A[(size_t)i * nx + j] = (fp[i] - fm[i]) / (2 * h);
        for (int i = 0; i < FSS_LIN_NY; i++) C[(size_t)i * nx + j] = (yp[i] - ym[i]) / (2 * h);
    }
    /* input columns: the equations are affine in the wrench and the SAS acceleration */
    for (int j = 0; j < nu && !st; j++) {
        double u[FSS_LIN_NU] = {0}, W[6], a[6];
        double hu = j < FSS_LIN_U_SAS ? 1.0 : 1e-3; /* N, N m; m/s^2, rad/s^2 */
        for (int sg = 0; sg < 2 && !st; sg++) {
            u[j] = sg ? -hu : hu;
            wrench_of(m0, CM33(R), u, W);
            memcpy(a, u + FSS_LIN_U_SAS, sizeof a);
            st = fss_plant_eval(P, &in, x0, a, W, sg ? fm : fp, sg ? ym : yp);
        }
        for (int i = 0; i < nx; i++) B[(size_t)i * nu + j] = (fp[i] - fm[i]) / (2 * hu);
        for (int i = 0; i < FSS_LIN_NY; i++) D[(size_t)i * nu + j] = (yp[i] - ym[i]) / (2 * hu);
    }
    if (st && err && !have_msg) snprintf(err, errlen, "linearisation: %s", fss_status_string(st));
    if (st) fss_linear_system_free(out);
    free(x);
    free(fp);
    free(fm);
    plant_free(P);
    free(P);
    return st;
}

/* The 24-state model of a system of 24 states (the same row-major layout). */
static void model_of_system(const fss_linear_system *s, fss_linear_model *out)
{
    memcpy(out->A, s->A, sizeof out->A);
    memcpy(out->B, s->B, sizeof out->B);
    memcpy(out->C, s->C, sizeof out->C);
    memcpy(out->D, s->D, sizeof out->D);
    memcpy(out->x0, s->x0, sizeof out->x0);
}

int fss_linearize(const fss_model *m0, fss_linear_model *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    int st = linearize_supported(m0, err, errlen);
    if (st) return st;
    fss_linear_system s;
    if ((st = fss_linearize_system(m0, &s, err, errlen))) return st;
    model_of_system(&s, out);
    fss_linear_system_free(&s);
    return FSS_OK;
}

typedef struct {
    double re, im;
} cplx;

static int cmp_cplx(const void *a, const void *b)
{
    const cplx *x = a, *y = b;
    double fx = fabs(x->im), fy = fabs(y->im);
    if (fx != fy) return (fx > fy) - (fx < fy);
    if (x->im != y->im) return (x->im > y->im) - (x->im < y->im);
    return (x->re > y->re) - (x->re < y->re);
}

int fss_linear_eigenvalues(const double *a, int n, double *re, double *im)
{
    gsl_matrix *A = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)n);
    gsl_eigen_nonsymm_workspace *w = gsl_eigen_nonsymm_alloc((size_t)n);
    cplx *c = malloc((size_t)n * sizeof *c);
    int rc = -1;
    if (A && ev && w && c) {
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) gsl_matrix_set(A, (size_t)i, (size_t)j, a[i * n + j]);
        if (!gsl_eigen_nonsymm(A, ev, w)) {
            for (int i = 0; i < n; i++) {
                c[i].re = GSL_REAL(gsl_vector_complex_get(ev, (size_t)i));
                c[i].im = GSL_IMAG(gsl_vector_complex_get(ev, (size_t)i));
            }
            qsort(c, (size_t)n, sizeof *c, cmp_cplx);
            for (int i = 0; i < n; i++) {
                re[i] = c[i].re;
                im[i] = c[i].im;
            }
            rc = n;
        }
    }
    free(c);
    if (w) gsl_eigen_nonsymm_free(w);
    gsl_vector_complex_free(ev);
    gsl_matrix_free(A);
    return rc;
}

/* ---- the lumped chains condensed (fss_linear_condense_chains_modes) ----
 * In first-order form. The chains' positions are x_c = T x_p + Phi q + y_r: their static shape with the platform's
 * pose x_p (T = -A_cx^-1 A_cp; A_cx the chains' velocity rows on their positions, A_cp on the pose), the K kept
 * fixed-interface modes q (A_cx Phi = Phi Lambda, Lambda = -omega^2; Psi^T the left eigenvectors, Psi^T Phi = I),
 * and a quasi-static residual y_r in the other modes (Psi^T y_r = 0). Their velocities are v_c = T_v v_p + Phi q'
 * (T_v = T A_pv, A_pv the pose rows on the velocity). The chains' rows, with
 * f = (A_cv + A_cc T_v) v_p + A_cc Phi q' + B_c u - T_v v_p' (A_cv their rows on v_p, A_cc on v_c), give
 *     q''  = Lambda q + Psi^T f                           (the kept modes, Craig-Bampton)
 *     y_r  = -A_cx^-1 P_r f,  P_r = I - Phi Psi^T           (the rest follows quasi-statically, with its inertia)
 * so y_r = G v_p' + H v_p + J u + M q'. Substituted into every row of the 24 states, the modes' and the outputs';
 * the platform's velocity rows are implicit in v_p' (E v_p' = ..., E = I - A_vx G - ...: the chains' mass added to
 * the platform's). With K = 0 it is Guyan's reduction (y_r the whole quasi-static response). */
static int lu_solve_cols(int n, const double *M, int ncols, double *X) /* X <- M^-1 X (X n x ncols, row-major) */
{
    gsl_matrix *A = gsl_matrix_alloc((size_t)n, (size_t)n);
    gsl_permutation *p = gsl_permutation_alloc((size_t)n);
    gsl_vector *b = gsl_vector_alloc((size_t)n);
    int s, st = (A && p && b) ? FSS_OK : FSS_ERR_NOMEM;
    if (!st) {
        for (int i = 0; i < n; i++)
            for (int j = 0; j < n; j++) gsl_matrix_set(A, (size_t)i, (size_t)j, M[(size_t)i * n + j]);
        if (gsl_linalg_LU_decomp(A, p, &s)) st = FSS_ERR_SINGULAR;
    }
    for (int c = 0; c < ncols && !st; c++) {
        for (int i = 0; i < n; i++) gsl_vector_set(b, (size_t)i, X[(size_t)i * ncols + c]);
        if (gsl_linalg_LU_svx(A, p, b)) st = FSS_ERR_SINGULAR;
        for (int i = 0; i < n; i++) X[(size_t)i * ncols + c] = gsl_vector_get(b, (size_t)i);
    }
    gsl_matrix_free(A);
    gsl_permutation_free(p);
    gsl_vector_free(b);
    return st;
}

/* The band whose chain modes a design keeps (Hz): the cabin's own modes (0.35-0.9 Hz on fast) and the SAS loop's
 * crossover lie below it; above it the chains respond quasi-statically in the loop's band (the residual y_r). */
#define CHAIN_MODE_BAND_HZ 2.0
typedef struct {
    double freq_hz, score;
    int idx;
} chain_mode_rank;
static int cmp_mode_score(const void *a, const void *b)
{
    double x = ((const chain_mode_rank *)a)->score, y = ((const chain_mode_rank *)b)->score;
    return x < y ? 1 : x > y ? -1 : 0;
}
static int cmp_mode_freq(const void *a, const void *b)
{
    double x = ((const chain_mode_rank *)a)->freq_hz, y = ((const chain_mode_rank *)b)->freq_hz;
    return x < y ? -1 : x > y ? 1 : 0;
}

/* The K fixed-interface modes of the chains (the platform held) that most change the platform's statics: mode i adds
 * the rank-one term A_vx phi_i psi_i^T A_cp / omega_i^2 to the chains' static compliance seen by the platform, scored
 * by its norm |A_vx phi_i| |psi_i^T A_cp| / omega_i^2. Phi (nq x K, each scaled to a largest node displacement of
 * 1 m), PsiT (K x nq), lam (K, -omega^2), freq (K, Hz), by frequency. */
static int chain_modes(const fss_linear_system *s, const double *Acx, int K, double *Phi, double *PsiT, double *lam,
                       double *freq)
{
    const int N = FSS_LIN_NX, nx = s->nx, nq = (nx - N) / 2, q0 = N, v0 = N + nq;
    gsl_matrix *M = gsl_matrix_alloc((size_t)nq, (size_t)nq), *V = gsl_matrix_alloc((size_t)nq, (size_t)nq);
    gsl_vector_complex *ev = gsl_vector_complex_alloc((size_t)nq);
    gsl_matrix_complex *evec = gsl_matrix_complex_alloc((size_t)nq, (size_t)nq);
    gsl_eigen_nonsymmv_workspace *ws = gsl_eigen_nonsymmv_alloc((size_t)nq);
    double *W = malloc(sizeof(double) * (size_t)nq * nq);
    chain_mode_rank *rk = malloc(sizeof *rk * (size_t)nq);
    int st = (M && V && ev && evec && ws && W && rk) ? FSS_OK : FSS_ERR_NOMEM;
    if (!st) {
        for (int i = 0; i < nq; i++)
            for (int j = 0; j < nq; j++) gsl_matrix_set(M, (size_t)i, (size_t)j, Acx[(size_t)i * nq + j]);
        if (gsl_eigen_nonsymmv(M, ev, evec, ws)) st = FSS_ERR_NOCONV;
    }
    /* the chains' stiffness is symmetric and their mass diagonal: real eigenvalues -omega^2 */
    for (int i = 0; i < nq && !st; i++) {
        gsl_complex l = gsl_vector_complex_get(ev, (size_t)i);
        if (GSL_REAL(l) >= 0 || fabs(GSL_IMAG(l)) > 1e-6 * fabs(GSL_REAL(l))) st = FSS_ERR_NOCONV;
        rk[i].idx = i;
        rk[i].freq_hz = sqrt(fabs(GSL_REAL(l))) / (2 * M_PI);
        for (int r = 0; r < nq; r++) gsl_matrix_set(V, (size_t)r, (size_t)i, GSL_REAL(gsl_matrix_complex_get(evec, (size_t)r, (size_t)i)));
    }
    if (!st) { /* W = V^-1: its rows the left eigenvectors */
        for (int i = 0; i < nq; i++)
            for (int j = 0; j < nq; j++) W[(size_t)i * nq + j] = (i == j);
        double *Vr = calloc((size_t)nq * nq, sizeof(double));
        if (!Vr) st = FSS_ERR_NOMEM;
        for (int i = 0; i < nq && !st; i++)
            for (int j = 0; j < nq; j++) Vr[(size_t)i * nq + j] = gsl_matrix_get(V, (size_t)i, (size_t)j);
        if (!st) st = lu_solve_cols(nq, Vr, nq, W);
        free(Vr);
    }
    for (int i = 0; i < nq && !st; i++) {
        double a2 = 0, b2 = 0, w2 = 4 * M_PI * M_PI * rk[i].freq_hz * rk[i].freq_hz;
        for (int r = 0; r < 6; r++) {
            double a = 0, b = 0;
            for (int j = 0; j < nq; j++) {
                a += s->A[(size_t)(FSS_LIN_X_V + r) * nx + q0 + j] * gsl_matrix_get(V, (size_t)j, (size_t)i);
                b += W[(size_t)i * nq + j] * s->A[(size_t)(v0 + j) * nx + FSS_LIN_X_T + r];
            }
            a2 += a * a, b2 += b * b;
        }
        rk[i].score = sqrt(a2 * b2) / w2;
        if (rk[i].freq_hz > CHAIN_MODE_BAND_HZ) rk[i].score *= 1e-12; /* quasi-static in the loop's band: the residual */
    }
    if (!st) {
        qsort(rk, (size_t)nq, sizeof *rk, cmp_mode_score);
        qsort(rk, (size_t)K, sizeof *rk, cmp_mode_freq);
        for (int k = 0; k < K; k++) {
            int i = rk[k].idx;
            double big = 0;
            for (int j = 0; j < nq; j++) big = fmax(big, fabs(gsl_matrix_get(V, (size_t)j, (size_t)i)));
            for (int j = 0; j < nq; j++) {
                Phi[(size_t)j * K + k] = gsl_matrix_get(V, (size_t)j, (size_t)i) / big;
                PsiT[(size_t)k * nq + j] = W[(size_t)i * nq + j] * big;
            }
            freq[k] = rk[k].freq_hz;
            lam[k] = -4 * M_PI * M_PI * freq[k] * freq[k];
        }
    }
    gsl_matrix_free(M), gsl_matrix_free(V), gsl_vector_complex_free(ev), gsl_matrix_complex_free(evec);
    if (ws) gsl_eigen_nonsymmv_free(ws);
    free(W), free(rk);
    return st;
}

int fss_linear_condense_chains_modes(const fss_linear_system *s, int K, fss_linear_system *out, double *freq_hz)
{
    memset(out, 0, sizeof *out);
    const int N = FSS_LIN_NX, nu = FSS_LIN_NU, ny = FSS_LIN_NY, nx = s->nx, nq = (s->nx - N) / 2, q0 = N, v0 = N + nq;
    if (nq <= 0 || nx != N + 2 * nq || K < 0 || K > nq) return FSS_ERR_INVALID;
    const int no = N + 2 * K, m0 = N, m1 = N + K; /* the reduced state: the 24, the modes q, their rates q' */
    const double *A = s->A, *B = s->B;
#define AT(i, j) A[(size_t)(i) * nx + (j)]
    /* Z's blocks (nq rows): G 0-5 (on v_p'), H 6-11 (on v_p), J 12.. (on u), M (on q', K): first the right sides
     * T_v, -(A_cv + A_cc T_v), -B_c, -A_cc Phi, then A_cx^-1 P_r of them */
    const int WZ = 12 + nu + K, cJ = 12, cM = 12 + nu;
    double *Acx = malloc(sizeof(double) * (size_t)nq * nq), *T = malloc(sizeof(double) * (size_t)nq * 6);
    double *Tv = malloc(sizeof(double) * (size_t)nq * 6), *Z = calloc((size_t)nq * WZ, sizeof(double));
    double *Phi = malloc(sizeof(double) * ((size_t)nq * K + 1)), *PsiT = malloc(sizeof(double) * ((size_t)K * nq + 1));
    double *lam = malloc(sizeof(double) * ((size_t)K + 1)), *fq = malloc(sizeof(double) * ((size_t)K + 1));
    double *Pm = calloc((size_t)K * WZ + 1, sizeof(double));
    const int nr = no + ny; /* the rows built: the reduced state's, then the outputs' */
    double *Ar = calloc((size_t)nr * no, sizeof(double)), *Br = calloc((size_t)nr * nu, sizeof(double));
    double *Gv = calloc((size_t)nr * 6, sizeof(double));
    int st = (Acx && T && Tv && Z && Phi && PsiT && lam && fq && Pm && Ar && Br && Gv) ? FSS_OK : FSS_ERR_NOMEM;
    for (int i = 0; i < nq && !st; i++) {
        for (int j = 0; j < nq; j++) Acx[(size_t)i * nq + j] = AT(v0 + i, q0 + j);
        for (int k = 0; k < 6; k++) T[(size_t)i * 6 + k] = -AT(v0 + i, FSS_LIN_X_T + k);
    }
    if (!st) st = lu_solve_cols(nq, Acx, 6, T); /* T = -A_cx^-1 A_cp */
    if (!st && K > 0) st = chain_modes(s, Acx, K, Phi, PsiT, lam, fq);
    for (int i = 0; i < nq && !st; i++) {
        double *z = Z + (size_t)i * WZ;
        for (int k = 0; k < 6; k++) {
            double tv = 0;
            for (int l = 0; l < 6; l++) tv += T[(size_t)i * 6 + l] * AT(FSS_LIN_X_T + l, FSS_LIN_X_V + k);
            Tv[(size_t)i * 6 + k] = z[k] = tv;
        }
    }
    for (int i = 0; i < nq && !st; i++) {
        double *z = Z + (size_t)i * WZ;
        for (int k = 0; k < 6; k++) {
            double h = -AT(v0 + i, FSS_LIN_X_V + k);
            for (int l = 0; l < nq; l++) h -= AT(v0 + i, v0 + l) * Tv[(size_t)l * 6 + k];
            z[6 + k] = h;
        }
        for (int k = 0; k < nu; k++) z[cJ + k] = -B[(size_t)(v0 + i) * nu + k];
        for (int j = 0; j < K; j++) {
            double mm = 0;
            for (int l = 0; l < nq; l++) mm -= AT(v0 + i, v0 + l) * Phi[(size_t)l * K + j];
            z[cM + j] = mm;
        }
    }
    /* the modes' share of the right sides, Psi^T Z, before the solve; then Z <- A_cx^-1 Z - Phi Lambda^-1 Psi^T Z */
    for (int j = 0; j < K && !st; j++)
        for (int c = 0; c < WZ; c++) {
            double v = 0;
            for (int l = 0; l < nq; l++) v += PsiT[(size_t)j * nq + l] * Z[(size_t)l * WZ + c];
            Pm[(size_t)j * WZ + c] = v;
        }
    if (!st) st = lu_solve_cols(nq, Acx, WZ, Z);
    for (int i = 0; i < nq && !st && K > 0; i++)
        for (int c = 0; c < WZ; c++) {
            double v = 0;
            for (int j = 0; j < K; j++) v += Phi[(size_t)i * K + j] * Pm[(size_t)j * WZ + c] / lam[j];
            Z[(size_t)i * WZ + c] -= v;
        }
    if (!st) {
        /* a row r of the 24 states or the outputs (its chain columns ax, av, its 24-state and input parts), the chains
         * substituted: r_x x + r_u u + (ax T) x_p + (ax H + av T_v) v_p + (ax Phi) q + (ax M + av Phi) q'
         * + (ax J) u + (ax G) v_p' */
        for (int r = 0; r < nr; r++) {
            int isx = r < N, ism = r >= N && r < no;
            double *ox = Ar + (size_t)r * no, *ou = Br + (size_t)r * nu, *og = Gv + (size_t)r * 6;
            if (ism) {
                int j = r < m1 ? r - m0 : r - m1;
                if (r < m1) { /* q' */
                    ox[m1 + j] = 1;
                    continue;
                }
                /* q'' = Lambda q + Psi^T f, f = -(the right sides) on [v_p'; v_p; u; q'] */
                const double *pm = Pm + (size_t)j * WZ;
                ox[m0 + j] = lam[j];
                for (int k = 0; k < 6; k++) og[k] = -pm[k], ox[FSS_LIN_X_V + k] = -pm[6 + k];
                for (int k = 0; k < nu; k++) ou[k] = -pm[cJ + k];
                for (int l = 0; l < K; l++) ox[m1 + l] = -pm[cM + l];
                continue;
            }
            int ro = isx ? r : r - no; /* the row of s: a state's or an output's */
            const double *row = isx ? A + (size_t)ro * nx : s->C + (size_t)ro * nx;
            const double *rowu = isx ? B + (size_t)ro * nu : s->D + (size_t)ro * nu;
            for (int j = 0; j < N; j++) ox[j] = row[j];
            for (int k = 0; k < nu; k++) ou[k] = rowu[k];
            for (int i = 0; i < nq; i++) {
                double ax = row[q0 + i], av = row[v0 + i];
                if (ax == 0 && av == 0) continue;
                const double *z = Z + (size_t)i * WZ;
                for (int k = 0; k < 6; k++) {
                    ox[FSS_LIN_X_T + k] += ax * T[(size_t)i * 6 + k];
                    ox[FSS_LIN_X_V + k] += ax * z[6 + k] + av * Tv[(size_t)i * 6 + k];
                    og[k] += ax * z[k];
                }
                for (int k = 0; k < nu; k++) ou[k] += ax * z[cJ + k];
                for (int j = 0; j < K; j++) {
                    ox[m0 + j] += ax * Phi[(size_t)i * K + j];
                    ox[m1 + j] += ax * z[cM + j] + av * Phi[(size_t)i * K + j];
                }
            }
        }
        /* the platform's velocity rows: (I - Gv_v) v_p' = Ar_v x + Br_v u */
        const int WX = no + nu;
        double E[36], *X = malloc(sizeof(double) * 6 * WX);
        if (!X) st = FSS_ERR_NOMEM;
        for (int a = 0; a < 6 && !st; a++) {
            const int r = FSS_LIN_X_V + a;
            for (int b = 0; b < 6; b++) E[a * 6 + b] = (a == b) - Gv[(size_t)r * 6 + b];
            for (int j = 0; j < no; j++) X[a * WX + j] = Ar[(size_t)r * no + j];
            for (int k = 0; k < nu; k++) X[a * WX + no + k] = Br[(size_t)r * nu + k];
        }
        if (!st) st = lu_solve_cols(6, E, WX, X);
        /* every row: its v_p' term with v_p' = X [x; u] */
        for (int r = 0; r < nr && !st; r++) {
            double *ox = Ar + (size_t)r * no, *ou = Br + (size_t)r * nu, *og = Gv + (size_t)r * 6;
            if (r >= FSS_LIN_X_V && r < FSS_LIN_X_V + 6) { /* v_p' itself */
                for (int j = 0; j < no; j++) ox[j] = X[(r - FSS_LIN_X_V) * WX + j];
                for (int k = 0; k < nu; k++) ou[k] = X[(r - FSS_LIN_X_V) * WX + no + k];
                continue;
            }
            for (int a = 0; a < 6; a++) {
                if (og[a] == 0) continue;
                for (int j = 0; j < no; j++) ox[j] += og[a] * X[a * WX + j];
                for (int k = 0; k < nu; k++) ou[k] += og[a] * X[a * WX + no + k];
            }
        }
        free(X);
    }
    if (!st) st = fss_linear_system_alloc(out, no, nu, ny);
    if (!st) {
        memcpy(out->A, Ar, sizeof(double) * (size_t)no * no);
        memcpy(out->B, Br, sizeof(double) * (size_t)no * nu);
        memcpy(out->C, Ar + (size_t)no * no, sizeof(double) * (size_t)ny * no);
        memcpy(out->D, Br + (size_t)no * nu, sizeof(double) * (size_t)ny * nu);
        memcpy(out->x0, s->x0, sizeof(double) * N);
        for (int i = 0; i < N; i++) snprintf(out->state_names[i], sizeof out->state_names[i], "%s", fss_lin_state_names[i]);
        for (int j = 0; j < K; j++) {
            snprintf(out->state_names[m0 + j], sizeof out->state_names[0], "cable_mode%d_m", j + 1);
            snprintf(out->state_names[m1 + j], sizeof out->state_names[0], "cable_mode%d_mps", j + 1);
            if (freq_hz) freq_hz[j] = fq[j];
        }
    }
#undef AT
    free(Acx), free(T), free(Tv), free(Z), free(Phi), free(PsiT), free(lam), free(fq), free(Pm), free(Ar), free(Br), free(Gv);
    return st;
}

int fss_linear_condense_chains(const fss_linear_system *s, fss_linear_model *out)
{
    memset(out, 0, sizeof *out);
    fss_linear_system r;
    int st = fss_linear_condense_chains_modes(s, 0, &r, NULL);
    if (st) return st;
    model_of_system(&r, out);
    fss_linear_system_free(&r);
    return FSS_OK;
}

int fss_linearize_condensed(const fss_model *m, fss_linear_model *out, char *err, size_t errlen)
{
    if (m->def.cable.model != FSS_CABLE_LUMPED) return fss_linearize(m, out, err, errlen);
    fss_linear_system s;
    int st = fss_linearize_system(m, &s, err, errlen);
    if (st) return st;
    st = fss_linear_condense_chains(&s, out);
    if (st && err) snprintf(err, errlen, "condensing the lumped chains: %s", fss_status_string(st));
    fss_linear_system_free(&s);
    return st;
}

int fss_linearize_condensed_modes(const fss_model *m, int K, fss_linear_system *out, double *freq_hz, char *err,
                                  size_t errlen)
{
    memset(out, 0, sizeof *out);
    fss_linear_system s;
    int st = fss_linearize_system(m, &s, err, errlen);
    if (st) return st;
    if (m->def.cable.model != FSS_CABLE_LUMPED) { /* no chains: the 24-state model itself */
        *out = s;
        return FSS_OK;
    }
    int nq = (s.nx - FSS_LIN_NX) / 2;
    if (K > nq) {
        if (err) snprintf(err, errlen, "%d cable modes asked for: the lumped chains have %d", K, nq);
        fss_linear_system_free(&s);
        return FSS_ERR_INVALID;
    }
    st = fss_linear_condense_chains_modes(&s, K, out, freq_hz);
    if (st && err) snprintf(err, errlen, "condensing the lumped chains (%d modes kept): %s", K, fss_status_string(st));
    fss_linear_system_free(&s);
    return st;
}
