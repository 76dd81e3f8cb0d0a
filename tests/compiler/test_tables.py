"""MSL-style table blocks (ModelicaStandardTables external functions written as
expressions, railcosim.compiler.tables) against a NumPy reference written here from the
documented behaviour: linear and constant segments, the four extrapolations, startTime,
shiftTime, timeScale, a repeated abscissa (a jump), der() of a table output.

The interface library (tests/compiler/tables/Tables.mo) is a stand-in written for these
tests with the MSL's external-function names, so CI needs no MSL."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from railcosim.compiler import UnsupportedModelicaError, build_fmu

TABLES = Path(__file__).parent / "tables"
ROWS = np.array([[0, 0, 1], [1, 2, 0], [2, 1, 4], [3, 3, 2]], dtype=float)


def reference(xs, ys, x, smooth="linear", extrap="last_two"):
    """The table at x (NumPy): the row interval by searchsorted (right-continuous at a
    repeated abscissa), linear or constant; hold / the line of the two end rows /
    periodic outside."""
    xs, ys, x = np.asarray(xs, float), np.asarray(ys, float), np.asarray(x, float)
    if extrap == "periodic":
        x = xs[0] + np.mod(x - xs[0], xs[-1] - xs[0])
    # the row interval holding x: the last row at or before x (so the later of two rows
    # with the same abscissa: the right limit at a jump)
    k = np.clip(np.searchsorted(xs, x, side="right") - 1, 0, len(xs) - 2)
    if smooth == "constant":
        inside = ys[k]
    else:
        dx = xs[k + 1] - xs[k]
        with np.errstate(invalid="ignore", divide="ignore"):
            inside = np.where(dx > 0, ys[k] + (ys[k + 1] - ys[k]) * (x - xs[k]) / dx,
                              ys[k + 1])
    if extrap == "periodic":
        return inside
    if extrap == "hold":
        left, right = np.full_like(x, ys[0]), np.full_like(x, ys[-1])
    else:
        left = ys[0] + (ys[1] - ys[0]) * (x - xs[0]) / (xs[1] - xs[0])
        right = ys[-2] + (ys[-1] - ys[-2]) * (x - xs[-2]) / (xs[-1] - xs[-2])
    return np.where(x >= xs[-1], right, np.where(x < xs[0], left, inside))


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    out = tmp_path_factory.mktemp("table-fmus")
    return lambda name: build_fmu(f"Tables.{name}", [TABLES], out, frontend="rumoca").fmu


def test_the_reference_is_the_documented_behaviour():
    """Spot values of the reference itself (so a wrong reference cannot pass the tests)."""
    xs, ys = ROWS[:, 0], ROWS[:, 1]
    assert reference(xs, ys, [0.5, 1.5, 2.5, 3.5, -1])[:].tolist() == [1, 1.5, 2, 4, -2]
    assert reference(xs, ys, [3.5, -1], extrap="hold").tolist() == [3, 0]
    assert reference(xs, ys, [3.5, 4.5], extrap="periodic").tolist() == [1, 1.5]
    assert reference(xs, ys, [0.5, 1, 2.99, 3], smooth="constant").tolist() == [0, 2, 1, 3]
    assert reference([0, 1, 1, 2], [0, 1, 3, 3], [0.5, 1, 1.5]).tolist() == [0.5, 3, 3]


def test_time_tables(fmu):
    names = ["hold.y[1]", "hold.y[2]", "lastTwo.y[1]", "periodic.y[1]", "steps.y[1]",
             "jump.y[1]", "sSteps", "sJump", "hold.tMin"]
    res = simulate_fmu(str(fmu("TimeTables")), stop_time=4.5, output_interval=0.01,
                       relative_tolerance=1e-10, output=names)
    t = res["time"]
    xs = ROWS[:, 0]
    expected = {
        "hold.y[1]": reference(xs, ROWS[:, 1], t, extrap="hold"),
        "hold.y[2]": reference(xs, ROWS[:, 2], t, extrap="hold"),
        "lastTwo.y[1]": 0.5 + reference(xs, ROWS[:, 1], t),
        "periodic.y[1]": reference(xs, ROWS[:, 1], t / 0.5, extrap="periodic"),
        "steps.y[1]": np.where(t >= 0.5, reference(xs, ROWS[:, 2], t - 0.5, "constant",
                                                   "hold"), 0.0),
        "jump.y[1]": reference([0, 1, 1, 2], [0, 1, 3, 3], t - 0.25, extrap="hold"),
    }
    for name, e in expected.items():
        # the output samples at a breakpoint hold the value after its event
        assert np.max(np.abs(res[name] - e)) < 1e-9, name
    # integrals of the step functions: exact when the jumps are events
    steps = [(0.5, 1.5, 1.0), (1.5, 2.5, 0.0), (2.5, 3.5, 4.0), (3.5, 4.5, 2.0)]
    s_steps = sum(v * np.clip(t - a, 0, b - a) for a, b, v in steps)
    s_jump = np.where(t < 1.25, np.clip(t - 0.25, 0, 1) ** 2 / 2, 0.5 + 3 * (t - 1.25))
    assert np.max(np.abs(res["sSteps"] - s_steps)) < 1e-8
    assert np.max(np.abs(res["sJump"] - s_jump)) < 1e-8
    assert np.all(res["hold.tMin"] == 0.0)


def test_lookup_tables_and_the_derivative_of_one(fmu):
    names = ["linear.y", "steps.y", "periodic.y", "slope"]
    res = simulate_fmu(str(fmu("Lookups")), stop_time=2.0, output_interval=0.01,
                       relative_tolerance=1e-10, output=names)
    t = res["time"]
    u = 3 * t - 1
    xs, ys = ROWS[:, 0], ROWS[:, 1]
    assert np.max(np.abs(res["linear.y"] - reference(xs, ys, u))) < 1e-9
    assert np.max(np.abs(res["steps.y"] - reference(xs, ys, u, "constant", "hold"))) < 1e-9
    assert np.max(np.abs(res["periodic.y"] - reference(xs, ys, u, extrap="periodic"))) < 1e-9
    slope = 3 * np.array([2.0 if x < 1 else -1.0 if x < 2 else 2.0 for x in u])
    away = np.min(np.abs(u[:, None] - xs[None, 1:3]), axis=1) > 1e-6
    assert np.max(np.abs(res["slope"] - slope)[away]) < 1e-9


def test_a_table_without_extrapolation_stops_outside_its_range(fmu):
    from fmpy.fmi1 import FMICallException

    with pytest.raises(FMICallException):
        simulate_fmu(str(fmu("OutOfRange")), stop_time=2.0, output_interval=0.1)
    res = simulate_fmu(str(fmu("OutOfRange")), stop_time=0.9, output_interval=0.1,
                       output=["tab.y"])
    assert np.max(np.abs(res["tab.y"] - reference(ROWS[:, 0], ROWS[:, 1],
                                                    3 * res["time"]))) < 1e-9


def test_the_table_settings_are_constants_of_the_fmu(fmu):
    """rumoca evaluated the table at build time: changing its rows in the FMU would do
    nothing, so they are not tunable parameters (nor the time settings)."""
    md = read_model_description(str(fmu("TimeTables")))
    var = {v.name: v for v in md.modelVariables}
    for name in ("rows[2,2]", "steps.startTime", "periodic.timeScale", "hold.columns[1]"):
        assert var[name].causality != "parameter", (name, var[name].causality)
    assert var["hold.offset"].causality == "parameter"  # read by an equation: tunable


def test_unsupported_smoothness_is_refused_naming_it(tmp_path):
    with pytest.raises(UnsupportedModelicaError) as err:
        build_fmu("Tables.Akima", [TABLES], tmp_path, frontend="rumoca", use_cache=False)
    msg = str(err.value)
    assert "ContinuousDerivative" in msg and "Tables.mo:" in msg and "Tables.Akima" in msg
