/* The Davenport approximation filter, Eq. (4) (Sect. 3.2): speed scaling, state-space
 * realisation, exact zero-order-hold discretisation and stationary covariances. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "fss/model.h"
#include "math/lin6.h"
#include "wind/wind_internal.h"

enum { EXPM_MAX = 4 };

/* C = A B for k x k row-major matrices (k <= EXPM_MAX); C may not alias A or B */
static void matmul(int k, const double *A, const double *B, double *C)
{
    for (int i = 0; i < k; i++)
        for (int j = 0; j < k; j++) {
            double s = 0;
            for (int l = 0; l < k; l++) s += A[i * k + l] * B[l * k + j];
            C[i * k + j] = s;
        }
}

/* Solve D X = N (k x k, k right-hand sides) by Gaussian elimination with partial pivoting;
 * D and N are overwritten, X is left in N. Returns 0 or -1 if D is singular. */
static int solve_k(int k, double *D, double *N)
{
    for (int c = 0; c < k; c++) {
        int p = c;
        for (int r = c + 1; r < k; r++)
            if (fabs(D[r * k + c]) > fabs(D[p * k + c])) p = r;
        if (!(fabs(D[p * k + c]) > 0)) return -1;
        if (p != c)
            for (int j = 0; j < k; j++) {
                double t = D[c * k + j]; D[c * k + j] = D[p * k + j]; D[p * k + j] = t;
                t = N[c * k + j]; N[c * k + j] = N[p * k + j]; N[p * k + j] = t;
            }
        for (int r = c + 1; r < k; r++) {
            double f = D[r * k + c] / D[c * k + c];
            for (int j = 0; j < k; j++) {
                D[r * k + j] -= f * D[c * k + j];
                N[r * k + j] -= f * N[c * k + j];
            }
        }
    }
    for (int c = k - 1; c >= 0; c--)
        for (int j = 0; j < k; j++) {
            double s = N[c * k + j];
            for (int l = c + 1; l < k; l++) s -= D[c * k + l] * N[l * k + j];
            N[c * k + j] = s / D[c * k + c];
        }
    return 0;
}

/* E = expm(M) for k x k (k <= EXPM_MAX): scaling and squaring with the [6/6] Pade approximant,
 * scaled so that ||M / 2^s||_1 <= 1/2 (truncation error below 1e-16 there). */
static int expm_k(int k, const double *M, double *E)
{
    enum { Q = 6 };
    double norm = 0;
    for (int j = 0; j < k; j++) {
        double s = 0;
        for (int i = 0; i < k; i++) s += fabs(M[i * k + j]);
        if (s > norm) norm = s;
    }
    if (!isfinite(norm)) return -1;
    int sq = 0;
    if (norm > 0.5) sq = (int)ceil(log2(norm / 0.5));
    double scale = ldexp(1.0, -sq);
    double X[EXPM_MAX * EXPM_MAX], P[EXPM_MAX * EXPM_MAX], T[EXPM_MAX * EXPM_MAX];
    double N[EXPM_MAX * EXPM_MAX], D[EXPM_MAX * EXPM_MAX];
    for (int i = 0; i < k * k; i++) X[i] = M[i] * scale;
    /* N = sum c_j X^j, D = sum (-1)^j c_j X^j, c_0 = 1, c_j = c_{j-1} (Q - j + 1) / ((2Q - j + 1) j) */
    memset(P, 0, sizeof P);
    for (int i = 0; i < k; i++) P[i * k + i] = 1;
    for (int i = 0; i < k * k; i++) N[i] = D[i] = P[i];
    double c = 1;
    for (int j = 1; j <= Q; j++) {
        c *= (double)(Q - j + 1) / ((double)(2 * Q - j + 1) * j);
        matmul(k, P, X, T);
        memcpy(P, T, sizeof(double) * (size_t)(k * k));
        double sgn = (j % 2) ? -1.0 : 1.0;
        for (int i = 0; i < k * k; i++) {
            N[i] += c * P[i];
            D[i] += sgn * c * P[i];
        }
    }
    if (solve_k(k, D, N)) return -1;
    for (int s = 0; s < sq; s++) {
        matmul(k, N, N, T);
        memcpy(N, T, sizeof(double) * (size_t)(k * k));
    }
    memcpy(E, N, sizeof(double) * (size_t)(k * k));
    return 0;
}

