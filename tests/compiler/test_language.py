"""Language constructs: redeclare works; what rumoca 0.10.2 cannot export is refused."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from railcosim.compiler import BuildError, UnsupportedModelicaError, build_fmu

LANGUAGE = Path(__file__).parent / "language"


def test_component_redeclare_replaces_the_component(tmp_path):
    """Holder's ConstSource (y = 2) redeclared as SineSource: h.out = sin(time)."""
    fmu = build_fmu("Language.Redeclare", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1, output=["h.out"])
    assert np.max(np.abs(res["h.out"] - np.sin(res["time"]))) < 1e-12


@pytest.mark.parametrize(
    ("model", "words"),
    [
        ("WhileLoop", "function statement"),  # a function with a while loop
        ("LoopBounds", "algorithm"),  # a for loop bounded by size() in an algorithm
    ],
)
def test_constructs_rumoca_cannot_export_are_refused_naming_the_model(tmp_path, model, words):
    """rumoca 0.10.2 has no DAE form for these; the build stops with its reason and the
    model's name (never an FMU that ignores the algorithm)."""
    with pytest.raises(BuildError) as err:
        build_fmu(f"Language.{model}", [LANGUAGE], tmp_path, frontend="rumoca", use_cache=False)
    msg = str(err.value)
    assert f"Language.{model}" in msg and words in msg


def test_array_constructors_with_an_iterator(tmp_path):
    """{e for k in 1:n} in a parameter binding, an equation, a reduction and a function:
    against the closed forms x[k] = sin(k t), total = sum_k w_k x[min(k, 3)] with
    w_k = 1/k, q = (1, 4, 9, 16) and s = 30 t^2 / 2."""
    fmu = build_fmu("Language.Comprehension", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    out = ["x[1]", "x[2]", "x[3]", "total", "q[4]", "s"]
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1, output=out)
    t = res["time"]
    x = [np.sin(k * t) for k in (1, 2, 3)]
    for k in range(3):
        assert np.max(np.abs(res[f"x[{k + 1}]"] - x[k])) < 1e-12
    total = x[0] + x[1] / 2 + x[2] / 3 + x[2] / 4
    assert np.max(np.abs(res["total"] - total)) < 1e-12
    assert np.all(res["q[4]"] == 16.0)
    assert np.max(np.abs(res["s"] - 15.0 * t**2)) < 1e-9


def test_array_constructor_with_two_iterators_is_refused(tmp_path):
    """rumoca 0.10.2 itself rejects it (shape mismatch, for either orientation of m); the
    converter's own refusal of several iterators stays behind that as a second guard."""
    with pytest.raises(BuildError) as err:
        build_fmu("Language.TwoIterators", [LANGUAGE], tmp_path, frontend="rumoca")
    msg = str(err.value)
    assert "Language.TwoIterators" in msg
    assert "2 iterators (i, j)" in msg or "shape mismatch" in msg


def test_ranges_as_vectors_and_subscripts(tmp_path):
    """a:b and a:s:b as vectors (rumoca 0.10.2 rejects Real ranges itself), as subscripts
    (x[2:4], m[2, 1:2]) and vector subscripts in two dimensions taken per dimension
    (m[1:2, {1, 3}] is 2 x 2, not numpy's paired indexing)."""
    fmu = build_fmu("Language.Ranges", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    out = ["y[1]", "y[3]", "z[1]", "z[2]", "w[1,1]", "w[1,2]", "w[2,1]", "w[2,2]", "e"]
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.25, output=out)
    t = res["time"]
    expected = {
        "y[1]": 2 * t,
        "y[3]": 4 * t,
        "z[1]": 4 * t,
        "z[2]": 5 * t,
        "w[1,1]": 1 * t,
        "w[1,2]": 3 * t,
        "w[2,1]": 4 * t,
        "w[2,2]": 6 * t,
        "e": 14.0 + 0 * t,
    }
    for name, value in expected.items():
        assert np.max(np.abs(res[name] - value)) < 1e-12, name


def test_subscript_zero_is_refused(tmp_path):
    """x[0] is out of range (Modelica subscripts start at 1): refused with the place, not
    read as numpy's last element."""
    with pytest.raises(BuildError) as err:
        build_fmu("Language.SubscriptZero", [LANGUAGE], tmp_path, frontend="rumoca")
    msg = str(err.value)
    assert "Language.SubscriptZero" in msg
    assert "out of range" in msg or "subscript" in msg


