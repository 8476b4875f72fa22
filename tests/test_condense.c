/* The lumped chains condensed into the 24-state model a controller is designed on (fss_linearize_condensed,
 * Guyan's reduction; docs/lqg.md, "Design model"): exact at statics, so the wind's static compliance at the terminal
 * and in the pose equals the full model's (fss_linearize_system, every chain node a state: an independent solve of
 * the whole system); close to it well below the cable modes, where the chains' inertia follows the platform
 * quasi-statically, and closer with that inertia than without it; the same model as fss_linearize for straight
 * cables, bit for bit; and the controllers are designed on it. */
#include <stdlib.h>
#include <string.h>

#include "fss/fss.h"
#include "fss/linear.h"
#include "fss/lqg.h"
#include "test.h"

static fss_model *fast_model(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_FAST);
    return test_model(&d);
}

/* the 24-state model as a linear system (for fss_freqresp) */
static void as_system(const fss_linear_model *l, fss_linear_system *s)
{
    CHECK(fss_linear_system_alloc(s, FSS_LIN_NX, FSS_LIN_NU, FSS_LIN_NY) == FSS_OK);
    memcpy(s->A, l->A, sizeof l->A);
    memcpy(s->B, l->B, sizeof l->B);
    memcpy(s->C, l->C, sizeof l->C);
    memcpy(s->D, l->D, sizeof l->D);
}

/* the largest relative difference of the wind-force-to-terminal and wind-force-to-pose-position responses
 * (rows 0-2 and 12-14, columns 0-2) of a and b at f Hz, relative to the largest of a's */
static double wind_response_difference(fss_freqresp *a, fss_freqresp *b, double f)
{
    double ar[FSS_LIN_NY * FSS_LIN_NU], ai[FSS_LIN_NY * FSS_LIN_NU], br[FSS_LIN_NY * FSS_LIN_NU], bi[FSS_LIN_NY * FSS_LIN_NU];
    CHECK(fss_freqresp_at(a, 2 * M_PI * f, ar, ai) == FSS_OK);
    CHECK(fss_freqresp_at(b, 2 * M_PI * f, br, bi) == FSS_OK);
    static const int rows[6] = {0, 1, 2, 12, 13, 14};
    double big = 0, diff = 0;
    for (int r = 0; r < 6; r++)
        for (int c = 0; c < 3; c++) {
            int k = rows[r] * FSS_LIN_NU + c;
            big = fmax(big, hypot(ar[k], ai[k]));
            diff = fmax(diff, hypot(ar[k] - br[k], ai[k] - bi[k]));
        }
    return diff / big;
}

static void test_condensed_against_the_full_model(void)
{
    fss_model *m = fast_model();
    char err[512];
    fss_linear_system full, cs;
    fss_linear_model *c = malloc(sizeof *c);
    CHECK_MSG(fss_linearize_system(m, &full, err, sizeof err) == FSS_OK, "%s", err);
    CHECK_MSG(fss_linearize_condensed(m, c, err, sizeof err) == FSS_OK, "%s", err);
    CHECK(full.nx > FSS_LIN_NX && full.chain_nodes > 0);
    as_system(c, &cs);
    /* the same chains without their inertia: the chains' velocity rows scaled by 1e6 (mass / 1e6: the static shape
     * is unchanged, the inertia they add vanishes) */
    fss_linear_system light;
    CHECK(fss_linear_system_alloc(&light, full.nx, full.nu, full.ny) == FSS_OK);
    memcpy(light.A, full.A, sizeof(double) * full.nx * full.nx);
    memcpy(light.B, full.B, sizeof(double) * full.nx * full.nu);
    memcpy(light.C, full.C, sizeof(double) * full.ny * full.nx);
    memcpy(light.D, full.D, sizeof(double) * full.ny * full.nu);
    memcpy(light.x0, full.x0, sizeof(double) * full.nx);
    int nq = (full.nx - FSS_LIN_NX) / 2;
    for (int i = FSS_LIN_NX + nq; i < full.nx; i++) {
        for (int j = 0; j < full.nx; j++) light.A[(size_t)i * full.nx + j] *= 1e6;
        for (int j = 0; j < full.nu; j++) light.B[(size_t)i * full.nu + j] *= 1e6;
    }
    fss_linear_model *cl = malloc(sizeof *cl);
    CHECK(fss_linear_condense_chains(&light, cl) == FSS_OK);
    fss_linear_system cls;
    as_system(cl, &cls);
    fss_freqresp *ff, *fc, *fl;
    CHECK(fss_freqresp_create(&full, &ff) == FSS_OK);
    CHECK(fss_freqresp_create(&cs, &fc) == FSS_OK);
    CHECK(fss_freqresp_create(&cls, &fl) == FSS_OK);
    /* statics: 1e-3 Hz, two decades below fast's lowest mode (below 1e-4 Hz the SAS's double integrators, zero
     * eigenvalues under its commanded acceleration, make j w I - A ill-conditioned: roundoff grows as 1/f^2) */
    double d0 = wind_response_difference(ff, fc, 1e-3), d1 = wind_response_difference(ff, fc, 0.05);
    double dl1 = wind_response_difference(ff, fl, 0.05);
    printf("fast, %d states condensed to %d: the wind's response at the terminal and the pose against the full model's: "
           "%.3g at 1e-3 Hz (statics), %.3g at 0.05 Hz (%.3g with the chains' inertia left out)\n",
           full.nx, FSS_LIN_NX, d0, d1, dl1);
    CHECK(d0 < 1e-5); /* Guyan's reduction is exact at statics */
    CHECK(d1 < 0.05); /* well below fast's lowest cable modes (0.23 Hz) */
    CHECK(d1 < dl1);  /* the chains' inertia carried by the platform */
    fss_freqresp_free(ff), fss_freqresp_free(fc), fss_freqresp_free(fl);
    fss_linear_system_free(&full), fss_linear_system_free(&cs), fss_linear_system_free(&light), fss_linear_system_free(&cls);
    free(c), free(cl), free(m);
}