int fss_wind_zoh(int n, const double *A, const double *B, double dt_s, double *Ad, double *Bd)
{
    if (n < 1 || n > EXPM_MAX - 1 || !(dt_s >= 0) || !isfinite(dt_s)) return FSS_ERR_INVALID;
    int k = n + 1;
    double M[EXPM_MAX * EXPM_MAX] = {0}, E[EXPM_MAX * EXPM_MAX];
    /* augmented matrix [A B; 0 0] dt: expm gives [Ad Bd; 0 1] */
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) M[i * k + j] = A[i * n + j] * dt_s;
        M[i * k + n] = B[i] * dt_s;
    }
    if (expm_k(k, M, E)) return FSS_ERR_INVALID;
    for (int i = 0; i < n; i++) {
        for (int j = 0; j < n; j++) Ad[i * n + j] = E[i * k + j];
        Bd[i] = E[i * k + n];
    }
    return FSS_OK;
}

/* Index of the symmetric 3x3 entry (i, j) in the 6-vector (00, 01, 02, 11, 12, 22). */
static int sym_index(int i, int j)
{
    static const int idx[3][3] = {{0, 1, 2}, {1, 3, 4}, {2, 4, 5}};
    return idx[i][j];
}

/* Solve L(P) = Q for symmetric 3x3 P (row-major), with L linear on symmetric matrices given by op(M, X). */
static int lyap_solve(void (*op)(const double *M, const double *X, double *Y), const double *M, const double *Q,
                      double *P)
{
    mat6 L;
    double q[6], p[6];
    mat6_zero(&L);
    for (int c = 0; c < 6; c++) {
        double E[9] = {0}, Y[9];
        for (int i = 0; i < 3; i++)
            for (int j = 0; j < 3; j++)
                if (sym_index(i, j) == c) E[i * 3 + j] = 1;
        op(M, E, Y);
        for (int i = 0; i < 3; i++)
            for (int j = i; j < 3; j++) L.a[sym_index(i, j)][c] = Y[i * 3 + j];
    }
    for (int i = 0; i < 3; i++)
        for (int j = i; j < 3; j++) q[sym_index(i, j)] = Q[i * 3 + j];
    if (mat6_solve(&L, q, p)) return -1;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) P[i * 3 + j] = p[sym_index(i, j)];
    return 0;
}

/* Y = A X + X A' */
static void op_continuous(const double *A, const double *X, double *Y)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0;
            for (int l = 0; l < 3; l++) s += A[i * 3 + l] * X[l * 3 + j] + X[i * 3 + l] * A[j * 3 + l];
            Y[i * 3 + j] = s;
        }
}

/* Y = X - Ad X Ad' */
static void op_discrete(const double *Ad, const double *X, double *Y)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0;
            for (int l = 0; l < 3; l++)
                for (int r = 0; r < 3; r++) s += Ad[i * 3 + l] * X[l * 3 + r] * Ad[j * 3 + r];
            Y[i * 3 + j] = X[i * 3 + j] - s;
        }
}

int wind_lyap_continuous(const double *A, const double *B, double *P)
{
    double Q[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) Q[i * 3 + j] = -0.5 * B[i] * B[j];
    return lyap_solve(op_continuous, A, Q, P);
}

int wind_lyap_discrete(const double *Ad, const double *Bd, double q, double *P)
{
    double Q[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) Q[i * 3 + j] = q * Bd[i] * Bd[j];
    return lyap_solve(op_discrete, Ad, Q, P);
}

