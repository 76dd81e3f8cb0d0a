"""Built-in functions, enumerations, der(expr) and a table-interpolation function
(rumoca front end), each against numpy / a closed form."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from scipy.integrate import quad

from railcosim.compiler import BuildError, build_fmu

BUILTINS = Path(__file__).parent / "builtins"
T = np.linspace(0.0, 1.0, 101)


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    out = tmp_path_factory.mktemp("builtin-fmus")
    return lambda name: build_fmu(f"Builtins.{name}", [BUILTINS], out, frontend="rumoca").fmu


def _run(path: Path, names: list[str], **kw) -> np.ndarray:
    return simulate_fmu(
        str(path), stop_time=1.0, output_interval=0.01, relative_tolerance=1e-10, output=names,
        **kw,
    )


def _semilinear(x, a, b):
    return np.where(x >= 0, a * x, b * x)


EXPECTED = {
    "a_atan2": lambda t: np.arctan2(np.sin(3 * t) - 0.2, np.cos(3 * t)),
    "a_integer": lambda t: np.floor(3 * t - 1),
    "a_semiLinear": lambda t: _semilinear(t - 0.5, 2, 3),
    "a_homotopy": lambda t: np.sin(t),  # homotopy(actual, simplified) = actual
    "a_piecewise": lambda t: np.sign(t - 0.3) + np.abs(t - 0.7) + np.maximum(t, 0.4)
    + np.minimum(t, 0.6),
    "a_exp": lambda t: np.sqrt(1 + t) + np.exp(-t) + np.log(2 + t) + np.log10(3 + t),
    "a_trig": lambda t: np.sinh(t) + np.cosh(t) + np.tanh(t) + np.arcsin(0.5 * t)
    + np.arccos(0.4 * t) + np.arctan(t) + np.tan(t),
    "a_round": lambda t: np.floor(4 * t) + np.ceil(4 * t),
    "a_smooth": lambda t: np.where(t > 0.5, (t - 0.5) ** 2, 0.0),
}


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_builtin_function_matches_numpy(fmu, name):
    res = _run(fmu("Math"), [name])
    t = res["time"]
    expected = EXPECTED[name](t)
    if name in ("a_integer", "a_round"):
        # step functions: compare away from the jumps (no events: evaluated directly)
        k = 3 if name == "a_integer" else 4
        away = np.abs(k * t - np.round(k * t)) > 1e-9
        t, expected, actual = t[away], expected[away], res[name][away]
    else:
        actual = res[name]
    assert np.max(np.abs(actual - expected)) < 1e-12


def test_table_interpolation_function_and_its_integral(fmu):
    xs, ys = [0, 1, 2, 4], [0, 2, 1, 5]
    res = _run(fmu("Table"), ["y", "area"])
    t = res["time"]
    assert np.max(np.abs(res["y"] - np.interp(2 * t, xs, ys))) < 1e-12
    area = [quad(lambda s: np.interp(2 * s, xs, ys), 0, ti, points=[0.5, 1.0])[0] for ti in t]
    assert np.max(np.abs(res["area"] - area)) < 1e-8


def test_table_data_are_tunable_parameters(fmu):
    res = _run(fmu("Table"), ["y"], start_values={"ys[2]": 4.0})
    assert np.max(np.abs(res["y"] - np.interp(2 * res["time"], [0, 1, 2, 4], [0, 4, 1, 5]))) < 1e-12


def test_enumeration_parameter(fmu):
    res = _run(fmu("Enumeration"), ["x"])
    assert np.max(np.abs(res["x"] - np.exp(-res["time"]))) < 1e-8


def test_der_of_an_expression_of_the_state(fmu):
    res = _run(fmu("DerOfExpression"), ["x", "y"])
    assert np.max(np.abs(res["y"] - 2 * np.exp(-res["time"]))) < 1e-8
    assert np.max(np.abs(res["x"] - np.exp(-res["time"]))) < 1e-8


def test_mod_rem_div_of_time_varying_arguments(fmu):
    """Against NumPy's definitions (floor for mod, truncation for div and rem; Modelica
    3.6, 3.7.2), Integer and Real, in an equation and in a function, with events at the
    jumps: s' = mod(t, 0.3) integrates to a sum of triangles."""
    names = ["y", "r", "d", "i", "k", "kr", "kd", "w", "s"]
    res = simulate_fmu(str(fmu("ModOfTime")), stop_time=1.0, output_interval=0.01,
                       relative_tolerance=1e-10, output=names)
    t = res["time"]
    a, b = 5 * t - 2, 1.5
    # samples within 1e-9 s of a jump of the sawtooths are not compared
    grid = np.abs(t[:, None] * np.array([5 / 1.5, 10.0, 7 / (2 * np.pi)])
                  - np.round(t[:, None] * np.array([5 / 1.5, 10.0, 7 / (2 * np.pi)]))) > 1e-6
    away = grid.all(axis=1)
    assert away.sum() > 60
    i = np.floor(10 * t + 1e-12) - 3
    expected = {
        "y": a - np.floor(a / b) * b,
        "r": (2 - 5 * t) - np.trunc((2 - 5 * t) / b) * b,
        "d": np.trunc(a / b),
        "i": i,
        "k": np.mod(i, 4),
        "kr": np.fmod(i, 4),
        "kd": np.trunc(i / 4),
        "w": np.mod(7 * t - 1, 2 * np.pi),
    }
    for name, e in expected.items():
        assert np.max(np.abs(res[name] - e)[away]) < 1e-9, name
    tri = 0.3**2 / 2  # one tooth of mod(t, 0.3)
    s = np.floor(t / 0.3 + 1e-12) * tri + np.mod(t, 0.3) ** 2 / 2
    assert np.max(np.abs(res["s"] - s)) < 1e-8


