"""fss — Python interface to libfss, the Feed Support System simulator (Shao et al. 2011).

A thin layer over the C library (cffi, ABI mode): every number and every document comes from
libfss, so a run here gives the same bits as the same run of the `fss` command line.

    import fss
    m = fss.Model("paper", overrides={"wind.v10_mps": 6})
    r = fss.simulate(m, control="dynamic", gain=2.6, duration=60)
    r.summary["terminal_error_rms_m"], r.series["t_s"], r.series["xC_m"]

See docs/python.md.
"""
import json
import math
import numbers
import os
import threading
import warnings

import numpy as np

from . import _lib

_ffi, _c, library_path = _lib.load()

__all__ = ["Model", "SimResult", "LinearModel", "FssError", "simulate", "modes", "linearize", "stability", "margins",
           "robustness", "sweep", "columns", "version", "library_path"]

_ERRLEN = 2048


class FssError(RuntimeError):
    """A computation of the library failed (not a bad input: those raise ValueError)."""


def version():
    """(version, git revision) of the loaded libfss."""
    return _ffi.string(_c.fss_version()).decode(), _ffi.string(_c.fss_git_revision()).decode()


def _err():
    return _ffi.new("char[]", _ERRLEN)


def _text(err):
    return _ffi.string(err).decode(errors="replace")


def _take_string(p):
    """A malloc'd string from the library as str (freed here)."""
    if p == _ffi.NULL:
        return None
    try:
        return _ffi.string(p).decode()
    finally:
        _c.fss_free(p)


def _cstr(text, what):
    """text (str or os.PathLike) as the bytes of a C string: a NUL inside would cut it short there."""
    text = os.fspath(text) if isinstance(text, os.PathLike) else text
    if not isinstance(text, str):
        raise TypeError(f"{what}: expected a string, got {type(text).__name__}")
    if "\0" in text:
        raise ValueError(f"{what} {text!r}: contains a NUL character")
    return text.encode()


def _int_arg(name, value):
    """An integer argument as a C int (the library checks its range): a float such as 1.7, a bool or
    a number beyond a C int is refused here, where the conversion would change it."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise ValueError(f"{name}={value!r}: expected an integer")
    if not -2**31 < int(value) < 2**31:
        raise ValueError(f"{name}={value}: beyond the range of a C int")
    return int(value)


def _value_text(value):
    """A Python value as the text `--set PATH=VALUE` takes (numbers round-trip exactly)."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):  # the model's flags (JSON true/false); before numbers: bool is an int
        return "true" if value else "false"
    if isinstance(value, numbers.Integral):
        return str(int(value))
    if isinstance(value, numbers.Real):
        return repr(float(value))
    if isinstance(value, (list, tuple, np.ndarray)):
        return ",".join(_value_text(v) for v in np.asarray(value, dtype=float).ravel().tolist())
    raise TypeError(f"cannot use {type(value).__name__} as a model value")


def _set(d, path, value):
    text = _value_text(value)
    err = _err()
    if _c.fss_model_def_set(d, _cstr(path, "model field"), _cstr(text, path), err, _ERRLEN):
        msg = _text(err)
        raise ValueError(msg if path in msg else f"{path}={text}: {msg}")


def _build(d):
    err = _err()
    m = _c.fss_model_new(d, err, _ERRLEN)
    if m == _ffi.NULL:
        raise ValueError("invalid model: " + _text(err))
    return _ffi.gc(m, _c.fss_model_free)


