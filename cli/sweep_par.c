/* fss sweep across processes and time: see sweep_par.h. */
#include "sweep_par.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>
#ifdef FSS_HAVE_MPI
#include <mpi.h>
#endif

void sweep_mpi_start(sweep_mpi *p)
{
    p->rank = 0;
    p->size = 1;
    p->active = 0;
#ifdef FSS_HAVE_MPI
    /* only under mpirun: a plain start stays a plain process */
    if (getenv("OMPI_COMM_WORLD_SIZE") || getenv("PMIX_RANK") || getenv("PMI_RANK")) {
        int provided;
        MPI_Init_thread(NULL, NULL, MPI_THREAD_FUNNELED, &provided);
        MPI_Comm_rank(MPI_COMM_WORLD, &p->rank);
        MPI_Comm_size(MPI_COMM_WORLD, &p->size);
        p->active = 1;
    }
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

int sweep_mpi_local_size(const sweep_mpi *p)
{
#ifdef FSS_HAVE_MPI
    if (!p->active || p->size < 2) return 1;
    MPI_Comm host;
    int n = 1;
    if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &host) == MPI_SUCCESS) {
        MPI_Comm_size(host, &n);
        MPI_Comm_free(&host);
    }
    return n > 0 ? n : 1;
#else
    (void)p;
    return 1;
#endif
}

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

static double get_num(const json_t *o, const char *key, int *bad)
{
    const json_t *v = json_object_get(o, key);
    if (json_is_number(v)) return json_number_value(v);
    const char *s = json_string_value(v);
    if (s && !strcmp(s, "nan")) return NAN;
    if (s && !strcmp(s, "inf")) return INFINITY;
    if (s && !strcmp(s, "-inf")) return -INFINITY;
    *bad = 1;
    return NAN;
}

static char *dump_line(json_t *o)
{
    char *s = json_dumps(o, JSON_COMPACT | JSON_REAL_PRECISION(17) | JSON_PRESERVE_ORDER);
    json_decref(o);
    if (!s) return NULL;
    size_t n = strlen(s);
    char *t = realloc(s, n + 2);
    if (!t) {
        free(s);
        return NULL;
    }
    t[n] = '\n';
    t[n + 1] = 0;
    return t;
}

char *sweep_stream_header(const char *field, const double *gains, int ngains, int seeds, double fixed_rot,
                          unsigned long long first_seed, unsigned long long model_hash)
{
    json_t *o = json_object(), *g = json_array();
    for (int i = 0; i < ngains; i++) json_array_append_new(g, num(gains[i]));
    char hash[32];
    snprintf(hash, sizeof hash, "%016llx", model_hash);
    json_object_set_new(o, "fss_sweep_stream", json_integer(1));
    json_object_set_new(o, "model_hash", json_string(hash));
    json_object_set_new(o, "first_seed", json_integer((json_int_t)first_seed));
    json_object_set_new(o, "seeds", json_integer(seeds));
    if (field) { /* a sweep over a model field (fss_sweep_field_ex) */
        json_object_set_new(o, "field", json_string(field));
        json_object_set_new(o, "values", g);
        return dump_line(o);
    }
    json_object_set_new(o, "gain_rot", num(fixed_rot));
    json_object_set_new(o, "gains", g);
    return dump_line(o);
}

/* the summary's fields, by name (every one, so a resumed sweep reports what a whole one does) */
#define SUMMARY_DOUBLES(X)                                                                                             \
    X(t_end_s) X(terminal_error_rms_m) X(terminal_error_max_m) X(pointing_error_rms_arcmin)                            \
    X(pointing_error_max_arcmin) X(platform_offset_max_m) X(sas_displacement_max_m) X(leg_force_max_N)                 \
    X(leg_force_deviation_max_N) X(diverged_at_s)

char *sweep_stream_line(int i, const fss_sweep_run *r)
{
    const fss_sim_summary *s = &r->summary;
    json_t *o = json_object();
    json_object_set_new(o, "i", json_integer(i));
    json_object_set_new(o, "gain", num(r->gain));
    json_object_set_new(o, "gain_rot", num(r->gain_rot));
    json_object_set_new(o, "seed", json_integer((json_int_t)r->seed));
    json_object_set_new(o, "status", json_integer(r->status));
    json_object_set_new(o, "steps", json_integer(s->steps));
#define PUT(f) json_object_set_new(o, #f, num(s->f));
    SUMMARY_DOUBLES(PUT)
#undef PUT
    json_t *a = json_array(), *b = json_array();
    for (int k = 0; k < 3; k++) {
        json_array_append_new(a, num(s->terminal_error_rms_xyz_m[k]));
        json_array_append_new(b, num(s->platform_offset_max_xyz_m[k]));
    }
    json_object_set_new(o, "terminal_error_rms_xyz_m", a);
    json_object_set_new(o, "platform_offset_max_xyz_m", b);
    json_object_set_new(o, "cable_slack_steps", json_integer(s->cable_slack_steps));
    json_object_set_new(o, "workspace_violations", json_integer(s->workspace_violations));
    json_object_set_new(o, "command_saturated_steps", json_integer(s->command_saturated_steps));
    json_object_set_new(o, "diverged", json_integer(s->diverged));
    return dump_line(o);
}

