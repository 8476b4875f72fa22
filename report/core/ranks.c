/* The report over MPI ranks (context.h, docs/performance.md "The report over MPI ranks"): every
 * rank runs every experiment; a parallel loop's units are split round-robin over the ranks
 * (continuing from the previous loop, so short loops do not all start on rank 0) and their
 * results travel as bytes from each unit's owner to every other rank. The ranks run the same
 * build, so a struct's bytes mean the same everywhere. Every exchange starts with a header
 * naming its sequence number: ranks that took different paths are stopped, never left waiting
 * in mismatched calls. */
#include <stdarg.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "core/context.h"

long report_split(report_ctx *ctx, int n)
{
    long base = ctx->unit_base;
    ctx->unit_base = (ctx->unit_base + (n > 0 ? n : 0)) % (ctx->nranks > 0 ? ctx->nranks : 1);
    return base;
}

int report_owner(const report_ctx *ctx, long base, int i)
{
    return ctx->nranks > 1 ? (int)((base + i) % ctx->nranks) : 0;
}

void report_rank_fail(report_ctx *ctx, int code, const char *fmt, ...)
{
    char msg[700];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    fprintf(stderr, "fss report: rank %d of %d: %s; stopping every rank (no report is written)\n", ctx->rank,
            ctx->nranks, msg);
    fflush(stderr);
    report_remove_pending();
    if (ctx->ranks && ctx->ranks->abort) ctx->ranks->abort(ctx->ranks->user, code);
    exit(code); /* not reached */
}

/* bcast in pieces below 2^30 bytes (MPI counts are int) */
static void bcast(report_ctx *ctx, int root, void *buf, size_t n)
{
    const size_t piece = (size_t)1 << 30;
    for (size_t off = 0; off < n; off += piece)
        ctx->ranks->bcast(ctx->ranks->user, root, (char *)buf + off, n - off < piece ? n - off : piece);
}

double report_now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void report_share_from(report_ctx *ctx, int root, void **buf, size_t *len)
{
    double t0 = report_now_s();
    uint64_t h[2] = {ctx->xseq, ctx->rank == root ? (uint64_t)*len : 0};
    bcast(ctx, root, h, sizeof h);
    if (h[0] != ctx->xseq)
        report_rank_fail(ctx, 1, "the ranks went different ways (exchange %llu here, %llu on rank %d)",
                         (unsigned long long)ctx->xseq, (unsigned long long)h[0], root);
    ctx->xseq++;
    if (ctx->rank != root) {
        *len = (size_t)h[1];
        *buf = malloc(*len ? *len : 1);
        if (!*buf) report_rank_fail(ctx, 1, "out of memory (%zu bytes from rank %d)", *len, root);
    }
    if (*len) bcast(ctx, root, *buf, *len);
    ctx->wait_s += report_now_s() - t0;
}

void report_agree(report_ctx *ctx, int value, const char *what)
{
    if (ctx->nranks < 2) return;
    for (int r = 0; r < ctx->nranks; r++) {
        int v = value, *p = &v;
        size_t n = sizeof v;
        report_share_from(ctx, r, (void **)&p, &n);
        int theirs = n == sizeof v ? *p : value + 1;
        if (p != &v) free(p);
        if (theirs != value)
            report_rank_fail(ctx, 1, "%s: %d here, %d on rank %d (the ranks went different ways)", what, value, theirs, r);
    }
}

void report_share_slots(report_ctx *ctx, long base, int n, const report_slots *out, int nout)
{
    if (ctx->nranks < 2 || n <= 0) return;
    for (int r = 0; r < ctx->nranks; r++) {
        size_t len = 0;
        for (int i = 0; i < n; i++)
            if (report_owner(ctx, base, i) == r)
                for (int j = 0; j < nout; j++) len += i < out[j].count ? out[j].size : 0;
        char *buf = NULL;
        if (ctx->rank == r) {
            buf = malloc(len ? len : 1);
            if (!buf) report_rank_fail(ctx, 1, "out of memory (%zu bytes of results)", len);
            size_t k = 0;
            for (int i = 0; i < n; i++)
                if (report_owner(ctx, base, i) == r)
                    for (int j = 0; j < nout; j++)
                        if (i < out[j].count) {
                            memcpy(buf + k, (char *)out[j].base + (size_t)i * out[j].stride, out[j].size);
                            k += out[j].size;
                        }
        }
        size_t got = len;
        report_share_from(ctx, r, (void **)&buf, &got);
        if (got != len) report_rank_fail(ctx, 1, "rank %d sent %zu bytes of results, %zu expected", r, got, len);
        if (ctx->rank != r) {
            size_t k = 0;
            for (int i = 0; i < n; i++)
                if (report_owner(ctx, base, i) == r)
                    for (int j = 0; j < nout; j++)
                        if (i < out[j].count) {
                            memcpy((char *)out[j].base + (size_t)i * out[j].stride, buf + k, out[j].size);
                            k += out[j].size;
                        }
        }
        free(buf);
    }
}