def test_an_error_after_a_rewritten_quotient_names_the_original_file_and_line(tmp_path):
    src = BUILTINS / "Builtins.mo"
    line = next(n for n, text in enumerate(src.read_text().splitlines(), 1)
                if "undefinedName" in text)
    with pytest.raises(BuildError) as err:
        build_fmu("Builtins.QuotientPlace", [BUILTINS], tmp_path, frontend="rumoca",
                  use_cache=False)
    msg = str(err.value)
    assert f"{src}:{line}" in msg and "undefinedName" in msg
    assert "quotient-overlay" not in msg


def test_block_diagram_with_real_input_output_connectors(fmu):
    res = _run(fmu("BlockDiagram"), ["x"])
    assert np.max(np.abs(res["x"] - np.exp(-0.6 * res["time"]))) < 1e-8


def test_matrix_and_vector_operations(fmu):
    from scipy.linalg import expm

    res = _run(fmu("Oscillator"), ["x[1]", "x[2]", "n2", "last", "c12"])
    a = np.array([[0.0, 1.0], [-4.0, -0.4]])
    x = np.array([expm(a * ti) @ [1.0, 0.0] for ti in res["time"]])
    assert np.max(np.abs(res["x[1]"] - x[:, 0])) < 1e-8
    assert np.max(np.abs(res["last"] - x[:, 1])) < 1e-8
    assert np.max(np.abs(res["n2"] - np.sum(x**2, axis=1))) < 1e-8
    assert np.allclose(res["c12"], (a @ np.array([[1.0, 2.0], [3.0, 4.0]]))[0, 1], rtol=0,
                       atol=1e-14)


def test_record_component(fmu):
    res = _run(fmu("RecordVariable"), ["x"])
    assert np.max(np.abs(res["x"] - np.exp(-2 * res["time"]))) < 1e-8


def test_multi_output_function_calls(tmp_path):
    """(a, b) = f(x) and its other forms against closed forms (x = exp(-t)); the function
    body is evaluated once per call, whichever outputs are read."""
    fmu = build_fmu("Builtins.MultiOutput", [BUILTINS], tmp_path, frontend="rumoca").fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1, output=["x", "a", "b"])
    x = np.exp(-res["time"])
    assert np.max(np.abs(res["x"] - x)) < 1e-8
    assert np.max(np.abs(res["a"] - 2 * x)) < 2e-8
    assert np.max(np.abs(res["b"] - 3 * x)) < 3e-8
    fmu = build_fmu("Builtins.MultiOutputForms", [BUILTINS], tmp_path, frontend="rumoca").fmu
    names = ["b", "s", "d[1]", "d[2]", "y"]
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.1, output=names)
    x = np.exp(-res["time"])
    for name, k in zip(names, [3, 7, 4, 1, 5], strict=True):
        assert np.max(np.abs(res[name] - k * x)) < 1e-7, name