int wind_filter_init(fss_model *m, char *err, size_t errlen)
{
    const fss_wind_def *w = &m->def.wind;
    fss_wind_model *wm = &m->wind;
    double d0 = w->filter_den[0];
    double a2 = w->filter_den[1] / d0, a1 = w->filter_den[2] / d0, a0 = w->filter_den[3] / d0;
    double b2 = w->filter_num[0] / d0, b1 = w->filter_num[1] / d0, b0 = w->filter_num[2] / d0;
    /* a stable filter: Hurwitz conditions of a monic cubic */
    if (!(a2 > 0 && a1 > 0 && a0 > 0 && a2 * a1 > a0)) {
        if (err)
            snprintf(err, errlen, "wind.filter_den=[%g,%g,%g,%g]: the Eq. (4) filter must be stable (all roots in the left half-plane)",
                     w->filter_den[0], w->filter_den[1], w->filter_den[2], w->filter_den[3]);
        return FSS_ERR_INVALID;
    }
    /* speed scaling: sqrt(r) TF(s / r) = sqrt(r) r (b2 s^2 + b1 r s + b0 r^2) / (s^3 + a2 r s^2 + a1 r^2 s + a0 r^3) */
    double r = 1.0, gain = 1.0;
    if (w->filter_scaling == FSS_FILTER_SCALING_SIMILARITY) {
        r = wm->spectrum_speed_mps / w->filter_fit_speed_mps;
        gain = sqrt(r) * r;
        if (!(r > 0)) { /* no wind: the gust is zero; keep a regular (unscaled) state matrix */
            r = 1.0;
            gain = 0.0;
            wm->filter_ratio = 0.0;
        } else {
            wm->filter_ratio = r;
        }
    } else {
        wm->filter_ratio = 1.0;
    }
    wm->filter_num[0] = gain * b2;
    wm->filter_num[1] = gain * b1 * r;
    wm->filter_num[2] = gain * b0 * r * r;
    wm->filter_den[0] = a2 * r;
    wm->filter_den[1] = a1 * r * r;
    wm->filter_den[2] = a0 * r * r * r;
    /* controllable canonical form: x1' = x2, x2' = x3, x3' = -a0 x1 - a1 x2 - a2 x3 + w; v_g = b0 x1 + b1 x2 + b2 x3 */
    memset(wm->filter_a, 0, sizeof wm->filter_a);
    wm->filter_a[0][1] = 1;
    wm->filter_a[1][2] = 1;
    wm->filter_a[2][0] = -wm->filter_den[2];
    wm->filter_a[2][1] = -wm->filter_den[1];
    wm->filter_a[2][2] = -wm->filter_den[0];
    wm->filter_b[0] = 0;
    wm->filter_b[1] = 0;
    wm->filter_b[2] = 1;
    wm->filter_c[0] = wm->filter_num[2];
    wm->filter_c[1] = wm->filter_num[1];
    wm->filter_c[2] = wm->filter_num[0];
    double P[9];
    if (wind_lyap_continuous(&wm->filter_a[0][0], wm->filter_b, P)) {
        if (err && wm->filter_ratio > 0 && wm->filter_ratio < 1e-2)
            snprintf(err, errlen,
                     "wind.v10_mps=%g: too weak a wind for the gust filter: scaled to %g m/s its time constants grow "
                     "%.3g-fold and its stationary variance cannot be solved; use wind.v10_mps=0 (no wind) or at least "
                     "0.01 m/s, or wind.filter_scaling=none", w->v10_mps, wm->spectrum_speed_mps, 1.0 / wm->filter_ratio);
        else if (err)
            snprintf(err, errlen, "wind.filter_den=[%g,%g,%g,%g]: the filter's stationary variance (Lyapunov equation) "
                     "cannot be solved", w->filter_den[0], w->filter_den[1], w->filter_den[2], w->filter_den[3]);
        return FSS_ERR_INVALID;
    }
    double var = 0;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) var += wm->filter_c[i] * P[i * 3 + j] * wm->filter_c[j];
    wm->filter_variance_m2ps2 = var;
    wm->filter_dt_s = m->def.sim.dt_s;
    if (fss_wind_zoh(3, &wm->filter_a[0][0], wm->filter_b, wm->filter_dt_s, &wm->filter_ad[0][0], wm->filter_bd)) {
        if (err) snprintf(err, errlen, "sim.dt_s=%g: the filter's discretisation failed", m->def.sim.dt_s);
        return FSS_ERR_INVALID;
    }
    return FSS_OK;
}

/* |TF_v(j w)|^2 from the polynomial coefficients (independent of the state space) */
double fss_wind_filter_psd(const fss_model *m, double f_hz)
{
    const fss_wind_model *wm = &m->wind;
    double om = 2.0 * M_PI * f_hz, o2 = om * om;
    double nr = wm->filter_num[2] - wm->filter_num[0] * o2, ni = wm->filter_num[1] * om;
    double dr = wm->filter_den[2] - wm->filter_den[0] * o2, di = wm->filter_den[1] * om - o2 * om;
    return (nr * nr + ni * ni) / (dr * dr + di * di);
}

double fss_wind_filter_output_psd(const fss_model *m, int noise, double dt_s, double f_hz)
{
    double h2 = fss_wind_filter_psd(m, f_hz);
    return noise == FSS_NOISE_UNIT_VARIANCE ? 2.0 * dt_s * h2 : h2;
}
