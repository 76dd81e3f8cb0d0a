"""The rumoca front end: pinned DAE JSON schema, validation, cache location, and the
cases the pymoca front end got silently wrong (each against an analytic solution)."""

from __future__ import annotations

import copy
import os
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException

from railcosim.compiler import BuildError, StructuralError, build_fmu
from railcosim.compiler import rumoca_frontend as rf
from railcosim.compiler.fmu import cache_key

from .test_compiled_models import CASES, max_relative_error

HERE = Path(__file__).parent
MODELS = HERE / "models"
SCOPING = HERE / "scoping"


@pytest.fixture(scope="module")
def rumoca_fmu(tmp_path_factory):
    out = tmp_path_factory.mktemp("rumoca-fmus")
    built: dict[str, object] = {}

    def build(name: str, sources: Path = MODELS):
        if name not in built:
            built[name] = build_fmu(name, [sources], out, frontend="rumoca")
        return built[name]

    return build


def _simulate(fmu, stop: float, dt: float, output: list[str], **kw):
    return simulate_fmu(
        str(fmu), stop_time=stop, output_interval=dt, relative_tolerance=1e-9, output=output, **kw
    )


# --------------------------------------------------------------------------- the schema


def test_installed_rumoca_is_the_pinned_version():
    assert rf.rumoca_version() == rf.RUMOCA_VERSION


def test_dae_export_has_the_schema_the_converter_reads(tmp_path):
    dae = rf.export_dae([MODELS], "CompilerTests.DeadBand", tmp_path)
    assert dae["schema_version"] == rf.SCHEMA_VERSION == 43
    assert "source_map" not in dae  # stripped (it embeds every source file)
    st = dae["storage"]
    for key in rf.STORAGE_KEYS:
        assert key in st, key
    roles = {v["name"]: v["role"] for v in st["variables"]}
    assert roles == {
        "m": "parameter",
        "k": "parameter",
        "gap": "parameter",
        "F0": "parameter",
        "x": "state",
        "v": "state",
        "F_contact": "output",
    }
    v = next(v for v in st["variables"] if v["name"] == "x")
    assert v["attributes"]["fixed"] == [True]
    assert v["attributes"]["unit"] == "m"
    kinds = {next(iter(n)) for n in st["expressions"]["nodes"]}
    assert kinds <= {"literal", "coordinate", "binary", "unary", "conditional"}
    # the dead band's two relations, each with a root (zero-crossing function)
    assert len(st["relations"]) == 2 and len(st["roots"]) == 2
    ops = {st["expressions"]["nodes"][r["relation"]["expression"]]["binary"]["operator"]
           for r in st["relations"]}
    assert ops == {"greater", "less"}


def test_dangling_node_reference_is_rejected(tmp_path):
    dae = rf.export_dae([MODELS], "CompilerTests.FirstOrder", tmp_path)
    bad = copy.deepcopy(dae)
    nodes = bad["storage"]["expressions"]["nodes"]
    body = next(n["binary"] for n in nodes if "binary" in n)
    body["lhs"] = len(nodes) + 7
    with pytest.raises(BuildError, match="dangling expression reference"):
        rf.validate(bad, "CompilerTests.FirstOrder")
    bad = copy.deepcopy(dae)
    bad["storage"]["variables"][0]["attributes"]["binding"] = -1
    with pytest.raises(BuildError, match="dangling expression reference -1 in attribute"):
        rf.validate(bad, "CompilerTests.FirstOrder")


def test_other_schema_version_is_refused(tmp_path):
    dae = rf.export_dae([MODELS], "CompilerTests.FirstOrder", tmp_path)
    dae["schema_version"] = 44
    with pytest.raises(BuildError, match=r"schema_version 44.*rumoca==0\.10\.2"):
        rf.validate(dae, "CompilerTests.FirstOrder")


def test_rumoca_cache_lives_under_ours_not_in_home(tmp_path, monkeypatch):
    home = tmp_path / "home"
    home.mkdir()
    monkeypatch.setenv("HOME", str(home))
    monkeypatch.delenv("XDG_CACHE_HOME", raising=False)
    monkeypatch.setenv("RAILCOSIM_CACHE", str(tmp_path / "cache"))
    build_fmu("CompilerTests.FirstOrder", [MODELS], tmp_path / "out", frontend="rumoca")
    assert any((tmp_path / "cache" / "rumoca").rglob("*"))
    assert not any(home.rglob("*")), list(home.rglob("*"))
    assert "XDG_CACHE_HOME" not in os.environ  # restored


