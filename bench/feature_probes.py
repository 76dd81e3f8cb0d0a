"""Feature probes: how often does the embedded compiler answer correctly, refuse clearly, or
answer wrongly without saying so?

Usage: .venv/bin/python bench/feature_probes.py [--only PATTERN] [--json OUT] [--out-dir DIR]
       [--no-cache] [--in-process] [--timeout S]

Each probe is one small model of ``bench/probes/Probes.mo`` (standard Modelica 3.x, no
library) exercising one feature (scoping, initialization, events, built-ins, language),
with an independent reference in ``bench/probes/references.py`` (closed forms, or SciPy
``solve_ivp`` DOP853 at rtol 1e-12 of the equations written out by hand; never the
compiler). A probe is built with the rumoca front end (``build_fmu``), simulated with
``fmpy.simulate_fmu`` (the FMU's own integrator at FMI tolerance 1e-10, as in
tests/compiler) and classified:

- ``correct``: every compared signal within its tolerance (by default 1e-6 of the
  reference's range for states of ODEs, 1e-9 for closed-form functions of time, absolute
  1e-6 s for event time stamps; samples within 1e-6 s of an event are not compared). For an
  *expected-error* probe: a BuildError, or an FMI error at initialization, whose message
  (or the FMU's log) names the variable or construct;
- ``refused``: a BuildError (its first line is the detail). Flags: ``no place`` when the
  message names neither a ``file:line`` nor the model, ``unexpected`` when the probe is one
  that should build (refusal is acceptable only for the probes marked so);
- ``wrong``: the FMU builds and runs but a signal is out of tolerance (the worst one, its
  error and tolerance are the detail), or an expected-error probe builds and runs;
- ``crash``: any other exception (internal error, an FMI error while simulating a probe
  that should run, a timeout, a worker that died).

Every probe runs in its own process (spawned; ``--in-process`` runs them here), with a
build cache in ``<out-dir>/cache`` unless ``$RAILCOSIM_CACHE`` is set. The table and the
counts go to stdout; ``--json`` also writes every outcome. The exit code is 0 whatever the
outcomes (a measurement, not a test).
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import fnmatch
import importlib.util
import io
import json
import multiprocessing
import os
import re
import sys
import tempfile
import time
import traceback
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from types import ModuleType
from typing import Any, Literal

import numpy as np

HERE = Path(__file__).resolve().parent
PROBES_MO = HERE / "probes" / "Probes.mo"
PACKAGE = "Probes"
OUTCOMES = ("correct", "refused", "wrong", "crash")
SIM_TOL = 1e-10  # FMI tolerance given to the FMU's integrator
ODE_TOL = 1e-6  # relative to the signal's range: states of ODEs
EXACT_TOL = 1e-9  # relative to the signal's range: closed-form functions of time
EVENT_TOL = 1e-6  # s: event time stamps


def _load_references() -> ModuleType:
    """bench/probes/references.py as a module (bench/probes is not a package)."""
    spec = importlib.util.spec_from_file_location(
        "railcosim_probe_references", HERE / "probes" / "references.py"
    )
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


ref = _load_references()

Reference = Callable[[np.ndarray], dict[str, Any]]
Measure = Callable[[np.ndarray], dict[str, float]]


@dataclass(frozen=True)
class Probe:
    """One feature probe: a model of Probes.mo and how to judge its result."""

    name: str
    group: str
    feature: str
    model: str  # class in the package Probes
    reference: Reference | None = None  # None for expected-error probes
    kind: Literal["value", "expected_error"] = "value"
    stop: float = 2.0  # s
    dt: float = 0.01  # s, output interval
    rtol: float = ODE_TOL  # tolerance relative to the reference's range
    atol: dict[str, float] = field(default_factory=dict)  # absolute tolerances per signal
    start_values: dict[str, float] = field(default_factory=dict)
    may_refuse: bool = False  # a refusal is an acceptable answer
    names: tuple[str, ...] = ()  # expected_error: words the error must contain (any of them)
    measure: Measure | None = None  # scalars measured from the result (e.g. a period)
    note: str = ""


@dataclass
class Outcome:
    """What one probe gave."""

    probe: str
    group: str
    feature: str
    kind: str
    outcome: str
    detail: str
    flags: list[str] = field(default_factory=list)
    signal: str | None = None
    error: float | None = None
    tolerance: float | None = None
    seconds: float = 0.0
    checks: dict[str, list[float]] = field(default_factory=dict)  # signal -> [error, tolerance]


def _pendulum_period(res: np.ndarray) -> dict[str, float]:
    """Mean period [s] from the downward zero crossings of x (interpolated: x'' = 0 there)."""
    t, x = res["time"], res["x"]
    k = np.nonzero((x[:-1] > 0) & (x[1:] <= 0))[0]
    crossings = t[k] + (t[k + 1] - t[k]) * x[k] / (x[k] - x[k + 1])
    if len(crossings) < 2:
        return {"period": float("nan")}
    return {"period": float((crossings[-1] - crossings[0]) / (len(crossings) - 1))}


_EVENT_STAMPS = {"t_hit": EVENT_TOL, "t_rise": EVENT_TOL, "t_change": EVENT_TOL}


def _probes() -> list[Probe]:
    exact = EXACT_TOL
    ev = _EVENT_STAMPS
    return [
        # ------------------------------------------------------------------ scoping
        Probe("NestedModifier", "scoping", "m(i(p = q)) with q of the enclosing model",
              "NestedModifier", ref.nested_modifier),
        Probe("SelfBinding", "scoping", "c(p = p): the component's p = the enclosing p",
              "SelfBinding", ref.self_binding),
        Probe("InnerOuter", "scoping", "inner/outer parameter two levels apart",
              "InnerOuter", ref.inner_outer),
        Probe("ExtendsModifier", "scoping", "extends Base(k = 4, u0 = 2, x(start = 3))",
              "ExtendsModifier", ref.extends_modifier),
        Probe("RedeclareComponent", "scoping", "redeclare of a replaceable component",
              "RedeclareComponent", ref.redeclare_component, rtol=exact),
        Probe("ParameterExpression", "scoping", "parameters bound to parameter expressions",
              "ParameterExpression", ref.parameter_expression),
        Probe("TunedParameterExpression", "scoping",
              "parameter expressions follow a parameter set at initialization",
              "ParameterExpression", ref.tuned_parameter_expression, start_values={"a": 1.0}),
        # ------------------------------------------------------------------ initialization
        Probe("MomentumStart", "initialization", "fixed start on p = m v with der(p)",
              "MomentumStart", ref.momentum_start),
        Probe("AliasStart", "initialization", "fixed start on an alias y = -x",
              "AliasStart", ref.alias_start),
        Probe("InitialEquation", "initialization", "initial equation x = 2, der(y) = 0",
              "InitialEquation", ref.initial_equation),
        Probe("OverdeterminedInit", "initialization",
              "fixed start and an inconsistent initial equation (error expected)",
              "OverdeterminedInit", kind="expected_error", names=("x",)),
        Probe("MissingParameter", "initialization",
              "parameter without any value (error expected)",
              "MissingParameter", kind="expected_error", names=("k",)),
        Probe("SingularInit", "initialization",
              "initial equations without a solution (error expected)",
              "SingularInit", kind="expected_error", names=("x", "y")),
        # ------------------------------------------------------------------ events
        Probe("BouncingBall", "events", "when h < 0: reinit(v, -e pre(v)); impact times",
              "BouncingBall", ref.bouncing_ball, stop=3.0, dt=0.005, atol=ev),
        Probe("SampleCounter", "events", "when sample(0, 0.1): Integer counter",
              "SampleCounter", ref.sample_counter),
        Probe("PreFibonacci", "events", "pre() of two discrete variables in one when",
              "PreFibonacci", ref.pre_fibonacci, stop=1.2),
        Probe("EdgeCounter", "events", "edge(b) of b = sin(3 t) > 0.4", "EdgeCounter",
              ref.edge_counter, stop=5.0, atol=ev),
        Probe("ChangeCounter", "events", "change(b) of b = x > 0.2 (x a state)",
              "ChangeCounter", ref.change_counter, stop=5.0, atol=ev),
        Probe("ElsewhenPriority", "events", "elsewhen: the first branch that fires wins",
              "ElsewhenPriority", ref.elsewhen_priority, stop=1.0),
        Probe("WhenInitial", "events", "when initial() (with pre at initialization)",
              "WhenInitial", ref.when_initial, stop=1.0),
        Probe("NoEventGuard", "events", "noEvent guard of sqrt, noEvent(abs()) integrated",
              "NoEventGuard", ref.noevent_guard),
        Probe("SmoothPoly", "events", "smooth(1, if ... ) of a state", "SmoothPoly",
              ref.smooth_poly),
        Probe("TimeEvent", "events", "when time >= 0.5: value and reinit(z, 2 pre(z))",
              "TimeEvent", ref.time_event, stop=1.0),
        Probe("BooleanIf", "events", "Boolean b = x > 0.5 in an if-expression (state event)",
              "BooleanIf", ref.boolean_if, stop=4.0),
        Probe("Hysteresis", "events", "relay with pre() in its own definition (MSL form)",
              "Hysteresis", ref.hysteresis, stop=5.0, may_refuse=True),
        # ------------------------------------------------------------------ built-ins
        Probe("Atan2", "built-ins", "atan2 in all quadrants", "Atan2", ref.atan2_probe,
              rtol=exact),
        Probe("ModRemDiv", "built-ins", "mod, rem, div of (negative) parameters",
              "ModRemDiv", ref.mod_rem_div),
        Probe("ModOfTime", "built-ins", "mod, rem, div of time-varying arguments",
              "ModOfTime", ref.mod_of_time, rtol=exact, may_refuse=True),
        Probe("FloorCeil", "built-ins", "floor, ceil, integer; integral of floor(3 t)",
              "FloorCeil", ref.floor_ceil),
        Probe("Sign", "built-ins", "sign(); integral of sign(cos 4t)", "Sign", ref.sign_probe),
        Probe("SemiLinear", "built-ins", "semiLinear(); its integral", "SemiLinear",
              ref.semi_linear),
        Probe("Homotopy", "built-ins", "homotopy() in a nonlinear equation", "Homotopy",
              ref.homotopy, rtol=1e-8),
        Probe("MinMaxVector", "built-ins", "min/max of a vector and of scalars",
              "MinMaxVector", ref.min_max_vector, rtol=exact),
        Probe("SumProduct", "built-ins", "sum, product, sum(... for i in 1:3)", "SumProduct",
              ref.sum_product, rtol=exact),
        Probe("CrossMatrix", "built-ins", "cross, transpose, matrix products", "CrossMatrix",
              ref.cross_matrix, rtol=exact),
        Probe("SizeEnd", "built-ins", "size() and x[end]", "SizeEnd", ref.size_end),
        Probe("ArrayConstructors", "built-ins", "fill, zeros, ones, cat, identity",
              "ArrayConstructors", ref.array_constructors, rtol=exact),
        # ------------------------------------------------------------------ language
        Probe("EnumerationIf", "language", "enumeration parameter in an if-expression",
              "EnumerationIf", ref.enumeration_if),
        Probe("ComponentArrayEach", "language", "array of components with each",
              "ComponentArrayEach", ref.component_array_each),
        Probe("ForEquations", "language", "for-equations (a chain)", "ForEquations",
              ref.for_equations, stop=4.0),
        Probe("ForConnect", "language", "connect in a for-loop over component arrays",
              "ForConnect", ref.for_connect, stop=3.0, may_refuse=True),
        Probe("DerOfProduct", "language", "der(x*y) and der(2*z)", "DerOfProduct",
              ref.der_of_product),
        Probe("BlockFeedback", "language", "RealInput/RealOutput blocks in a loop",
              "BlockFeedback", ref.block_feedback),
        Probe("RecordParameter", "language", "record parameter with a modifier",
              "RecordParameter", ref.record_parameter),
        Probe("RecordConstructor", "language", "record parameter bound to a constructor",
              "RecordConstructor", ref.record_constructor, may_refuse=True),
        Probe("FunctionFor", "language", "function with a for loop (Horner, n:-1:1)",
              "FunctionFor", ref.function_for),
        Probe("FunctionWhile", "language", "function with a while loop (Newton)",
              "FunctionWhile", ref.function_while, rtol=exact, may_refuse=True),
        Probe("FunctionIfNoElse", "language", "function with if without else",
              "FunctionIfNoElse", ref.function_if_no_else, rtol=exact),
        Probe("AlgorithmSection", "language", "algorithm section in a model",
              "AlgorithmSection", ref.algorithm_section, may_refuse=True),
        Probe("TableInterpolation", "language", "1-D table function over parameter arrays",
              "TableInterpolation", ref.table_interpolation),
        Probe("RCCircuit", "language", "flow connectors: R-(C||R) circuit", "RCCircuit",
              ref.rc_circuit, stop=0.5, dt=0.005),
        Probe("Pendulum", "language", "index 3: Cartesian pendulum (energy, exact period)",
              "Pendulum", ref.pendulum, stop=6.0, dt=1e-3,
              atol={"E": 1e-6 * 9.81 * 0.8, "period": 1e-6 * ref.pendulum_period()},
              measure=_pendulum_period),
        Probe("TwoMass", "language", "v_rel = der(s_rel) between two masses", "TwoMass",
              ref.two_mass, stop=3.0),
    ]


PROBES: list[Probe] = _probes()


def probe_named(name: str) -> Probe:
    """The probe called ``name``."""
    for p in PROBES:
        if p.name == name:
            return p
    raise KeyError(name)


# ----------------------------------------------------------------------------- classification


def _has_place(msg: str, model: str) -> bool:
    return bool(re.search(r"\.mo:\d+", msg)) or model in msg


def _names(msg: str, words: tuple[str, ...]) -> bool:
    return any(re.search(rf"(?<![\w.]){re.escape(w)}(?![\w(])", msg) for w in words)


def _first_line(msg: str) -> str:
    return (msg.strip().splitlines() or [""])[0]


def compare(probe: Probe, res: np.ndarray) -> Outcome:
    """Classify a simulation result against the probe's reference: correct or wrong."""
    assert probe.reference is not None
    t = np.asarray(res["time"], dtype=float)
    expected = probe.reference(t)
    measured: dict[str, float] = probe.measure(res) if probe.measure else {}
    worst: tuple[float, str, float, float] | None = None  # (error/tol, signal, error, tol)
    checks: dict[str, list[float]] = {}
    for name, want in expected.items():
        if np.isscalar(want):
            got = measured.get(name, float("nan"))
            err = abs(got - float(want))
            tol = probe.atol.get(name, probe.rtol * max(abs(float(want)), 1.0))
        else:
            want = np.asarray(want, dtype=float)
            ok = np.isfinite(want)
            got_arr = np.asarray(res[name], dtype=float)
            diff = np.abs(got_arr[ok] - want[ok])
            err = float(np.max(diff)) if diff.size else 0.0
            if diff.size and not np.all(np.isfinite(diff)):
                err = float("inf")
            span = float(np.ptp(want[ok])) if ok.any() else 0.0
            scale = span if span > 0 else max(float(np.max(np.abs(want[ok]), initial=0.0)), 1.0)
            tol = probe.atol.get(name, probe.rtol * scale)
        checks[name] = [err, tol]
        ratio = err / tol if np.isfinite(err) else float("inf")
        if worst is None or not ratio <= worst[0]:
            worst = (ratio, name, err, tol)
    assert worst is not None, f"probe {probe.name} compares nothing"
    ratio, name, err, tol = worst
    outcome = "correct" if ratio <= 1.0 else "wrong"
    detail = f"worst {name}: |error| {err:.3g} (tolerance {tol:.3g})"
    return Outcome(probe.name, probe.group, probe.feature, probe.kind, outcome, detail,
                   signal=name, error=err, tolerance=tol, checks=checks)


