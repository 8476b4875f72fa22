/* Two 3-vectors at once, one per lane of a two-double vector (GCC/Clang vector extension): the
 * operations of vec3.h in the same order, so each lane rounds exactly as the scalar code does.
 * For loops over independent items (the six SAS legs, two at a time). No allocation. */
#ifndef FSS_MATH_VEC3X2_H
#define FSS_MATH_VEC3X2_H

#include <math.h>
#include <string.h>

#include "math/vec3.h"

typedef double f2 __attribute__((vector_size(16)));
typedef struct { f2 x, y, z; } v3x2;

static inline f2 f2_set(double a) { return (f2){a, a}; }
static inline f2 f2_make(double a, double b) { return (f2){a, b}; }
static inline f2 f2_sqrt(f2 a) { return (f2){sqrt(a[0]), sqrt(a[1])}; }
/* two consecutive doubles as one lane pair (unaligned 16-byte load and store) */
static inline f2 f2_load(const double *a)
{
    f2 v;
    memcpy(&v, a, sizeof v);
    return v;
}
static inline void f2_store(double *a, f2 v) { memcpy(a, &v, sizeof v); }

static inline v3x2 v3x2_make(f2 x, f2 y, f2 z) { v3x2 r = {x, y, z}; return r; }
/* both lanes a */
static inline v3x2 v3x2_bcast(v3 a) { return v3x2_make(f2_set(a.x), f2_set(a.y), f2_set(a.z)); }
/* lanes a[i], a[i + 1] */
static inline v3x2 v3x2_load2(const double (*a)[3], int i)
{
    return v3x2_make(f2_make(a[i][0], a[i + 1][0]), f2_make(a[i][1], a[i + 1][1]), f2_make(a[i][2], a[i + 1][2]));
}
static inline void v3x2_store2(v3x2 v, double (*a)[3], int i)
{
    a[i][0] = v.x[0], a[i][1] = v.y[0], a[i][2] = v.z[0];
    a[i + 1][0] = v.x[1], a[i + 1][1] = v.y[1], a[i + 1][2] = v.z[1];
}
static inline v3 v3x2_lane(v3x2 v, int k) { return v3_make(v.x[k], v.y[k], v.z[k]); }
static inline v3x2 v3x2_add(v3x2 a, v3x2 b) { return v3x2_make(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline v3x2 v3x2_sub(v3x2 a, v3x2 b) { return v3x2_make(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline v3x2 v3x2_neg(v3x2 a) { return v3x2_make(-a.x, -a.y, -a.z); }
static inline v3x2 v3x2_scale(v3x2 a, f2 s) { return v3x2_make(s * a.x, s * a.y, s * a.z); }
static inline v3x2 v3x2_axpy(f2 s, v3x2 a, v3x2 b) { return v3x2_make(s * a.x + b.x, s * a.y + b.y, s * a.z + b.z); }
static inline f2 v3x2_dot(v3x2 a, v3x2 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline v3x2 v3x2_cross(v3x2 a, v3x2 b)
{
    return v3x2_make(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
/* A v for the same matrix in both lanes (m3_mulv) */
static inline v3x2 m3_mulv2(m3 a, v3x2 v)
{
    return v3x2_make(f2_set(a.m[0][0]) * v.x + f2_set(a.m[0][1]) * v.y + f2_set(a.m[0][2]) * v.z,
                     f2_set(a.m[1][0]) * v.x + f2_set(a.m[1][1]) * v.y + f2_set(a.m[1][2]) * v.z,
                     f2_set(a.m[2][0]) * v.x + f2_set(a.m[2][1]) * v.y + f2_set(a.m[2][2]) * v.z);
}
static inline v3x2 v3x2_m3mulv(m3 a, v3x2 v) { return m3_mulv2(a, v); }
/* a + e x r + w x (w x r) (cabin_point_acc) */
static inline v3x2 v3x2_point_acc(v3x2 a, v3x2 w, v3x2 e, v3x2 r)
{
    return v3x2_add(a, v3x2_add(v3x2_cross(e, r), v3x2_cross(w, v3x2_cross(w, r))));
}

#endif