class Model:
    """A validated, immutable model (fss_model), resolved as the command line does:
    preset, then the model file, then the overrides.

    preset     -- "paper" | "physical" | "fast"; None: the model file's "preset", else "paper"
    model_file -- a JSON model file overriding any subset of the preset (docs/model-file.md)
    overrides  -- {"path": value} as `--set path=value`, e.g. {"wind.v10_mps": 6,
                  "cable.nominal_position_m": [0, 0, 150.3]}

    Bad input raises ValueError with the library's message (field, value, accepted range).
    """

    def __init__(self, preset=None, model_file=None, overrides=None):
        err = _err()
        preset_id = 0
        if model_file is not None:
            model_file = os.fspath(model_file)
            fp = _c.fss_model_file_preset(_cstr(model_file, "model_file"), err, _ERRLEN)
            if fp == -2:
                raise ValueError(_text(err))
            if fp >= 0:
                preset_id = fp
        if preset is not None:
            file_preset = preset_id if model_file is not None and fp >= 0 else None
            preset_id = _c.fss_preset_from_name(_cstr(str(preset), "preset"))
            if preset_id < 0:
                raise ValueError(f"preset '{preset}': must be paper|physical|fast")
            if file_preset is not None and file_preset != preset_id:
                warnings.warn(f"preset {preset}, but {model_file} says \"preset\": "
                              f"\"{_ffi.string(_c.fss_preset_name(file_preset)).decode()}\"; the file's values "
                              f"override the {preset} preset wherever it sets them", stacklevel=2)
        d = _ffi.gc(_c.fss_model_def_new(preset_id), _c.fss_model_def_free)
        if model_file is not None:
            if _c.fss_model_def_load_file(d, _cstr(model_file, "model_file"), err, _ERRLEN):
                raise ValueError(_text(err))
            _set(d, "preset", _ffi.string(_c.fss_preset_name(preset_id)).decode())
        for path, value in (overrides or {}).items():
            _set(d, path, value)
        self._m = _build(d)

    @classmethod
    def _from_def(cls, d):
        self = cls.__new__(cls)
        self._m = _build(d)
        return self

    def _def_copy(self):
        return _ffi.gc(_c.fss_model_def_clone(_c.fss_model_get_def(self._m)), _c.fss_model_def_free)

    def derive(self, overrides):
        """A new Model: this one with more overrides {"path": value}."""
        d = self._def_copy()
        for path, value in overrides.items():
            _set(d, path, value)
        return Model._from_def(d)

    def get(self, path):
        """One field as the text `fss params` prints."""
        buf = _ffi.new("char[]", 4096)
        if _c.fss_model_def_get_text(_c.fss_model_get_def(self._m), _cstr(path, "model field"), buf, 4096):
            raise ValueError(f"unknown model field \"{path}\": see docs/model-file.md")
        return _ffi.string(buf).decode()

    def params(self):
        """The resolved model as a dict: the same as `fss params --json` ("derived" and
        "provenance" blocks included); itself a valid model file (json.dump it)."""
        s = _take_string(_c.fss_params_json(self._m))
        if s is None:
            raise MemoryError("fss_params_json")
        return json.loads(s)

    @property
    def dt_s(self):
        return float(self.get("sim.dt_s"))

    def __repr__(self):
        return f"<fss.Model preset={self.get('preset')} hash={self.params()['provenance']['model_hash']}>"


def columns():
    """The time-series columns of `fss simulate --csv`: a list of (name, printf format)."""
    return [(_ffi.string(_c.fss_sim_column_name(i)).decode(), _ffi.string(_c.fss_sim_column_format(i)).decode())
            for i in range(_c.fss_sim_column_count())]


class SimResult:
    """The result of fss.simulate: .summary (dict, the document of `fss simulate --json`),
    .series (dict of numpy arrays keyed by the CSV columns of `fss simulate --csv`, same rows;
    empty with series=False), .model (the Model the run used)."""

    def __init__(self, model, summary, series):
        self.model, self.summary, self.series = model, summary, series

    @property
    def diverged(self):
        return self.summary["diverged"]

    def __repr__(self):
        return (f"<fss.SimResult control={self.summary['control']} terminal_error_rms_m="
                f"{self.summary['terminal_error_rms_m']:.6g} diverged={self.summary['diverged']}>")


