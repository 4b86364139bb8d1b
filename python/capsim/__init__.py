"""capsim from Python: the capsule-robot simulator as a library.

The same code as the ``capsim`` command line, called in-process::

    import capsim
    capsim.scenes()                                   # built-in scene names
    scene = capsim.load("paper-fig6-rho0.9", set={"params.rho": 1.5})
    scene.params["dimensionless"]["rho"]              # 1.5
    run = capsim.run(scene, engine="ode")             # or "rapier", or "both" (a dict)
    run.summary["avg_velocity_m_s"], run.trace["x_m"]
    sw = capsim.sweep("paper-fig3", range=(0.1, 5.1), steps=100)
    capsim.validate("paper-fig6-rho0.9")["vs_rigid"]["max_theta_rad"]

``set=`` takes a dict ``{"section.key": value}`` (or a list of
``"section.key=value"`` strings): the CLI's ``--set`` with the same checks.
Numbers are written with ``repr`` (shortest round-trip form), so
``set={"params.rho": 1.5}`` is ``--set params.rho=1.5``.

Errors are exceptions with the CLI's message (what it prints after
``error: ``), all :class:`CapsimError`: :class:`SceneError` (bad scene, bad
``set=``; exit 2 in the CLI), :class:`InputError` (any other argument refused
before work starts, and a name, path or ``set=`` text that is not valid
UTF-8, also a ``ValueError``; exit 2) and
:class:`SimulationError` (an engine or study failed; exit 1). Lift-off is not
an error: ``run.summary["status"] == "liftoff"`` (exit 3 in the CLI).

A call estimated to take more than a minute warns first with a
:class:`CostWarning` (a ``UserWarning``) carrying the estimate the CLI
prints as ``note: about ... of solving``: :func:`run`, :func:`sweep`,
:func:`continue_`.

Long calls release the GIL. Ctrl-C interrupts a :func:`sweep` as it does the
CLI: the points in progress stop (and are left out), the
``KeyboardInterrupt`` is re-raised and carries the finished points as
``.sweep`` (a :class:`Sweep`). It interrupts a :func:`run` and a
:func:`validate` at the engine's next step, and a :func:`continue_` at its
next branch point (in its transient or a solve, at the next step).
"""

from __future__ import annotations

import decimal
import json
import math
import numbers
import os
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _capsim
from ._capsim import CapsimError, CostWarning, InputError, SceneError, SimulationError

__all__ = [
    "COLUMNS",
    "MODES",
    "CapsimError",
    "CostWarning",
    "InputError",
    "Run",
    "Scene",
    "SceneError",
    "SimulationError",
    "Sweep",
    "load",
    "run",
    "continue_",
    "scenes",
    "sweep",
    "validate",
]

__version__ = "0.1.0"

#: The columns of ``trace.csv``, in order: the keys of :attr:`Run.trace`.
COLUMNS: Tuple[str, ...] = tuple(_capsim.COLUMNS)

#: ``mode`` strings by integer code: the code is the sliding direction
#: sgn(ẋ), i.e. ``MODES[code + 1]``: -1 ``"slip-"``, 0 ``"stick"``, +1 ``"slip+"``.
MODES: Tuple[str, str, str] = ("slip-", "stick", "slip+")
_MODE_ARRAY = np.array(MODES)

SetArg = Union[None, Mapping[str, Any], Sequence[str]]


def _shown(v: Any) -> str:
    """`v` as a message quotes it: its repr, cut at 40 characters."""
    shown = repr(v)
    return shown if len(shown) <= 40 else shown[:40] + "…"


