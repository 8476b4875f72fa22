#include "math/lin6.h"
#include "math/lin6_lu.h"

#include <math.h>
#include <string.h>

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

int mat6_spatial_solve(const mat6 *A, const double b[6], double x[6])
{
    double M = A->a[0][0];
    if (!(M > 0)) return -1;
    /* -[c]x in the upper right block: A[0][4] = c_z, A[0][5] = -c_y, A[1][5] = c_x */
    v3 c = v3_make(A->a[1][5], -A->a[0][5], A->a[0][4]), f = v3_make(b[0], b[1], b[2]);
    double iM = 1.0 / M;
    v3 n = v3_sub(v3_make(b[3], b[4], b[5]), v3_scale(v3_cross(c, f), iM));
    /* the inertia about the mass centre, L D L^T of its lower triangle */
    double cc = v3_dot(c, c), cv[3] = {c.x, c.y, c.z}, J[3][3];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j <= i; j++) J[i][j] = A->a[3 + i][3 + j] - ((i == j ? cc : 0.0) - cv[i] * cv[j]) * iM;
    double d0 = J[0][0];
    if (!(d0 > 0)) return -1;
    double l10 = J[1][0] / d0, l20 = J[2][0] / d0;
    double d1 = J[1][1] - l10 * J[1][0];
    if (!(d1 > 0)) return -1;
    double l21 = (J[2][1] - l20 * J[1][0]) / d1;
    double d2 = J[2][2] - l20 * J[2][0] - l21 * (J[2][1] - l20 * J[1][0]);
    if (!(d2 > 0)) return -1;
    double y0 = n.x, y1 = n.y - l10 * y0, y2 = n.z - l20 * y0 - l21 * y1;
    double e2 = y2 / d2, e1 = y1 / d1 - l21 * e2, e0 = y0 / d0 - l10 * e1 - l20 * e2;
    v3 e = v3_make(e0, e1, e2);
    v3 a = v3_scale(v3_add(f, v3_cross(c, e)), iM);
    x[0] = a.x, x[1] = a.y, x[2] = a.z, x[3] = e.x, x[4] = e.y, x[5] = e.z;
    return 0;
}
