"""Library conformance: find a library's examples, check simulated signals against references.

Used by ``bench/msl_conformance.py`` (the Modelica Standard Library against the
MAP-LIB reference results) and by the tests (a small library of our own).

- :func:`discover_examples`: the non-partial ``model``/``block``/``class`` definitions
  inside a package named ``Examples`` (at any depth) that carry an ``experiment``
  annotation, with StartTime/StopTime/Interval/Tolerance.
- :func:`read_reference`: a reference result ``<dir>/<A>/<B>/.../<Name>/<Name>.csv``
  (first column ``time``, quoted headers, as in the MAP-LIB repositories) and its
  ``comparisonSignals.txt`` (one signal per line, ``time`` first; lines starting with
  ``//`` are commented out).
- :func:`compare_signal`: the simulation interpolated linearly onto the reference
  times must lie within ``rel_tol`` times the signal's range (max - min of the
  reference; for a constant signal ``rel_tol * max(|r|, 1e-12)``). Reference samples
  within one output interval of an event (a time stamp that appears twice in the
  reference: the values left and right of a discontinuity) are not compared, since the
  simulation is sampled on its own grid and interpolating across a jump mixes the two
  sides.
"""

from __future__ import annotations

import csv
import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

_HEAD = re.compile(
    r"\b(?:(partial)\s+)?(?:(?:encapsulated|replaceable|redeclare|final|inner|outer|"
    r"expandable|impure|pure|operator)\s+)*"
    # `record extends X` defines X; `function f(...)` / `function A.b(...)` is a function
    # partial application, not a definition
    r"(model|block|class|package|connector|record|function|type)\s+(?:extends\s+)?"
    r"([A-Za-z_]\w*)\b"
    r"(?!\s*[.(])\s*(=)?"
)
_END = re.compile(r"\bend\s+([A-Za-z_]\w*)\s*;")
_EXPERIMENT = re.compile(r"\bexperiment\s*\(")
_KEYS = ("StartTime", "StopTime", "Interval", "Tolerance")


@dataclass
class Example:
    """One example class: its name, file and experiment settings [s]."""

    name: str
    file: Path
    experiment: dict[str, float] = field(default_factory=dict)

    @property
    def start(self) -> float:
        return self.experiment.get("StartTime", 0.0)

    @property
    def stop(self) -> float:
        return self.experiment.get("StopTime", 1.0)

    @property
    def interval(self) -> float:
        """Output interval [s]: Interval, else (stop - start)/500 (the usual tool default)."""
        return self.experiment.get("Interval", (self.stop - self.start) / 500.0)

    @property
    def tolerance(self) -> float:
        return self.experiment.get("Tolerance", 1e-4)


def _blank(text: str) -> str:
    """Comments and strings replaced by spaces (same length, so offsets stay valid)."""

    def spaces(m: re.Match) -> str:
        return re.sub(r"[^\n]", " ", m.group(0))

    return re.sub(r'"(?:[^"\\]|\\.)*"|/\*.*?\*/|//[^\n]*', spaces, text, flags=re.S)


def _experiment(text: str, start: int) -> dict[str, float]:
    depth, i = 1, start
    while i < len(text) and depth:
        depth += {"(": 1, ")": -1}.get(text[i], 0)
        i += 1
    out: dict[str, float] = {}
    for key, val in re.findall(r"\b(\w+)\s*=\s*([-+0-9.eE]+)", text[start : i - 1]):
        if key in _KEYS:
            try:
                out[key] = float(val)
            except ValueError:
                continue
    return out


def classes_with_experiment(file: Path, prefix: str) -> list[tuple[str, bool, dict]]:
    """(qualified name, partial, experiment) of every class in ``file`` with an experiment.

    ``prefix``: the name of the enclosing package (from the ``within`` clause / path).
    """
    text = _blank(file.read_text(encoding="utf-8", errors="replace"))
    events: list[tuple[int, str, re.Match]] = [(m.start(), "head", m) for m in _HEAD.finditer(text)]
    events += [(m.start(), "end", m) for m in _END.finditer(text)]
    events += [(m.start(), "exp", m) for m in _EXPERIMENT.finditer(text)]
    events.sort(key=lambda e: e[0])
    stack: list[tuple[str, bool]] = []
    found: list[tuple[str, bool, dict]] = []
    short_open: tuple[str, bool] | None = None  # a short class definition `model A = B(...)`
    short_end = -1
    for pos, kind, m in events:
        if short_open is not None and pos > short_end:
            short_open = None
        if kind == "head":
            if text[max(0, m.start() - 4) : m.start()].strip().endswith("end"):
                continue  # `end model` never occurs, but be safe
            name = m.group(3)
            qual = ".".join([prefix] * bool(prefix) + [s[0] for s in stack] + [name])
            if m.group(4):  # short definition: ends at the next ';' at depth 0
                short_open = (qual, bool(m.group(1)))
                short_end = text.find(";", m.end())
                short_end = len(text) if short_end < 0 else short_end
            else:
                stack.append((name, bool(m.group(1))))
        elif kind == "end":
            if stack and stack[-1][0] == m.group(1):
                stack.pop()
        elif kind == "exp":
            if short_open is not None:
                found.append((short_open[0], short_open[1], _experiment(text, m.end())))
            elif stack:
                qual = ".".join([prefix] * bool(prefix) + [s[0] for s in stack])
                found.append((qual, stack[-1][1], _experiment(text, m.end())))
    return found