def _logged_run(fmu: Path, stop: float, output: list[str]):
    """Run the FMU in steps of 0.01 s with its log messages collected: (the rows of
    (time, outputs...) so far, the exception that stopped the run or None, the log).
    Through FMU2Slave with a plain logger callback: simulate_fmu(logger=...) registers a
    process-global logger proxy that dangles after the test and crashes later FMU calls."""
    from fmpy import extract, read_model_description

    from .test_fmi_runtime import logging_slave

    md = read_model_description(str(fmu))
    slave, messages = logging_slave(extract(str(fmu)), md, "logged")
    rows, error = [], None
    try:
        slave.init(tol=1e-8)
        t = 0.0
        rows.append((t, *slave.get(*output)))
        while t < stop - 1e-12:
            slave.fmu.doStep(t, 0.01)
            t = round(t + 0.01, 10)
            rows.append((t, *slave.get(*output)))
    except Exception as exc:  # the FMU's error status, raised by FMPy
        error = exc
    slave.fmu.freeInstance()
    return np.array(rows), error, messages


def test_function_asserts_are_checked_only_where_the_call_is_evaluated(tmp_path):
    """checkedSqrt asserts u >= 0 and is called in the branch noEvent(x > 0) only; x = 1 - t goes
    negative at t = 1, so the run to 2 s must pass, with y = sqrt(1 - t) then 0. The
    binding e = unitVector(n) is (1, 2, 2)/3."""
    fmu = build_fmu("Language.FunctionAssertGuarded", [LANGUAGE], tmp_path, frontend="rumoca",
                    use_cache=False).fmu
    rows, error, log = _logged_run(fmu, 2.0, ["y", "e[1]", "e[3]"])
    assert error is None, log
    t = rows[:, 0]
    assert abs(t[-1] - 2.0) < 1e-9
    assert np.max(np.abs(rows[:, 1] - np.sqrt(np.clip(1 - t, 0, None)))) < 1e-6
    assert rows[0, 2] == pytest.approx(1 / 3, rel=1e-15)
    assert rows[0, 3] == pytest.approx(2 / 3, rel=1e-15)


def test_a_violated_function_assert_stops_the_run_with_its_message(tmp_path):
    """Without the guard the same call fails once x = 1 - t < 0: after t = 1 s, with the
    function's message (never a NaN result)."""
    fmu = build_fmu("Language.FunctionAssertFails", [LANGUAGE], tmp_path, frontend="rumoca",
                    use_cache=False).fmu
    rows, error, log = _logged_run(fmu, 2.0, ["y"])
    assert error is not None and rows[-1, 0] < 1.02
    failed = [m for m in log if "checkedSqrt: u must be non-negative" in m]
    assert failed, log
    t_fail = float(failed[0].split("assertion failed at t=")[1].split(":")[0])
    assert 1.0 < t_fail <= 1.02


def test_a_function_assert_in_a_reinit_value_is_refused(tmp_path):
    """A reinit value is evaluated at the event only; its assert cannot be a continuous
    condition, so the build stops naming the function and the place."""
    with pytest.raises(UnsupportedModelicaError) as err:
        build_fmu("Language.FunctionAssertInReinit", [LANGUAGE], tmp_path, frontend="rumoca",
                  use_cache=False)
    msg = str(err.value)
    assert "Language.mo:" in msg and "checkedSqrt" in msg and "reinit" in msg


def test_record_values_of_functions(tmp_path):
    """A function returning a record, a record as a function input and a record equation:
    x = exp(-t), q = (x, 2 x), s = 3 + 3 x."""
    fmu = build_fmu("Language.RecordValues", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1,
                       output=["x", "q.a", "q.b", "s"])
    x = np.exp(-res["time"])
    assert np.max(np.abs(res["x"] - x)) < 1e-8
    assert np.max(np.abs(res["q.a"] - x)) < 1e-8
    assert np.max(np.abs(res["q.b"] - 2 * x)) < 1e-8
    assert np.max(np.abs(res["s"] - (3 + 3 * x))) < 1e-8


