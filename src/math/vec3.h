/* Small fixed-size 3-vector and 3x3 matrix helpers (pure, inline, no allocation).
 * Vectors are passed and returned by value so formulas read like the paper:
 *   v3 a = v3_add(v3_cross(eps, r), v3_cross(w, v3_cross(w, r)));   (A.21)
 */
#ifndef FSS_MATH_VEC3_H
#define FSS_MATH_VEC3_H

#include <math.h>

typedef struct { double x, y, z; } v3;
typedef struct { double m[3][3]; } m3; /* row-major: m[row][col] */

/* Pass a double[3][3] to a const double[3][3] parameter (C17 does not convert implicitly). */
#define CM33(a) ((const double(*)[3])(a))

static inline v3 v3_make(double x, double y, double z) { v3 r = {x, y, z}; return r; }
static inline v3 v3_zero(void) { v3 r = {0, 0, 0}; return r; }
static inline v3 v3_load(const double a[3]) { v3 r = {a[0], a[1], a[2]}; return r; }
static inline void v3_store(v3 v, double a[3]) { a[0] = v.x; a[1] = v.y; a[2] = v.z; }
static inline double v3_get(v3 v, int i) { return i == 0 ? v.x : (i == 1 ? v.y : v.z); }
static inline v3 v3_add(v3 a, v3 b) { return v3_make(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline v3 v3_sub(v3 a, v3 b) { return v3_make(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline v3 v3_neg(v3 a) { return v3_make(-a.x, -a.y, -a.z); }
static inline v3 v3_scale(v3 a, double s) { return v3_make(s * a.x, s * a.y, s * a.z); }
static inline v3 v3_axpy(double s, v3 a, v3 b) { return v3_make(s * a.x + b.x, s * a.y + b.y, s * a.z + b.z); }
static inline double v3_dot(v3 a, v3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline v3 v3_cross(v3 a, v3 b)
{
    return v3_make(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
static inline double v3_norm(v3 a) { return sqrt(v3_dot(a, a)); }
static inline v3 v3_unit(v3 a)
{
    double n = v3_norm(a);
    return n > 0 ? v3_scale(a, 1.0 / n) : a;
}

static inline m3 m3_zero(void) { m3 r = {{{0}}}; return r; }
static inline m3 m3_identity(void)
{
    m3 r = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}};
    return r;
}
static inline m3 m3_load(const double a[3][3])
{
    m3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.m[i][j] = a[i][j];
    return r;
}
static inline void m3_store(m3 a, double out[3][3])
{
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) out[i][j] = a.m[i][j];
}
static inline m3 m3_diag(double a, double b, double c)
{
    m3 r = {{{a, 0, 0}, {0, b, 0}, {0, 0, c}}};
    return r;
}
static inline m3 m3_cols(v3 c0, v3 c1, v3 c2)
{
    m3 r = {{{c0.x, c1.x, c2.x}, {c0.y, c1.y, c2.y}, {c0.z, c1.z, c2.z}}};
    return r;
}
static inline v3 m3_col(m3 a, int j) { return v3_make(a.m[0][j], a.m[1][j], a.m[2][j]); }
static inline v3 m3_mulv(m3 a, v3 v)
{
    return v3_make(a.m[0][0] * v.x + a.m[0][1] * v.y + a.m[0][2] * v.z,
                   a.m[1][0] * v.x + a.m[1][1] * v.y + a.m[1][2] * v.z,
                   a.m[2][0] * v.x + a.m[2][1] * v.y + a.m[2][2] * v.z);
}
/* a^T v */
static inline v3 m3_tmulv(m3 a, v3 v)
{
    return v3_make(a.m[0][0] * v.x + a.m[1][0] * v.y + a.m[2][0] * v.z,
                   a.m[0][1] * v.x + a.m[1][1] * v.y + a.m[2][1] * v.z,
                   a.m[0][2] * v.x + a.m[1][2] * v.y + a.m[2][2] * v.z);
}
static inline m3 m3_mul(m3 a, m3 b)
{
    m3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r.m[i][j] = a.m[i][0] * b.m[0][j] + a.m[i][1] * b.m[1][j] + a.m[i][2] * b.m[2][j];
    return r;
}
static inline m3 m3_transpose(m3 a)
{
    m3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.m[i][j] = a.m[j][i];
    return r;
}
static inline m3 m3_add(m3 a, m3 b)
{
    m3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.m[i][j] = a.m[i][j] + b.m[i][j];
    return r;
}
static inline m3 m3_sub(m3 a, m3 b)
{
    m3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.m[i][j] = a.m[i][j] - b.m[i][j];
    return r;
}
static inline m3 m3_scale(m3 a, double s)
{
    m3 r;
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) r.m[i][j] = s * a.m[i][j];
    return r;
}
/* a b^T */
static inline m3 m3_outer(v3 a, v3 b)
{
    m3 r = {{{a.x * b.x, a.x * b.y, a.x * b.z}, {a.y * b.x, a.y * b.y, a.y * b.z}, {a.z * b.x, a.z * b.y, a.z * b.z}}};
    return r;
}
/* [a]x: the skew-symmetric matrix with [a]x b = a x b */
static inline m3 m3_skew(v3 a)
{
    m3 r = {{{0, -a.z, a.y}, {a.z, 0, -a.x}, {-a.y, a.x, 0}}};
    return r;
}
/* R I R^T: an inertia tensor expressed in a rotated frame, Eqs. (17), (25), (A.29)-(A.31) */
static inline m3 m3_rotate_tensor(m3 R, m3 I) { return m3_mul(m3_mul(R, I), m3_transpose(R)); }
/* Parallel-axis term m (|r|^2 1 - r r^T): inertia of a point mass m at r about the origin */
static inline m3 m3_parallel_axis(double m, v3 r)
{
    m3 t = m3_scale(m3_identity(), v3_dot(r, r));
    return m3_scale(m3_sub(t, m3_outer(r, r)), m);
}
static inline double m3_det(m3 a)
{
    return a.m[0][0] * (a.m[1][1] * a.m[2][2] - a.m[1][2] * a.m[2][1]) -
           a.m[0][1] * (a.m[1][0] * a.m[2][2] - a.m[1][2] * a.m[2][0]) +
           a.m[0][2] * (a.m[1][0] * a.m[2][1] - a.m[1][1] * a.m[2][0]);
}

/* Elementary rotations about the x, y, z axes by angle t (rad). */
static inline m3 m3_rot_x(double t)
{
    double c = cos(t), s = sin(t);
    m3 r = {{{1, 0, 0}, {0, c, -s}, {0, s, c}}};
    return r;
}
static inline m3 m3_rot_y(double t)
{
    double c = cos(t), s = sin(t);
    m3 r = {{{c, 0, s}, {0, 1, 0}, {-s, 0, c}}};
    return r;
}
static inline m3 m3_rot_z(double t)
{
    double c = cos(t), s = sin(t);
    m3 r = {{{c, -s, 0}, {s, c, 0}, {0, 0, 1}}};
    return r;
}

#endif
