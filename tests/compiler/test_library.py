"""Libraries from MODELICAPATH / --library, and the conformance bench on a library of our own.

The library under tests/compiler/library/libs is ours: ``TinyLib 1.2.0`` (a structured package
in a versioned folder; its ``uses`` annotation names TinyBase) and ``TinyBase.mo`` (a
single-file library). Expected values are the closed-form solutions of the first-order
lag T y' = k u - y (written out here, not taken from the compiler).
"""

from __future__ import annotations

import csv
import os
import subprocess
import sys
from pathlib import Path

import fmpy
import numpy as np
import pytest

from railcosim.cli import main
from railcosim.compiler import BuildError, build_fmu, conformance
from railcosim.compiler.library import find_library, library_path, library_root, resolve_libraries

HERE = Path(__file__).resolve().parent
LIBS = HERE / "library" / "libs"
USER = HERE / "library" / "user"
ROOT = HERE.parents[1]
BENCH = ROOT / "bench" / "msl_conformance.py"


@pytest.fixture
def no_modelicapath(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("MODELICAPATH", raising=False)


def _pkg(folder: Path, name: str) -> Path:
    folder.mkdir(parents=True)
    (folder / "package.mo").write_text(f"package {name}\nend {name};\n")
    return folder


def test_lookup_rules_of_the_library_path(tmp_path, monkeypatch):
    a, b = tmp_path / "a", tmp_path / "b"
    _pkg(a / "L 1.0.0", "L")
    _pkg(a / "L 1.10.0", "L")  # 1.10 > 1.9 > 1.0 (numeric, not text, order)
    _pkg(a / "L 1.9.0", "L")
    b.mkdir()
    (b / "L.mo").write_text("package L\nend L;\n")
    (b / "F.mo").write_text("package F\nend F;\n")
    assert find_library("L", [a]).path == a / "L 1.10.0"
    assert find_library("L", [a]).version == "1.10.0"
    assert find_library("L", [b, a]).path == b / "L.mo"  # first directory wins
    _pkg(a / "L", "L")
    assert find_library("L", [a]).path == a / "L"  # unversioned wins in its directory
    assert find_library("F", [a]) is None
    assert find_library("F", [a, b]).path == b / "F.mo"
    # a --library that is itself a library provides exactly that library
    assert find_library("L", [a / "L 1.0.0"]).path == a / "L 1.0.0"
    assert find_library("F", [a / "L 1.0.0"]) is None
    # MODELICAPATH comes after the --library directories, split by os.pathsep
    monkeypatch.setenv("MODELICAPATH", os.pathsep.join([str(b), str(a)]))
    assert library_path([a / "L 1.0.0"]) == [a / "L 1.0.0", b, a]


def test_library_roots_never_expose_a_second_copy_of_a_project_class(tmp_path):
    libs = tmp_path / "libs"
    _pkg(libs / "L", "L")
    _pkg(libs / "V 2.0", "V")
    (libs / "P.mo").write_text("package P\nend P;\n")  # an old copy of the project's P
    lib = find_library("L", [libs])
    assert library_root(lib, tmp_path / "cache", set()) == libs.resolve()
    own = library_root(lib, tmp_path / "cache", {"P"})  # the project declares P
    assert own != libs.resolve()
    assert sorted(p.name for p in own.iterdir()) == ["L"]
    assert (own / "L").resolve() == (libs / "L").resolve()
    versioned = library_root(find_library("V", [libs]), tmp_path / "cache", set())
    assert sorted(p.name for p in versioned.iterdir()) == ["V"]  # plain name for rumoca
    assert (versioned / "V" / "package.mo").read_text().startswith("package V")


def test_uses_annotation_brings_in_the_libraries_a_library_needs(no_modelicapath):
    libs = resolve_libraries([USER / "UseTiny.mo"], [USER], [LIBS], "UseTiny")
    assert [(lib.name, lib.path.name, lib.version) for lib in libs] == [
        ("TinyBase", "TinyBase.mo", ""),
        ("TinyLib", "TinyLib 1.2.0", "1.2.0"),
    ]


def test_user_model_imports_a_library_class_from_modelicapath(tmp_path, monkeypatch):
    monkeypatch.setenv("MODELICAPATH", str(LIBS))
    result = build_fmu("UseTiny", [USER], tmp_path / "out")
    res = fmpy.simulate_fmu(
        str(result.fmu), stop_time=1.0, output_interval=0.01, output=["lag.y"]
    )
    exact = np.exp(-res["time"] / 0.25)  # T = 0.25 s, y0 = 1, u = 0
    assert np.max(np.abs(res["lag.y"] - exact)) < 1e-6
    md = fmpy.read_model_description(str(result.fmu))
    units = {v.name: v.unit or (v.declaredType and v.declaredType.unit) for v in md.modelVariables}
    assert units["lag.T"] == "s"  # from the type TinyBase.SI.Time of the other library


def test_cli_library_option(tmp_path, capsys, no_modelicapath):
    code = main(["build", "UseTiny", "--modelica", str(USER), "--library", str(LIBS),
                 "--out", str(tmp_path / "out")])
    assert code == 0, capsys.readouterr().err
    assert (tmp_path / "out" / "UseTiny.fmu").is_file()


def test_a_library_that_is_not_found_is_an_error_naming_it(tmp_path, no_modelicapath):
    with pytest.raises(BuildError) as err:
        build_fmu("UseTiny", [USER], tmp_path / "out")
    msg = str(err.value)
    assert "TinyLib" in msg
    assert f"{USER / 'UseTiny.mo'}:" in msg


def test_a_missing_library_only_matters_for_the_classes_the_model_uses(tmp_path, no_modelicapath):
    """A file beside the model that refers to a library not on the path does not stop the
    build of a model that does not use it; a model that uses it (directly or through a
    class of another file) is still refused, naming that file and line."""
    src = tmp_path / "src"
    src.mkdir()
    (src / "Lone.mo").write_text(
        'model Lone "Decay, uses nothing else"\n'
        '  Real x(start = 1, fixed = true) "state [1]";\n'
        "equation\n  der(x) = -x;\nend Lone;\n"
    )
    (src / "Other.mo").write_text(
        'model Other "Needs a library that is not installed"\n'
        '  NoSuchLib.Blocks.Gain g "from the missing library";\n'
        "end Other;\n"
    )
    (src / "Front.mo").write_text(
        'model Front "Uses Other"\n  Other o "component of the class that needs NoSuchLib";\n'
        "end Front;\n"
    )
    fmu = build_fmu("Lone", [src], tmp_path / "out").fmu
    res = fmpy.simulate_fmu(str(fmu), stop_time=1.0, output_interval=0.5, output=["x"])
    assert res["x"][-1] == pytest.approx(np.exp(-1.0), rel=1e-5)
    for name in ("Other", "Front"):
        with pytest.raises(BuildError) as err:
            build_fmu(name, [src], tmp_path / "out")
        assert f"{src / 'Other.mo'}:2: class 'NoSuchLib'" in str(err.value), name


def test_a_missing_library_directory_is_an_error(tmp_path, no_modelicapath):
    with pytest.raises(BuildError, match=r"--library .*nowhere: no such directory"):
        build_fmu("UseTiny", [USER], tmp_path / "out", libraries=[tmp_path / "nowhere"])


def test_the_model_may_be_a_library_class(tmp_path, no_modelicapath):
    result = build_fmu("TinyLib.Examples.Step", [], tmp_path / "out", libraries=[LIBS])
    md = fmpy.read_model_description(str(result.fmu))
    assert md.modelName == "TinyLib.Examples.Step"
    exp = md.defaultExperiment  # from the class's experiment annotation
    assert (float(exp.stopTime), float(exp.tolerance)) == (2.0, 1e-8)


def test_discover_examples_takes_non_partial_classes_with_an_experiment():
    examples = conformance.discover_examples(LIBS / "TinyLib 1.2.0")
    assert [e.name for e in examples] == ["TinyLib.Examples.Step"]
    ex = examples[0]
    assert ex.experiment == {"StartTime": 0.0, "StopTime": 2.0, "Interval": 0.01,
                             "Tolerance": 1e-8}
    assert ex.file == LIBS / "TinyLib 1.2.0" / "Examples" / "package.mo"


def test_discovery_is_not_fooled_by_partial_application_or_record_extends(tmp_path):
    """``function f(a = 1)`` (a function partial application) and ``redeclare record
    extends S`` (defines S, ends with ``end S;``) must not open classes of their own."""
    (tmp_path / "package.mo").write_text(
        'package L "lib"\n package Examples "ex"\n'
        '  model A "uses a partial application"\n'
        "   function f \"f\" input Real x; output Real y; algorithm y := x; end f;\n"
        "   Real z = solve(function f(x = 1), Modelica.Math.g(function L.h(k = 2)));\n"
        "   annotation(experiment(StopTime = 2));\n  end A;\n"
        '  package Medium "medium"\n   redeclare record extends State "s" Real p; end State;\n'
        "  end Medium;\n"
        '  model B "after the record"\n   annotation(experiment(StopTime = 3));\n  end B;\n'
        " end Examples;\nend L;\n"
    )
    found = {e.name: e.stop for e in conformance.discover_examples(tmp_path)}
    assert found == {"L.Examples.A": 2.0, "L.Examples.B": 3.0}


def test_compare_signal_uses_the_range_and_skips_event_instants():
    t = np.linspace(0.0, 1.0, 101)
    r = 10.0 + np.sin(2 * np.pi * t)  # range 2: tolerance 2e-3
    ok = conformance.compare_signal("x", t, r, t, r + 1.9e-3, 0.01)
    assert ok.ok and ok.tolerance == pytest.approx(2e-3)
    bad = conformance.compare_signal("x", t, r, t, r + 2.1e-3 * (t > 0.5), 0.01)
    assert not bad.ok and bad.at_time > 0.5
    # a jump at t = 0.505 (two reference rows at that time): samples next to it are skipped
    t_ref = np.sort(np.append(t, [0.505, 0.505]))
    r_ref = np.where(t_ref < 0.505, 0.0, 1.0)
    r_ref[np.flatnonzero(t_ref == 0.505)[1]] = 1.0
    t_sim = np.linspace(0.0, 1.0, 1001)
    s = np.where(t_sim < 0.505, 0.0, 1.0)
    chk = conformance.compare_signal("j", t_ref, r_ref, t_sim, s, 0.01)
    assert chk.ok, chk
    late = conformance.compare_signal("j", t_ref, r_ref, t_sim, np.where(t_sim < 0.6, 0, 1.0),
                                      0.01)
    assert not late.ok  # a jump in the wrong place is found


def test_coarse_output_grid_fails_a_fast_transient_that_the_reference_grid_passes(tmp_path):
    """Why the bench simulates on the reference's own grid (``creation.txt``).

    A spring-damper transient like the one in ``Blocks.Examples.PID_Controller``
    (``x = exp(-zeta w t) sin(w_d t)``, w = 70.7 rad/s, zeta = 0.35) sampled *exactly* on a
    grid ten times coarser than the reference's (500 instead of 5000 intervals) fails the
    1e-3-of-range check through linear interpolation alone; on the reference grid the same
    exact values pass. The MAP-LIB references use 5000 intervals and tolerance 1e-6 when
    the annotation gives none.
    """
    w, zeta = 70.7, 0.35
    wd = w * np.sqrt(1 - zeta**2)

    def exact(t: np.ndarray) -> np.ndarray:
        return np.exp(-zeta * w * t) * np.sin(wd * t)

    t_ref = np.linspace(0.0, 4.0, 5001)
    coarse = np.linspace(0.0, 4.0, 501)
    bad = conformance.compare_signal("x", t_ref, exact(t_ref), coarse, exact(coarse), 0.008)
    assert not bad.ok and bad.max_error > 5 * bad.tolerance
    good = conformance.compare_signal("x", t_ref, exact(t_ref), t_ref, exact(t_ref), 0.0008)
    assert good.ok and good.max_error < 1e-12
    folder = tmp_path / "A" / "Examples" / "B"
    folder.mkdir(parents=True)
    (folder / "creation.txt").write_text(
        'modelName="A.Examples.B"\nStartTime=0\nStopTime=4 // from model\n'
        "Interval=0.0008 // (stopTime-startTime)/5000\n"
        "Tolerance=1e-06 // used default, because no tolerance annotation in model\n"
    )
    assert conformance.reference_settings(tmp_path, "A.Examples.B") == {
        "StartTime": 0.0, "StopTime": 4.0, "Interval": 0.0008, "Tolerance": 1e-6
    }
    assert conformance.reference_settings(tmp_path, "A.Examples.Missing") == {}


def _tiny_reference(root: Path, signals: str, header: str) -> conformance.Reference:
    """A reference folder A/Examples/B with the given comparisonSignals.txt and CSV
    header (two rows, x = 1 and 2 at t = 0 and 0.5), read back."""
    folder = root / "A" / "Examples" / "B"
    folder.mkdir(parents=True)
    (folder / "comparisonSignals.txt").write_text(signals)
    (folder / "B.csv").write_text(f"{header}\n0,1\n0.5,2\n")
    return conformance.read_reference(root, "A.Examples.B")


def test_reference_time_column_may_be_capitalised(tmp_path):
    ref = _tiny_reference(tmp_path, "time\nx\n", '"Time","x"')
    assert ref.time.tolist() == [0.0, 0.5] and ref.columns["x"].tolist() == [1.0, 2.0]


def test_commented_out_comparison_signals_are_not_compared(tmp_path):
    """MAP-LIB comments a signal out with "//" (Clocked HoldWithDAeffects1)."""
    ref = _tiny_reference(tmp_path, "time\nx\n// y\n", '"time","x"')
    assert ref.signals == ["x"]


def _write_reference(root: Path, scale: float) -> None:
    folder = root / "TinyLib" / "Examples" / "Step"
    folder.mkdir(parents=True)
    (folder / "comparisonSignals.txt").write_text("time\nlag.y\n")
    # the settings the reference tool used (MAP-LIB's creation.txt): finer than the annotation
    (folder / "creation.txt").write_text(
        "[ResultCreationLog]\n// Experiment settings (standardized annotation)\nStartTime=0\n"
        "StopTime=2 // from model\nInterval=0.005 // used annotation from model, multiplied "
        "by 0.5\nTolerance=1e-09 // used annotation from model, multiplied by 0.1\n"
    )
    t = np.linspace(0.0, 2.0, 401)  # on the reference's output grid (Interval = 0.005 s)
    y = scale * 2.0 * (1.0 - np.exp(-t / 0.5))  # k u = 2, T = 0.5 s, y0 = 0
    with (folder / "Step.csv").open("w", newline="") as fh:
        w = csv.writer(fh, quoting=csv.QUOTE_NONNUMERIC)
        w.writerow(["time", "lag.y"])
        w.writerows(zip(t.tolist(), y.tolist(), strict=True))


@pytest.mark.parametrize(("scale", "verdict"), [(1.0, "1/1 verified"), (1.01, "0/1 verified")])
def test_conformance_bench_on_a_library_of_our_own(tmp_path, scale, verdict, no_modelicapath):
    ref = tmp_path / "ref"
    _write_reference(ref, scale)
    out = tmp_path / "result.json"
    proc = subprocess.run(
        [sys.executable, str(BENCH), str(LIBS), str(ref), "--package", "TinyLib",
         "--json", str(out), "--timeout", "600"],
        capture_output=True, text=True, check=False, cwd=tmp_path,
        env={**os.environ, "RAILCOSIM_CACHE": str(tmp_path / "cache")},
    )
    assert proc.returncode == 0, proc.stderr
    assert f"score: {verdict}" in proc.stdout
    import json

    data = json.loads(out.read_text())
    (row,) = data["results"]
    assert row["name"] == "TinyLib.Examples.Step"
    # simulated over the reference's own settings, not the annotation's (0.01 s, 1e-8)
    assert row["experiment"]["Interval"] == 0.005
    assert row["experiment"]["Tolerance"] == 1e-9
    if scale == 1.0:
        assert row["stage"] == "ok"
        assert row["signals"][0]["max_error"] < 1e-5
    else:
        assert row["stage"] == "verify"
        assert data["summary"]["reasons"] == {"signal outside tolerance": 1}
        assert "lag.y" in row["message"]


def test_pymoca_front_end_refuses_libraries_instead_of_parsing_them(tmp_path, no_modelicapath):
    with pytest.raises(BuildError, match=r"pymoca front end does not load libraries .*TinyLib"):
        build_fmu("UseTiny", [USER], tmp_path / "out", libraries=[LIBS], frontend="pymoca")
