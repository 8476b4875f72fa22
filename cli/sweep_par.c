/* fss sweep across processes and time: see sweep_par.h. */
#include "sweep_par.h"

#include <errno.h>
#include <fcntl.h>
#include <jansson.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include "io/output_file.h"
#ifdef FSS_HAVE_MPI
#include <mpi.h>
#endif

#ifdef FSS_HAVE_MPI
/* FNV-1a 64 of n bytes */
static uint64_t fnv64(const void *buf, size_t n)
{
    uint64_t h = 1469598103934665603ULL;
    for (size_t i = 0; i < n; i++) h = (h ^ ((const unsigned char *)buf)[i]) * 1099511628211ULL;
    return h;
}

/* the arguments as one block: each followed by its NUL */
static char *args_block(int argc, char **argv, size_t *len)
{
    size_t n = 0;
    for (int i = 0; i < argc; i++) n += strlen(argv[i]) + 1;
    char *b = malloc(n ? n : 1);
    if (!b) return NULL;
    size_t k = 0;
    for (int i = 0; i < argc; i++) {
        size_t m = strlen(argv[i]) + 1;
        memcpy(b + k, argv[i], m);
        k += m;
    }
    *len = n;
    return b;
}

/* Rank 0 says how rank r's arguments (b, n bytes) differ from its own (a, m bytes): the first
 * that differs, after the option it belongs to (the first argument, the command, is skipped). */
static void say_args_differ(const char *cmd, int r, const char *a, size_t m, const char *b, size_t n)
{
    const char *p = a, *q = b, *opt = "";
    while (p < a + m && q < b + n && !strcmp(p, q)) {
        opt = p != a && !strncmp(p, "--", 2) ? p : "";
        p += strlen(p) + 1;
        q += strlen(q) + 1;
    }
    int value = opt[0] && (p >= a + m || strncmp(p, "--", 2)) && (q >= b + n || strncmp(q, "--", 2));
    const char *sp = value ? " " : "";
    if (!value) opt = "";
    if (p < a + m && q < b + n)
        fprintf(stderr, "fss %s: rank %d has '%.200s%s%.200s' where rank 0 has '%.200s%s%.200s'\n", cmd, r, opt, sp, q, opt, sp, p);
    else if (q < b + n)
        fprintf(stderr, "fss %s: rank %d has '%.200s%s%.200s' where rank 0 has no more arguments\n", cmd, r, opt, sp, q);
    else
        fprintf(stderr, "fss %s: rank %d has no more arguments where rank 0 has '%.200s%s%.200s'\n", cmd, r, opt, sp, p);
}
#endif

int sweep_mpi_start(sweep_mpi *p, const char *cmd, int argc, char **argv)
{
    p->rank = 0;
    p->size = 1;
    p->active = 0;
    p->local_size = 1;
    p->agreed = 0;
#ifdef FSS_HAVE_MPI
    /* only under mpirun: a plain start stays a plain process */
    if (!(getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK"))) return 0;
    int provided;
    MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &p->rank);
    MPI_Comm_size(MPI_COMM_WORLD, &p->size);
    p->active = 1;
    if (p->size < 2) return 0;
    MPI_Comm host; /* the ranks on this host share its CPUs (--jobs 0) */
    if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &host) == MPI_SUCCESS) {
        MPI_Comm_size(host, &p->local_size);
        MPI_Comm_free(&host);
        if (p->local_size < 1) p->local_size = 1;
    }
    /* every rank must run the same command: the arguments' hashes, compared on every rank */
    size_t len = 0;
    char *mine = args_block(argc, argv, &len);
    uint64_t h = mine ? fnv64(mine, len) : 0, *all = malloc((size_t)p->size * sizeof *all);
    int nomem = !mine || !all, any_nomem = 0;
    MPI_Allreduce(&nomem, &any_nomem, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    if (any_nomem) {
        if (nomem) fprintf(stderr, "fss %s: rank %d: out of memory\n", cmd, p->rank);
        free(mine);
        free(all);
        return 1;
    }
    MPI_Allgather(&h, 1, MPI_UINT64_T, all, 1, MPI_UINT64_T, MPI_COMM_WORLD);
    int differ = 0;
    for (int r = 1; r < p->size; r++) differ |= all[r] != all[0];
    if (differ) { /* rank 0 gathers the arguments and says what differs */
        int n = (int)len, *lens = p->rank == 0 ? malloc((size_t)p->size * sizeof *lens) : NULL,
            *offs = p->rank == 0 ? malloc((size_t)p->size * sizeof *offs) : NULL;
        MPI_Gather(&n, 1, MPI_INT, lens, 1, MPI_INT, 0, MPI_COMM_WORLD);
        char *text = NULL;
        if (p->rank == 0 && lens && offs) {
            size_t total = 0;
            for (int r = 0; r < p->size; r++) offs[r] = (int)total, total += (size_t)lens[r];
            text = malloc(total ? total : 1);
        }
        MPI_Gatherv(mine, n, MPI_CHAR, text, lens, offs, MPI_CHAR, 0, MPI_COMM_WORLD);
        if (p->rank == 0) {
            fprintf(stderr, "fss %s: the MPI ranks were started with different arguments (every rank must run the same "
                            "command; nothing is run):\n", cmd);
            for (int r = 1; r < p->size && text; r++)
                if (all[r] != all[0])
                    say_args_differ(cmd, r, text, (size_t)lens[0], text + offs[r], (size_t)lens[r]);
        }
        free(text);
        free(lens);
        free(offs);
    }
    free(mine);
    free(all);
    return differ ? 2 : 0;
#else
    (void)cmd, (void)argc, (void)argv;
    return 0;
#endif
}

