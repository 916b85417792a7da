"""Remora from Python: the built-in vehicles' generated models and the closed-loop runner.

    import remora
    auv = remora.models["micro_auv"]
    p = auv.params()                      # dict-like: names, values, units (p.units["m"] == "kg")
    M, H, S = auv.dynamics(q, qdot, vc)   # q, qdot (6,) or (N, 6); vc (3,), (N, 3) or None
    qddot = auv.forward_dynamics(q, qdot, vc, tau)
    series, summary = remora.run("S1a", controller="smc", seed=3)

Arrays are NumPy float64; a leading batch axis is evaluated in C++ (no Python loop). Bad input
raises ValueError naming the argument (or the scenario file, line and field).
"""

import collections.abc
import json
import os
import tempfile

import numpy as np

from . import _remora

__all__ = ["models", "Model", "Params", "run", "scenario_path", "InputFileError", "__version__"]

__version__ = _remora.version
InputFileError = _remora.InputFileError  # a ValueError: a bad scenario or vehicle file


class Params(collections.abc.MutableMapping):
    """A vehicle's model parameters: name -> value (float), in the generated declaration order,
    with the vehicle file's units in ``units`` (name -> unit string, "" when dimensionless).
    Only the model's names can be set; values must be finite real numbers within the vehicle
    file's bounds (a mass, inertia, density, g or volume > 0; added mass and damping >= 0)."""

    def __init__(self, names, values, units):
        self._names = tuple(names)
        self._index = {n: i for i, n in enumerate(self._names)}
        self._values = np.array(values, dtype=np.float64)
        self.units = dict(zip(self._names, units))

    def __getitem__(self, name):
        return float(self._values[self._key(name)])

    def __setitem__(self, name, value):
        key = self._key(name)
        value = _number(f"params[{name!r}]", value)
        problem = _remora.parameter_problem(name, value)  # the vehicle file's bounds
        if problem:
            raise ValueError(f"params[{name!r}]: {problem}")
        self._values[key] = value

    def __delitem__(self, name):
        raise TypeError("a model parameter cannot be removed")

    def __iter__(self):
        return iter(self._names)

    def __len__(self):
        return len(self._names)

    def _key(self, name):
        if name not in self._index:
            raise KeyError(f"{name!r} is not a parameter of this model")
        return self._index[name]

    def copy(self):
        return Params(self._names, self._values.copy(), [self.units[n] for n in self._names])

    def to_array(self):
        """The values in declaration order (a copy)."""
        return self._values.copy()

    def __repr__(self):
        items = ", ".join(f"{n}={self[n]:g} [{self.units[n] or '-'}]" for n in self._names[:4])
        return f"Params({items}, ... {len(self)} in all)"


def _number(name, value):
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, float, np.integer,
                                                                     np.floating)):
        raise ValueError(f"{name}: expected a real number, got {type(value).__name__}")
    value = float(value)
    if not np.isfinite(value):
        raise ValueError(f"{name}: {value} is not finite")
    return value


def _array(name, value, width):
    """`value` as a float64 array of shape (N, width), and whether it was one row (width,)."""
    if value is None:
        raise ValueError(f"{name}: missing (expected {width} numbers or an (N, {width}) array)")
    try:
        a = np.asarray(value)
    except Exception as e:  # ragged lists and the like
        raise ValueError(f"{name}: not an array of numbers ({e})") from None
    if a.dtype == object:
        raise ValueError(f"{name}: not an array of numbers (ragged or mixed types)")
    if a.dtype.kind not in "iuf":
        raise ValueError(f"{name}: expected real numbers, got dtype {a.dtype}")
    if a.ndim == 1 and a.shape[0] == width:
        single = True
        a = a.reshape(1, width)
    elif a.ndim == 2 and a.shape[1] == width:
        single = False
    else:
        raise ValueError(f"{name}: expected shape ({width},) or (N, {width}), got {a.shape}")
    a = np.ascontiguousarray(a, dtype=np.float64)
    bad = np.argwhere(~np.isfinite(a))
    if bad.size:
        where = tuple(int(i) for i in bad[0][1:]) if single else tuple(int(i) for i in bad[0])
        raise ValueError(f"{name}{list(where)}: {a[tuple(bad[0])]} is not finite")
    return a, single


def _batch(**arrays):
    """Broadcasts single rows against the batch; returns the (N, w) arrays and whether all were
    single rows."""
    n = {name: a.shape[0] for name, (a, single) in arrays.items() if not single}
    sizes = set(n.values())
    if len(sizes) > 1:
        raise ValueError("batch sizes differ: " + ", ".join(f"{k} has {v}" for k, v in n.items()))
    rows = sizes.pop() if sizes else 1
    out = {name: (np.repeat(a, rows, axis=0) if single and rows != 1 else a)
           for name, (a, single) in arrays.items()}
    return out, not n