def _refusal(probe: Probe, msg: str) -> Outcome:
    """A BuildError: correct for an expected-error probe that names its variable, else refused."""
    first = _first_line(msg)
    flags = [] if _has_place(msg, f"{PACKAGE}.{probe.model}") else ["no place"]
    if probe.kind == "expected_error":
        if _names(msg, probe.names):
            return Outcome(probe.name, probe.group, probe.feature, probe.kind, "correct", first,
                           flags)
        flags.append(f"does not name {' or '.join(probe.names)}")
        return Outcome(probe.name, probe.group, probe.feature, probe.kind, "refused", first, flags)
    if not probe.may_refuse:
        flags.append("unexpected")
    return Outcome(probe.name, probe.group, probe.feature, probe.kind, "refused", first, flags)


def _simulate(probe: Probe, fmu: Path, log: io.StringIO) -> np.ndarray:
    """simulate_fmu of the probe's signals; the FMU's log messages go to ``log``."""
    from fmpy import read_model_description, simulate_fmu

    names = {v.name for v in read_model_description(str(fmu)).modelVariables}
    wanted: list[str] = []
    if probe.reference is not None:
        wanted = [k for k, v in probe.reference(np.array([0.0, 0.5])).items()
                  if not np.isscalar(v)]
    missing = [n for n in wanted if n not in names]
    if missing:
        raise LookupError(f"the FMU has no variable {', '.join(missing)}")
    with contextlib.redirect_stdout(log):  # fmpy's default logger prints the FMU's messages
        return simulate_fmu(str(fmu), stop_time=probe.stop, output_interval=probe.dt,
                            relative_tolerance=SIM_TOL, output=wanted or None,
                            start_values=dict(probe.start_values))