int sweep_mpi_agree(sweep_mpi *p, const char *cmd, int status, unsigned long long model_hash)
{
    p->agreed = 1;
#ifdef FSS_HAVE_MPI
    if (!p->active || p->size < 2) return status;
    uint64_t mine[2] = {(uint64_t)(status < 0 ? 1 : status), model_hash}, *all = malloc((size_t)p->size * 2 * sizeof *all);
    if (!all) MPI_Abort(MPI_COMM_WORLD, 1);
    MPI_Allgather(mine, 2, MPI_UINT64_T, all, 2, MPI_UINT64_T, MPI_COMM_WORLD);
    int worst = 0, nbad = 0, first_bad = -1, hash_differs = 0;
    for (int r = 0; r < p->size; r++) {
        if (all[2 * r]) {
            nbad++;
            if (first_bad < 0) first_bad = r;
            if ((int)all[2 * r] > worst) worst = (int)all[2 * r];
        }
        hash_differs |= all[2 * r + 1] != all[1];
    }
    if (p->rank == 0 && nbad && worst != 0)
        fprintf(stderr, "fss %s: %d of %d MPI ranks stopped before the first run (rank %d first: its message says why): every "
                        "rank stops\n", cmd, nbad, p->size, first_bad);
    if (!nbad && hash_differs) {
        if (p->rank == 0) {
            fprintf(stderr, "fss %s: the MPI ranks built different models from the same arguments (a --model file or the "
                            "environment differs between the hosts); nothing is run:\n", cmd);
            for (int r = 1; r < p->size; r++)
                if (all[2 * r + 1] != all[1])
                    fprintf(stderr, "fss %s: rank %d: model_hash %016llx where rank 0 has %016llx\n", cmd, r,
                            (unsigned long long)all[2 * r + 1], (unsigned long long)all[1]);
        }
        worst = 2;
    }
    free(all);
    return nbad ? (status ? status : worst) : worst;
#else
    (void)cmd, (void)model_hash;
    return status;
#endif
}

void sweep_mpi_stop(sweep_mpi *p)
{
#ifdef FSS_HAVE_MPI
    if (p->active) MPI_Finalize();
#endif
    p->active = 0;
}

int sweep_mpi_bcast_int(const sweep_mpi *p, int v)
{
#ifdef FSS_HAVE_MPI
    if (p->active) MPI_Bcast(&v, 1, MPI_INT, 0, MPI_COMM_WORLD);
#else
    (void)p;
#endif
    return v;
}

void sweep_mpi_bcast_bytes(const sweep_mpi *p, void *buf, size_t n)
{
#ifdef FSS_HAVE_MPI
    if (p->active && n) MPI_Bcast(buf, (int)n, MPI_BYTE, 0, MPI_COMM_WORLD);
#else
    (void)p, (void)buf, (void)n;
#endif
}