class _UserController:
    """A Python callable behind fss_controller: called at every control tick (every step) through
    a libffi closure — slow (tens of microseconds a step) but exact."""

    def __init__(self, controller, model):
        update = controller.update if hasattr(controller, "update") else controller
        init = getattr(controller, "init", None)
        if not callable(update):
            raise TypeError("controller must be callable (meas) -> (a_mps2, e_radps2), or have .update(meas)")
        self.error = None
        self.model = model
        ftype = "void(void *, const fss_model *, const fss_measurement *, fss_sas_command *)"

        def on_update(ctx, m, meas, cmd):
            if self.error is not None:
                return
            try:
                out = update(meas)
                if out is None:  # hold the last command, as the built-in controllers do
                    return
                a, e = out
                for i in range(3):
                    cmd.a_mps2[i] = float(a[i])
                    cmd.e_radps2[i] = float(e[i])
            except BaseException as exc:  # noqa: BLE001 -- re-raised after the step
                self.error = exc

        def on_init(ctx, m):
            if init is None or self.error is not None:
                return
            try:
                init(model)
            except BaseException as exc:  # noqa: BLE001
                self.error = exc

        self._update = _ffi.callback(ftype, on_update)
        self._init = _ffi.callback("void(void *, const fss_model *)", on_init)
        self._name = _ffi.new("char[]", b"python")
        self.c = _ffi.new("fss_controller *", {"name": self._name, "init": self._init, "update": self._update,
                                                "ctx": _ffi.NULL})

    def check(self):
        if self.error is not None:
            raise self.error


def _wind_series(wind, dt):
    """(t_s, values, is_speed) from an array of forces (N) sampled at dt, or a dict with
    "force_N" or "v_mps" (and optionally "t_s"), as the columns of `--wind FILE.csv`."""
    if isinstance(wind, dict):
        if ("force_N" in wind) == ("v_mps" in wind):
            raise ValueError("wind: give exactly one of the columns force_N, v_mps")
        is_speed = "v_mps" in wind
        v = np.ascontiguousarray(wind["v_mps" if is_speed else "force_N"], dtype=float)
        t = wind.get("t_s")
    else:
        is_speed, v, t = False, np.ascontiguousarray(wind, dtype=float), None
    if v.ndim != 1 or v.size < 1:
        raise ValueError("wind: expected a 1-D array of samples")
    t = np.arange(v.size) * dt if t is None else np.ascontiguousarray(t, dtype=float)
    if t.shape != v.shape:
        raise ValueError(f"wind: t_s has {t.size} samples but the values {v.size}")
    if not np.all(np.isfinite(v)) or not np.all(np.isfinite(t)):
        raise ValueError("wind: samples must be finite")
    if v.size > 1 and not np.all(np.diff(t) > 0):
        raise ValueError("wind: t_s must be strictly increasing")
    return t, v, is_speed


def _run_model(model, control, gain, gain_rot, overrides, duration=None, seed=None):
    """The model of one run: model with the run's options applied as the CLI applies them
    (options, then --set, then --gain / --gain-rot), each value checked by the library as the
    CLI's (a seed of 1.7 is an error there, not seed 1)."""
    d = model._def_copy()
    if control is not None:
        _set(d, "control.kind", control)
    if duration is not None:
        _set(d, "sim.duration_s", duration)
    if seed is not None:
        _set(d, "sim.seed", seed)
    for path, value in (overrides or {}).items():
        _set(d, path, value)
    if gain is not None:
        _set(d, "control.gain", gain)
        _set(d, "control.gain_rot", gain)
    if gain_rot is not None:
        _set(d, "control.gain_rot", gain_rot)
    return Model._from_def(d)


def _stability_of(model, design=None):
    """fss_closed_loop_stability of model (with design: fss_design_stability, the controller designed on
    design) in a buffer (freed with it), or None (warned) if it fails."""
    buf = _ffi.new("char[]", _c.fss_sizeof(b"fss_stability"))
    st = _ffi.cast("fss_stability *", buf)
    err = _err()
    bad = (_c.fss_design_stability(model._m, design._m, st, err, _ERRLEN) if design is not None
           else _c.fss_closed_loop_stability(model._m, st, err, _ERRLEN))
    if bad:
        warnings.warn("no closed-loop stability: " + _text(err), stacklevel=3)
        return None
    return buf, _ffi.gc(st, _c.fss_stability_free)