def test_string_constant_beside_a_parameter_subscript(tmp_path):
    """A String constant (no symbol) must not break folding the subscript a[k]
    (it was an AttributeError; MSL Clocked.Examples.Elementary.BooleanSignals.BackSample):
    der(x) = a[2] = 2, so x(1) = 2."""
    fmu = build_fmu("Builtins.StringConstantBesideSubscript", [BUILTINS], tmp_path).fmu
    res = simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.5, output=["x"])
    assert abs(res["x"][-1] - 2.0) < 1e-9


def test_diagonal_and_subscripts_by_an_integer_parameter_array(fmu):
    """der(x) = -diagonal(d) x gives x[k] = exp(-d[k] t); y = x[seq[1]] = x[3]; z =
    sum_k d[seq[k]] x[k]. seq is consumed at build time, so it is exported as a constant
    (a tunable seq would silently not change the subscripts)."""
    path = fmu("DiagonalAndIndexArray")
    res = _run(path, ["x[1]", "x[2]", "x[3]", "y", "z", "w"])
    t = res["time"]
    x = [np.exp(-k * t) for k in (1.0, 2.0, 3.0)]
    for k in range(3):
        assert np.max(np.abs(res[f"x[{k + 1}]"] - x[k])) < 1e-8
    assert np.max(np.abs(res["y"] - x[2])) < 1e-8
    assert np.max(np.abs(res["z"] - (3 * x[0] + 1 * x[1] + 2 * x[2]))) < 1e-8
    assert np.max(np.abs(res["w"] - t)) < 1e-12
    md = read_model_description(str(path))
    seq = {v.name: v for v in md.modelVariables if v.name.startswith("seq[")}
    assert seq and all(v.variability == "constant" for v in seq.values()), seq


def test_outer_product_and_skew(fmu):
    """o = a b^T and skew(a) v = a x v for a = (1, 2, 3) t, against numpy."""
    names = [f"o[{i},{j}]" for i in (1, 2, 3) for j in (1, 2)]
    names += [f"s[{i},{j}]" for i in (1, 2, 3) for j in (1, 2, 3)]
    res = _run(fmu("OuterProductAndSkew"), names)
    for k, t in enumerate(res["time"]):
        a = np.array([1.0, 2.0, 3.0]) * t
        o = np.outer(a, [4.0, 5.0])
        s = np.array([[res[f"s[{i},{j}]"][k] for j in (1, 2, 3)] for i in (1, 2, 3)])
        assert np.allclose([[res[f"o[{i},{j}]"][k] for j in (1, 2)] for i in (1, 2, 3)], o,
                           rtol=0, atol=1e-12)
        v = np.array([0.3, -1.1, 2.0])
        assert np.allclose(s @ v, np.cross(a, v), rtol=0, atol=1e-12)


def test_der_of_an_expression(fmu):
    """der(x*y) = -x with y = 1 + t: (x y)' = -x, x(0) = 1 gives x = (1 + t)^-2; and
    der(2*z) = -z: z = exp(-t/2) (rumoca takes der() of variables only: rewritten with an
    auxiliary variable, source_rewrites)."""
    res = _run(fmu("DerOfProduct"), ["x", "z"])
    t = res["time"]
    assert np.max(np.abs(res["x"] - (1 + t) ** -2)) < 1e-8
    assert np.max(np.abs(res["z"] - np.exp(-t / 2))) < 1e-8


def test_der_of_an_array_expression_is_refused_naming_it(tmp_path):
    with pytest.raises(BuildError) as err:
        build_fmu("Builtins.DerOfArray", [BUILTINS], tmp_path, frontend="rumoca",
                  use_cache=False)
    msg = str(err.value)
    assert "der(2*v)" in msg and "Builtins.mo:" in msg and "Builtins.DerOfArray" in msg
    assert "source-rewrites" not in msg