static int parse_run(const json_t *o, int n, int *index, fss_sweep_run *r)
{
    int bad = 0;
    memset(r, 0, sizeof *r);
    const json_t *ji = json_object_get(o, "i");
    if (!json_is_integer(ji) || json_integer_value(ji) < 0 || json_integer_value(ji) >= n) return -1;
    *index = (int)json_integer_value(ji);
    fss_sim_summary *s = &r->summary;
    r->gain = get_num(o, "gain", &bad);
    r->gain_rot = get_num(o, "gain_rot", &bad);
    r->seed = (uint64_t)json_integer_value(json_object_get(o, "seed"));
    r->status = (int)json_integer_value(json_object_get(o, "status"));
    s->steps = (long)json_integer_value(json_object_get(o, "steps"));
#define GET(f) s->f = get_num(o, #f, &bad);
    SUMMARY_DOUBLES(GET)
#undef GET
    const json_t *a = json_object_get(o, "terminal_error_rms_xyz_m"), *b = json_object_get(o, "platform_offset_max_xyz_m");
    if (json_array_size(a) != 3 || json_array_size(b) != 3) return -1;
    for (int k = 0; k < 3; k++) {
        const json_t *x = json_array_get(a, (size_t)k), *y = json_array_get(b, (size_t)k);
        if (!json_is_number(x) || !json_is_number(y)) return -1;
        s->terminal_error_rms_xyz_m[k] = json_number_value(x);
        s->platform_offset_max_xyz_m[k] = json_number_value(y);
    }
    s->cable_slack_steps = (long)json_integer_value(json_object_get(o, "cable_slack_steps"));
    s->workspace_violations = (long)json_integer_value(json_object_get(o, "workspace_violations"));
    s->command_saturated_steps = (long)json_integer_value(json_object_get(o, "command_saturated_steps"));
    s->diverged = (int)json_integer_value(json_object_get(o, "diverged"));
    return bad ? -1 : 0;
}

int sweep_stream_read(const char *path, const char *header, int n, fss_sweep_run *runs, unsigned char *skip, int *found,
                      long *good_bytes)
{
    *found = 0;
    *good_bytes = 0;
    FILE *fp = fopen(path, "r");
    if (!fp) {
        if (errno == ENOENT) return 0; /* nothing finished yet */
        fprintf(stderr, "fss sweep: --resume %s: %s\n", path, strerror(errno));
        return 2;
    }
    char *line = NULL;
    size_t cap = 0;
    ssize_t len;
    long lineno = 0;
    int st = 0;
    while ((len = getline(&line, &cap, fp)) > 0) {
        lineno++;
        if (line[len - 1] != '\n') break; /* the run being written when the sweep stopped */
        long end = *good_bytes + (long)len;
        if (lineno == 1) {
            if (strcmp(line, header)) {
                fprintf(stderr, "fss sweep: --resume %s: the stream is of a different sweep (its first line differs: "
                                "same model, gains, seeds and --gain-rot are needed)\n", path);
                st = 2;
                break;
            }
            *good_bytes = end;
            continue;
        }
        json_error_t e;
        json_t *o = json_loads(line, 0, &e);
        int i;
        fss_sweep_run r;
        if (!o || parse_run(o, n, &i, &r)) {
            fprintf(stderr, "fss sweep: --resume %s: line %ld is not a run of this sweep\n", path, lineno);
            json_decref(o);
            st = 2;
            break;
        }
        json_decref(o);
        if (!skip[i]) (*found)++;
        runs[i] = r;
        skip[i] = 1;
        *good_bytes = end;
    }
    free(line);
    fclose(fp);
    return st;
}

int sweep_stream_append(int fd, const char *text)
{
    size_t n = strlen(text);
    ssize_t w = write(fd, text, n);
    return w == (ssize_t)n ? 0 : -1;
}