class Model:
    """One built-in vehicle's generated model (``remora.models[name]``)."""

    def __init__(self, core):
        self._core = core
        self.name = core["name"]
        self.thruster_names = tuple(core["thruster_names"])
        self.num_thrusters = len(self.thruster_names)
        self.function_costs = [dict(c) for c in core["function_costs"]]

    def params(self):
        """The generated default parameters (the vehicle file's values), a fresh Params."""
        c = self._core
        return Params(c["param_names"], c["param_defaults"], c["param_units"])

    def _params_array(self, params):
        if params is None:
            return np.asarray(self._core["param_defaults"], dtype=np.float64)
        if isinstance(params, Params) and tuple(params) == tuple(self._core["param_names"]):
            return params.to_array()
        if not isinstance(params, collections.abc.Mapping):
            raise ValueError(f"params: expected a Params or a dict of name -> value, got "
                             f"{type(params).__name__}")
        p = self.params()  # defaults, with the given values replacing them
        for name, value in params.items():
            if name not in p:
                raise ValueError(f"params: {name!r} is not a parameter of {self.name}")
            p[name] = value
        return p.to_array()

    def _states(self, q, qdot, vc, **more):
        arrays = {"q": _array("q", q, 6), "qdot": _array("qdot", qdot, 6),
                  "vc": _array("vc", np.zeros(3) if vc is None else vc, 3)}
        for name, (value, width) in more.items():
            arrays[name] = _array(name, value, width)
        return _batch(**arrays)

    def dynamics(self, q, qdot, vc=None, params=None):
        """M (6x6), H (6) and S (6 x thrusters) at the state(s): M(q) qddot + H(q, qdot_r) =
        S(q) tau (docs/model.md). q, qdot: (6,) or (N, 6) [m, rad; m/s, rad/s]; vc: the
        world-frame current (3,) or (N, 3) [m/s], zero if None. With a batch axis the results
        have it too: (N, 6, 6), (N, 6), (N, 6, m)."""
        p = self._params_array(params)
        a, single = self._states(q, qdot, vc)
        M, H, S = self._core["dynamics"](p, a["q"], a["qdot"], a["vc"])
        return (M[0], H[0], S[0]) if single else (M, H, S)

    def forward_dynamics(self, q, qdot, vc=None, tau=None, params=None):
        """qddot = M^-1 (S tau - H) [m/s^2, rad/s^2]; tau: (m,) or (N, m) [N], in
        thruster_names order. theta = q[4] at ±pi/2 (singular) raises ValueError."""
        p = self._params_array(params)
        a, single = self._states(q, qdot, vc, tau=(tau, self.num_thrusters))
        qddot = self._core["forward_dynamics"](p, a["q"], a["qdot"], a["vc"], a["tau"])
        return qddot[0] if single else qddot

    def __repr__(self):
        return f"<remora model {self.name}: {self.num_thrusters} thrusters " \
               f"{', '.join(self.thruster_names)}>"


class _Models(dict):
    def __missing__(self, name):
        raise KeyError(f"no built-in model {name!r} (built in: {', '.join(self)})")


models = _Models((name, Model(core)) for name, core in _remora.models.items())


def _scenarios_dir():
    here = os.path.dirname(os.path.abspath(__file__))
    # Installed: PREFIX/lib/python3/dist-packages/remora -> PREFIX/share/remora/scenarios.
    installed = os.path.normpath(os.path.join(here, "..", "..", "..", "..", "share", "remora",
                                              "scenarios"))
    return installed if os.path.isdir(installed) else _remora.source_scenarios_dir


def scenario_path(name):
    """The path of a built-in scenario file by name ("S1a", "S3", ...)."""
    path = os.path.join(_scenarios_dir(), name + ".yaml")
    if not os.path.isfile(path):
        known = sorted(f[:-5] for f in os.listdir(_scenarios_dir()) if f.endswith(".yaml"))
        raise ValueError(f"scenario: no built-in scenario {name!r} (built in: "
                         f"{', '.join(known)})")
    return path


def _scenario_file(scenario):
    """A run's or campaign's scenario argument as a file path, by `remora run`'s rule: an
    existing file, else a built-in scenario's name; the file itself is checked when read."""
    path = _remora.find_scenario_file(scenario, _scenarios_dir())
    if not os.path.lexists(path):
        raise ValueError(f"scenario: no such file {path!r}")
    return path


