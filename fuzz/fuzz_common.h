/* Shared pieces of the libFuzzer harnesses (fuzz/README.md): a model built once, the input as a
 * stream, and the oracle that no accepted input yields a non-finite number. */
#ifndef FSS_FUZZ_COMMON_H
#define FSS_FUZZ_COMMON_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fss/fss.h"

/* A short run of the paper preset (10 steps): cheap enough for thousands of inputs per second. */
static inline const fss_model *fuzz_model(void)
{
    static fss_model m;
    static int ready;
    if (!ready) {
        fss_model_def d = fss_default_model_def(FSS_PRESET_PAPER);
        d.sim.duration_s = 0.1;
        d.control.kind = FSS_CONTROL_DYNAMIC;
        char err[512];
        if (fss_model_init(&m, &d, err, sizeof err)) {
            fprintf(stderr, "fuzz: model: %s\n", err);
            abort();
        }
        ready = 1;
    }
    return &m;
}

/* The input as a read-only stream (NULL for an empty input, which fmemopen refuses). */
static inline FILE *fuzz_stream(const unsigned char *data, size_t size)
{
    return size ? fmemopen((void *)data, size, "r") : NULL;
}

/* The oracle: a finding if a text output holds "nan" or "inf" as a number. */
static inline void fuzz_assert_finite_text(const char *s, size_t n, const char *what)
{
    for (size_t i = 0; i + 3 <= n; i++)
        if ((!strncmp(s + i, "nan", 3) || !strncmp(s + i, "inf", 3)) && (i == 0 || strchr(",- \n[:", s[i - 1]))) {
            fprintf(stderr, "fuzz: %s holds a non-finite number at byte %zu\n", what, i);
            abort();
        }
}

#endif
