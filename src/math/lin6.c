#include "math/lin6.h"

#include <math.h>
#include <string.h>

/* fmax/fmin written out (they are library calls otherwise); same results, NaN included:
 * a NaN candidate never replaces the running value. */
static inline double max_of(double acc, double x) { return x > acc ? x : acc; }
static inline double min_of(double acc, double x) { return x < acc ? x : acc; }

/* LU with partial pivoting in place (row k swapped with piv[k]); the pivots' smallest and
 * largest magnitudes. Locals for everything the loops update, so nothing aliases a. */
static int lu6(double a[6][6], int piv[6], double *minpiv, double *maxpiv)
{
    double mn = INFINITY, mx = 0.0, scale = 0.0;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) scale = max_of(scale, fabs(a[i][j]));
    const double tiny = 1e-14 * scale;
    int st = 0;
    _Pragma("GCC unroll 6") for (int k = 0; k < 6; k++) {
        int p = k;
        double big = fabs(a[k][k]);
        for (int i = k + 1; i < 6; i++)
            if (fabs(a[i][k]) > big) p = i, big = fabs(a[i][k]);
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < 6; j++) {
                double t = a[k][j];
                a[k][j] = a[p][j];
                a[p][j] = t;
            }
        double d = a[k][k];
        mn = min_of(mn, fabs(d));
        mx = max_of(mx, fabs(d));
        if (!(fabs(d) > tiny)) {
            st = -1;
            break;
        }
        _Pragma("GCC unroll 6") for (int i = k + 1; i < 6; i++) {
            double f = a[i][k] / d;
            a[i][k] = f;
            _Pragma("GCC unroll 6") for (int j = k + 1; j < 6; j++) a[i][j] -= f * a[k][j];
        }
    }
    *minpiv = mn;
    *maxpiv = mx;
    return st;
}

static void lu6_solve(const double (*a)[6], const int piv[6], double x_[6])
{
    double x[6];
    for (int i = 0; i < 6; i++) x[i] = x_[i];
    for (int k = 0; k < 6; k++) {
        double t = x[k];
        x[k] = x[piv[k]];
        x[piv[k]] = t;
    }
    for (int i = 1; i < 6; i++)
        for (int j = 0; j < i; j++) x[i] -= a[i][j] * x[j];
    for (int i = 5; i >= 0; i--) {
        for (int j = i + 1; j < 6; j++) x[i] -= a[i][j] * x[j];
        x[i] /= a[i][i];
    }
    for (int i = 0; i < 6; i++) x_[i] = x[i];
}

int mat6_solve(const mat6 *A, const double b[6], double x[6])
{
    double a[6][6], y[6], mn, mx;
    int piv[6];
    memcpy(a, A->a, sizeof a);
    if (lu6(a, piv, &mn, &mx)) return -1;
    memcpy(y, b, sizeof y);
    lu6_solve((const double(*)[6])a, piv, y);
    memcpy(x, y, sizeof y);
    return 0;
}

int mat6_inverse(const mat6 *A, mat6 *inv)
{
    double a[6][6], mn, mx;
    int piv[6];
    memcpy(a, A->a, sizeof a);
    if (lu6(a, piv, &mn, &mx)) return -1;
    for (int j = 0; j < 6; j++) {
        double e[6] = {0};
        e[j] = 1.0;
        lu6_solve((const double(*)[6])a, piv, e);
        for (int i = 0; i < 6; i++) inv->a[i][j] = e[i];
    }
    return 0;
}

double mat6_pivot_ratio(const mat6 *A)
{
    double a[6][6], mn, mx;
    int piv[6];
    memcpy(a, A->a, sizeof a);
    if (lu6(a, piv, &mn, &mx)) return INFINITY;
    return mx / mn;
}

int mat6_lu_factor(const mat6 *A, mat6_lu *lu)
{
    memcpy(lu->a, A->a, sizeof lu->a);
    lu->ok = lu6(lu->a, lu->piv, &lu->minpiv, &lu->maxpiv) == 0;
    return lu->ok ? 0 : -1;
}

void mat6_lu_solve(const mat6_lu *lu, const double b[6], double x[6])
{
    double y[6];
    memcpy(y, b, sizeof y);
    lu6_solve(lu->a, lu->piv, y);
    memcpy(x, y, sizeof y);
}

double mat6_lu_pivot_ratio(const mat6_lu *lu) { return lu->ok ? lu->maxpiv / lu->minpiv : INFINITY; }

void mat6_mul(const mat6 *A, const mat6 *B, mat6 *C)
{
    mat6 t;
    for (int i = 0; i < 6; i++)
        for (int j = 0; j < 6; j++) {
            double s = 0;
            for (int k = 0; k < 6; k++) s += A->a[i][k] * B->a[k][j];
            t.a[i][j] = s;
        }
    *C = t;
}

void mat6_zero(mat6 *A) { memset(A, 0, sizeof *A); }

void mat6_set_block(mat6 *A, int r, int c, m3 blk)
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) A->a[3 * r + i][3 * c + j] = blk.m[i][j];
}

m3 mat6_get_block(const mat6 *A, int r, int c)
{
    m3 b;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) b.m[i][j] = A->a[3 * r + i][3 * c + j];
    return b;
}

int mat6_spd_solve(const mat6 *A, const double b[6], double x[6])
{
    /* A = L D L^T from the lower triangle (no pivoting: A symmetric positive definite) */
    double L[6][6], d[6], y[6];
    for (int j = 0; j < 6; j++) {
        double djj = A->a[j][j];
        for (int k = 0; k < j; k++) djj -= L[j][k] * L[j][k] * d[k];
        if (!(djj > 0)) return -1;
        d[j] = djj;
        for (int i = j + 1; i < 6; i++) {
            double v = A->a[i][j];
            for (int k = 0; k < j; k++) v -= L[i][k] * L[j][k] * d[k];
            L[i][j] = v / djj;
        }
    }
    for (int i = 0; i < 6; i++) {
        double v = b[i];
        for (int k = 0; k < i; k++) v -= L[i][k] * y[k];
        y[i] = v;
    }
    for (int i = 5; i >= 0; i--) {
        double v = y[i] / d[i];
        for (int k = i + 1; k < 6; k++) v -= L[k][i] * x[k];
        x[i] = v;
    }
    return 0;
}