def test_default_front_end_is_rumoca(monkeypatch):
    from railcosim.compiler.fmu import default_frontend

    monkeypatch.delenv("RAILCOSIM_FRONTEND", raising=False)
    assert default_frontend() == "rumoca"
    monkeypatch.setenv("RAILCOSIM_FRONTEND", "pymoca")
    assert default_frontend() == "pymoca"
    monkeypatch.setenv("RAILCOSIM_FRONTEND", "omc")
    with pytest.raises(BuildError, match="RAILCOSIM_FRONTEND='omc'"):
        default_frontend()


def test_generation_tool_and_cache_key_name_the_front_end(rumoca_fmu, pymoca_fmu):
    result = rumoca_fmu("CompilerTests.FirstOrder")
    md = read_model_description(str(result.fmu))
    assert f"front end rumoca {rf.RUMOCA_VERSION}" in md.generationTool
    md = read_model_description(str(pymoca_fmu("CompilerTests.FirstOrder").fmu))
    assert "front end pymoca 0.12.0" in md.generationTool
    keys = {
        fe: cache_key("CompilerTests.FirstOrder", [MODELS], {"optimize": "O2", "frontend": fe})
        for fe in ("rumoca", "pymoca")
    }
    assert keys["rumoca"] != keys["pymoca"]


def test_unknown_front_end_is_refused(tmp_path):
    with pytest.raises(BuildError, match="unknown front end 'omc'"):
        build_fmu("CompilerTests.FirstOrder", [MODELS], tmp_path, frontend="omc")  # type: ignore[arg-type]


# --------------------------------------------------------------------------- same results


@pytest.fixture(scope="module")
def pymoca_fmu(tmp_path_factory):
    out = tmp_path_factory.mktemp("pymoca-fmus")
    return lambda name: build_fmu(name, [MODELS], out, frontend="pymoca")


@pytest.mark.parametrize("model", sorted(CASES))
def test_pymoca_front_end_still_matches_independent_solution(pymoca_fmu, model):
    """The default front end is rumoca (test_compiled_models); pymoca stays selectable."""
    reference, stop, dt, start = CASES[model]
    result = pymoca_fmu(f"CompilerTests.{model}")
    t = np.linspace(0.0, stop, round(stop / dt) + 1)
    expected = reference(t)
    res = simulate_fmu(
        str(result.fmu),
        stop_time=stop,
        output_interval=dt,
        relative_tolerance=1e-8,
        output=list(expected),
        start_values=start,
    )
    md = read_model_description(str(result.fmu))
    states = {v.derivative.name for v in md.modelVariables if v.derivative is not None}
    for name, values in expected.items():
        err = max_relative_error(res[name], values)
        bound = 1e-6 if name in states else 1e-5
        assert err <= bound, f"{model}: {name} relative error {err:.2e} > {bound:.0e}"


def test_syntax_error_names_file_line_and_column(tmp_path):
    bad = HERE / "bad" / "SyntaxError.mo"
    with pytest.raises(BuildError) as err:
        build_fmu("SyntaxError.Broken", [bad], tmp_path, frontend="rumoca", use_cache=False)
    assert f"{bad}:6:" in str(err.value)


def test_index2_model_is_reduced_and_matches_the_rigid_body(rumoca_fmu):
    """phi1 = phi2 (index 3 with der(phi) = w): index reduction; 2 der(w) = 1, phi = t^2/4."""
    r = rumoca_fmu("CompilerTests.Index2")
    res = _simulate(r.fmu, 2.0, 0.05, ["phi1", "phi2", "w1", "w2"])
    t = res["time"]
    for name in ("phi1", "phi2"):
        assert max_relative_error(res[name], t**2 / 4.0) < 1e-9
    for name in ("w1", "w2"):
        assert max_relative_error(res[name], t / 2.0) < 1e-9


def test_when_reinit_that_pymoca_refused_now_runs(tmp_path):
    """x' = -x, reset to 1 when x < 0.5: x = exp(-(t mod ln 2))."""
    src = tmp_path / "W.mo"
    src.write_text(
        "model W\n  Real x(start=1, fixed=true);\nequation\n  der(x) = -x;\n"
        "  when x < 0.5 then\n    reinit(x, 1);\n  end when;\nend W;\n"
    )
    r = build_fmu("W", [src], tmp_path / "out", frontend="rumoca", use_cache=False)
    res = _simulate(r.fmu, 3.0, 0.01, ["x"])
    t = res["time"]
    phase = np.mod(t, np.log(2.0))
    away = (phase > 1e-6) & (np.log(2.0) - phase > 1e-6)
    assert np.max(np.abs(res["x"][away] - np.exp(-phase[away]))) < 1e-8


# --------------------------------------------------------------------------- item 2


def _x(result, name: str, t: np.ndarray) -> np.ndarray:
    res = _simulate(result.fmu, float(t[-1]), float(t[1] - t[0]), [name])
    return res[name]