def _fmt_value(v: Any, key: str = "", depth: int = 0) -> str:
    """A ``set=`` value as ``--set`` text: numbers and booleans as TOML
    writes them, a list as a TOML array, a str as it is (read as the CLI
    reads ``--set`` text)."""
    if v is None:
        raise TypeError(f"set[{key!r}] = None: give a value (a number, a bool, a str or a list)")
    if isinstance(v, np.ndarray) and v.ndim == 0:
        v = v.item()
    if isinstance(v, (np.datetime64, np.timedelta64)):
        # (np.timedelta64 is a NumPy integer: its count went in as seconds
        # whatever its unit; np.datetime64 went in as its text.)
        raise TypeError(
            f"set[{key!r}] = {v!r}: a date or a duration is not a scene value; give the number "
            "in the key's unit (seconds for *_s keys)"
        )
    if isinstance(v, (list, tuple, np.ndarray)):
        # Scene arrays are flat (control.t_s); a list that holds itself
        # recursed until Python's RecursionError.
        if depth >= 8:
            raise TypeError(f"set[{key!r}]: lists nested deeper than 8 (or holding themselves)")
        # Inside an array a str is a TOML string.
        # (json.dumps would escape a lone surrogate as ASCII: checked first.)
        return "[" + ", ".join(
            json.dumps(_utf8(x, f"set[{key!r}]"))
            if isinstance(x, str)
            else _fmt_value(x, key, depth + 1)
            for x in v
        ) + "]"
    if isinstance(v, Mapping):
        raise TypeError(f"set[{key!r}]: a table is not a value; give each key its own entry")
    if isinstance(v, np.bool_):
        v = bool(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float, np.integer, np.floating)):
        if isinstance(v, np.floating):
            # (np.longdouble holds 1e400 and 1e-400, which float() makes inf and 0.)
            return _as_float(v, key)
        if isinstance(v, float):
            return repr(float(v))
        if abs(int(v)) < 2**63:
            return str(int(v))
        # Beyond TOML's 64-bit integers: as a float, which the scene's
        # checks then refuse by its size (past 1.8e308, refused here: it
        # was echoed as `inf`).
        return _as_float(v, key)
    if isinstance(v, str):
        return v
    if isinstance(v, (numbers.Real, decimal.Decimal)):
        # Decimal, Fraction: their value, not their text (Fraction is "3/2");
        # a whole one as a whole number, which count keys take.
        try:
            if v == v and abs(v) != float("inf") and v == int(v) and abs(int(v)) < 2**63:
                return str(int(v))
        except (ArithmeticError, ValueError) as e:
            # Decimal's signalling NaN raised decimal.InvalidOperation.
            raise InputError(
                f"set[{key!r}] = {_shown(v)}: not a number a scene can take ({type(e).__name__}); "
                "give a finite number"
            ) from None
        return _as_float(v, key)
    # bytes, complex, other objects went in as their str(): "b'1.5'", "(1+2j)".
    raise TypeError(
        f"set[{key!r}] = {_shown(v)}: give a number, a bool, a str or a list of them"
    )


def _as_float(v: Any, key: str) -> str:
    """A number `set[key]` as the float text TOML reads: refused when it is
    beyond a float (10**400 was echoed as `inf`; a Fraction beyond it raised
    OverflowError) or so small it becomes 0 (Decimal("1e-400") ran as 0)."""
    beyond = InputError(
        f"set[{key!r}] = {_shown(v)}: beyond the range of a float; a scene number must be "
        "within ±1e12"
    )
    try:
        with np.errstate(over="ignore", under="ignore"):
            f = float(v)
    except (ArithmeticError, ValueError):
        raise beyond from None
    # float(Decimal("1E+400")) is inf without an error.
    if math.isinf(f) and not (v == f):
        raise beyond
    if f == 0.0 and v != 0:
        raise InputError(
            f"set[{key!r}] = {_shown(v)}: too small to compute with (it reads as 0): a number "
            "must be, unless 0, at least 1e-300 in size"
        )
    return repr(f)


def _text(value: Any, what: str, valid: str) -> str:
    """`value` as the text argument `what`: a TypeError naming it and what it
    takes when it is not a str (the extension's own said only "'int' object
    is not an instance of 'str'"), else :func:`_utf8`."""
    if not isinstance(value, str):
        raise TypeError(f"{what} = {value!r}: must be a str, {valid}")
    return _utf8(value, what)


def _utf8(text: Any, what: str) -> Any:
    """`text` if it is valid UTF-8, as the CLI takes its arguments; a str
    made from undecodable bytes (``os.fsdecode`` of a non-UTF-8 file name:
    lone surrogates) is an InputError here, not a UnicodeEncodeError from
    the extension. Anything but a str is passed on as it is (its own checks
    follow)."""
    if not isinstance(text, str):
        return text
    try:
        text.encode("utf-8")
    except UnicodeEncodeError:
        raise InputError(
            f"{what} = {text!r}: is not valid UTF-8 (made from bytes that are not: a file name "
            "in another encoding?); capsim takes names, paths and values as UTF-8, as its "
            "command line does: rename the file or give the text as UTF-8"
        ) from None
    return text