def run(scenario, *, out_dir=None, mat=False, **overrides):
    """Runs a scenario (docs/closed-loop.md) and returns (series, summary).

    scenario: a scenario file's path, a built-in scenario's name ("S1a"), or a dict with the
    file's structure. overrides: top-level scenario fields replacing the scenario's (mappings are
    merged key by key), e.g. duration=2, current={"enabled": False}; ``controller`` ("asmc",
    "smc", "pd") and ``seed`` (an integer >= 0) act as `remora run --controller/--seed`.
    series: a dict of column name -> 1-D float64 array (the CSV's columns, the same numbers);
    summary: the run's JSON summary as a dict (summary["completed"] is False when the plant
    diverged). out_dir: also keep the CSV and JSON there (and a .mat file when mat=True)."""
    controller = overrides.pop("controller", None)
    seed = overrides.pop("seed", None)
    if isinstance(controller, collections.abc.Mapping):
        overrides["controller"], controller = controller, None
    if controller is not None and not isinstance(controller, str):
        raise ValueError(f"controller: expected 'asmc', 'smc' or 'pd', got {controller!r}")
    if seed is not None and (isinstance(seed, (bool, np.bool_))
                             or not isinstance(seed, (int, np.integer))):
        raise ValueError(f"seed: expected an integer, got {seed!r}")  # bounds: the CLI's
    if isinstance(scenario, os.PathLike):
        scenario = os.fspath(scenario)
    if isinstance(scenario, str):
        is_file = True
        source = _scenario_file(scenario)
    elif isinstance(scenario, collections.abc.Mapping):
        is_file = False
        source = _json("scenario", scenario)
    else:
        raise ValueError(f"scenario: expected a file path, a name or a dict, got "
                         f"{type(scenario).__name__}")
    overrides_json = _json("overrides", overrides)
    with tempfile.TemporaryDirectory(prefix="remora-run-") as tmp:
        where = tmp if out_dir is None else os.fspath(out_dir)
        os.makedirs(where, exist_ok=True)
        files = _remora.run(source, is_file, overrides_json, controller or "",
                            "" if seed is None else str(int(seed)), where, bool(mat))
        columns, values = _remora.read_csv(files["csv"])
        with open(files["json"], encoding="utf-8") as f:
            summary = json.load(f)
    series = {name: values[:, i].copy() for i, name in enumerate(columns)}
    return series, summary


def campaign(scenario, *, runs=100, controllers=("asmc", "smc", "pd"), uncertainty=None,
             seed=None, jobs=0, shard=(1, 1), resume=False, out_dir=None, simd=True):
    """Runs `remora campaign` (docs/campaign.md) and returns (rows, summary).

    scenario: a scenario file's path or a built-in scenario's name ("S1b"). rows: runs.csv as a
    dict of column name -> 1-D array (float64 for numbers, str for run outcome, controller, mode,
    cause and axis names); summary: summary.json as a dict. out_dir: keep the campaign's files
    there (needed for resume); by default a temporary folder. simd: `--simd on` (True, several
    draws at once in SIMD lanes where the processor has them) or `off`; the rows are the same."""
    if isinstance(scenario, os.PathLike):
        scenario = os.fspath(scenario)
    if not isinstance(scenario, str):
        raise ValueError(f"scenario: expected a file path or a name, got {type(scenario).__name__}")
    scenario = _scenario_file(scenario)
    # Integers only here; their bounds are `remora campaign`'s, checked by its parser in C++.
    for name, value in (("runs", runs), ("jobs", jobs), ("seed", 0 if seed is None else seed)):
        if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
            raise ValueError(f"{name}: expected an integer, got {value!r}")
    if isinstance(controllers, str):
        controllers = controllers.split(",")
    if not isinstance(shard, (tuple, list)) or len(shard) != 2 or any(
            isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)) for v in shard):
        raise ValueError(f"shard: expected (K, N), two integers, got {shard!r}")
    if not isinstance(simd, (bool, np.bool_)):
        raise ValueError(f"simd: expected True or False, got {simd!r}")
    import csv
    with tempfile.TemporaryDirectory(prefix="remora-campaign-") as tmp:
        where = tmp if out_dir is None else os.fspath(out_dir)
        files = _remora.campaign(scenario, str(int(runs)), list(controllers), uncertainty or "",
                                 "" if seed is None else str(int(seed)), str(int(jobs)),
                                 f"{int(shard[0])}/{int(shard[1])}", bool(resume), where,
                                 bool(simd))
        with open(files["runs_csv"], newline="", encoding="utf-8") as f:
            table = list(csv.reader(f))
        with open(files["summary_json"], encoding="utf-8") as f:
            summary = json.load(f)
    header, body = table[0], table[1:]
    text = {"controller", "mode", "outcome", "cause", "margin_axis", "prediction",
            "prediction_axis"}
    rows = {}
    for i, name in enumerate(header):
        column = [r[i] for r in body]
        # early_warning is empty where the warning did not fire: NaN.
        rows[name] = np.array(column, dtype=str) if name in text \
            else np.array([float(v) if v != "" else np.nan for v in column], dtype=np.float64)
    return rows, summary


def _plain(value):
    if isinstance(value, (np.ndarray, np.generic)):
        return value.tolist()
    raise TypeError(f"{type(value).__name__} is not a number, string, list or dict")


def _json(name, value):
    try:
        return json.dumps(value, allow_nan=False, default=_plain)
    except (TypeError, ValueError) as e:
        raise ValueError(f"{name}: cannot be written as a scenario ({e})") from None


def column_unit(column):
    """The unit of a time-series column, e.g. column_unit("K_1")."""
    return _remora.column_unit(column)
