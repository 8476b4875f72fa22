"""Loading libfss with cffi in ABI mode (dlopen): no compiler, no second build system.

The declarations below restate the parts of include/fss/*.h the package uses. Opaque types
(fss_model_def, fss_model, fss_sim, fss_sim_record) are handled through pointers only; the
structs whose layout Python touches are checked against the library's fss_sizeof() at import, and
field for field (names, types, array sizes, order) against include/fss/*.h by
python/tests/test_fss.py (class Declarations), so a change to one of those structs fails the tests
until this copy follows it.
"""
import ctypes.util
import os
import subprocess

import cffi

CDEF = r"""
typedef struct fss_model_def fss_model_def;
typedef struct fss_model fss_model;
typedef struct fss_sim fss_sim;
typedef struct fss_sim_record fss_sim_record;
typedef struct fss_sweep_run fss_sweep_run;

typedef struct {
    long steps;
    double t_end_s;
    double terminal_error_rms_m;
    double terminal_error_max_m;
    double terminal_error_rms_xyz_m[3];
    double pointing_error_rms_arcmin;
    double pointing_error_max_arcmin;
    double platform_offset_max_m;
    double platform_offset_max_xyz_m[3];
    double sas_displacement_max_m;
    double leg_force_max_N;
    double leg_force_deviation_max_N;
    long cable_slack_steps;
    long workspace_violations;
    long limit_steps[3];
    double first_limit_at_s[3];
    double winch_speed_max_mps;
    double winch_accel_max_mps2;
    double cable_tension_min_N, cable_tension_max_N;
    int tracking;
    int diverged;
    int diverged_reason;
    double diverged_at_s;
    long command_saturated_steps;
    long poses_sampled;
    long poses_lost;
    long poses_delivered;
    int pose_estimator;
    long poses_fused;
    long poses_late;
    long poses_dropped;
    long poses_before_start;
    double pose_fusion_lost_s;
    double pose_fusion_gap_max_s;
    double alignment_s;
    double alignment_accel_bias_mps2[3], alignment_gyro_bias_radps[3];
    long pose_outage_events;
    long poses_lost_outage;
    long leg_saturated_steps;
    long leg_saturation_events;
    int leg_fault_detected;
    double leg_fault_detected_at_s;
    double leg_fault_limit_mps;
    double leg_shortfall_max_s;
} fss_sim_summary;

typedef struct fss_stability fss_stability;

typedef struct {
    double A[24][24], B[24][12];
    double C[18][24], D[18][12];
    double x0[24];
} fss_linear_model;
extern const char *const fss_lin_state_names[24];
extern const char *const fss_lin_input_names[12];
extern const char *const fss_lin_output_names[18];
int fss_linearize(const fss_model *m, fss_linear_model *out, char *err, size_t errlen);
int fss_closed_loop_stability(const fss_model *m, fss_stability *out, char *err, size_t errlen);
void fss_stability_free(fss_stability *st);

typedef struct {
    double t_s;
    int pose_new;
    double pose_t_m[3];
    double pose_phi_rad[3];
    double pose_time_s;
    int accel_new;
    double accel_mps2[3];
    double accel_radps2[3];
    double R_GB[3][3];
    double thA_rad, thB_rad;
    double sas_t_m[3], sas_v_mps[3];
    double sas_rho_rad[3], sas_w_radps[3];
    double gyro_radps[3];
    int ref_active;
    double ref_offset_m[3];
    double ref_phi_rad[3];
    double ref_v_mps[3], ref_w_radps[3];
    double ref_a_mps2[3], ref_e_radps2[3];
    double ref_R[3][3];
} fss_measurement;

typedef struct {
    double a_mps2[3];
    double e_radps2[3];
} fss_sas_command;

typedef struct {
    const char *name;
    void (*init)(void *ctx, const fss_model *m);
    void (*update)(void *ctx, const fss_model *m, const fss_measurement *meas, fss_sas_command *cmd);
    void *ctx;
    int (*state_size)(const void *ctx);
    void (*get_state)(const void *ctx, double *x);
    void (*set_state)(void *ctx, const double *x);
} fss_controller;
int fss_model_controller(const fss_model *design, fss_controller *out, char *err, size_t errlen);
int fss_design_stability(const fss_model *truth, const fss_model *design, fss_stability *out, char *err, size_t errlen);
void fss_controller_free(fss_controller *c);
char *fss_stability_design_json(const fss_model *truth, const fss_model *design, char *err, size_t errlen);
const char *fss_uncertainty_default(void);
char *fss_margins_json(const fss_model *truth, const fss_model *design, char *err, size_t errlen);
char *fss_robustness_json(const fss_model *nominal, const fss_model *design, const char *uncertainty_text, const char *set_name,
                          uint64_t sample_seed, int samples, int seeds, int jobs, const volatile int *stop, char *err, size_t errlen);
char *fss_sweep_gains_json_design(const fss_model_def *base, const fss_model_def *design, const double *gains, int ngains,
                                  int nseeds, double fixed_gain_rot, int jobs, const volatile int *stop, char *err,
                                  size_t errlen);

const char *fss_version(void);
const char *fss_git_revision(void);
const char *fss_preset_name(int preset);
int fss_preset_from_name(const char *name);
const char *fss_status_string(int status);

fss_model_def *fss_model_def_new(int preset);
fss_model_def *fss_model_def_clone(const fss_model_def *def);
void fss_model_def_free(fss_model_def *def);
fss_model *fss_model_new(const fss_model_def *def, char *err, size_t errlen);
void fss_model_free(fss_model *m);
const fss_model_def *fss_model_get_def(const fss_model *m);
size_t fss_sizeof(const char *type_name);

int fss_model_file_preset(const char *path, char *err, size_t errlen);
int fss_model_def_load_file(fss_model_def *def, const char *path, char *err, size_t errlen);
int fss_model_def_set(fss_model_def *def, const char *path, const char *value, char *err, size_t errlen);
int fss_model_def_get_text(const fss_model_def *def, const char *path, char *buf, size_t n);

int fss_sim_create(const fss_model *m, const fss_controller *controller, fss_sim **out, char *err, size_t errlen);
int fss_model_sim_create(const fss_model *m, fss_sim **out, char *err, size_t errlen);
void fss_sim_free(fss_sim *s);
int fss_sim_set_wind_series(fss_sim *s, int n, const double *t_s, const double *value, int is_speed, char *err,
                            size_t errlen);
int fss_sim_step(fss_sim *s);
const fss_sim_record *fss_sim_last(const fss_sim *s);
void fss_sim_get_summary(const fss_sim *s, fss_sim_summary *out);
long fss_sim_total_steps(const fss_sim *s);
void fss_sim_set_detail(fss_sim *s, int detail);

char *fss_params_json(const fss_model *m);
char *fss_sim_summary_json(const fss_model *m, const fss_sim_summary *s, const fss_stability *stab);
char *fss_stability_json(const fss_model *m, char *err, size_t errlen);
char *fss_modes_json(const fss_model *m, int ncoupled, char *err, size_t errlen);
char *fss_sweep_gains_json(const fss_model_def *base, const double *gains, int ngains, int nseeds,
                           double fixed_gain_rot, int jobs, char *err, size_t errlen);
char *fss_sweep_gains_json_ex(const fss_model_def *base, const double *gains, int ngains, int nseeds,
                              double fixed_gain_rot, int jobs, const volatile int *stop, char *err, size_t errlen);
int fss_sweep_check(const char *field, const double *values, int nvalues, int nseeds, double fixed_gain_rot, int jobs,
                    char *err, size_t errlen);
int fss_modes_check_coupled(int ncoupled, char *err, size_t errlen);
int fss_sim_column_count(void);
const char *fss_sim_column_name(int i);
const char *fss_sim_column_format(int i);
void fss_sim_record_values(const fss_sim_record *r, double *values);
void fss_free(void *p);
"""