def test_element_assignments_in_functions(tmp_path):
    """y[k] := v and m[2, :] := {...}: y = (x, 3 x, 2 x), m = {{0, x}, {3 x, 4 x}} with
    x = exp(-t)."""
    fmu = build_fmu("Language.ElementAssignments", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    names = ["y[1]", "y[2]", "y[3]", "m[1,1]", "m[1,2]", "m[2,1]", "m[2,2]"]
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1, output=names)
    x = np.exp(-res["time"])
    expected = [x, 3 * x, 2 * x, 0 * x, x, 3 * x, 4 * x]
    for name, e in zip(names, expected, strict=True):
        assert np.max(np.abs(res[name] - e)) < 1e-8, name


def test_if_expression_between_record_values(tmp_path):
    """pairSum(if x < 0.5 then makePair(x) else makePair(2 x)) = 3 x below 0.5, else 6 x
    (x = exp(-t) passes 0.5 at t = ln 2)."""
    fmu = build_fmu("Language.RecordChoice", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.01, output=["a"])
    x = np.exp(-res["time"])
    away = np.abs(res["time"] - np.log(2)) > 0.011
    expected = np.where(x < 0.5, 3 * x, 6 * x)
    assert np.max(np.abs(res["a"] - expected)[away]) < 1e-8


def test_loops_inside_if_branches_of_functions(tmp_path):
    """rumoca 0.10.2 refuses an if-statement whose branch holds a loop; the front end
    predicates it (function_branches). Against np.interp, a loop count and a polynomial;
    ``Real p = poly(c, time)`` beside a state is the binding rumoca miscounted."""
    fmu = build_fmu("Language.LoopsInBranches", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.01,
                       relative_tolerance=1e-10, output=["y", "k", "p", "s"])
    t = res["time"]
    xs, ys = [0, 0.5, 1.5, 2, 3], [1, 3, -1, 0, 2]
    assert np.max(np.abs(res["y"] - np.interp(4 * t - 0.5, xs, ys))) < 1e-12
    x = 20 * t - 1
    k = np.where(x > 0, np.ceil(np.log2(np.maximum(x, 1e-300)) - 1e-12).clip(min=0), -1)
    exact = np.abs(np.log2(np.maximum(x, 1e-300)) - np.round(np.log2(np.maximum(x, 1e-300))))
    away = exact > 1e-9
    assert np.all((res["k"] == k)[away])
    assert np.max(np.abs(res["p"] - (1 - 2 * t + 0.5 * t**2 + 0.25 * t**3))) < 1e-12
    s = t - t**2 + t**3 / 6 + t**4 / 16
    assert np.max(np.abs(res["s"] - s)) < 1e-8


def test_algorithm_sections_of_models_become_the_equations_of_their_final_values(tmp_path):
    """Straight-line assignments and if-statements (rumoca 0.10.2 refuses two outputs and
    conditional reassignment): ``y := 2 x; z := y + 1`` and the ``Language.Branchy``
    section against closed forms (x = exp(-t)), with the events of its relations."""
    fmu = build_fmu("Language.AlgorithmInModel", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1, output=["x", "y", "z"])
    x = np.exp(-res["time"])
    assert np.max(np.abs(res["y"] - 2 * x)) < 1e-8
    assert np.max(np.abs(res["z"] - (2 * x + 1))) < 1e-8
    fmu = build_fmu("Language.Branchy", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.01,
                       relative_tolerance=1e-10, output=["x", "z", "k", "n"])
    t = res["time"]
    x = np.exp(-t)
    y = 2 * x
    z = np.where(y > 1.5, y - 1.5, 0.0) + 1
    k = np.where(y > 1.5, 1, np.where(y > 1, 0, -1))
    away = (np.abs(y - 1.5) > 1e-6) & (np.abs(y - 1) > 1e-6)
    assert np.max(np.abs(res["x"] - x)) < 1e-8
    assert np.max(np.abs(res["z"] - z)[away]) < 1e-8
    assert np.all((res["k"] == k)[away])
    # n counts the events of the relations: k falls from 1 to 0 at y = 1.5 (t = ln(4/3))
    # and to -1 at y = 1 (t = ln 2); n = pre(n) + 1 in a when-equation on k's change
    assert res["n"][-1] == 2