def _sets(set: SetArg) -> List[str]:
    """``set=`` as the CLI's ``--set`` strings, in order."""
    if set is None:
        return []
    if isinstance(set, str):
        return [_utf8(set, "set")]
    if isinstance(set, Mapping):
        for k in set:
            # A key 1 or ("params", "rho") went in as its text (`1` "is not a
            # key but a table").
            if not isinstance(k, str):
                raise TypeError(f"set key {_shown(k)}: must be a str \"section.key\"")
        return [_utf8(f"{k}={_fmt_value(v, k)}", "set") for k, v in set.items()]
    if isinstance(set, (list, tuple)) and all(isinstance(s, str) for s in set):
        return [_utf8(s, "set") for s in set]
    raise InputError(
        f"set = {_shown(set)}: must be a dict {{\"section.key\": value}}, a \"section.key=value\" "
        "string or a list of them"
    )


def scenes() -> List[str]:
    """The names of the built-in scenes (``capsim list``)."""
    return list(_capsim.scenes())


class Scene:
    """A loaded, validated scene: a name or path plus ``set=`` overrides.

    A Scene refers to its file, it does not copy it: each call that takes
    the Scene (:func:`run`, :func:`sweep`) reads the file again, relative to
    the working directory of that call, and sees any edit made since.

    A Scene is read-only; :attr:`params` (a fresh copy on each access) is
    the resolved model as a dict: ``dimensionless``
    (lambda, rho, v, h, omega), ``si`` (the scene's SI keys: M_kg, m_kg, l_m,
    g_m_s2, k_nm_per_rad, c_nms_per_rad, A_nm, Omega_rad_s), ``scale``,
    ``friction`` (static_fwd/static_bwd/kinetic_fwd/kinetic_bwd: the only μ),
    ``normal_force`` ("rigid" or "paper"), ``input``, ``initial`` (SI and
    dimensionless), ``duration_s``/``duration_tau``, ``output_interval_s``,
    ``ode``, ``engine`` (rigid-body settings) and ``sweep`` (defaults or None).
    """

    __slots__ = ("_source", "_sets", "_params")

    def __init__(self, name_or_path: Union[str, "os.PathLike[str]", "Scene"], set: SetArg = None):
        """Load and check a scene, as :func:`load` does (raises
        :class:`SceneError`). What it holds comes from that load alone: a
        constructor that took its fields skipped load's checks
        (``Scene("nope", [], {})`` was accepted)."""
        source, sets = _source_and_sets(name_or_path, set)
        self._source = source
        self._sets = sets
        self._params = _capsim.load_scene(source, sets)

    @property
    def source(self) -> str:
        """The built-in name or the path this Scene was loaded from."""
        return self._source

    @property
    def sets(self) -> List[str]:
        """The ``set=`` overrides, as the CLI's ``--set`` strings in order (a copy)."""
        return list(self._sets)

    @property
    def params(self) -> Dict[str, Any]:
        """The resolved model (a fresh copy each time: editing it changes no run;
        give ``set=`` to :func:`load` instead)."""
        return json.loads(self._params)

    @property
    def name(self) -> str:
        """The scene's ``name``."""
        return self.params["name"]

    @property
    def friction(self) -> Dict[str, float]:
        """The friction law's coefficients."""
        return self.params["friction"]

    def __repr__(self) -> str:
        sets = "".join(f" --set {s}" for s in self.sets)
        return f"<capsim.Scene {self.source}{sets}>"


