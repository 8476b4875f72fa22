/* Monte Carlo over an uncertain truth model (fss/robustness.h, docs/margins.md "Robustness"). */
#include "fss/robustness.h"

#include <jansson.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fss/design.h"
#include "fss/modelfile.h"
#include "model/model_fields.h"
#include "analysis/run_internal.h"
#include "control/ctrl_ops.h"

enum { D_UNIFORM, D_LOGUNIFORM, D_NORMAL };
static const char *const dist_names[] = {"uniform", "loguniform", "normal"};

enum { MAX_ALSO = 8 };

typedef struct {
    char name[96];
    const model_field *f;     /* NULL: the actuator gain (applied by the runner) */
    int dist, relative, independent;
    double lo, hi;            /* the draw's range (a normal's bounds) */
    double mean, sigma;       /* a normal's */
    int nalso;
    const model_field *also[MAX_ALSO];
} unc_field;

struct fss_uncertainty {
    int n;
    unc_field fld[FSS_ROBUSTNESS_MAX_FIELDS];
    fss_model_def nominal;
    uint64_t hash;
};

static double *field_ptr(fss_model_def *d, const model_field *f) { return (double *)((char *)d + f->offset); }

static int is_numeric(const model_field *f)
{
    return f->type == FT_NUM || f->type == FT_VEC3 || f->type == FT_MAT3 || f->type == FT_PTS6 || f->type == FT_ARR;
}

/* a [lo, hi] pair of numbers */
static int pair(const json_t *v, double *lo, double *hi)
{
    if (!json_is_array(v) || json_array_size(v) != 2 || !json_is_number(json_array_get(v, 0)) ||
        !json_is_number(json_array_get(v, 1)))
        return -1;
    *lo = json_number_value(json_array_get(v, 0));
    *hi = json_number_value(json_array_get(v, 1));
    return isfinite(*lo) && isfinite(*hi) ? 0 : -1;
}

/* The value of field f in def with the draw x (a factor when relative), every element; FSS_OK or the
 * field's range message. */
static int apply(fss_model_def *def, const fss_model_def *nom, const model_field *f, int relative, double x, int element,
                 const char *name, char *err, size_t errlen)
{
    double *p = field_ptr(def, f);
    const double *p0 = field_ptr((fss_model_def *)nom, f);
    int nd = model_field_ndoubles(f);
    for (int k = 0; k < nd; k++) {
        if (element >= 0 && k != element) continue;
        double v = relative ? p0[k] * x : x;
        if (model_field_check(f, name, v, err, errlen)) return FSS_ERR_INVALID;
        p[k] = v;
    }
    return FSS_OK;
}

static uint64_t fnv(uint64_t h, const void *b, size_t n)
{
    for (size_t i = 0; i < n; i++) h = (h ^ ((const unsigned char *)b)[i]) * 1099511628211ULL;
    return h;
}

