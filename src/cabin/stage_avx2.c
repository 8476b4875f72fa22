/* The cabin stage (stage_body.h) for processors with AVX2, chosen at run time by stage.c. Built
 * with -mavx2 -mno-fma -ffp-contract=off (CMakeLists.txt): no fused multiply-add, so every
 * operation rounds as in the baseline build and the results are the same bits. */
#include "cabin/cabin_eval.h"

#if FSS_HAVE_AVX2
#if !defined(__AVX2__) || defined(__FMA__)
#error "stage_avx2.c must be compiled with -mavx2 -mno-fma"
#endif
#define STAGE_FN(f) f##_avx2
#define STAGE_W 4 /* legs 0..3, then 4, 5 */
#include "cabin/stage_body.h"
#else /* not built for AVX2: the generic pair */
int cabin_stage_eval_avx2(const fss_model *m, const fss_cabin_motion *in, const double BRP[3][3], fss_cabin_kin *k,
                          cabin_stage *st)
{
    return cabin_stage_eval_generic(m, in, BRP, k, st);
}
int cabin_stage_forces_avx2(CABIN_STAGE_FORCES_ARGS)
{
    return cabin_stage_forces_generic(m, st, acc, g_static, out, out_static);
}
double cabin_stage_power_avx2(const fss_model *m, const cabin_stage *st, const double acc[6])
{
    return cabin_stage_power_generic(m, st, acc);
}
#endif
