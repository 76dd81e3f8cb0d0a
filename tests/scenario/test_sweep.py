"""Sweep files: expansion count, stable names, links, and errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from railcosim.scenario import ScenarioError, load_sweep, load_sweep_cases
from railcosim.track import speed_for_cant_deficiency

from .conftest import SCENARIOS, VALID

SWEEP = """\
base: base.yaml
vary:
  track.segments[2].radius_m: [2000, 500]
  operation.cant_deficiency_mm: [0, 85, 125]
  parameters.vehicle.lambda: [0.15, 0.08]
link: {parameters.steering.lambda: parameters.vehicle.lambda}
labels:
  track.segments[2].radius_m: r
  operation.cant_deficiency_mm: d
  parameters.vehicle.lambda: l
"""


def test_expansion_count_order_names_and_links(write) -> None:
    write("base.yaml", VALID)
    cases = load_sweep(write("sweep.yaml", SWEEP))
    assert len(cases) == 2 * 3 * 2
    names = [n for n, _ in cases]
    assert names[:3] == ["r2000_d0_l0p15", "r2000_d0_l0p08", "r2000_d85_l0p15"]
    assert names[-1] == "r500_d125_l0p08"
    assert len(set(names)) == len(names)
    by_name = dict(cases)
    sc = by_name["r500_d85_l0p08"]
    assert sc.name == "r500_d85_l0p08"
    assert sc.track.segments[2].radius_m == 500.0
    assert sc.parameters["vehicle"]["lambda"] == 0.08
    assert sc.parameters["steering"]["lambda"] == 0.08  # linked
    assert sc.speed_mps == pytest.approx(speed_for_cant_deficiency(500.0, 0.15, 0.085))
    # relative paths still resolve against the base file
    assert sc.system == sc.source.parent / "sys" / "active.ssd"
    assert "name: r500_d85_l0p08" in sc.text  # sweep cases: the validated case as YAML
    # stable: loading again gives the same names in the same order
    assert [n for n, _ in load_sweep(write("sweep2.yaml", SWEEP))] == names


def test_default_labels_and_grouped_fields(write) -> None:
    write("base.yaml", VALID)
    text = """\
    base: base.yaml
    vary:
      operation.cant_deficiency_mm: [40, 105]
      steering.mode, system:
        - [passive, sys/passive.ssd]
        - [active, sys/active.ssd]
    """
    cases = load_sweep_cases(write("sw.yaml", text))
    assert [c.name for c in cases] == [
        "cant_deficiency_mm-40_mode-passive",
        "cant_deficiency_mm-40_mode-active",
        "cant_deficiency_mm-105_mode-passive",
        "cant_deficiency_mm-105_mode-active",
    ]
    first = cases[0]
    assert first.scenario.steering.mode == "passive"
    assert first.scenario.system.name == "passive.ssd"
    assert first.values["steering.mode"] == "passive"


def test_thesis_matrix_has_80_cases() -> None:
    cases = load_sweep_cases(SCENARIOS / "thesis_matrix.yaml")
    assert len(cases) == 80
    names = {c.name: c for c in cases}
    assert len(names) == 80
    c = names["r1000_d85_l0p15_active"]
    assert c.scenario.system.name == "active.ssd"
    assert c.scenario.speed_kmh == pytest.approx(141.0, abs=1.0)
    p = names["r500_d125_l0p08_passive"]
    assert p.scenario.system.name == "passive.ssd"
    assert p.scenario.steering.mode == "passive"
    assert p.scenario.parameters["steering"]["lambda"] == 0.08
    assert p.scenario.stop_time_s == pytest.approx(24.0)
    radii = sorted({c.scenario.track.segments[2].radius_m for c in cases})
    assert radii == [500.0, 1000.0, 1500.0, 2000.0]


@pytest.mark.parametrize(
    ("sweep", "fragment"),
    [
        (
            "base: base.yaml\nvary:\n  track.segments[9].radius_m: [1, 2]\n",
            "sw.yaml:3: vary.track.segments[9].radius_m: track.segments[9]: index out of range, "
            "the base scenario has 5 entries",
        ),
        (
            "base: base.yaml\nvary: {operation.cant_deficiency_mm: [0, -200]}\n",
            "operation.cant_deficiency_mm: expected cant + cant deficiency > 0",
        ),
        (
            "base: base.yaml\nvary: {steering.mode: [passive, semi]}\n",
            "sw.yaml:2: case mode-semi: steering.mode: expected 'passive' or 'active', got 'semi'",
        ),
        ("base: base.yaml\nvary: {a..b: [1]}\n", "expected a dotted field path"),
        (
            "base: base.yaml\nvary: {steering.mode: [active]}\nlink: {x.y: nope}\n",
            "sw.yaml:3: link.x.y: expected one of the varied fields (steering.mode), got 'nope'",
        ),
        ("base: base.yaml\nvary: {steering.mode: []}\n", "vary.steering.mode: expected"),
        (
            "base: base.yaml\nvarry: {steering.mode: [active]}\n",
            "unknown top-level key 'varry'; allowed keys: base, labels, link, prefix, vary",
        ),
        ("base: missing.yaml\nvary: {steering.mode: [active]}\n", "missing.yaml: file not found"),
        (
            "base: base.yaml\nvary: {steering.mode: [active, active]}\n",
            "two cases get the same name 'mode-active'",
        ),
    ],
)
def test_sweep_errors(write, sweep: str, fragment: str) -> None:
    write("base.yaml", VALID)
    f = write("sw.yaml", sweep)
    with pytest.raises(ScenarioError) as exc:
        load_sweep(f)
    assert fragment in str(exc.value)


def test_case_error_names_sweep_case_and_base(write, tmp_path: Path) -> None:
    write("base.yaml", VALID)
    f = write("sw.yaml", "base: base.yaml\nvary:\n  track.segments[2].radius_m: [1000, -5]\n")
    with pytest.raises(ScenarioError) as exc:
        load_sweep(f)
    msg = str(exc.value)
    assert msg.startswith(f"invalid sweep file {f} (1 problem):")
    assert (
        f"{f}:3: case radius_m-m5: track.segments[2].radius_m: expected a number > 0, got -5"
    ) in msg
    # a problem outside the varied fields points at the base file
    write("base2.yaml", VALID.replace("mode: active", "mode: activ"))
    g = write("sw2.yaml", "base: base2.yaml\nvary:\n  master.step_s: [0.001]\n")
    with pytest.raises(ScenarioError) as exc:
        load_sweep(g)
    assert f"{tmp_path / 'base2.yaml'}:18: steering.mode: expected" in str(exc.value)
