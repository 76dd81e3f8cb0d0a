"""The harness of bench/feature_probes.py: one probe the compiler answers correctly, one
expected-error probe, and the classifications `wrong` (a deliberately wrong reference, an
expected error that is not reported) and `refused`, so that a harness that calls
everything correct fails here."""

from __future__ import annotations

import dataclasses
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "bench"))

import feature_probes as fp  # noqa: E402


@pytest.fixture(scope="module")
def out(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("probes")


def test_every_probe_model_exists_and_every_value_probe_has_a_reference():
    text = fp.PROBES_MO.read_text()
    assert len(fp.PROBES) >= 42
    assert len({p.name for p in fp.PROBES}) == len(fp.PROBES)
    for p in fp.PROBES:
        assert f"model {p.model} " in text, p.model
        assert (p.reference is None) == (p.kind == "expected_error"), p.name
        assert p.kind == "value" or p.names, p.name


def test_a_supported_feature_is_correct(out):
    """ExtendsModifier: x = 0.5 + 2.5 exp(-4 t), far inside the tolerance (1e-6 of 2.5)."""
    o = fp.run_probe(fp.probe_named("ExtendsModifier"), out)
    assert o.outcome == "correct", o.detail
    assert o.signal == "x" and o.error is not None and o.tolerance is not None
    assert o.error < 1e-3 * o.tolerance


def test_a_parameter_without_value_is_a_correct_expected_error(out):
    o = fp.run_probe(fp.probe_named("MissingParameter"), out)
    assert o.kind == "expected_error"
    assert o.outcome == "correct", o.detail
    assert "'k'" in o.detail and "Probes.mo:" in o.detail


def test_a_slightly_wrong_reference_is_classified_wrong(out):
    """The reference's rate 4.0001 instead of 4 moves x by at most 2.5e-4 x 0.25/e = 2.3e-5,
    nine times the tolerance: the harness must notice."""
    base = fp.probe_named("ExtendsModifier")
    probe = dataclasses.replace(
        base, reference=lambda t: {"x": 0.5 + 2.5 * np.exp(-4.0001 * t)}
    )
    o = fp.run_probe(probe, out)
    assert o.outcome == "wrong", o.detail
    assert o.signal == "x" and o.error is not None and o.tolerance is not None
    assert 5 * o.tolerance < o.error < 20 * o.tolerance


def test_an_expected_error_that_builds_and_runs_is_wrong(out):
    base = fp.probe_named("ExtendsModifier")
    probe = dataclasses.replace(base, kind="expected_error", reference=None, names=("x",))
    assert fp.run_probe(probe, out).outcome == "wrong"


def test_refusals_are_flagged_without_a_place_or_when_unexpected():
    probe = fp.probe_named("ExtendsModifier")
    o = fp._refusal(probe, "rumoca failed: something\nmore")
    assert o.outcome == "refused" and o.detail == "rumoca failed: something"
    assert o.flags == ["no place", "unexpected"]
    ok = dataclasses.replace(probe, may_refuse=True)
    assert fp._refusal(ok, "/x/Probes.mo:3: a construct is not supported").flags == []


def test_compare_skips_nan_samples_and_scales_by_the_range():
    probe = dataclasses.replace(
        fp.probe_named("ExtendsModifier"),
        reference=lambda t: {"x": np.where(t > 0.5, np.nan, 10 * t)},
    )
    res = np.zeros(3, dtype=[("time", float), ("x", float)])
    res["time"] = [0.0, 0.5, 1.0]
    res["x"] = [0.0, 5.0 + 4e-6, 99.0]  # the last sample is masked by the reference
    o = fp.compare(probe, res)
    assert o.outcome == "correct" and abs(o.tolerance - 5e-6) < 1e-18
    res["x"][1] = 5.0 + 6e-6
    assert fp.compare(probe, res).outcome == "wrong"