void sweep_mpi_bcast_from(const sweep_mpi *p, int root, void *buf, size_t n)
{
#ifdef FSS_HAVE_MPI
    if (!p->active || !n) return;
    /* a rank that waits sleeps between tests (0.1 ms growing to 5 ms) instead of spinning in
     * MPI_Bcast: on a shared host the spinning rank would take the core the others compute on */
    MPI_Request req;
    MPI_Ibcast(buf, (int)n, MPI_BYTE, root, MPI_COMM_WORLD, &req);
    long wait_ns = 100000;
    for (int done = 0;;) {
        MPI_Test(&req, &done, MPI_STATUS_IGNORE);
        if (done) break;
        struct timespec ts = {0, wait_ns};
        nanosleep(&ts, NULL);
        if (wait_ns < 5000000) wait_ns += wait_ns / 2;
    }
#else
    (void)p, (void)root, (void)buf, (void)n;
#endif
}

int sweep_mpi_local_size(const sweep_mpi *p) { return p->local_size > 0 ? p->local_size : 1; }

int sweep_mpi_max_int(const sweep_mpi *p, int v)
{
#ifdef FSS_HAVE_MPI
    int m = v;
    if (p->active) MPI_Allreduce(&v, &m, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return m;
#else
    (void)p;
    return v;
#endif
}

void sweep_mpi_abort(const sweep_mpi *p, int code)
{
#ifdef FSS_HAVE_MPI
    if (p->active) MPI_Abort(MPI_COMM_WORLD, code);
#else
    (void)p;
#endif
    exit(code);
}

void sweep_mpi_gather(const sweep_mpi *p, fss_sweep_run *runs, int n, const unsigned char *skip)
{
#ifdef FSS_HAVE_MPI
    if (!p->active || p->size < 2) return;
    /* every rank sends its own runs in index order; the ranks are homogeneous (same build) */
    for (int r = 1; r < p->size; r++) {
        for (int i = r; i < n; i += p->size) {
            if (skip && skip[i]) continue;
            if (p->rank == r) MPI_Send(&runs[i], (int)sizeof runs[i], MPI_BYTE, 0, i, MPI_COMM_WORLD);
            if (p->rank == 0) MPI_Recv(&runs[i], (int)sizeof runs[i], MPI_BYTE, r, i, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        }
    }
#else
    (void)p, (void)runs, (void)n, (void)skip;
#endif
}

const char *sweep_mpi_name(void)
{
#ifdef FSS_HAVE_MPI
    return "mpi";
#else
    return "none";
#endif
}

/* doubles as JSON that round-trips: finite with 17 digits, else a string */
static json_t *num(double x)
{
    if (isfinite(x)) return json_real(x);
    return json_string(isnan(x) ? "nan" : (x > 0 ? "inf" : "-inf"));
}

/* a number of a stream line: a JSON number or "nan", "inf", "-inf"; a missing or other value sets *bad */
static double get_num_value(const json_t *v, int *bad)
{
    if (json_is_number(v)) return json_number_value(v);
    const char *s = json_string_value(v);
    if (s && !strcmp(s, "nan")) return NAN;
    if (s && !strcmp(s, "inf")) return INFINITY;
    if (s && !strcmp(s, "-inf")) return -INFINITY;
    *bad = 1;
    return NAN;
}

static double get_num(const json_t *o, const char *key, int *bad) { return get_num_value(json_object_get(o, key), bad); }

/* an integer field that must be present */
static json_int_t get_int(const json_t *o, const char *key, int *bad)
{
    const json_t *v = json_object_get(o, key);
    if (!json_is_integer(v)) *bad = 1;
    return json_integer_value(v);
}

static uint64_t fnv1a(const char *s, size_t n)
{
    uint64_t h = 1469598103934665603ULL;
    for (size_t i = 0; i < n; i++) h = (h ^ (unsigned char)s[i]) * 1099511628211ULL;
    return h;
}

/* one line: the object's compact JSON with, as its last member, "check": FNV-1a 64 of the JSON
 * without it (so a line changed by hand or by a disk fault is recognised) */
static char *dump_line(json_t *o, int with_check)
{
    char *s = json_dumps(o, JSON_COMPACT | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
    json_decref(o);
    if (!s) return NULL;
    size_t n = strlen(s);
    char *t = realloc(s, n + 40);
    if (!t) {
        free(s);
        return NULL;
    }
    if (with_check && n >= 2 && t[n - 1] == '}')
        snprintf(t + n - 1, 41, ",\"check\":\"%016llx\"}\n", (unsigned long long)fnv1a(t, n));
    else
        snprintf(t + n, 40, "\n");
    return t;
}

static void hash_text(char *buf, size_t n, unsigned long long h) { snprintf(buf, n, "%016llx", h); }

char *sweep_stream_header(const sweep_stream_spec *sp)
{
    json_t *o = json_object(), *g = json_array();
    for (int i = 0; i < sp->ngains; i++) json_array_append_new(g, num(sp->gains[i]));
    char hash[32];
    hash_text(hash, sizeof hash, sp->model_hash);
    json_object_set_new(o, "fss_sweep_stream", json_integer(SWEEP_STREAM_VERSION));
    json_object_set_new(o, "model_hash", json_string(hash));
    json_object_set_new(o, "first_seed", json_integer((json_int_t)sp->first_seed));
    json_object_set_new(o, "seeds", json_integer(sp->seeds));
    if (sp->design_hash) { /* the controllers designed on a design model */
        char dh[32];
        hash_text(dh, sizeof dh, sp->design_hash);
        json_object_set_new(o, "design_model_hash", json_string(dh));
    }
    if (sp->field) { /* a sweep over a model field (fss_sweep_field_ex) */
        json_object_set_new(o, "field", json_string(sp->field));
        json_object_set_new(o, "values", g);
        return dump_line(o, 0);
    }
    json_object_set_new(o, "gain_rot", num(sp->fixed_rot));
    json_object_set_new(o, "gains", g);
    return dump_line(o, 0);
}

/* the summary's fields, by name (every one the sweep's documents use, so a resumed sweep reports
 * what a whole one does) */
#define SUMMARY_DOUBLES(X)                                                                                             \
    X(t_end_s) X(terminal_error_rms_m) X(terminal_error_max_m) X(pointing_error_rms_arcmin)                            \
    X(pointing_error_max_arcmin) X(platform_offset_max_m) X(sas_displacement_max_m) X(leg_force_max_N)                 \
    X(leg_force_deviation_max_N) X(diverged_at_s) X(leg_shortfall_max_s)
#define SUMMARY_LONGS(X) X(steps) X(cable_slack_steps) X(workspace_violations) X(command_saturated_steps)

char *sweep_stream_line(const sweep_stream_spec *sp, int i, const fss_sweep_run *r)
{
    const fss_sim_summary *s = &r->summary;
    char hash[32];
    hash_text(hash, sizeof hash, sp->model_hash);
    json_t *o = json_object();
    json_object_set_new(o, "i", json_integer(i));
    if (sp->field) json_object_set_new(o, "value", num(sp->gains[i / sp->seeds]));
    json_object_set_new(o, "gain", num(r->gain));
    json_object_set_new(o, "gain_rot", num(r->gain_rot));
    json_object_set_new(o, "seed", json_integer((json_int_t)r->seed));
    json_object_set_new(o, "model_hash", json_string(hash));
    json_object_set_new(o, "status", json_integer(r->status));
#define PUT(f) json_object_set_new(o, #f, num(s->f));
    SUMMARY_DOUBLES(PUT)
#undef PUT
#define PUTL(f) json_object_set_new(o, #f, json_integer(s->f));
    SUMMARY_LONGS(PUTL)
#undef PUTL
    json_t *a = json_array(), *b = json_array();
    for (int k = 0; k < 3; k++) {
        json_array_append_new(a, num(s->terminal_error_rms_xyz_m[k]));
        json_array_append_new(b, num(s->platform_offset_max_xyz_m[k]));
    }
    json_object_set_new(o, "terminal_error_rms_xyz_m", a);
    json_object_set_new(o, "platform_offset_max_xyz_m", b);
    json_object_set_new(o, "diverged", json_integer(s->diverged));
    json_object_set_new(o, "leg_fault_detected", json_integer(s->leg_fault_detected));
    return dump_line(o, 1);
}

/* The run of one stream line, every field required and checked against what run i of this
 * sweep is: 0, or -1 with the reason in why. */
static int parse_run(const char *line, size_t len, const sweep_stream_spec *sp, int n, int *index, fss_sweep_run *r,
                     char *why, size_t whylen)
{
    static const char tail[] = ",\"check\":\"";
    const char *c = NULL;
    for (const char *q = strstr(line, tail); q; q = strstr(q + 1, tail)) c = q;
    size_t k = c ? (size_t)(c - line) : 0;
    /* ,"check":"<16 hex>"}\n ends the line */
    if (!c || len != k + sizeof tail - 1 + 16 + 3 || strcmp(line + len - 3, "\"}\n")) {
        snprintf(why, whylen, "no check at its end (\"check\": the line's FNV-1a 64)");
        return -1;
    }
    char body[SWEEP_STREAM_MAX_LINE + 2];
    if (k + 1 >= sizeof body) {
        snprintf(why, whylen, "too long");
        return -1;
    }
    memcpy(body, line, k);
    body[k] = '}';
    body[k + 1] = 0;
    char want[20], got[20];
    snprintf(want, sizeof want, "%016llx", (unsigned long long)fnv1a(body, k + 1));
    snprintf(got, sizeof got, "%.16s", c + sizeof tail - 1);
    if (strcmp(want, got)) {
        snprintf(why, whylen, "its check %s is not that of its text (%s): the line was changed", got, want);
        return -1;
    }
    json_error_t e;
    json_t *o = json_loads(body, JSON_REJECT_DUPLICATES, &e);
    if (!json_is_object(o)) {
        snprintf(why, whylen, "not a JSON object (%s)", o ? "" : e.text);
        json_decref(o);
        return -1;
    }
    int bad = 0;
    memset(r, 0, sizeof *r);
    json_int_t i = get_int(o, "i", &bad);
    fss_sim_summary *s = &r->summary;
    double value = sp->field ? get_num(o, "value", &bad) : NAN;
    r->gain = get_num(o, "gain", &bad);
    r->gain_rot = get_num(o, "gain_rot", &bad);
    json_int_t seed = get_int(o, "seed", &bad);
    r->seed = (uint64_t)seed;
    r->status = (int)get_int(o, "status", &bad);
#define GET(f) s->f = get_num(o, #f, &bad);
    SUMMARY_DOUBLES(GET)
#undef GET
#define GETL(f) s->f = (long)get_int(o, #f, &bad);
    SUMMARY_LONGS(GETL)
#undef GETL
    s->diverged = (int)get_int(o, "diverged", &bad);
    s->leg_fault_detected = (int)get_int(o, "leg_fault_detected", &bad);
    const json_t *a = json_object_get(o, "terminal_error_rms_xyz_m"), *b = json_object_get(o, "platform_offset_max_xyz_m");
    if (json_array_size(a) != 3 || json_array_size(b) != 3) bad = 1;
    for (int q = 0; q < 3 && !bad; q++) {
        s->terminal_error_rms_xyz_m[q] = get_num_value(json_array_get(a, (size_t)q), &bad);
        s->platform_offset_max_xyz_m[q] = get_num_value(json_array_get(b, (size_t)q), &bad);
    }
    const char *mh = json_string_value(json_object_get(o, "model_hash"));
    /* exactly these members: none missing (no silent 0), none unknown */
    size_t members = 1 + (sp->field != NULL) + 5 + 11 + 4 + 2 + 1 + 1; /* (... doubles, longs, arrays, diverged, leg) */
    if (bad || !mh || json_object_size(o) != members) {
        snprintf(why, whylen, "a member is missing, of the wrong type or unknown");
        json_decref(o);
        return -1;
    }
    char hash[32];
    hash_text(hash, sizeof hash, sp->model_hash);
    int ok = 1;
    if (i < 0 || i >= n)
        ok = 0, snprintf(why, whylen, "run i=%lld: the sweep has runs 0..%d", (long long)i, n - 1);
    else if (strcmp(mh, hash))
        ok = 0, snprintf(why, whylen, "run %lld: model_hash %s, the sweep's is %s", (long long)i, mh, hash);
    else if (seed < 0 || (uint64_t)seed != sp->first_seed + (uint64_t)(i % sp->seeds))
        ok = 0, snprintf(why, whylen, "run %lld: seed %lld, run %lld of this sweep has seed %llu", (long long)i, (long long)seed,
                         (long long)i, (unsigned long long)(sp->first_seed + (uint64_t)(i % sp->seeds)));
    else if (sp->field ? !(value == sp->gains[i / sp->seeds] && r->gain == sp->base_gain && r->gain_rot == sp->base_gain_rot)
                       : !(r->gain == sp->gains[i / sp->seeds] &&
                           r->gain_rot == (isfinite(sp->fixed_rot) ? sp->fixed_rot : sp->gains[i / sp->seeds])))
        ok = 0, snprintf(why, whylen, "run %lld: %s %.17g, gain_rot %.17g are not those of run %lld of this sweep", (long long)i,
                         sp->field ? sp->field : "gain", sp->field ? value : r->gain, r->gain_rot, (long long)i);
    json_decref(o);
    *index = (int)i;
    return ok ? 0 : -1;
}

/* the command a stream belongs to, for messages */
#define CMD(sp) ((sp)->cmd ? (sp)->cmd : "sweep")

int sweep_stream_read(int fd, const char *path, const char *header, const sweep_stream_spec *sp, int n,
                      fss_sweep_run *runs, unsigned char *skip, int *found, long *good_bytes)
{
    *found = 0;
    *good_bytes = 0;
    int fd2 = dup(fd);
    FILE *fp = fd2 >= 0 && lseek(fd2, 0, SEEK_SET) == 0 ? fdopen(fd2, "r") : NULL;
    if (!fp) {
        fprintf(stderr, "fss %s: --resume %s: cannot read: %s\n", CMD(sp), path, strerror(errno));
        if (fd2 >= 0) close(fd2);
        return 2;
    }
    int *seen = calloc((size_t)(n > 0 ? n : 1), sizeof *seen); /* the line of each run read */
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    long lineno = 0;
    int st = seen ? 0 : 1;
    while (!st && (len = getline(&line, &cap, fp)) > 0) {
        lineno++;
        if (line[len - 1] != '\n') break; /* the run being written when the sweep stopped */
        long end = *good_bytes + (long)len;
        if (lineno == 1) {
            if (strcmp(line, header)) {
                json_t *h = json_loads(line, 0, NULL);
                json_int_t v = json_integer_value(json_object_get(h, "fss_sweep_stream"));
                json_decref(h);
                if (v > 0 && v != SWEEP_STREAM_VERSION)
                    fprintf(stderr, "fss %s: --resume %s: a stream of format %lld (this fss writes %d, with a check per "
                                    "line): start a new stream\n", CMD(sp), path, (long long)v, SWEEP_STREAM_VERSION);
                else
                    fprintf(stderr, "fss %s: --resume %s: the stream is of a different %s (its first line differs: "
                                    "%s are needed)\n", CMD(sp), path, CMD(sp),
                            sp->cmd ? "the same models, uncertainty set, samples, seeds and sample seed"
                                    : "same model, gains, seeds and --gain-rot");
                st = 2;
                break;
            }
            *good_bytes = end;
            continue;
        }
        int i = -1;
        fss_sweep_run r;
        char why[300];
        if (len > SWEEP_STREAM_MAX_LINE || parse_run(line, (size_t)len, sp, n, &i, &r, why, sizeof why)) {
            if (len > SWEEP_STREAM_MAX_LINE) snprintf(why, sizeof why, "%zd bytes, longer than any run's line", len);
            fprintf(stderr, "fss %s: --resume %s: line %ld is not a run of this %s: %s (nothing is resumed; a damaged "
                            "stream is not trusted: start a new one)\n", CMD(sp), path, lineno, CMD(sp), why);
            st = 2;
            break;
        }
        if (seen[i]) {
            fprintf(stderr, "fss %s: --resume %s: line %ld: run %d again (first on line %d): a stream has each run once\n",
                    CMD(sp), path, lineno, i, seen[i]);
            st = 2;
            break;
        }
        seen[i] = (int)lineno;
        if (!skip[i]) (*found)++;
        runs[i] = r;
        skip[i] = 1;
        *good_bytes = end;
    }
    if (st == 1) fprintf(stderr, "fss %s: out of memory\n", CMD(sp));
    free(line);
    free(seen);
    fclose(fp);
    return st;
}

int sweep_stream_lock(int fd, const char *path, const char *opt)
{
    if (flock(fd, LOCK_EX | LOCK_NB) == 0) return 0;
    if (errno == EWOULDBLOCK) {
        fprintf(stderr, "fss sweep: %s %s: another fss sweep is writing this stream now (it holds the stream's lock): wait "
                        "for it to end, then resume\n", opt, path);
        return 2;
    }
    return 0; /* a file that cannot be locked (a device, a file system without locks): written as before */
}

int sweep_stream_append(int fd, const char *text)
{
    size_t n = strlen(text);
    ssize_t w = write(fd, text, n);
    return w == (ssize_t)n ? 0 : -1;
}

int sweep_stream_open(const sweep_mpi *mp, const char *cmd, const char *stream, const char *resume, const char *header,
                      const sweep_stream_spec *sp, int n, fss_sweep_run *runs, unsigned char *skip, int *fd)
{
    const char *spath = resume ? resume : stream, *sopt = resume ? "--resume" : "--stream";
    int bad = 0, found = 0;
    *fd = -1;
    if (mp->rank == 0 && spath) {
        long good = 0;
        struct stat sb;
        *fd = open(spath, O_RDWR | O_CREAT | O_APPEND, 0644);
        if (*fd < 0) {
            fprintf(stderr, "fss %s: %s %s: cannot write: %s\n", cmd, sopt, spath, strerror(errno));
            bad = 4;
        }
        if (!bad) bad = sweep_stream_lock(*fd, spath, sopt); /* one study at a time writes a stream */
        if (!bad && resume) bad = sweep_stream_read(*fd, resume, header, sp, n, runs, skip, &found, &good);
        if (!bad && fstat(*fd, &sb) == 0 && S_ISREG(sb.st_mode) && ftruncate(*fd, good)) {
            fprintf(stderr, "fss %s: %s %s: cannot write: %s\n", cmd, sopt, spath, strerror(errno));
            bad = 4;
        }
        if (!bad && good == 0 && sweep_stream_append(*fd, header)) {
            fprintf(stderr, "fss %s: %s %s: cannot write: %s\n", cmd, sopt, spath, strerror(errno));
            bad = 4;
        }
        if (resume && !bad) fprintf(stderr, "fss %s: %s: %d of %d runs finished before\n", cmd, resume, found, n);
    }
    bad = sweep_mpi_bcast_int(mp, bad);
    if (bad) { /* rank 0 said why */
        if (*fd >= 0) close(*fd);
        *fd = -1;
        return bad;
    }
    sweep_mpi_bcast_bytes(mp, skip, (size_t)n);
    if (spath && mp->rank != 0 && (*fd = open(spath, O_WRONLY | O_APPEND)) < 0)
        fprintf(stderr, "fss %s: warning: rank %d: cannot append to %s; its runs are still gathered\n", cmd, mp->rank, spath);
    return 0;
}

void sweep_stream_run(int i, const fss_sweep_run *r, void *user)
{
    sweep_stream_state *st = user;
    char *line = sweep_stream_line(st->spec, i, r);
    errno = 0;
    if ((!line || sweep_stream_append(st->fd, line)) && !st->failed++) {
        if (errno) /* a short write sets none: the full disk or the size limit, when it is one */
            snprintf(st->why, sizeof st->why, "%s", strerror(errno));
        else if (!fss_file_space_reason(NULL, st->fd, st->why, sizeof st->why))
            snprintf(st->why, sizeof st->why, "a short write");
    }
    free(line);
}

int sweep_stream_failed(const sweep_stream_state *st, const char *cmd, const char *stream, const char *resume)
{
    if (!st->failed) return 0;
    fprintf(stderr, "fss %s: %s %s: %d run%s could not be written: %s (the stream is incomplete)\n", cmd,
            resume ? "--resume" : "--stream", resume ? resume : stream, st->failed, st->failed == 1 ? "" : "s", st->why);
    return 4;
}
