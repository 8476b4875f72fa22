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
    int st = plant_init(P, m0, 0, err, errlen);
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

int fss_linearize(const fss_model *m0, fss_linear_model *out, char *err, size_t errlen)
{
    memset(out, 0, sizeof *out);
    int st = linearize_supported(m0, err, errlen);
    if (st) return st;
    fss_linear_system s;
    if ((st = fss_linearize_system(m0, &s, err, errlen))) return st;
    memcpy(out->A, s.A, sizeof out->A); /* 24 states: the same row-major layout */
    memcpy(out->B, s.B, sizeof out->B);
    memcpy(out->C, s.C, sizeof out->C);
    memcpy(out->D, s.D, sizeof out->D);
    memcpy(out->x0, s.x0, sizeof out->x0);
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

/* ---- the lumped chains condensed into the 24-state model (fss_linearize_condensed) ----
 * Guyan's reduction in first-order form. The chains follow the platform's pose quasi-statically, x_c = T x_p with
 * T = -A_cx^-1 A_cp (the chains' velocity rows: A_cx on the chains' positions, A_cp on the platform's pose), and
 * carry their inertia: with v_c = T_v v_p (T_v = T A_pv, A_pv the pose rows on the velocity) and v_c' = T_v v_p',
 * the chains' rows give x_c = T x_p + G v_p' + H v_p + J u, G = A_cx^-1 T_v, H = -A_cx^-1 (A_cv + A_cc T_v),
 * J = -A_cx^-1 B_c. Substituted into every row of the 24 states and the outputs; the platform's velocity rows are
 * implicit in v_p' (E v_p' = ..., E = I - A_vx G: the chains' mass added to the platform's, T^T M_c T). */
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

int fss_linear_condense_chains(const fss_linear_system *s, fss_linear_model *out)
{
    memset(out, 0, sizeof *out);
    const int N = FSS_LIN_NX, nu = FSS_LIN_NU, nx = s->nx, nq = (s->nx - N) / 2, q0 = N, v0 = N + nq;
    if (nq <= 0 || nx != N + 2 * nq) return FSS_ERR_INVALID;
    const double *A = s->A, *B = s->B;
#define AT(i, j) A[(size_t)(i) * nx + (j)]
    /* the chains' velocity rows: A_cx (nq x nq), and the columns they are solved for: T (6), T_v (6), H (6), J (nu) */
    double *Acx = malloc(sizeof(double) * (size_t)nq * nq), *R = malloc(sizeof(double) * (size_t)nq * (18 + nu));
    double *G = malloc(sizeof(double) * (size_t)nq * 6);
    if (!Acx || !R || !G) {
        free(Acx), free(R), free(G);
        return FSS_ERR_NOMEM;
    }
    const int W = 18 + nu; /* R's columns: 0-5 T, 6-11 T_v (then G), 12-17 H, 18.. J */
    for (int i = 0; i < nq; i++) {
        for (int j = 0; j < nq; j++) Acx[(size_t)i * nq + j] = AT(v0 + i, q0 + j);
        for (int k = 0; k < 6; k++) R[(size_t)i * W + k] = -AT(v0 + i, FSS_LIN_X_T + k);
        for (int k = 0; k < nu; k++) R[(size_t)i * W + 18 + k] = -B[(size_t)(v0 + i) * nu + k];
    }
    int st = lu_solve_cols(nq, Acx, W, R); /* T = -A_cx^-1 A_cp; J = -A_cx^-1 B_c (T_v and H columns still 0) */
    if (!st) {
        /* T_v = T A_pv; H's right side -(A_cv + A_cc T_v); G's right side T_v */
        double *rhs = malloc(sizeof(double) * (size_t)nq * 12);
        if (!rhs) st = FSS_ERR_NOMEM;
        for (int i = 0; i < nq && !st; i++)
            for (int k = 0; k < 6; k++) {
                double tv = 0;
                for (int l = 0; l < 6; l++) tv += R[(size_t)i * W + l] * AT(FSS_LIN_X_T + l, FSS_LIN_X_V + k);
                R[(size_t)i * W + 6 + k] = tv;
            }
        for (int i = 0; i < nq && !st; i++)
            for (int k = 0; k < 6; k++) {
                double h = -AT(v0 + i, FSS_LIN_X_V + k);
                for (int l = 0; l < nq; l++) h -= AT(v0 + i, v0 + l) * R[(size_t)l * W + 6 + k];
                rhs[(size_t)i * 12 + k] = R[(size_t)i * W + 6 + k];
                rhs[(size_t)i * 12 + 6 + k] = h;
            }
        if (!st) st = lu_solve_cols(nq, Acx, 12, rhs);
        for (int i = 0; i < nq && !st; i++)
            for (int k = 0; k < 6; k++) {
                G[(size_t)i * 6 + k] = rhs[(size_t)i * 12 + k];
                R[(size_t)i * W + 12 + k] = rhs[(size_t)i * 12 + 6 + k];
            }
        free(rhs);
    }
    if (!st) {
        /* a row r (of A or C, its chain columns ax, av and its 24-state and input parts) with the chains substituted:
         * r_x x + r_u u + (ax T) x_p + (ax H + av T_v) v_p + (ax J) u + (ax G) v_p' */
        double Ar[FSS_LIN_NX][FSS_LIN_NX], Br[FSS_LIN_NX][FSS_LIN_NU], Gv[FSS_LIN_NX][6];
        double Cr[FSS_LIN_NY][FSS_LIN_NX], Dr[FSS_LIN_NY][FSS_LIN_NU], Gy[FSS_LIN_NY][6];
        for (int pass = 0; pass < 2; pass++) {
            int nr = pass ? FSS_LIN_NY : N;
            for (int r = 0; r < nr; r++) {
                const double *row = pass ? s->C + (size_t)r * nx : A + (size_t)r * nx;
                const double *rowu = pass ? s->D + (size_t)r * nu : B + (size_t)r * nu;
                double *ox = pass ? Cr[r] : Ar[r], *ou = pass ? Dr[r] : Br[r], *og = pass ? Gy[r] : Gv[r];
                for (int j = 0; j < N; j++) ox[j] = row[j];
                for (int k = 0; k < nu; k++) ou[k] = rowu[k];
                for (int k = 0; k < 6; k++) og[k] = 0;
                for (int i = 0; i < nq; i++) {
                    double ax = row[q0 + i], av = row[v0 + i];
                    if (ax == 0 && av == 0) continue;
                    const double *Ri = R + (size_t)i * W;
                    for (int k = 0; k < 6; k++) {
                        ox[FSS_LIN_X_T + k] += ax * Ri[k];
                        ox[FSS_LIN_X_V + k] += ax * Ri[12 + k] + av * Ri[6 + k];
                        og[k] += ax * G[(size_t)i * 6 + k];
                    }
                    for (int k = 0; k < nu; k++) ou[k] += ax * Ri[18 + k];
                }
            }
        }
        /* the platform's velocity rows: (I - Gv_v) v_p' = Ar_v x + Br_v u */
        double E[36], X[6 * (FSS_LIN_NX + FSS_LIN_NU)];
        const int WX = N + nu;
        for (int a = 0; a < 6; a++) {
            for (int b = 0; b < 6; b++) E[a * 6 + b] = (a == b) - Gv[FSS_LIN_X_V + a][b];
            for (int j = 0; j < N; j++) X[a * WX + j] = Ar[FSS_LIN_X_V + a][j];
            for (int k = 0; k < nu; k++) X[a * WX + N + k] = Br[FSS_LIN_X_V + a][k];
        }
        st = lu_solve_cols(6, E, WX, X);
        /* every row: its v_p' term with v_p' = X [x; u] */
        for (int pass = 0; pass < 2 && !st; pass++) {
            int nr = pass ? FSS_LIN_NY : N;
            for (int r = 0; r < nr; r++) {
                double *ox = pass ? Cr[r] : Ar[r], *ou = pass ? Dr[r] : Br[r], *og = pass ? Gy[r] : Gv[r];
                if (!pass && r >= FSS_LIN_X_V && r < FSS_LIN_X_V + 6) { /* v_p' itself */
                    for (int j = 0; j < N; j++) ox[j] = X[(r - FSS_LIN_X_V) * WX + j];
                    for (int k = 0; k < nu; k++) ou[k] = X[(r - FSS_LIN_X_V) * WX + N + k];
                    continue;
                }
                for (int a = 0; a < 6; a++) {
                    if (og[a] == 0) continue;
                    for (int j = 0; j < N; j++) ox[j] += og[a] * X[a * WX + j];
                    for (int k = 0; k < nu; k++) ou[k] += og[a] * X[a * WX + N + k];
                }
            }
        }
        if (!st) {
            memcpy(out->A, Ar, sizeof Ar);
            memcpy(out->B, Br, sizeof Br);
            memcpy(out->C, Cr, sizeof Cr);
            memcpy(out->D, Dr, sizeof Dr);
            memcpy(out->x0, s->x0, sizeof out->x0);
        }
    }
#undef AT
    free(Acx), free(R), free(G);
    return st;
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