def _hermite_reference(xs, ys, x):
    """Cubic Hermite interpolation with centred slopes (0 at the ends), held outside:
    value and derivative d/dx (NumPy, from the formula, independent of the model)."""
    xs, ys = np.asarray(xs, float), np.asarray(ys, float)
    n = len(xs)
    m = np.zeros(n)
    m[1:-1] = (ys[2:] - ys[:-2]) / (xs[2:] - xs[:-2])
    y, dy = np.empty_like(x), np.zeros_like(x)
    for k, v in enumerate(x):
        if v <= xs[0]:
            y[k] = ys[0]
        elif v >= xs[-1]:
            y[k] = ys[-1]
        else:
            i = np.searchsorted(xs, v, side="right") - 1
            h = xs[i + 1] - xs[i]
            t = (v - xs[i]) / h
            h00, h10 = 2 * t**3 - 3 * t**2 + 1, t**3 - 2 * t**2 + t
            h01, h11 = -2 * t**3 + 3 * t**2, t**3 - t**2
            y[k] = h00 * ys[i] + h10 * h * m[i] + h01 * ys[i + 1] + h11 * h * m[i + 1]
            d00, d10 = 6 * t**2 - 6 * t, 3 * t**2 - 4 * t + 1
            d01, d11 = -6 * t**2 + 6 * t, 3 * t**2 - 2 * t
            dy[k] = (d00 * ys[i] + d01 * ys[i + 1]) / h + d10 * m[i] + d11 * m[i + 1]
    return y, dy


def test_a_c1_table_function_and_the_derivative_of_its_value(tmp_path):
    """The C1 variant of a table function over parameter arrays: values and der() (index
    reduction differentiates the function) against the formula in NumPy; the slope is
    continuous at the nodes (C1) where the linear table's jumps."""
    fmu = build_fmu("Language.C1Table", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.005,
                       relative_tolerance=1e-10, output=["y", "slope"])
    t = res["time"]
    xs, ys = [0, 0.5, 1.5, 2, 3], [1, 3, -1, 0, 2]
    y, dy = _hermite_reference(xs, ys, 4 * t - 0.5)
    assert np.max(np.abs(res["y"] - y)) < 1e-12
    away = np.min(np.abs((4 * t - 0.5)[:, None] - np.array(xs)[None, :]), axis=1) > 1e-9
    assert np.max(np.abs(res["slope"] - 4 * dy)[away]) < 1e-9
    # C1: the slope the model matches has no jump at the inner nodes
    for node in xs[1:-1]:
        _, d = _hermite_reference(xs, ys, np.array([node - 1e-9, node + 1e-9]))
        assert abs(d[1] - d[0]) < 1e-6


def test_an_algorithm_rumoca_cannot_export_is_refused_at_its_line(tmp_path):
    """A for loop in a model's algorithm (not rewritten): the refusal names the file, the
    line of the section and the class (rumoca's own message names no place)."""
    src = LANGUAGE / "Language.mo"
    lines = src.read_text().splitlines()
    start = next(n for n, t in enumerate(lines, 1) if "model LoopBounds" in t)
    line = next(n for n, t in enumerate(lines, 1) if n > start and t.strip() == "algorithm")
    with pytest.raises(UnsupportedModelicaError) as err:
        build_fmu("Language.LoopBounds", [LANGUAGE], tmp_path, frontend="rumoca",
                  use_cache=False)
    msg = str(err.value)
    assert f"Language.mo:{line}:" in msg and "class 'Language.LoopBounds'" in msg
    assert "\n" not in msg


def test_recursive_functions(tmp_path):
    """A recursion that ends on a parameter (factorial(n) with n = 5: its Integer argument
    takes the parameter's value, which becomes an FMU constant) builds; one that only the
    run could end (countdown(time)) is refused naming the function, never an internal
    RecursionError (MSL Polyphase numberOfSymmetricBaseSystems)."""
    fmu = build_fmu("Language.Recursion", [LANGUAGE], tmp_path, frontend="rumoca").fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1, output=["y"])
    assert np.max(np.abs(res["y"] - 120 * res["time"])) < 1e-12
    with pytest.raises(UnsupportedModelicaError) as err:
        build_fmu("Language.EndlessRecursion", [LANGUAGE], tmp_path, frontend="rumoca",
                  use_cache=False)
    msg = str(err.value)
    assert "recursive function 'Language.countdown'" in msg and "Language.mo:" in msg