def _source(name_or_path: Any, what: str = "name_or_path") -> str:
    """A scene's name or path as text; anything else is a TypeError (None
    and 5 were looked up as scenes `None` and `5`)."""
    if isinstance(name_or_path, str):
        return _utf8(name_or_path, what)
    if isinstance(name_or_path, bytes):
        # A bytes path, as a PathLike over bytes is: decoded as the file system does.
        return _utf8(os.fsdecode(name_or_path), what)
    if isinstance(name_or_path, os.PathLike):
        path = os.fspath(name_or_path)
        # A bytes path (a PathLike over bytes) is decoded as the file system does.
        return _utf8(os.fsdecode(path), what)
    raise TypeError(
        f"{what} = {name_or_path!r}: must be a scene's name or a path (str, bytes or os.PathLike), "
        "or a capsim.Scene"
    )


def load(name_or_path: Union[str, "os.PathLike[str]", "Scene"], set: SetArg = None) -> Scene:
    """Load a built-in scene or a scene file (a str or a path) with ``set=`` overrides
    (a :class:`Scene` again, with ``set=`` after its own).

    Raises :class:`SceneError` with the CLI's message (and ``file``,
    ``line``, ``column``, ``key``, ``arg`` where known).
    """
    return Scene(name_or_path, set)


class Run:
    """One engine's run.

    * :attr:`summary` — the content of ``summary.json`` (same keys, same numbers).
    * :attr:`trace` — ``trace.csv`` as a dict of NumPy arrays keyed by
      :data:`COLUMNS`: float64 for every column but ``mode``, which is an
      array of strings ("slip+", "slip-", "stick"). The float64 columns are
      read-only views into the engine's samples (no copy; strided): use
      ``.copy()`` for a writable, contiguous array.
    * :attr:`mode_code` — the ``mode`` column as int8 codes, sgn(ẋ):
      -1 slip-, 0 stick, +1 slip+ (``MODES[code + 1]`` is the string).
    * :attr:`switches` — the located mode changes: dicts ``t_s``, ``from``, ``to``.
    """

    def __init__(self, raw: Dict[str, Any]):
        self.summary: Dict[str, Any] = raw["summary"]
        self._switch_arrays = (raw["switch_t_s"], raw["switch_from"], raw["switch_to"])
        self._switches: Optional[List[Dict[str, Any]]] = None
        self.mode_code: np.ndarray = raw["mode_code"]
        self._numeric: Dict[str, np.ndarray] = raw["columns"]
        self._trace: Optional[Dict[str, np.ndarray]] = None
        self._freeze()

    def _freeze(self) -> None:
        # The mode and switch arrays are what trace["mode"] and switches are
        # made from later: writable, an edit corrupted them (or raised
        # IndexError there). Read-only as the float columns are.
        cached = self._trace.values() if self._trace is not None else ()
        for a in (self.mode_code, *self._switch_arrays, *self._numeric.values(), *cached):
            a.flags.writeable = False

    def __setstate__(self, state: Dict[str, Any]) -> None:
        # (An unpickled array is writable again.)
        self.__dict__.update(state)
        self._freeze()

    @property
    def trace(self) -> Dict[str, np.ndarray]:
        """``trace.csv``'s columns by name (made on first use: the ``mode``
        strings cost more than the float64 views, and a script that reads
        :attr:`mode_code` or the summary only never needs them)."""
        if self._trace is None:
            numeric = self._numeric
            self._trace = {
                name: (_MODE_ARRAY.take(self.mode_code + 1) if name == "mode" else numeric[name])
                for name in COLUMNS
            }
            # Kept for later reads: read-only as the rest.
            self._trace["mode"].flags.writeable = False
        return self._trace

    @property
    def switches(self) -> List[Dict[str, Any]]:
        """The located mode changes, in time order: ``{"t_s", "from", "to"}``
        (modes as strings; made from :attr:`switch_arrays` on first use)."""
        if self._switches is None:
            t, a, b = self._switch_arrays
            self._switches = [
                {"t_s": float(ti), "from": MODES[ai + 1], "to": MODES[bi + 1]}
                for ti, ai, bi in zip(t.tolist(), a.tolist(), b.tolist())
            ]
        return self._switches

    @property
    def switch_arrays(self) -> Tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The switches as arrays: times (float64, s), from and to (int8 mode codes)."""
        return self._switch_arrays

    @property
    def engine(self) -> str:
        """"ode" or "rapier"."""
        return self.summary["engine"]

    @property
    def status(self) -> str:
        """"ok" or "liftoff" (the trace stops at lift-off)."""
        return self.summary["status"]

    def to_pandas(self):
        """The trace as a pandas DataFrame (needs pandas; ``mode`` categorical)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Run.to_pandas() needs pandas: pip install pandas") from e
        df = pd.DataFrame({k: v for k, v in self.trace.items()})
        df["mode"] = pd.Categorical(df["mode"], categories=list(MODES))
        return df

    def __repr__(self) -> str:
        s = self.summary
        return (
            f"<capsim.Run {s['scene']} [{s['engine']}] {s['status']}: "
            f"{len(self.trace['t_s'])} samples, final x {s['final_x_m']:.6g} m>"
        )