def _fmu_error(text: str) -> str:
    """The first error line of the FMU's log ('' if none)."""
    for line in text.splitlines():
        if line.startswith(("[ERROR]", "[FATAL]")):
            return line
    return ""


def run_probe(probe: Probe, out_dir: Path, *, use_cache: bool = True) -> Outcome:
    """Build, simulate and classify one probe (in this process)."""
    from railcosim.compiler import BuildError, build_fmu

    t0 = time.perf_counter()

    def done(outcome: str, detail: str, flags: list[str] | None = None) -> Outcome:
        return Outcome(probe.name, probe.group, probe.feature, probe.kind, outcome, detail,
                       flags or [], seconds=time.perf_counter() - t0)

    try:
        fmu = build_fmu(f"{PACKAGE}.{probe.model}", [PROBES_MO], out_dir, frontend="rumoca",
                        use_cache=use_cache).fmu
    except BuildError as exc:
        o = _refusal(probe, str(exc))
        o.seconds = time.perf_counter() - t0
        return o
    except Exception as exc:  # noqa: BLE001 - every other exception is a crash of the compiler
        return done("crash", f"build: {type(exc).__name__}: {_first_line(str(exc))}")
    log = io.StringIO()
    try:
        res = _simulate(probe, fmu, log)
    except Exception as exc:  # noqa: BLE001 - FMPy raises plain Exceptions
        text, msg = log.getvalue(), _first_line(str(exc))
        fmu_error = _fmu_error(text)
        detail = f"{type(exc).__name__}: {msg}" + (f" | FMU log: {fmu_error}" if fmu_error else "")
        if probe.kind != "expected_error":
            return done("crash", f"simulate: {detail}")
        flags = []
        at_init = "InitializationMode" in msg
        if not at_init:
            flags.append("error while simulating, not at initialization")
        named = _names(f"{msg}\n{text}", probe.names)
        if not named:
            flags.append(f"does not name {' or '.join(probe.names)}")
        return done("correct" if at_init and named else "refused", detail, flags)
    if probe.kind == "expected_error":
        return done("wrong", "built and ran: the error was not reported")
    try:
        o = compare(probe, res)
    except Exception as exc:  # noqa: BLE001 - e.g. a signal missing from the result
        return done("crash", f"compare: {type(exc).__name__}: {_first_line(str(exc))}")
    o.seconds = time.perf_counter() - t0
    return o


