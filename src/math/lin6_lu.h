/* The 6x6 LU with partial pivoting and its solve (lin6.c's mat6_solve, mat6_lu_factor,
 * mat6_lu_solve), inline so that a file built for another instruction set (the cabin stage's AVX2
 * build, src/cabin/stage_avx2.c) gets its own copy: the same operations, the same results. */
#ifndef FSS_MATH_LIN6_LU_H
#define FSS_MATH_LIN6_LU_H

#include <math.h>
#include <string.h>

#include "math/vec3x2.h"

/* fmax/fmin written out (they are library calls otherwise); same results, NaN included:
 * a NaN candidate never replaces the running value. */
static inline double max_of(double acc, double x) { return x > acc ? x : acc; }
static inline double min_of(double acc, double x) { return x < acc ? x : acc; }

/* LU with partial pivoting in place (row k swapped with piv[k]); the pivots' smallest and
 * largest magnitudes. Locals for everything the loops update, so nothing aliases a. */
static inline int lu6(double a[6][6], int piv[6], double *minpiv, double *maxpiv)
{
    /* two values at a time where a row allows it (each lane as the scalar operation: the same
     * results); NaN never replaces the running maximum */
    typedef long long i2 __attribute__((vector_size(16)));
    const f2 sign = f2_set(-0.0);
    double mn = INFINITY, mx = 0.0, scale = 0.0;
    /* the largest magnitude, lane 0 over the even columns, lane 1 over the odd: row by row from 0
     * (a NaN never replaces a running value), then the rows' maxima pairwise (a maximum is exact
     * in any order: the same value as one running maximum, without its chain of 18 dependent steps) */
    f2 rm[6];
    for (int i = 0; i < 6; i++) {
        f2 r = f2_set(0.0);
        for (int j = 0; j < 6; j += 2) {
            f2 x;
            memcpy(&x, &a[i][j], sizeof x);
            x = (f2)((i2)x & ~(i2)sign); /* |x| */
            i2 gt = x > r;
            r = (f2)((gt & (i2)x) | (~gt & (i2)r));
        }
        rm[i] = r;
    }
    for (int w = 1; w < 6; w *= 2)
        for (int i = 0; i + w < 6; i += 2 * w) {
            i2 gt = rm[i + w] > rm[i];
            rm[i] = (f2)((gt & (i2)rm[i + w]) | (~gt & (i2)rm[i]));
        }
    f2 sc2 = rm[0];
    scale = max_of(max_of(scale, sc2[0]), sc2[1]);
    const double tiny = 1e-14 * scale;
    int st = 0;
    _Pragma("GCC unroll 6") for (int k = 0; k < 6; k++) {
        int p = k;
        double big = fabs(a[k][k]);
        for (int i = k + 1; i < 6; i++)
            if (fabs(a[i][k]) > big) p = i, big = fabs(a[i][k]);
        piv[k] = p;
        if (p != k)
            for (int j = 0; j < 6; j += 2) {
                f2 t, u;
                memcpy(&t, &a[k][j], sizeof t);
                memcpy(&u, &a[p][j], sizeof u);
                memcpy(&a[k][j], &u, sizeof u);
                memcpy(&a[p][j], &t, sizeof t);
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
            int j = k + 1;
            f2 f2v = f2_set(f);
            for (; j + 1 < 6; j += 2) {
                f2 x, y;
                memcpy(&x, &a[i][j], sizeof x);
                memcpy(&y, &a[k][j], sizeof y);
                x -= f2v * y;
                memcpy(&a[i][j], &x, sizeof x);
            }
            if (j < 6) a[i][j] -= f * a[k][j];
        }
    }
    *minpiv = mn;
    *maxpiv = mx;
    return st;
}

static inline void lu6_solve(const double (*a)[6], const int piv[6], double x_[6])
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

/* lu6_solve for two right-hand sides at once, one per lane (each lane's operations those of
 * lu6_solve: the same results); the two substitutions' division chains overlap. */
static inline void lu6_solve2(const double (*a)[6], const int piv[6], double x0[6], double x1[6])
{
    f2 x[6];
    for (int i = 0; i < 6; i++) x[i] = f2_make(x0[i], x1[i]);
    for (int k = 0; k < 6; k++) {
        f2 t = x[k];
        x[k] = x[piv[k]];
        x[piv[k]] = t;
    }
    for (int i = 1; i < 6; i++)
        for (int j = 0; j < i; j++) x[i] -= f2_set(a[i][j]) * x[j];
    for (int i = 5; i >= 0; i--) {
        for (int j = i + 1; j < 6; j++) x[i] -= f2_set(a[i][j]) * x[j];
        x[i] /= f2_set(a[i][i]);
    }
    for (int i = 0; i < 6; i++) x0[i] = x[i][0], x1[i] = x[i][1];
}

#endif