int fss_uncertainty_parse(const char *text, const char *path, const fss_model_def *nominal, fss_uncertainty **out,
                          char *err, size_t errlen)
{
    *out = NULL;
    const char *src = path ? path : "the uncertainty set";
    json_error_t je;
    json_t *root = json_loads(text, JSON_REJECT_DUPLICATES, &je);
    if (!json_is_object(root)) {
        if (err) snprintf(err, errlen, "%s: not a JSON object (line %d: %s)", src, je.line, root ? "" : je.text);
        json_decref(root);
        return FSS_ERR_PARSE;
    }
    fss_uncertainty *u = calloc(1, sizeof *u);
    if (!u) {
        json_decref(root);
        return FSS_ERR_NOMEM;
    }
    u->nominal = *nominal;
    int st = FSS_OK;
    const char *key;
    json_t *val;
    json_object_foreach(root, key, val) {
        if (strcmp(key, "fss_uncertainty") && strcmp(key, "description") && strcmp(key, "fields")) {
            if (err) snprintf(err, errlen, "%s: unknown key \"%s\" (accepted: fss_uncertainty, description, fields)", src, key);
            st = FSS_ERR_PARSE;
            break;
        }
    }
    json_t *ver = json_object_get(root, "fss_uncertainty"), *fields = json_object_get(root, "fields");
    if (!st && (!json_is_integer(ver) || json_integer_value(ver) != 1)) {
        if (err) snprintf(err, errlen, "%s: \"fss_uncertainty\": 1 expected (the format's version)", src);
        st = FSS_ERR_PARSE;
    }
    if (!st && (!json_is_object(fields) || json_object_size(fields) == 0)) {
        if (err) snprintf(err, errlen, "%s: \"fields\": an object of model fields, each with its distribution, expected", src);
        st = FSS_ERR_PARSE;
    }
    if (!st && json_object_size(fields) > FSS_ROBUSTNESS_MAX_FIELDS) {
        if (err) snprintf(err, errlen, "%s: %zu fields: at most %d", src, json_object_size(fields), FSS_ROBUSTNESS_MAX_FIELDS);
        st = FSS_ERR_INVALID;
    }
    json_object_foreach(fields, key, val) {
        if (st) break;
        unc_field *q = &u->fld[u->n];
        memset(q, 0, sizeof *q);
        snprintf(q->name, sizeof q->name, "%s", key);
        int actuator = !strcmp(key, "actuator.gain");
        if (!actuator) {
            q->f = model_field_find(key);
            if (!q->f) {
                const char *sug = model_field_suggest(key);
                if (err)
                    snprintf(err, errlen, "%s: field \"%s\": no such model field%s%s%s (docs/model-file.md; or actuator.gain)", src,
                             key, sug ? " (did you mean " : "", sug ? sug : "", sug ? "?)" : "");
                st = FSS_ERR_INVALID;
                break;
            }
            if (!is_numeric(q->f)) {
                if (err) snprintf(err, errlen, "%s: field \"%s\": not a number (an enumeration, integer or flag is not drawn)", src, key);
                st = FSS_ERR_INVALID;
                break;
            }
        }
        if (!json_is_object(val)) {
            if (err) snprintf(err, errlen, "%s: field \"%s\": an object with its distribution expected", src, key);
            st = FSS_ERR_PARSE;
            break;
        }
        int ndist = 0;
        const char *k2;
        json_t *v2;
        json_object_foreach(val, k2, v2) {
            if (!strcmp(k2, "uniform") || !strcmp(k2, "loguniform") || !strcmp(k2, "normal")) {
                ndist++;
                q->dist = !strcmp(k2, "uniform") ? D_UNIFORM : !strcmp(k2, "loguniform") ? D_LOGUNIFORM : D_NORMAL;
            } else if (strcmp(k2, "relative") && strcmp(k2, "bounds") && strcmp(k2, "also") && strcmp(k2, "reason") &&
                       strcmp(k2, "independent")) {
                if (err)
                    snprintf(err, errlen, "%s: field \"%s\": unknown key \"%s\" (accepted: uniform, loguniform, normal, relative, "
                                          "bounds, also, independent, reason)", src, key, k2);
                st = FSS_ERR_PARSE;
                break;
            }
        }
        if (st) break;
        if (ndist != 1) {
            if (err) snprintf(err, errlen, "%s: field \"%s\": exactly one of uniform, loguniform, normal expected", src, key);
            st = FSS_ERR_PARSE;
            break;
        }
        json_t *rel = json_object_get(val, "relative"), *ind = json_object_get(val, "independent");
        if ((rel && !json_is_boolean(rel)) || (ind && !json_is_boolean(ind))) {
            if (err) snprintf(err, errlen, "%s: field \"%s\": \"relative\" and \"independent\" are true or false", src, key);
            st = FSS_ERR_PARSE;
            break;
        }
        q->relative = json_is_true(rel);
        q->independent = json_is_true(ind);
        json_t *d = json_object_get(val, dist_names[q->dist]), *bounds = json_object_get(val, "bounds");
        if (q->dist != D_NORMAL) {
            if (pair(d, &q->lo, &q->hi) || !(q->lo <= q->hi)) {
                if (err) snprintf(err, errlen, "%s: field \"%s\": \"%s\": [lo, hi] with lo <= hi expected", src, key, dist_names[q->dist]);
                st = FSS_ERR_INVALID;
                break;
            }
            if (q->dist == D_LOGUNIFORM && !(q->lo > 0)) {
                if (err) snprintf(err, errlen, "%s: field \"%s\": \"loguniform\": lo > 0 expected", src, key);
                st = FSS_ERR_INVALID;
                break;
            }
            if (bounds) {
                if (err) snprintf(err, errlen, "%s: field \"%s\": \"bounds\" belong to a normal (a %s's range is its bounds)", src, key,
                                  dist_names[q->dist]);
                st = FSS_ERR_PARSE;
                break;
            }
        } else {
            json_t *mean = json_object_get(d, "mean"), *sigma = json_object_get(d, "sigma");
            if (!json_is_object(d) || !json_is_number(sigma) || (mean && !json_is_number(mean)) || (!mean && !q->relative) ||
                json_object_size(d) != (size_t)(1 + (mean != NULL))) {
                if (err)
                    snprintf(err, errlen, "%s: field \"%s\": \"normal\": {\"mean\": m, \"sigma\": s} expected (with \"relative\": "
                                          "true the mean is a factor, 1 when left out)", src, key);
                st = FSS_ERR_PARSE;
                break;
            }
            q->mean = mean ? json_number_value(mean) : 1.0;
            q->sigma = json_number_value(sigma);
            if (!(q->sigma > 0) || !isfinite(q->mean)) {
                if (err) snprintf(err, errlen, "%s: field \"%s\": \"normal\": sigma > 0 and a finite mean expected", src, key);
                st = FSS_ERR_INVALID;
                break;
            }
            if (pair(bounds, &q->lo, &q->hi) || !(q->lo < q->hi)) {
                if (err)
                    snprintf(err, errlen, "%s: field \"%s\": a normal needs \"bounds\": [lo, hi], lo < hi (a truth model beyond "
                                          "them is none)", src, key);
                st = FSS_ERR_INVALID;
                break;
            }
            double pa = 0.5 * erfc(-(q->lo - q->mean) / (q->sigma * M_SQRT2)), pb = 0.5 * erfc(-(q->hi - q->mean) / (q->sigma * M_SQRT2));
            if (pb - pa < 1e-3) {
                if (err) snprintf(err, errlen, "%s: field \"%s\": the bounds hold %.3g of the normal's probability: at least 0.001", src,
                                  key, pb - pa);
                st = FSS_ERR_INVALID;
                break;
            }
        }
        if (actuator && q->relative) {
            if (err) snprintf(err, errlen, "%s: field \"actuator.gain\": a factor already (nominal 1): no \"relative\"", src);
            st = FSS_ERR_INVALID;
            break;
        }
        if (!actuator && !q->relative && !q->independent && model_field_ndoubles(q->f) > 1) {
            if (err) snprintf(err, errlen, "%s: field \"%s\": a vector or matrix is drawn relative to its nominal (\"relative\": true) "
                                           "or per element (\"independent\": true)", src, key);
            st = FSS_ERR_INVALID;
            break;
        }
        json_t *also = json_object_get(val, "also");
        if (also) {
            if (!json_is_array(also) || json_array_size(also) > MAX_ALSO || !q->relative || actuator) {
                if (err) snprintf(err, errlen, "%s: field \"%s\": \"also\": a list of at most %d fields scaled by the same factor "
                                               "(relative draws only)", src, key, MAX_ALSO);
                st = FSS_ERR_INVALID;
                break;
            }
            for (size_t a = 0; a < json_array_size(also) && !st; a++) {
                const char *an = json_string_value(json_array_get(also, a));
                const model_field *af = an ? model_field_find(an) : NULL;
                if (!af || !is_numeric(af)) {
                    if (err) snprintf(err, errlen, "%s: field \"%s\": \"also\": \"%s\" is no numeric model field", src, key, an ? an : "?");
                    st = FSS_ERR_INVALID;
                }
                q->also[q->nalso++] = af;
            }
            if (st) break;
        }
        json_t *reason = json_object_get(val, "reason");
        if (reason && !json_is_string(reason)) {
            if (err) snprintf(err, errlen, "%s: field \"%s\": \"reason\" is text", src, key);
            st = FSS_ERR_PARSE;
            break;
        }
        /* both extremes must be models */
        for (int e = 0; e < 2 && !st && !actuator; e++) {
            fss_model_def t = *nominal;
            double x = e ? q->hi : q->lo;
            char why[400];
            st = apply(&t, nominal, q->f, q->relative, x, -1, key, why, sizeof why);
            for (int a = 0; a < q->nalso && !st; a++) st = apply(&t, nominal, q->also[a], 1, x, -1, q->also[a]->path, why, sizeof why);
            if (st && err) snprintf(err, errlen, "%s: field \"%s\": its %s %g gives %s", src, key, e ? "upper end" : "lower end", x, why);
        }
        if (!st && actuator && !(q->lo >= 0)) {
            if (err) snprintf(err, errlen, "%s: field \"actuator.gain\": a factor >= 0 expected", src);
            st = FSS_ERR_INVALID;
        }
        if (!st) u->n++;
    }
    if (!st) { /* the set's hash: its canonical text and the nominal model */
        char *canon = json_dumps(root, JSON_COMPACT | JSON_SORT_KEYS | JSON_REAL_PRECISION(17));
        uint64_t h = fnv(1469598103934665603ULL, canon ? canon : "", canon ? strlen(canon) : 0);
        free(canon);
        uint64_t hn = fss_model_def_hash(nominal);
        u->hash = fnv(h, &hn, sizeof hn);
    }
    json_decref(root);
    if (st) {
        free(u);
        return st;
    }
    *out = u;
    return FSS_OK;
}