T = np.linspace(0.0, 2.0, 41)


def test_nested_modifier_binds_the_enclosing_q(rumoca_fmu):
    """m(i(q = q)): m.i.q = NestedModifier.q = 5 (pymoca bound Holder.q = 2)."""
    r = rumoca_fmu("Scoping.NestedModifier", SCOPING)
    assert max_relative_error(_x(r, "x", T), np.exp(-5.0 * T)) < 1e-7


def test_self_modifier_c_p_equals_p_resolves(rumoca_fmu):
    """c(q = q) in a file: builds (and does not break the other models of the file)."""
    r = rumoca_fmu("Scoping.SelfModifier", SCOPING)
    assert max_relative_error(_x(r, "x", T), np.exp(-3.0 * T)) < 1e-7


def test_outer_parameter_takes_the_inner_value(rumoca_fmu):
    r = rumoca_fmu("Scoping.InnerOuter", SCOPING)
    assert max_relative_error(_x(r, "v", T), 9.81 * T) < 1e-9
    md = read_model_description(str(r.fmu))
    names = {v.name for v in md.modelVariables}
    assert "e.g" not in names  # no separate parameter (pymoca made it 0)


def test_fixed_start_of_a_momentum_state_holds(rumoca_fmu):
    """der(p) with p = m v: p(0) = 4 (pymoca started at 0)."""
    r = rumoca_fmu("Scoping.MomentumState", SCOPING)
    res = _simulate(r.fmu, 2.0, 0.05, ["p", "v"])
    assert max_relative_error(res["p"], 4.0 * np.exp(-T)) < 1e-7
    assert max_relative_error(res["v"], 2.0 * np.exp(-T)) < 1e-7


def test_fixed_start_on_an_algebraic_alias_initializes_the_state(rumoca_fmu):
    """y(start = 3, fixed = true), y = 2 x, x free: x(0) = 1.5."""
    r = rumoca_fmu("Scoping.AliasStart", SCOPING)
    res = _simulate(r.fmu, 2.0, 0.05, ["x", "y"])
    assert max_relative_error(res["x"], 1.5 * np.exp(-T)) < 1e-7
    assert max_relative_error(res["y"], 3.0 * np.exp(-T)) < 1e-7


@pytest.mark.parametrize(
    ("model", "line"),
    [("OverInitialized", "Scoping.mo:60"), ("ConflictingStarts", "Scoping.mo:67")],
)
def test_overdetermined_initialization_is_an_error(tmp_path, model, line):
    with pytest.raises(StructuralError) as err:
        build_fmu(f"Scoping.{model}", [SCOPING], tmp_path, frontend="rumoca", use_cache=False)
    msg = str(err.value)
    assert f"Scoping.{model}" in msg and line in msg and "cannot be solved" in msg


def test_numerically_inconsistent_initialization_is_refused_at_build_time(tmp_path):
    """x1 + x2 = 1 and 2 x1 + 2 x2 = 3: structurally regular, but the matrix of these
    linear initial equations is singular (no solution): refused naming the equations and
    the states (it used to fail only at initialization, and a variant with other numbers
    passed: Newton went to 1e16 and the residual test scaled with it)."""
    with pytest.raises(StructuralError) as err:
        build_fmu("Scoping.InconsistentInitial", [SCOPING], tmp_path, frontend="rumoca",
                  use_cache=False)
    msg = str(err.value)
    assert "Scoping.InconsistentInitial" in msg and "singular" in msg
    assert "x1" in msg and "x2" in msg and "Scoping.mo:" in msg


def test_parameter_without_value_is_an_error_naming_it(tmp_path):
    with pytest.raises(BuildError) as err:
        build_fmu("Scoping.MissingValue", [SCOPING], tmp_path, frontend="rumoca", use_cache=False)
    msg = str(err.value)
    assert "Scoping.mo:84" in msg and "parameter 'k' has no value" in msg
    assert "Scoping.MissingValue" in msg


def test_parameter_fixed_false_is_determined_by_its_initial_equation(rumoca_fmu):
    """k(fixed = false) with k = 2 x(0) = 2: x = exp(-2 t)."""
    r = rumoca_fmu("Scoping.FreeParameter", SCOPING)
    res = _simulate(r.fmu, 2.0, 0.05, ["x", "k"])
    assert max_relative_error(res["x"], np.exp(-2.0 * T)) < 1e-7
    assert np.allclose(res["k"], 2.0, rtol=0, atol=1e-12)