def _within(file: Path) -> str:
    text = _blank(file.read_text(encoding="utf-8", errors="replace"))
    m = re.search(r"^\s*within\s*([\w.]*)\s*;", text, re.M)
    return m.group(1) if m else ""


def discover_examples(library: Path, pattern: str = "*") -> list[Example]:
    """Example classes of the library directory ``library`` (e.g. ``.../Modelica``).

    An example is a non-partial class with an ``experiment`` annotation whose qualified
    name contains a package ``Examples``; ``pattern`` is an fnmatch pattern on the name.
    """
    from fnmatch import fnmatchcase

    out: dict[str, Example] = {}
    for file in sorted(library.rglob("*.mo")):
        for name, partial, exp in classes_with_experiment(file, _within(file)):
            if partial or ".Examples." not in f".{name}." or name in out:
                continue
            if fnmatchcase(name, pattern):
                out[name] = Example(name, file, exp)
    return [out[n] for n in sorted(out)]


@dataclass
class Reference:
    """A reference result: times [s], the columns by signal name, the signals to compare."""

    csv: Path
    time: np.ndarray
    columns: dict[str, np.ndarray]
    signals: list[str]


def reference_folder(ref_root: Path, model_name: str) -> Path:
    """``ref_root/A/B/.../Name`` for class ``A.B....Name`` (MAP-LIB layout)."""
    return ref_root.joinpath(*model_name.split("."))


def read_reference(ref_root: Path, model_name: str) -> Reference:
    """The reference CSV and comparison signals of ``model_name``; OSError/ValueError if absent."""
    folder = reference_folder(ref_root, model_name)
    short = model_name.rsplit(".", 1)[-1]
    path = folder / f"{short}.csv"
    sig_file = folder / "comparisonSignals.txt"
    signals = [s.strip() for s in sig_file.read_text(encoding="utf-8").splitlines() if s.strip()]
    # MAP-LIB comments a signal out with "//" (HoldWithDAeffects1: "// shiftSample1.y")
    signals = [s for s in signals if s != "time" and not s.startswith("//")]
    with path.open(newline="", encoding="utf-8") as fh:
        reader = csv.reader(fh)
        header = [h.strip() for h in next(reader)]
        rows = [[float(v) for v in row] for row in reader if row]
    data = np.array(rows, dtype=float)
    if data.ndim != 2 or data.shape[1] != len(header):
        raise ValueError(f"{path}: rows do not match the header ({len(header)} columns)")
    cols = {h: data[:, k] for k, h in enumerate(header)}
    # the time column is "time" in most MAP-LIB files and "Time" in some (EddyCurrentBrake)
    time_col = next((h for h in header if h.lower() == "time"), None)
    if time_col is None:
        raise ValueError(f"{path}: no 'time' column")
    return Reference(path, cols[time_col], cols, signals)


_SETTING = re.compile(r"^\s*(StartTime|StopTime|Interval|Tolerance)\s*=\s*([-+0-9.eE]+)", re.M)


def reference_settings(ref_root: Path, model_name: str) -> dict[str, float]:
    """The experiment the reference was computed with (``creation.txt``), or ``{}``.

    MAP-LIB writes the settings its tool used in ``creation.txt``
    (``Interval=0.0008 // (stopTime-startTime)/5000``, ``Tolerance=1e-06``): where the
    model's ``experiment`` annotation gives no Interval or Tolerance, the reference used
    5000 output intervals and 1e-6, not a tool's usual 500 and 1e-4. Comparing against
    a simulation sampled ten times coarser than the reference interpolates linearly
    across fast transients and reports errors the simulation does not have.
    """
    path = reference_folder(ref_root, model_name) / "creation.txt"
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError:
        return {}
    return {k: float(v) for k, v in _SETTING.findall(text)}


@dataclass
class SignalCheck:
    """Result of one signal: max |sim - ref| and the allowed deviation (both in its unit)."""

    name: str
    max_error: float
    tolerance: float
    at_time: float
    compared: int

    @property
    def ok(self) -> bool:
        return self.max_error <= self.tolerance


def compare_signal(
    name: str,
    t_ref: np.ndarray,
    r: np.ndarray,
    t_sim: np.ndarray,
    s: np.ndarray,
    interval: float,
    rel_tol: float = 1e-3,
) -> SignalCheck:
    """Compare one signal (see the module docstring for the rule)."""
    span = float(np.max(r) - np.min(r)) if r.size else 0.0
    tol = rel_tol * span if span > 0 else rel_tol * max(float(np.max(np.abs(r))), 1e-12)
    events = t_ref[1:][np.diff(t_ref) <= 0]
    keep = (t_ref >= t_sim[0] - 1e-12) & (t_ref <= t_sim[-1] + 1e-12)
    for te in events:
        keep &= np.abs(t_ref - te) > interval * (1 + 1e-9)
    if not np.any(keep):
        return SignalCheck(name, math.inf, tol, math.nan, 0)
    # the simulation may also repeat a time stamp at events: keep its last value there
    last = np.append(np.diff(t_sim) > 0, True)
    sim = np.interp(t_ref[keep], t_sim[last], s[last])
    err = np.abs(sim - r[keep])
    if not np.all(np.isfinite(err)):
        return SignalCheck(name, math.inf, tol, float(t_ref[keep][~np.isfinite(err)][0]), 0)
    k = int(np.argmax(err))
    return SignalCheck(name, float(err[k]), tol, float(t_ref[keep][k]), int(keep.sum()))