def _hash_of(model):
    return model.params()["provenance"]["model_hash"]


def _design_of(design_model, control, gain, gain_rot, overrides, duration=None, seed=None):
    """The design model of a run (a Model, or None: the run's own), with the run's options applied as the
    command line applies them to --design-model (its control, gains, overrides, duration and seed)."""
    if design_model is None:
        return None
    if not isinstance(design_model, Model):
        raise TypeError(f"design_model: expected an fss.Model, got {type(design_model).__name__}")
    return _run_model(design_model, control, gain, gain_rot, overrides, duration, seed)


def _with_design(summary, design):
    """The provenance's design_model_hash (and the controller's law and gains when a design model is given)."""
    prov = summary.get("provenance")
    if isinstance(prov, dict):
        prov["design_model_hash"] = prov["model_hash"] if design is None else _hash_of(design)
    if design is not None:
        for key, path in (("control", "control.kind"), ("gain", "control.gain"), ("gain_rot", "control.gain_rot")):
            if key in summary:
                v = design.get(path)
                summary[key] = v if key == "control" else float(v)
    return summary


def simulate(model, control=None, gain=None, duration=None, seed=None, wind=None, every=1, gain_rot=None,
             overrides=None, series=True, stability=True, design_model=None):
    """The coupled simulation of `fss simulate` (Sects. 7, 8).

    control  -- "none" | "kinematic" | "dynamic" (None: the model's control.kind, "none" in the presets),
                or a Python controller: a callable meas -> (a_mps2[3], e_radps2[3]) (the SAS end
                effector's commanded acceleration relative to its base, in {B}; None holds the last
                command), or an object with .update(meas) and optionally .init(model); meas has the
                fields of fss_measurement (include/fss/control.h). Slow but exact.
    gain     -- dynamic gain lambda; sets gain_rot too, as --gain does (None: the model's)
    gain_rot -- rotational gain overriding gain
    duration -- sim.duration_s (None: the model's, 600 s in the presets); seed -- sim.seed
    wind     -- measured wind replacing the generator: a numpy array of forces (N) sampled at
                sim.dt_s, or a dict {"force_N": ...} / {"v_mps": ...} (optionally with "t_s")
    every    -- keep every N-th step in .series (as --every); series=False keeps none (faster)
    overrides-- more {"path": value} for this run, as --set
    stability-- compute the closed loop's linear stability for the summary's closed_loop_* fields,
                as the CLI does (tens of ms); False leaves them None
    design_model -- a Model to design the controller on (as --design-model: the run's options applied to it
                too); the simulation runs model (the truth). None: model's own controller. The summary's
                provenance names both hashes (model_hash, design_model_hash)
    """
    if _int_arg("every", every) < 1:
        raise ValueError(f"every={every}: must be an integer >= 1")
    user = None
    kind = control
    if control is not None and not isinstance(control, str):
        user, kind = control, "user"
    run_model = _run_model(model, kind, gain, gain_rot, overrides, duration, seed)
    m = run_model._m
    if user is None and run_model.get("control.kind") == "user":
        raise ValueError("control.kind=user: pass the controller itself as control=")
    ctrl = _UserController(user, run_model) if user is not None else None
    design = None
    if design_model is not None:
        if user is not None:
            raise ValueError("design_model: a Python controller is its own design; give one of control=<callable>, design_model=")
        design = _design_of(design_model, kind, gain, gain_rot, overrides, duration, seed)
        if _hash_of(design) == _hash_of(run_model):
            design = None  # the same model: the run of the model's own controller, bit for bit
    err = _err()
    sp = _ffi.new("fss_sim **")
    dctrl = None
    if design is not None:  # the design model's own controller, run on the truth (released after the run)
        dctrl = _ffi.new("fss_controller *")
        if _c.fss_model_controller(design._m, dctrl, err, _ERRLEN):
            raise ValueError("design_model: " + _text(err))
        dctrl = _ffi.gc(dctrl, _c.fss_controller_free)
        stab = _stability_of(run_model, design) if stability else None  # (before the run: it runs the controller)
        st = _c.fss_sim_create(m, dctrl, sp, err, _ERRLEN)
    else:
        # a Python controller, or the model's own (designed here for lqg; the simulation releases it)
        st = _c.fss_sim_create(m, ctrl.c, sp, err, _ERRLEN) if ctrl else _c.fss_model_sim_create(m, sp, err, _ERRLEN)
    sim = _ffi.gc(sp[0], _c.fss_sim_free) if sp[0] != _ffi.NULL else None
    if st:
        raise ValueError(_text(err))
    if wind is not None:
        t, v, is_speed = _wind_series(wind, run_model.dt_s)
        if _c.fss_sim_set_wind_series(sim, int(v.size), _ffi.cast("const double *", _ffi.from_buffer(t)),
                                      _ffi.cast("const double *", _ffi.from_buffer(v)), int(is_speed), err, _ERRLEN):
            raise ValueError("wind: " + _text(err))
    ncol = _c.fss_sim_column_count()
    every = int(every)
    if series:
        rows = np.empty((_c.fss_sim_total_steps(sim) // every + 2, ncol))
        buf = _ffi.cast("double *", _ffi.from_buffer(rows))
    else:
        _c.fss_sim_set_detail(sim, 0)
        rows = np.empty((0, ncol))
    step, last, values = _c.fss_sim_step, _c.fss_sim_last, _c.fss_sim_record_values
    k = n = 0
    if series and ctrl is None:
        while step(sim):
            if k % every == 0:
                values(last(sim), buf + n * ncol)
                n += 1
            k += 1
    else:
        while step(sim):
            if ctrl is not None and ctrl.error is not None:
                break
            if series and k % every == 0:
                values(last(sim), buf + n * ncol)
                n += 1
            k += 1
        if ctrl is not None:
            ctrl.check()
    s = _ffi.new("fss_sim_summary *")
    _c.fss_sim_get_summary(sim, s)
    if s.diverged and series:  # the state that exceeded the bound, as the CSV has it
        values(last(sim), buf + n * ncol)
        n += 1
    if design is None:
        stab = _stability_of(run_model) if stability and user is None else None
    summary = json.loads(_take_string(_c.fss_sim_summary_json(m, s, stab[1] if stab else _ffi.NULL)))
    summary = _with_design(summary, design)
    del sim  # (the simulation before its controller)
    out = {}
    for i, (name, fmt) in enumerate(columns()):
        col = rows[:n, i].copy()
        out[name] = col.astype(np.int64) if fmt == "%d" else col
    return SimResult(run_model, summary, out)


def modes(model, coupled_modes=24):
    """Modes of the cable platform carrying the cabin: the dict of `fss modes --json`
    (coupled_modes: with cable.model=lumped, the number of coupled platform + cable modes, as
    --coupled-modes)."""
    n = _int_arg("coupled_modes", coupled_modes)
    err = _err()
    if _c.fss_modes_check_coupled(n, err, _ERRLEN):  # the check of `fss modes --coupled-modes`
        raise ValueError("modes: " + _text(err))
    s = _take_string(_c.fss_modes_json(model._m, n, err, _ERRLEN))
    if s is None:
        raise FssError("modes: " + _text(err))
    return json.loads(s)


def sweep(model, gains, seeds=1, jobs=None, gain_rot=None, design_model=None):
    """Gain sweep of the dynamic controller (Fig. 20): the dict of `fss sweep --json`.

    gains -- the gains lambda (a sequence); seeds -- wind seeds per gain: the model's sim.seed,
    +1, ...; jobs -- threads (results are identical for any number; None: all CPUs);
    gain_rot -- fix the rotational gain (None: equal to each gain); design_model -- a Model every run's
    controller is designed on (with the run's gain and seed), as --design-model.
    The inputs are checked by the library's fss_sweep_check, as `fss sweep` checks them (a gain
    outside control.gain's range, an infinite gain_rot are errors); Ctrl-C (KeyboardInterrupt)
    stops the sweep within a simulation step.
    """
    g = np.ascontiguousarray(gains, dtype=float)
    if g.ndim != 1:
        raise ValueError("gains: expected a 1-D sequence of numbers")
    seeds = _int_arg("seeds", seeds)
    jobs = (os.cpu_count() or 1) if jobs is None else _int_arg("jobs", jobs)
    fixed = math.nan if gain_rot is None else float(gain_rot)
    err = _err()
    if _c.fss_sweep_check(_ffi.NULL, _ffi.cast("const double *", _ffi.from_buffer(g)), int(g.size), seeds, fixed, jobs,
                          err, _ERRLEN):
        raise ValueError("sweep: " + _text(err))
    if design_model is not None and not isinstance(design_model, Model):
        raise TypeError(f"design_model: expected an fss.Model, got {type(design_model).__name__}")
    ddef = _c.fss_model_get_def(design_model._m) if design_model is not None else _ffi.NULL
    s = _stoppable("fss.sweep", lambda stop: _c.fss_sweep_gains_json_design(
        _c.fss_model_get_def(model._m), ddef, _ffi.cast("const double *", _ffi.from_buffer(g)), int(g.size), seeds, fixed,
        jobs, stop, err, _ERRLEN))
    if s is None:
        raise ValueError("sweep: " + _text(err))
    return json.loads(s)


def _stoppable(name, call):
    """call(stop) (a C call returning a malloc'd string, with a stop flag) on a thread of its own, so that this
    one can take a KeyboardInterrupt at once (a C call only sees Python's signal handlers when it returns): the
    interrupt sets the stop flag, the call ends within a simulation step and the interrupt is raised. The
    string as str (None: NULL)."""
    stop = _ffi.new("int *")
    out = []
    worker = threading.Thread(target=lambda: out.append(call(stop)), name=name, daemon=True)
    worker.start()
    try:
        while worker.is_alive():
            worker.join(0.05)
    except BaseException:
        stop[0] = 1
        worker.join()
        if out:
            _take_string(out[0])
        raise
    return _take_string(out[0])


class LinearModel:
    """The coupled plant linearised about its unloaded equilibrium (fss_linearize, `fss linearize`):
    x' = A x + B u, y = C x + D u (deviations, SI), numpy arrays at full precision; state_names,
    input_names, output_names as in `fss linearize --json`; x0 the equilibrium. The controller is
    not part of it: the SAS command is an input (docs/stability.md)."""

    def __init__(self, A, B, C, D, x0, state_names, input_names, output_names):
        self.A, self.B, self.C, self.D, self.x0 = A, B, C, D, x0
        self.state_names, self.input_names, self.output_names = state_names, input_names, output_names

    def index(self, kind, name):
        """Position of a named state ("x"), input ("u") or output ("y")."""
        names = {"x": self.state_names, "u": self.input_names, "y": self.output_names}[kind]
        return names.index(name)

    def __iter__(self):  # A, B, C, D = fss.linearize(m)
        return iter((self.A, self.B, self.C, self.D))


def linearize(model):
    """The plant linearised (fss_linearize): a LinearModel with numpy A, B, C, D and the names."""
    lm = _ffi.new("fss_linear_model *")
    err = _err()
    if _c.fss_linearize(model._m, lm, err, _ERRLEN):
        raise FssError("linearize: " + _text(err))

    def arr(field, rows, cols):
        return np.frombuffer(_ffi.buffer(field), dtype=np.float64).reshape(rows, cols).copy()

    def names(table, n):
        return [_ffi.string(table[i]).decode() for i in range(n)]

    nx, nu, ny = 24, 12, 18
    return LinearModel(arr(lm.A, nx, nx), arr(lm.B, nx, nu), arr(lm.C, ny, nx), arr(lm.D, ny, nu),
                       arr(lm.x0, 1, nx)[0], names(_c.fss_lin_state_names, nx), names(_c.fss_lin_input_names, nu),
                       names(_c.fss_lin_output_names, ny))


def stability(model, control=None, gain=None, gain_rot=None, overrides=None, design_model=None):
    """Linear stability of the sampled closed loop exactly as fss.simulate runs it: the dict of
    `fss stability --json` (every eigenvalue of the one-period map as growth rate and frequency).
    control, gain (sets gain_rot too), gain_rot, overrides and design_model as in fss.simulate."""
    if control is not None and not isinstance(control, str):
        raise ValueError("stability: control must be none|kinematic|dynamic|lqg|robust (a Python controller has no state callbacks)")
    return _loop_document("stability", _c.fss_stability_design_json, model, control, gain, gain_rot, overrides, design_model)


def _loop_document(what, fn, model, control, gain, gain_rot, overrides, design_model):
    """The JSON document fn(truth, design, err, n) of the run's truth model and its design model."""
    run_model = _run_model(model, control, gain, gain_rot, overrides)
    design = _design_of(design_model, control, gain, gain_rot, overrides)
    err = _err()
    s = _take_string(fn(run_model._m, design._m if design is not None else _ffi.NULL, err, _ERRLEN))
    if s is None:
        raise ValueError(what + ": " + _text(err))
    return json.loads(s)


def margins(model, control=None, gain=None, gain_rot=None, overrides=None, design_model=None):
    """Stability margins of the sampled loop (`fss margins --json`, docs/margins.md): the loop cut at the SAS
    command and at the measurements; per channel the gain factors down and up, the phase and the extra delay
    that make it unstable, and each cut's disk margin (input_disk_margin, output_disk_margin: gain_low,
    gain_high, phase_deg, alpha with mu's bounds). null / None: no loss of stability in that direction.
    control, gain, gain_rot, overrides and design_model as in fss.simulate."""
    if control is not None and not isinstance(control, str):
        raise ValueError("margins: control must be none|kinematic|dynamic|lqg|robust")
    return _loop_document("margins", _c.fss_margins_json, model, control, gain, gain_rot, overrides, design_model)


def robustness(model, uncertainty, samples=100, seeds=1, sample_seed=1, jobs=None, control=None, gain=None,
               gain_rot=None, overrides=None, duration=None, design_model=None):
    """Monte Carlo over an uncertain truth model (`fss robustness --json`, docs/margins.md): samples truth
    models drawn from the uncertainty set (a path of a JSON file, "default" for the built-in set of
    examples/uncertainty/default.json, or the set as a dict), the controller designed once on the nominal model (or design_model) and run on each
    for the model's duration (or duration) with seeds wind seeds; the fraction meeting FAST's requirements,
    the errors' distribution, the diverged runs and the fields that drive the failures (Spearman's rank
    correlation, the worst runs' draws). Draw i depends only on (sample_seed, i); results are the same for
    any jobs (threads; None: all CPUs). Ctrl-C stops it within a step."""
    if isinstance(uncertainty, dict):
        text, name = json.dumps(uncertainty), "uncertainty"
    elif uncertainty == "default":  # the built-in set (examples/uncertainty/default.json)
        text, name = _ffi.string(_c.fss_uncertainty_default()).decode(), "default"
    else:
        name = os.fspath(uncertainty)
        with open(name, encoding="utf-8") as f:
            text = f.read()
    samples, seeds, sample_seed = _int_arg("samples", samples), _int_arg("seeds", seeds), _int_arg("sample_seed", sample_seed)
    if sample_seed < 0:
        raise ValueError(f"sample_seed={sample_seed}: must be >= 0")
    jobs = (os.cpu_count() or 1) if jobs is None else _int_arg("jobs", jobs)
    run_model = _run_model(model, control, gain, gain_rot, overrides, duration)
    design = _design_of(design_model, control, gain, gain_rot, overrides, duration)
    err = _err()
    s = _stoppable("fss.robustness", lambda stop: _c.fss_robustness_json(
        run_model._m, design._m if design is not None else _ffi.NULL, _cstr(text, "uncertainty"), _cstr(name, "uncertainty"),
        sample_seed, samples, seeds, jobs, stop, err, _ERRLEN))
    if s is None:
        raise ValueError("robustness: " + _text(err))
    return json.loads(s)