def _source_and_sets(scene_or_name: Union[str, Scene], set: SetArg) -> Tuple[str, List[str]]:
    if isinstance(scene_or_name, Scene):
        return scene_or_name.source, scene_or_name.sets + _sets(set)
    return _source(scene_or_name, "scene"), _sets(set)


def run(
    scene_or_name: Union[str, Scene], engine: str = "ode", set: SetArg = None
) -> Union[Run, Dict[str, Run]]:
    """Run a scene (a :class:`Scene`, a built-in name or a file) as ``capsim run``.

    ``engine`` is "ode", "rapier" or "both"; "both" gives ``{"ode": Run,
    "rapier": Run}``. ``set=`` adds overrides (after a Scene's own).
    Raises :class:`SceneError` or :class:`SimulationError`; lift-off is
    ``run.summary["status"] == "liftoff"``.
    """
    source, sets = _source_and_sets(scene_or_name, set)
    engine = _text(engine, "engine", '"ode", "rapier" or "both"')
    engines = ["ode", "rapier"] if engine == "both" else [engine]
    runs = [Run(r) for r in _capsim.run_engines(source, sets, engines)]
    if engine == "both":
        return {r.engine: r for r in runs}
    return runs[0]


class Sweep:
    """A parameter sweep: one Poincaré section per value.

    * :attr:`table` — ``sweep.csv``'s columns: ``index`` (int64), ``param``
      (str, the swept key), ``value``, ``outcome`` ("ok"/"liftoff"/"error"),
      ``period`` (list of int or None where the CSV says "none"),
      ``avg_velocity_m_s``, ``stick_fraction``, ``stick_phases_per_period``,
      ``min_normal_force_n`` (float64), ``n_points`` (int64), ``message``,
      ``transient_periods`` (int64: forcing periods dropped before recording).
    * :attr:`poincare` — ``poincare.csv``'s columns (one row per section
      point): ``index``, ``value``, ``k``, ``t_s``, ``theta_rad``,
      ``theta_dot_rad_s``, ``x_m``, ``x_dot_m_s``.
    * :attr:`interrupted` — True when Ctrl-C stopped it (finished points only).
    """

    def __init__(self, raw: Dict[str, Any], interrupted: bool = False):
        self.param: str = raw["param"]
        table = dict(raw["table"])
        n = len(table["index"])
        self.table: Dict[str, Any] = {
            "index": table["index"],
            "param": [self.param] * n,
            **{k: v for k, v in table.items() if k != "index"},
        }
        self.poincare: Dict[str, np.ndarray] = dict(raw["poincare"])
        self.interrupted = interrupted

    def rows(self) -> List[Dict[str, Any]]:
        """``sweep.csv`` as one dict per row (Python scalars)."""
        keys = list(self.table)
        return [
            {k: (self.table[k][i].item() if isinstance(self.table[k], np.ndarray) else self.table[k][i]) for k in keys}
            for i in range(len(self.table["index"]))
        ]

    def to_pandas(self):
        """(sweep table, Poincaré points) as two pandas DataFrames (needs pandas)."""
        try:
            import pandas as pd
        except ImportError as e:  # pragma: no cover - depends on the environment
            raise ImportError("Sweep.to_pandas() needs pandas: pip install pandas") from e

        return pd.DataFrame(self.table), pd.DataFrame(self.poincare)

    def __len__(self) -> int:
        return len(self.table["index"])

    def __repr__(self) -> str:
        part = ", interrupted" if self.interrupted else ""
        return f"<capsim.Sweep {self.param}: {len(self)} points{part}>"