# structs whose layout the declarations above must match
CHECKED_STRUCTS = ("fss_sim_summary", "fss_measurement", "fss_sas_command", "fss_controller", "fss_linear_model")


def _repo_build_lib():
    """build/libfss.so of the source tree this package sits in (python/fss/ -> repo root)."""
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    path = os.path.join(root, "build", "libfss.so")
    return path if os.path.exists(path) else None


def _pkgconfig_lib():
    try:
        out = subprocess.run(["pkg-config", "--variable=libdir", "fss"], capture_output=True, text=True, timeout=10)
    except (OSError, subprocess.SubprocessError):
        return None
    path = os.path.join(out.stdout.strip(), "libfss.so")
    return path if out.returncode == 0 and os.path.exists(path) else None


def library_candidates():
    """Where libfss is looked for, in order: $FSS_LIB, build/libfss.so of the source tree,
    pkg-config's libdir of an installed fss, the dynamic loader's search path."""
    env = os.environ.get("FSS_LIB")
    if env:
        return [env]
    found = [_repo_build_lib(), _pkgconfig_lib(), ctypes.util.find_library("fss"), "libfss.so.0"]
    return [p for p in found if p]


def load():
    ffi = cffi.FFI()
    ffi.cdef(CDEF)
    errors = []
    for path in library_candidates():
        try:
            # RTLD_NODELETE: stays mapped to the end (leak reports under ASan can name its functions)
            lib = ffi.dlopen(path, ffi.RTLD_NOW | getattr(ffi, "RTLD_NODELETE", 0))
            break
        except OSError as e:
            errors.append(f"{path}: {e}")
    else:
        raise ImportError("fss: cannot load libfss (" + "; ".join(errors) + "); build it (README: cmake -S . -B build "
                          "&& cmake --build build) or set FSS_LIB to the path of libfss.so")
    for name in CHECKED_STRUCTS:
        want = lib.fss_sizeof(name.encode())
        if want != ffi.sizeof(name):
            raise ImportError(f"fss: {name} is {want} bytes in {path} but {ffi.sizeof(name)} in the Python declarations "
                              "(python/fss/_lib.py): the binding and the library disagree")
    return ffi, lib, path