void fss_uncertainty_free(fss_uncertainty *u) { free(u); }
int fss_uncertainty_count(const fss_uncertainty *u) { return u->n; }
const char *fss_uncertainty_name(const fss_uncertainty *u, int j) { return j >= 0 && j < u->n ? u->fld[j].name : NULL; }
uint64_t fss_uncertainty_hash(const fss_uncertainty *u) { return u->hash; }

void fss_uncertainty_describe(const fss_uncertainty *u, int j, const char **dist, int *relative, double *lo, double *hi,
                              double *mean, double *sigma)
{
    const unc_field *q = &u->fld[j];
    if (dist) *dist = dist_names[q->dist];
    if (relative) *relative = q->relative;
    if (lo) *lo = q->lo;
    if (hi) *hi = q->hi;
    if (mean) *mean = q->dist == D_NORMAL ? q->mean : NAN;
    if (sigma) *sigma = q->dist == D_NORMAL ? q->sigma : NAN;
}

/* ---- the draws: a counter-based generator (SplitMix64 of seed, sample, field, element, try) ---- */

static uint64_t mix(uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* a uniform in (0, 1) that depends only on its five arguments */
static double unit(uint64_t seed, long i, int j, int e, int c)
{
    uint64_t z = mix(seed ^ mix((uint64_t)i * 0x100000001b3ULL ^ mix(((uint64_t)j << 40) ^ ((uint64_t)e << 20) ^ (uint64_t)c)));
    return ((double)(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);
}

static double draw(const unc_field *q, uint64_t seed, long i, int j, int e)
{
    switch (q->dist) {
    case D_UNIFORM: return q->lo + (q->hi - q->lo) * unit(seed, i, j, e, 0);
    case D_LOGUNIFORM: return q->lo * pow(q->hi / q->lo, unit(seed, i, j, e, 0));
    default:
        for (int c = 0; c < 20000; c += 2) { /* Box-Muller, repeated until inside the bounds */
            double a = unit(seed, i, j, e, c), b = unit(seed, i, j, e, c + 1);
            double x = q->mean + q->sigma * sqrt(-2 * log(a)) * cos(2 * M_PI * b);
            if (x >= q->lo && x <= q->hi) return x;
        }
        return fmin(fmax(q->mean, q->lo), q->hi); /* (the bounds hold >= 0.1 %: never reached in practice) */
    }
}

int fss_uncertainty_sample(const fss_uncertainty *u, uint64_t seed, long i, fss_model_def *truth, double *values,
                           double *actuator_gain, char *err, size_t errlen)
{
    fss_model_def t = u->nominal;
    double g = 1.0;
    for (int j = 0; j < u->n; j++) {
        const unc_field *q = &u->fld[j];
        double x = draw(q, seed, i, j, 0);
        if (values) values[j] = x;
        if (!q->f) {
            g = x;
            continue;
        }
        int st = FSS_OK;
        if (q->independent && model_field_ndoubles(q->f) > 1) { /* each element its own draw, a factor or a value (values: the first) */
            for (int e = 0; e < model_field_ndoubles(q->f) && !st; e++)
                st = apply(&t, &u->nominal, q->f, q->relative, e ? draw(q, seed, i, j, e) : x, e, q->name, err, errlen);
        } else {
            st = apply(&t, &u->nominal, q->f, q->relative, x, -1, q->name, err, errlen);
        }
        for (int a = 0; a < q->nalso && !st; a++) st = apply(&t, &u->nominal, q->also[a], 1, x, -1, q->also[a]->path, err, errlen);
        if (st) return st;
    }
    if (truth) *truth = t;
    if (actuator_gain) *actuator_gain = g;
    return FSS_OK;
}

/* the default set: examples/uncertainty/default.json, the same text (tests/test_robustness_cli.sh) */
/* (one literal a line: the whole text is longer than a C string literal may portably be) */
static const char *const default_set_lines[] = {
    "{\n",
    "  \"fss_uncertainty\": 1,\n",
    "  \"description\": \"How far the truth may differ from the physical preset (docs/margins.md, 'The default uncertainty set'): the plant (cable stiffness, masses, damping), the sensing and actuation chain (pose latency, computation delay, servo bandwidth, actuator gain), the sensor noise and the truth-only imperfections of the sensors and drives (scale factors, misalignments, unmodelled bias, correlated pose error, pose dropouts and jitter, transport delay, per-drive gain). The controller is designed on the nominal model and learns none of it.\",\n",
    "  \"fields\": {\n",
    "    \"cable.modulus_pa\": {\"uniform\": [0.8, 1.2], \"relative\": true,\n",
    "      \"reason\": \"EA of a steel strand cable +-20 %: the effective modulus of a stranded cable (lay, creep, temperature) against the nominal 160 GPa\"},\n",
    "    \"cabin.platform.mass_kg\": {\"uniform\": [0.9, 1.1], \"relative\": true, \"also\": [\"cabin.platform.inertia_kgm2\"],\n",
    "      \"reason\": \"masses +-10 % (with their inertias): cabling, fittings and instruments added to the design masses\"},\n",
    "    \"cabin.framework.mass_kg\": {\"uniform\": [0.9, 1.1], \"relative\": true, \"also\": [\"cabin.framework.inertia_kgm2\"],\n",
    "      \"reason\": \"as the platform's\"},\n",
    "    \"cabin.sas_base.mass_kg\": {\"uniform\": [0.9, 1.1], \"relative\": true, \"also\": [\"cabin.sas_base.inertia_kgm2\"],\n",
    "      \"reason\": \"as the platform's\"},\n",
    "    \"sas.end_effector.mass_kg\": {\"uniform\": [0.9, 1.1], \"relative\": true, \"also\": [\"sas.end_effector.inertia_kgm2\"],\n",
    "      \"reason\": \"the feed and receivers carried: +-10 %\"},\n",
    "    \"cable.damping_nspm\": {\"loguniform\": [0.5, 2], \"relative\": true,\n",
    "      \"reason\": \"cable damping x0.5..2: no measurement of the cables' damping is published; a factor of two either way\"},\n",
    "    \"cable.structural_damping_ratio\": {\"loguniform\": [0.5, 2], \"relative\": true,\n",
    "      \"reason\": \"the structure's damping ratio x0.5..2, as the cables'\"},\n",
    "    \"sensors.pose_latency_s\": {\"uniform\": [0.22, 0.26],\n",
    "      \"reason\": \"the total station's latency 0.24 s +-0.02 s (a fifth of its 0.1 s measuring cycle): processing and data link vary\"},\n",
    "    \"control.delay_s\": {\"uniform\": [0.005, 0.02],\n",
    "      \"reason\": \"the control computer's delay 5..20 ms against the designed 10 ms (the simulation applies whole steps of 10 ms)\"},\n",
    "    \"sas.servo_bandwidth_hz\": {\"uniform\": [4, 6],\n",
    "      \"reason\": \"the SAS servo's bandwidth 5 Hz +-20 %: load and temperature of the drives\"},\n",
    "    \"actuator.gain\": {\"uniform\": [0.9, 1.1],\n",
    "      \"reason\": \"the SAS drives' gain +-10 % (calibration): applied by fss robustness to the designed command\"},\n",
    "    \"sensors.pose_noise_m\": {\"loguniform\": [0.5, 2], \"relative\": true, \"also\": [\"sensors.pose_noise_rad\"],\n",
    "      \"reason\": \"the pose noise x0.5..2 (weather, range)\"},\n",
    "    \"sensors.accel_noise_mps2\": {\"loguniform\": [0.5, 2], \"relative\": true, \"also\": [\"sensors.accel_noise_radps2\"],\n",
    "      \"reason\": \"the accelerometers' noise x0.5..2 against the data sheet\"},\n",
    "    \"sensors.gyro_noise_radps\": {\"loguniform\": [0.5, 2], \"relative\": true,\n",
    "      \"reason\": \"the gyro's noise x0.5..2 against the data sheet\"},\n",
    "    \"sensors.accel_scale_factor\": {\"uniform\": [0.9999, 1.0001], \"relative\": true, \"independent\": true,\n",
    "      \"reason\": \"each accelerometer's scale factor +-100 ppm after calibration (a servo accelerometer; on the vertical axis gravity makes it a +-0.1 mg bias): truth only\"},\n",
    "    \"sensors.gyro_scale_factor\": {\"uniform\": [0.999, 1.001], \"relative\": true, \"independent\": true,\n",
    "      \"reason\": \"each gyro axis's scale factor +-0.1 % (a tactical fibre-optic gyro): truth only\"},\n",
    "    \"sensors.accel_misalignment_rad\": {\"uniform\": [-0.0001, 0.0001], \"independent\": true,\n",
    "      \"reason\": \"the accelerometer triad's misalignment +-0.1 mrad per axis after the installation's alignment (tilted by gravity it is a +-0.1 mg bias): truth only\"},\n",
    "    \"sensors.gyro_misalignment_rad\": {\"uniform\": [-0.001, 0.001], \"independent\": true,\n",
    "      \"reason\": \"the gyro triad's mounting misalignment +-1 mrad per axis: truth only\"},\n",
    "    \"sensors.accel_bias_unmodelled_mps2\": {\"uniform\": [-0.001, 0.001], \"independent\": true,\n",
    "      \"reason\": \"a turn-on accelerometer bias the design does not know, +-0.1 mg per axis (a 1 mg bias is an alignment failure, not an uncertainty): truth only\"},\n",
    "    \"sensors.pose_gm_sigma_m\": {\"uniform\": [0, 0.001], \"independent\": true,\n",
    "      \"reason\": \"a correlated (Gauss-Markov) error of the total stations' position up to 1 mm per axis (refraction over the 300 m sight lines): truth only\"},\n",
    "    \"sensors.pose_gm_tau_s\": {\"uniform\": [10, 60], \"independent\": true,\n",
    "      \"reason\": \"its correlation time 10..60 s (the air's thermal layering changes in minutes): truth only\"},\n",
    "    \"sensors.pose_dropout_probability\": {\"uniform\": [0, 0.002],\n",
    "      \"reason\": \"a beam interruption of the total stations starts with a probability up to 0.2 % per sample (about once a minute at 10 Hz): truth only\"},\n",
    "    \"sensors.pose_dropout_burst_samples\": {\"uniform\": [1, 50],\n",
    "      \"reason\": \"and lasts 1..50 samples on average (up to 5 s at 10 Hz: a beam blocked; at most 9 % of the poses lost): truth only\"},\n",
    "    \"sensors.pose_latency_jitter_s\": {\"uniform\": [0, 0.1],\n",
    "      \"reason\": \"each pose up to one 0.1 s measuring cycle later than the latency (the data link's queue): truth only\"},\n",
    "    \"sas.transport_delay_s\": {\"uniform\": [0, 0.005],\n",
    "      \"reason\": \"the drives' transport delay 0..5 ms beyond the computer's (a fieldbus cycle and the drive's own 1 kHz loop): truth only\"},\n",
    "    \"sas.actuator_gain\": {\"uniform\": [0.95, 1.05], \"relative\": true, \"independent\": true,\n",
    "      \"reason\": \"each of the six drives' gain +-5 % beyond the common calibration factor (actuator.gain): truth only\"}\n",
    "  }\n",
    "}\n",
};

static char default_set[8192];
static void default_set_join(void)
{
    size_t n = 0;
    for (size_t i = 0; i < sizeof default_set_lines / sizeof *default_set_lines; i++) {
        size_t k = strlen(default_set_lines[i]);
        if (n + k >= sizeof default_set) break; /* (cannot happen: tests/test_robustness_cli.sh compares the whole text) */
        memcpy(default_set + n, default_set_lines[i], k);
        n += k;
    }
    default_set[n] = 0;
}
const char *fss_uncertainty_default(void)
{
    static pthread_once_t once = PTHREAD_ONCE_INIT;
    pthread_once(&once, default_set_join);
    return default_set;
}

int fss_run_meets_requirements(const fss_sweep_run *r)
{
    const fss_sim_summary *s = &r->summary;
    return !r->status && !s->diverged && s->steps > 0 && s->terminal_error_rms_m <= 0.010 && s->pointing_error_rms_arcmin <= 8.0 &&
           s->workspace_violations == 0;
}

/* ---- the runner ---- */

/* The designed controller behind a gain on its command (actuator.gain: the loop cut at the SAS
 * command): the controller keeps its own held command, the plant gets it times the gain. */
typedef struct {
    fss_controller inner;
    double gain;
    fss_sas_command held;
} gain_ctx;

static void gain_init(void *ctx, const fss_model *m)
{
    gain_ctx *g = ctx;
    memset(&g->held, 0, sizeof g->held);
    if (g->inner.init) g->inner.init(g->inner.ctx, m);
}

static void gain_update(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd)
{
    gain_ctx *g = ctx;
    g->inner.update(g->inner.ctx, m, meas, &g->held);
    for (int k = 0; k < 3; k++) {
        cmd->a_mps2[k] = g->gain * g->held.a_mps2[k];
        cmd->e_radps2[k] = g->gain * g->held.e_radps2[k];
    }
}

typedef struct {
    const fss_model_def *nominal, *design;
    const fss_uncertainty *u;
    uint64_t seed;
    int seeds, n, nt, next, done, wrap;
    const int *todo;
    fss_sweep_run *runs;
    const fss_sweep_opts *opts;
    void (*progress)(int, int, void *);
    void *puser;
    pthread_mutex_t lock;
    int status;
    char err[400];
} rb_pool;

static void rb_one(rb_pool *p, fss_controller *ctrl, int i)
{
    fss_sweep_run *r = &p->runs[i];
    long sample = i / p->seeds;
    int k = i % p->seeds;
    fss_model_def d;
    double g = 1;
    r->gain = p->design->control.gain;
    r->gain_rot = p->design->control.gain_rot;
    r->seed = p->nominal->sim.seed + (uint64_t)k;
    const volatile int *stop = p->opts ? p->opts->stop : NULL;
    fss_model *m = NULL;
    fss_sim *s = NULL;
    if (stop && *stop) {
        r->status = FSS_ERR_STOPPED;
    } else if ((r->status = fss_uncertainty_sample(p->u, p->seed, sample, &d, NULL, &g, NULL, 0)) == FSS_OK) {
        d.sim.seed = r->seed;
        m = malloc(sizeof *m);
        r->status = !m ? FSS_ERR_NOMEM : fss_model_init(m, &d, NULL, 0);
        gain_ctx gc = {*ctrl, g, {{0}, {0}}};
        fss_controller wrapped = {.name = ctrl->name, .init = gain_init, .update = gain_update, .ctx = &gc};
        if (!r->status) r->status = fss_sim_create(m, p->wrap ? &wrapped : ctrl, &s, NULL, 0);
        if (!r->status) r->status = analysis_run_to_end(s, stop, &r->summary);
        const ctrl_ops *ops = ctrl_ops_of(ctrl);
        if (!r->status && p->wrap && ops && ops->pose_stats) { /* (behind the gain the simulation sees a user's controller:
                                                                  the leg monitor's counts from the designed one) */
            fss_lqg_pose_stats ps;
            ops->pose_stats(ctrl->ctx, &ps);
            r->summary.leg_fault_detected = ps.leg_fault_detected;
            r->summary.leg_fault_detected_at_s = ps.leg_fault_detected_at_s;
            r->summary.leg_fault_limit_mps = ps.leg_fault_limit_mps;
            r->summary.leg_shortfall_max_s = ps.leg_shortfall_max_s;
        }
        fss_sim_free(s);
    }
    free(m);
    if (p->opts && p->opts->on_run && r->status != FSS_ERR_STOPPED) {
        pthread_mutex_lock(&p->lock);
        p->opts->on_run(i, r, p->opts->user);
        pthread_mutex_unlock(&p->lock);
    }
}

static void *rb_worker(void *arg)
{
    rb_pool *p = arg;
    /* this thread's controller: designed once on the design model, reset by every run's init */
    fss_model *dm = malloc(sizeof *dm);
    fss_controller c = {0};
    char err[360] = ""; /* (room for the prefix in p->err) */
    int st = !dm ? FSS_ERR_NOMEM : fss_model_init(dm, p->design, err, sizeof err);
    if (!st) st = fss_model_controller(dm, &c, err, sizeof err);
    if (st) {
        pthread_mutex_lock(&p->lock);
        if (!p->status) {
            p->status = st;
            snprintf(p->err, sizeof p->err, "the design model: %s", err[0] ? err : fss_status_string(st));
        }
        pthread_mutex_unlock(&p->lock);
    }
    for (;;) {
        pthread_mutex_lock(&p->lock);
        int k = !p->status && p->next < p->nt ? p->next++ : -1;
        pthread_mutex_unlock(&p->lock);
        if (k < 0) break;
        rb_one(p, &c, p->todo[k]);
        pthread_mutex_lock(&p->lock);
        p->done++;
        if (p->progress) p->progress(p->done, p->nt, p->puser);
        pthread_mutex_unlock(&p->lock);
    }
    fss_controller_free(&c);
    free(dm);
    return NULL;
}

int fss_robustness_run(const fss_model_def *nominal, const fss_model_def *design, const fss_uncertainty *u, uint64_t seed,
                       int samples, int seeds, int jobs, const fss_sweep_opts *opts, fss_sweep_run *runs,
                       void (*progress)(int done, int total, void *user), void *user, char *err, size_t errlen)
{
    if (samples < 1 || seeds < 1 || (long)samples * seeds > FSS_SWEEP_MAX_RUNS) {
        if (err) snprintf(err, errlen, "%d samples x %d seeds: 1.. runs, at most %d", samples, seeds, FSS_SWEEP_MAX_RUNS);
        return FSS_ERR_INVALID;
    }
    int n = samples * seeds, rank = 0, nranks = 1;
    if (opts && opts->nranks > 1) rank = opts->rank, nranks = opts->nranks;
    int *todo = malloc((size_t)n * sizeof *todo);
    if (!todo) return FSS_ERR_NOMEM;
    int nt = 0;
    for (int i = 0; i < n; i++) {
        if (opts && opts->skip && opts->skip[i]) continue;
        memset(&runs[i], 0, sizeof runs[i]);
        if (i % nranks == rank) todo[nt++] = i;
    }
    rb_pool p = {nominal, design, u, seed, seeds, n, nt, 0, 0, 0, todo, runs, opts, progress, user, PTHREAD_MUTEX_INITIALIZER, 0, ""};
    for (int j = 0; j < u->n; j++) p.wrap |= u->fld[j].f == NULL;
    if (jobs < 1) jobs = 1;
    if (jobs > nt) jobs = nt > 0 ? nt : 1;
    pthread_t *th = calloc((size_t)jobs, sizeof *th);
    if (!th) {
        free(todo);
        return FSS_ERR_NOMEM;
    }
    int started = 0;
    for (int j = 1; j < jobs; j++)
        if (pthread_create(&th[started], NULL, rb_worker, &p) == 0) started++;
    rb_worker(&p);
    for (int j = 0; j < started; j++) pthread_join(th[j], NULL);
    free(th);
    free(todo);
    pthread_mutex_destroy(&p.lock);
    if (p.status && err) snprintf(err, errlen, "%s", p.err);
    return p.status;
}