static void test_straight_cables_unchanged(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_PHYSICAL);
    fss_model *m = test_model(&d);
    char err[512];
    fss_linear_model *a = malloc(sizeof *a), *b = malloc(sizeof *b);
    CHECK_MSG(fss_linearize(m, a, err, sizeof err) == FSS_OK, "%s", err);
    CHECK_MSG(fss_linearize_condensed(m, b, err, sizeof err) == FSS_OK, "%s", err);
    CHECK(!memcmp(a, b, sizeof *a));
    free(a), free(b), free(m);
}

/* lqg and robust are designed on fast itself (its chains condensed) */
static void test_designed_on_fast(void)
{
    fss_model_def d = fss_default_model_def(FSS_PRESET_FAST);
    for (int k = 0; k < 2; k++) {
        d.control.kind = k ? FSS_CONTROL_ROBUST : FSS_CONTROL_LQG;
        fss_model *m = test_model(&d);
        char err[512];
        fss_lqg *c = NULL;
        CHECK_MSG(fss_lqg_create(m, &c, err, sizeof err) == FSS_OK, "%s", err);
        fss_lqg_free(c);
        free(m);
    }
}

/* Craig-Bampton: K of the chains' fixed-interface modes kept, the rest quasi-static (fss_linear_condense_chains_modes).
 * Every mode kept, the reduction is a change of coordinates (x_c = T x_p + Phi q, no residual): the full model's
 * response at every frequency, through the cable modes. Fewer, it converges to it as modes are added, in the band of
 * the cables' lowest modes (0.25 Hz) where the 24-state Guyan model is wrong by its whole size; and K = 0 is that
 * model, bit for bit. */
static void test_cable_modes_kept(void)
{
    fss_model *m = fast_model();
    char err[512];
    fss_linear_system full, g0;
    CHECK_MSG(fss_linearize_system(m, &full, err, sizeof err) == FSS_OK, "%s", err);
    const int nq = (full.nx - FSS_LIN_NX) / 2;
    fss_linear_model *c = malloc(sizeof *c);
    CHECK(fss_linear_condense_chains(&full, c) == FSS_OK);
    CHECK(fss_linear_condense_chains_modes(&full, 0, &g0, NULL) == FSS_OK);
    CHECK(g0.nx == FSS_LIN_NX && !memcmp(g0.A, c->A, sizeof c->A) && !memcmp(g0.C, c->C, sizeof c->C));
    fss_freqresp *ff;
    CHECK(fss_freqresp_create(&full, &ff) == FSS_OK);
    const int Ks[4] = {0, 12, 24, nq};
    double e25[4], e1[4], fq[1024];
    CHECK(nq <= 1024);
    for (int i = 0; i < 4; i++) {
        fss_linear_system r;
        CHECK(fss_linear_condense_chains_modes(&full, Ks[i], &r, fq) == FSS_OK);
        CHECK(r.nx == FSS_LIN_NX + 2 * Ks[i]);
        for (int k = 1; k < Ks[i] && Ks[i] < nq; k++) CHECK(fq[k] >= fq[k - 1] && fq[k] <= 2.0); /* the band, ascending */
        fss_freqresp *fr;
        CHECK(fss_freqresp_create(&r, &fr) == FSS_OK);
        e25[i] = wind_response_difference(ff, fr, 0.25);
        e1[i] = wind_response_difference(ff, fr, 1.0);
        fss_freqresp_free(fr);
        fss_linear_system_free(&r);
    }
    printf("fast, cable modes kept 0 / 12 / 24 / all %d: the wind's response against the full model's at 0.25 Hz "
           "%.3g / %.3g / %.3g / %.3g, at 1 Hz %.3g / %.3g / %.3g / %.3g\n",
           nq, e25[0], e25[1], e25[2], e25[3], e1[0], e1[1], e1[2], e1[3]);
    CHECK(e25[3] < 1e-6 && e1[3] < 1e-6); /* every mode kept: exact */
    CHECK(e25[0] > 0.5);                  /* Guyan at the cables' modes: wrong by its size */
    CHECK(e25[1] < e25[0] / 10 && e25[2] < e25[1] && e25[2] < 0.01);
    CHECK(e1[2] < e1[0] / 5);
    /* more modes than the chains have: refused */
    fss_linear_system bad;
    CHECK(fss_linear_condense_chains_modes(&full, nq + 1, &bad, NULL) == FSS_ERR_INVALID);
    fss_freqresp_free(ff);
    fss_linear_system_free(&full), fss_linear_system_free(&g0);
    free(c), free(m);
}

int main(void)
{
    test_condensed_against_the_full_model();
    test_straight_cables_unchanged();
    test_designed_on_fast();
    test_cable_modes_kept();
    printf("%d passed, %d failed\n", test_passed_, test_failed_);
    return test_failed_ ? 1 : 0;
}