def sweep(
    scene_or_name: Union[str, Scene],
    param: Optional[str] = None,
    range: Optional[Tuple[float, float]] = None,
    steps: Optional[int] = None,
    engine: str = "ode",
    transient: Union[int, str] = 100,
    record: int = 50,
    period_tol: Optional[float] = None,
    threads: int = 0,
    set: SetArg = None,
    shard: Optional[Tuple[int, int]] = None,
) -> Sweep:
    """Poincaré sections over a parameter, as ``capsim sweep``.

    ``param``, ``range=(FROM, TO)`` (inclusive) and ``steps`` default to the
    scene's ``[sweep]`` table; ``transient``/``record`` are forcing periods
    (``transient="auto"`` or ``"auto:CAP"`` stops each point's transient
    once its section point repeats, as ``--transient auto``);
    ``period_tol`` defaults to 1e-6 (ODE) or 1e-4 (rapier); ``threads=0`` uses
    every core; ``shard=(i, n)`` runs slice i of n. The result has the content
    of ``sweep.csv`` and ``poincare.csv``, bit-identical for any thread count.

    Ctrl-C: the points in progress stop and are left out, then ``KeyboardInterrupt`` is
    raised with the finished points as its ``.sweep`` attribute.
    """
    source, sets = _source_and_sets(scene_or_name, set)
    engine = _text(engine, "engine", '"ode" or "rapier"')
    param = param if param is None else _text(param, "param", 'a scene key such as "params.rho"')
    transient = _utf8(transient, "transient")
    raw, interrupt = _capsim.run_sweep(
        source, sets, param, range, steps, engine, transient, record, period_tol, threads, shard
    )
    if interrupt is not None:
        interrupt.sweep = Sweep(raw, interrupted=True)
        raise interrupt
    return Sweep(raw)


def _csv_columns(text: str) -> Dict[str, List[Any]]:
    """A CSV text as {column: values}; numbers as float, the rest as str."""
    import csv
    import io

    rows = list(csv.reader(io.StringIO(text)))
    header, body = rows[0], rows[1:]
    out: Dict[str, List[Any]] = {}
    for j, name in enumerate(header):
        col = [r[j] for r in body]
        try:
            out[name] = [float(v) for v in col]
        except ValueError:
            out[name] = col
    return out


def continue_(
    scene: Union[str, Scene],
    param: str,
    from_: float,
    to: float,
    period: int = 1,
    transient: int = 300,
    set: SetArg = None,
) -> Dict[str, Any]:
    """Continue a periodic orbit in ``param`` from ``from_`` to ``to``, as
    ``capsim continue``: shooting on the stroboscopic section, pseudo-arclength
    continuation, Floquet multipliers, located events.

    Returns ``{"branch": ..., "events": ..., "stopped": ..., "note": ...}``:
    the columns of ``branch.csv`` and ``events.csv`` (numbers as float, text
    columns as str), the same content as the CLI's files; why the branch
    ended before ``to`` (what the CLI prints as ``continuation stopped early:
    ...``) or None; and, when it did not stop but turned back at a fold and
    ends on the ``from_`` side short of ``to``, a sentence saying so (the
    CLI's ``note: the branch turned back ...``), else None.
    """
    source, sets = _source_and_sets(scene, set)
    param = _text(param, "param", 'a key under [params] such as "params.rho"')
    branch, events, stopped, note = _capsim.continue_branch(
        source, sets, param, from_, to, period, transient
    )
    return {
        "branch": _csv_columns(branch),
        "events": _csv_columns(events),
        "stopped": stopped,
        "note": note,
    }


def validate(case_or_scene: Union[str, Scene], set: SetArg = None) -> Dict[str, Any]:
    """Cross-check rapier against the ODE, as ``capsim validate NAME``.

    A suite case (``validation/cases.toml``) is checked against its
    tolerances; any other scene (or a case with ``set=``) is an ad-hoc run
    with none. Returns the case's ``metrics.json`` content: ``vs_rigid`` /
    ``vs_paper`` metrics, the three summaries and ``failures`` (empty when it
    passed). Ctrl-C stops it at the running engine's next step.
    """
    source, sets = _source_and_sets(case_or_scene, set)
    return json.loads(_capsim.validate_case(source, sets))