# ----------------------------------------------------------------------------- runner


def _child(name: str, out_dir: str, use_cache: bool, conn: Any) -> None:
    try:
        o = run_probe(probe_named(name), Path(out_dir), use_cache=use_cache)
    except BaseException as exc:  # noqa: BLE001 - reported to the parent as a crash
        p = probe_named(name)
        o = Outcome(p.name, p.group, p.feature, p.kind, "crash",
                    f"harness: {type(exc).__name__}: {exc} {traceback.format_exc(limit=2)}")
    conn.send(dataclasses.asdict(o))
    conn.close()


def run_isolated(probe: Probe, out_dir: Path, *, use_cache: bool = True,
                 timeout: float = 300.0) -> Outcome:
    """run_probe in a spawned process: a hang (timeout) or a dying process is a crash."""
    ctx = multiprocessing.get_context("spawn")
    parent, child = ctx.Pipe(duplex=False)
    t0 = time.perf_counter()
    proc = ctx.Process(target=_child, args=(probe.name, str(out_dir), use_cache, child))
    proc.start()
    child.close()
    result: dict[str, Any] | None = None
    if parent.poll(timeout):
        with contextlib.suppress(EOFError):
            result = parent.recv()
    proc.join(5.0)
    if proc.is_alive():
        proc.terminate()
        proc.join(5.0)
    if result is not None:
        return Outcome(**result)
    why = (f"timeout after {timeout:.0f} s" if proc.exitcode in (None, -15)
           else f"worker died (exit code {proc.exitcode})")
    return Outcome(probe.name, probe.group, probe.feature, probe.kind, "crash", why,
                   seconds=time.perf_counter() - t0)


