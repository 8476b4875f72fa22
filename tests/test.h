/* Tiny test harness: CHECK / NEAR macros, one binary per subsystem. Each test
 * binary prints "N passed, N failed" and exits non-zero on any failure. */
#ifndef FSS_TEST_H
#define FSS_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "fss/model.h"
#include "fss/sim.h"

static int test_passed_ = 0, test_failed_ = 0;

#define CHECK(cond)                                                                    \
    do {                                                                               \
        if (cond) {                                                                    \
            test_passed_++;                                                            \
        } else {                                                                       \
            test_failed_++;                                                            \
            fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond);   \
        }                                                                              \
    } while (0)

#define CHECK_MSG(cond, ...)                                                           \
    do {                                                                               \
        if (cond) {                                                                    \
            test_passed_++;                                                            \
        } else {                                                                       \
            test_failed_++;                                                            \
            fprintf(stderr, "%s:%d: CHECK failed: %s: ", __FILE__, __LINE__, #cond);   \
            fprintf(stderr, __VA_ARGS__);                                              \
            fputc('\n', stderr);                                                       \
        }                                                                              \
    } while (0)

/* |a - b| <= tol, printing both values on failure */
#define NEAR(a, b, tol)                                                                        \
    do {                                                                                       \
        double a_ = (a), b_ = (b), t_ = (tol);                                                 \
        if (fabs(a_ - b_) <= t_) {                                                             \
            test_passed_++;                                                                    \
        } else {                                                                               \
            test_failed_++;                                                                    \
            fprintf(stderr, "%s:%d: NEAR failed: %s = %.12g, %s = %.12g, |diff| = %.3g > %.3g\n", \
                    __FILE__, __LINE__, #a, a_, #b, b_, fabs(a_ - b_), t_);                    \
        }                                                                                      \
    } while (0)

/* relative: |a - b| <= rel * max(|a|, |b|) */
#define NEAR_REL(a, b, rel)                                                                    \
    do {                                                                                       \
        double a_ = (a), b_ = (b), r_ = (rel);                                                 \
        double s_ = fmax(fabs(a_), fabs(b_));                                                  \
        if (fabs(a_ - b_) <= r_ * s_) {                                                        \
            test_passed_++;                                                                    \
        } else {                                                                               \
            test_failed_++;                                                                    \
            fprintf(stderr, "%s:%d: NEAR_REL failed: %s = %.12g, %s = %.12g, rel diff = %.3g > %.3g\n", \
                    __FILE__, __LINE__, #a, a_, #b, b_, fabs(a_ - b_) / s_, r_);               \
        }                                                                                      \
    } while (0)

/* a model initialised from d on the heap (the caller frees it with free); a bad d is a failed
 * check with fss_model_init's message */
static inline fss_model *test_model(const fss_model_def *d)
{
    fss_model *m = malloc(sizeof *m);
    char err[512];
    int st = fss_model_init(m, d, err, sizeof err);
    CHECK_MSG(st == FSS_OK, "%s", err);
    return m;
}

/* a simulation of m run by c (the caller frees it with fss_sim_free); a failure is a failed check */
static inline fss_sim *test_sim_start(const fss_model *m, const fss_controller *c)
{
    fss_sim *s = NULL;
    char err[512];
    int st = fss_sim_create(m, c, &s, err, sizeof err);
    CHECK_MSG(st == FSS_OK, "%s", err);
    return s;
}

static inline int test_report(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, test_passed_, test_failed_);
    return test_failed_ ? 1 : 0;
}

#endif