def test_parameter_fixed_false_without_initial_equation_is_an_error(tmp_path):
    """Without an initial equation k would silently keep its start value (0)."""
    with pytest.raises(StructuralError) as err:
        build_fmu("Scoping.FreeParameterWithoutEquation", [SCOPING], tmp_path,
                  frontend="rumoca", use_cache=False)
    msg = str(err.value)
    assert "Scoping.mo:114" in msg and "parameter 'k' has fixed = false" in msg
    assert "no initial equation determines it" in msg
    assert "Scoping.FreeParameterWithoutEquation" in msg


def test_parameter_evaluated_at_build_time_cannot_be_set(rumoca_fmu):
    """rumoca folds some if-branches on parameters: such a parameter is exported as a
    constant, so that setting it fails instead of being silently ignored."""
    r = rumoca_fmu("Scoping.FoldedBranch", SCOPING)
    md = read_model_description(str(r.fmu))
    s = next(v for v in md.modelVariables if v.name == "s")
    assert s.variability == "constant"
    res = _simulate(r.fmu, 1.0, 0.5, ["y"])
    assert np.allclose(res["y"], 2.0)
    with pytest.raises(Exception, match="could not be set: s"):
        _simulate(r.fmu, 1.0, 0.5, ["y"], start_values={"s": 0})


def test_parameter_in_an_if_stays_tunable(rumoca_fmu):
    r = rumoca_fmu("Scoping.ParameterBranch", SCOPING)
    assert max_relative_error(_simulate(r.fmu, 2.0, 0.05, ["x"])["x"], np.exp(-T)) < 1e-7
    res = _simulate(r.fmu, 2.0, 0.05, ["x"], start_values={"mode": 2})
    assert max_relative_error(res["x"], np.exp(T)) < 1e-7


def test_fmu_sources_are_complete(rumoca_fmu):
    r = rumoca_fmu("CompilerTests.DeadBand")
    with zipfile.ZipFile(r.fmu) as zf:
        names = set(zf.namelist())
    assert {"modelDescription.xml", "binaries/linux64/DeadBand.so"} <= names
    assert {"sources/DeadBand.c", "sources/model_casadi.c", "sources/rcs_runtime.c"} <= names


EXPERIMENT_SOURCE = '''package Exp "Experiments of nested classes"
  model Outer "Holds a nested example before its own annotation"
    model Inner "Nested class with an experiment of its own"
      Real z(start = 0, fixed = true) "state [1]";
    equation
      der(z) = 1;
      annotation (experiment(StopTime = 7, Interval = 0.5));
    end Inner;
    Real x(start = 1, fixed = true) "state [1]";
  equation
    der(x) = -x;
    annotation (Documentation(info = "<html>run with experiment(StopTime=99)</html>"),
      experiment(StartTime = 0, StopTime = 3, Tolerance = 1e-7));
  end Outer;
  model Plain "No annotation of its own, a nested one only"
    model Sub "Nested"
      Real y "algebraic [1]";
    equation
      y = 1;
      annotation (experiment(StopTime = 5));
    end Sub;
    Real x(start = 1, fixed = true) "state [1]";
  equation
    der(x) = -x;
  end Plain;
end Exp;
'''


def test_experiment_is_the_class_own_annotation_not_a_nested_or_quoted_one(tmp_path):
    """The experiment annotation of the built class: not the first ``experiment(`` in its
    text (a nested class's annotation or one inside a documentation string)."""
    src = tmp_path / "src"
    src.mkdir()
    (src / "Exp.mo").write_text(EXPERIMENT_SOURCE)
    own = rf._experiment_from_source([src], "Exp.Outer")
    assert own == {"StartTime": 0.0, "StopTime": 3.0, "Tolerance": 1e-7}
    assert rf._experiment_from_source([src], "Exp.Plain") == {}
    assert rf._experiment_from_source([src], "Exp.Outer.Inner") == {
        "StopTime": 7.0,
        "Interval": 0.5,
    }


def test_a_diverged_initialization_is_not_accepted(rumoca_fmu):
    """With a tunable coefficient the singularity is not known at build time: Newton on
    the singular system ends near 1e16 with residuals 1 and 2, which passed when the
    residual tolerance (1e-8 (1 + max|x|)) grew with the run-away solution; now it stops
    growing at 1e3 times the start values' size, and the FMU refuses to initialize."""
    from fmpy import extract

    from .test_fmi_runtime import logging_slave

    r = rumoca_fmu("Scoping.TunableInconsistentInitial", SCOPING)
    md = read_model_description(str(r.fmu))
    slave, messages = logging_slave(extract(str(r.fmu)), md, "diverged")
    with pytest.raises(FMICallException, match="fmi2ExitInitializationMode"):
        slave.init()
    assert any("initialization failed" in m for m in messages), messages
    slave.fmu.freeInstance()
