/* Tiny test harness: CHECK / NEAR macros, one binary per subsystem. Each test
 * binary prints "N passed, N failed" and exits non-zero on any failure. */
#ifndef FSS_TEST_H
#define FSS_TEST_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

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

static inline int test_report(const char *name)
{
    printf("%s: %d passed, %d failed\n", name, test_passed_, test_failed_);
    return test_failed_ ? 1 : 0;
}

#endif
