/* Four 3-vectors at once, one per lane of a four-double vector (GCC/Clang vector extension): the
 * operations of vec3.h and vec3x2.h in the same order, so each lane rounds exactly as the scalar
 * code does. Only for files built for AVX (src/cabin/stage_avx2.c); no allocation. */
#ifndef FSS_MATH_VEC3X4_H
#define FSS_MATH_VEC3X4_H

#ifndef __AVX__
#error "math/vec3x4.h is for files built with -mavx2"
#endif

#include <immintrin.h>
#include <math.h>

#include "math/vec3x2.h"

typedef double f4 __attribute__((vector_size(32)));
typedef struct { f4 x, y, z; } v3x4;

static inline f4 f4_set(double a) { return (f4){a, a, a, a}; }
/* the correctly rounded square root of each lane (IEEE 754, as sqrt(); one instruction, no errno) */
static inline f4 f4_sqrt(f4 a) { return (f4)_mm256_sqrt_pd((__m256d)a); }
/* the low and high pairs of lanes, and a pair repeated (data movement only: vextractf128, vinsertf128) */
static inline f2 f4_lo(f4 a) { return (f2)_mm256_castpd256_pd128((__m256d)a); }
static inline f2 f4_hi(f4 a) { return (f2)_mm256_extractf128_pd((__m256d)a, 1); }
static inline f4 f4_dup2(f2 a) { return (f4)_mm256_set_m128d((__m128d)a, (__m128d)a); }

static inline v3x4 v3x4_make(f4 x, f4 y, f4 z) { v3x4 r = {x, y, z}; return r; }
static inline v3x4 v3x4_bcast(v3 a) { return v3x4_make(f4_set(a.x), f4_set(a.y), f4_set(a.z)); }
static inline v3x4 v3x4_add(v3x4 a, v3x4 b) { return v3x4_make(a.x + b.x, a.y + b.y, a.z + b.z); }
static inline v3x4 v3x4_sub(v3x4 a, v3x4 b) { return v3x4_make(a.x - b.x, a.y - b.y, a.z - b.z); }
static inline v3x4 v3x4_neg(v3x4 a) { return v3x4_make(-a.x, -a.y, -a.z); }
static inline v3x4 v3x4_scale(v3x4 a, f4 s) { return v3x4_make(s * a.x, s * a.y, s * a.z); }
static inline v3x4 v3x4_axpy(f4 s, v3x4 a, v3x4 b) { return v3x4_make(s * a.x + b.x, s * a.y + b.y, s * a.z + b.z); }
static inline f4 v3x4_dot(v3x4 a, v3x4 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static inline v3x4 v3x4_cross(v3x4 a, v3x4 b)
{
    return v3x4_make(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x);
}
/* A v for the same matrix in every lane (m3_mulv) */
static inline v3x4 v3x4_m3mulv(m3 a, v3x4 v)
{
    return v3x4_make(f4_set(a.m[0][0]) * v.x + f4_set(a.m[0][1]) * v.y + f4_set(a.m[0][2]) * v.z,
                     f4_set(a.m[1][0]) * v.x + f4_set(a.m[1][1]) * v.y + f4_set(a.m[1][2]) * v.z,
                     f4_set(a.m[2][0]) * v.x + f4_set(a.m[2][1]) * v.y + f4_set(a.m[2][2]) * v.z);
}
/* a + e x r + w x (w x r) (cabin_point_acc) */
static inline v3x4 v3x4_point_acc(v3x4 a, v3x4 w, v3x4 e, v3x4 r)
{
    return v3x4_add(a, v3x4_add(v3x4_cross(e, r), v3x4_cross(w, v3x4_cross(w, r))));
}

#endif
