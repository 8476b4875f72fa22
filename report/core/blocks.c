/* Paragraphs, tables and per-seed values of the report's sections (report.h). */
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "core/context.h"

report_stat report_stats(const double *v, int n)
{
    report_stat s = {0, NAN, NAN, NAN, NAN};
    double sum = 0;
    for (int i = 0; i < n; i++) {
        if (!isfinite(v[i])) continue;
        if (s.n == 0 || v[i] < s.min) s.min = v[i];
        if (s.n == 0 || v[i] > s.max) s.max = v[i];
        sum += v[i];
        s.n++;
    }
    if (s.n == 0) return s;
    s.mean = sum / s.n;
    double ss = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(v[i])) ss += (v[i] - s.mean) * (v[i] - s.mean);
    s.sd = s.n > 1 ? sqrt(ss / (s.n - 1)) : NAN;
    return s;
}

/* Append formatted text to a block's buffer (grown as needed). */
static void block_vappend(report_block *b, const char *fmt, va_list ap)
{
    va_list aq;
    va_copy(aq, ap);
    int need = vsnprintf(NULL, 0, fmt, aq);
    va_end(aq);
    if (need < 0) return;
    if (b->len + (size_t)need + 2 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (cap < b->len + (size_t)need + 2) cap *= 2;
        char *t = realloc(b->text, cap);
        if (!t) return;
        b->text = t;
        b->cap = cap;
    }
    vsnprintf(b->text + b->len, b->cap - b->len, fmt, ap);
    b->len += (size_t)need;
}

static void block_append(report_block *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    block_vappend(b, fmt, ap);
    va_end(ap);
}

static report_block *new_block(report_ctx *ctx, int is_table)
{
    if (ctx->nblocks >= REPORT_MAX_BLOCKS) {
        ctx->dropped_blocks++; /* never silently: the experiment fails (report/core/run.c) */
        return NULL;
    }
    report_block *b = &ctx->blocks[ctx->nblocks++];
    memset(b, 0, sizeof *b);
    b->is_table = is_table;
    snprintf(b->section, sizeof b->section, "%s", ctx->exp ? ctx->exp->key : "");
    return b;
}

void report_text(report_ctx *ctx, const char *fmt, ...)
{
    report_block *b = new_block(ctx, 0);
    if (!b) return;
    va_list ap;
    va_start(ap, fmt);
    block_vappend(b, fmt, ap);
    va_end(ap);
}

report_block *report_table_begin(report_ctx *ctx, const char *id, const char *caption, const char *header)
{
    report_block *b = new_block(ctx, 1);
    if (!b) return NULL;
    snprintf(b->id, sizeof b->id, "%s", id);
    snprintf(b->caption, sizeof b->caption, "%s", caption);
    block_append(b, "%s\n", header);
    return b;
}

void report_table_row(report_block *t, const char *fmt, ...)
{
    if (!t) return;
    va_list ap;
    va_start(ap, fmt);
    block_vappend(t, fmt, ap);
    va_end(ap);
    block_append(t, "\n");
}

void report_seed_values(report_ctx *ctx, const char *label, const char *unit, const double *v, int n)
{
    if (ctx->nseedsets >= REPORT_MAX_SEEDSETS || n < 1) return;
    report_seedset *s = &ctx->seedsets[ctx->nseedsets];
    memset(s, 0, sizeof *s);
    s->v = malloc((size_t)n * sizeof *s->v);
    if (!s->v) return;
    memcpy(s->v, v, (size_t)n * sizeof *v);
    s->n = n;
    snprintf(s->section, sizeof s->section, "%s", ctx->exp ? ctx->exp->key : "");
    snprintf(s->label, sizeof s->label, "%s", label);
    snprintf(s->unit, sizeof s->unit, "%s", unit);
    ctx->nseedsets++;
}

void report_blocks_free(report_ctx *ctx)
{
    for (int i = 0; i < ctx->nblocks; i++) free(ctx->blocks[i].text);
    for (int i = 0; i < ctx->nseedsets; i++) free(ctx->seedsets[i].v);
    ctx->nblocks = ctx->nseedsets = 0;
}