def select(pattern: str | None) -> list[Probe]:
    """Probes whose name matches the glob ``pattern`` (or contains it); all without one."""
    if not pattern:
        return list(PROBES)
    pats = [p.strip() for p in pattern.split(",") if p.strip()]
    return [p for p in PROBES
            if any(fnmatch.fnmatch(p.name, q) or q.lower() in p.name.lower() for q in pats)]


def counts(outcomes: list[Outcome]) -> dict[str, int]:
    """Number of probes per outcome (all four keys)."""
    c = Counter(o.outcome for o in outcomes)
    return {k: c.get(k, 0) for k in OUTCOMES}


def table(outcomes: list[Outcome], width: int = 110) -> str:
    """Plain-text table: probe, feature, outcome (+flags), detail."""
    rows = [("probe", "group", "kind", "outcome", "detail")]
    for o in outcomes:
        mark = o.outcome + (f" [{'; '.join(o.flags)}]" if o.flags else "")
        detail = o.detail if len(o.detail) <= width else o.detail[: width - 3] + "..."
        kind = "error" if o.kind == "expected_error" else "value"
        rows.append((o.probe, o.group, kind, mark, detail))
    w = [max(len(r[i]) for r in rows) for i in range(4)]
    lines = ["  ".join(r[i].ljust(w[i]) for i in range(4)) + "  " + r[4] for r in rows]
    lines.insert(1, "-" * min(sum(w) + 8 + 20, 200))
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    """Run the probes, print the table and the counts, optionally write JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--only", help="comma-separated globs or substrings of probe names")
    ap.add_argument("--json", type=Path, help="write every outcome and the counts here")
    ap.add_argument("--out-dir", type=Path,
                    default=Path(tempfile.gettempdir()) / "railcosim-feature-probes",
                    help="FMUs (and the build cache unless $RAILCOSIM_CACHE is set)")
    ap.add_argument("--no-cache", action="store_true", help="build every FMU afresh")
    ap.add_argument("--in-process", action="store_true", help="no worker process per probe")
    ap.add_argument("--timeout", type=float, default=300.0, help="seconds per probe")
    args = ap.parse_args(argv)
    args.out_dir.mkdir(parents=True, exist_ok=True)
    os.environ.setdefault("RAILCOSIM_CACHE", str(args.out_dir / "cache"))
    probes = select(args.only)
    outcomes: list[Outcome] = []
    t0 = time.perf_counter()
    for p in probes:
        if args.in_process:
            o = run_probe(p, args.out_dir, use_cache=not args.no_cache)
        else:
            o = run_isolated(p, args.out_dir, use_cache=not args.no_cache, timeout=args.timeout)
        outcomes.append(o)
        print(f"  {p.name:<26} {o.outcome:<8} {o.seconds:6.1f} s", file=sys.stderr, flush=True)
    print(table(outcomes))
    c = counts(outcomes)
    print()
    print(f"{len(outcomes)} probes: " + ", ".join(f"{c[k]} {k}" for k in OUTCOMES))
    for kind in ("value", "expected_error"):
        sub = counts([o for o in outcomes if o.kind == kind])
        n = sum(sub.values())
        if n:
            print(f"  {kind}: {n} probes: " + ", ".join(f"{sub[k]} {k}" for k in OUTCOMES))
    unexpected = [o.probe for o in outcomes if "unexpected" in o.flags]
    placeless = [o.probe for o in outcomes if "no place" in o.flags]
    if unexpected:
        print(f"  refusals of probes that should build: {', '.join(unexpected)}")
    if placeless:
        print(f"  refusals naming neither file:line nor model: {', '.join(placeless)}")
    print(f"  wall time {time.perf_counter() - t0:.0f} s")
    if args.json:
        from importlib import metadata

        doc = {
            "counts": c,
            "probes": [dataclasses.asdict(o) for o in outcomes],
            "settings": {"sim_tolerance": SIM_TOL, "ode_tolerance": ODE_TOL,
                         "exact_tolerance": EXACT_TOL, "event_tolerance_s": EVENT_TOL,
                         "rumoca": metadata.version("rumoca"),
                         "date": time.strftime("%Y-%m-%d %H:%M:%S")},
        }
        args.json.write_text(json.dumps(doc, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
