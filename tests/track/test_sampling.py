"""Track.sample: accuracy against the exact layout, hold beyond the ends, no allocation."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railcosim.track import (
    Curve,
    Straight,
    Track,
    TrackSample,
    Transition,
    layout_from_segments,
    synthesize_alignment,
)


@pytest.fixture
def track() -> Track:
    lay = layout_from_segments(
        [
            Straight(30),
            Transition(45.3),
            Curve(120.7, radius=600, cant=0.13),
            Transition(45.3),
            Straight(30, grade=0.01),
        ]
    )
    return Track(lay, synthesize_alignment("ore_b176_low", 2, track_length_m=lay.length))


def test_grid_sampling_matches_exact_evaluation(track: Track) -> None:
    s = np.random.default_rng(1).uniform(0.0, track.length, 5000)
    smp = track.sample(s)
    ex = track.evaluate_exact(s)
    # geometry: exact on the grid away from slope breaks; bound ds*|jump|/4 there
    np.testing.assert_allclose(smp.kappa, ex["kappa"], atol=0.05 / (600 * 45.3) / 4 + 1e-15)
    np.testing.assert_allclose(smp.phi, ex["phi"], atol=0.05 * 0.13 / 1.5 / 45.3 / 4 + 1e-12)
    np.testing.assert_allclose(smp.y_irr, ex["y_irr"], atol=1e-5)
    far = np.abs(s - (track.length - 30)) > track.ds  # away from the grade step
    np.testing.assert_allclose(smp.grade[far], ex["grade"][far], atol=1e-15)


def test_values_are_held_beyond_the_ends(track: Track) -> None:
    end = track.sample(np.array([track.length]))
    beyond = track.sample(np.array([track.length + 0.01, track.length + 50.0, 1e9]))
    start = track.sample(np.array([0.0]))
    before = track.sample(np.array([-0.01, -10.0, -1e9]))
    for field in ("kappa", "phi", "grade", "y_irr"):
        np.testing.assert_array_equal(getattr(beyond, field), getattr(end, field)[0])
        np.testing.assert_array_equal(getattr(before, field), getattr(start, field)[0])
    assert end.grade[0] == pytest.approx(0.01)
    assert end.y_irr[0] == pytest.approx(track.irregularity.evaluate(track.length), abs=1e-12)


def test_out_buffer_is_filled_in_place(track: Track) -> None:
    buf = track.new_sample(7)
    data_id = id(buf.data)
    s = np.linspace(100.0, 115.0, 7)
    res = track.sample(s, out=buf)
    assert res is buf and id(buf.data) == data_id
    assert np.shares_memory(buf.kappa, buf.data)
    expected = track.sample(s.copy())
    np.testing.assert_array_equal(buf.data, expected.data)
    np.testing.assert_allclose(buf.kappa, 1.0 / 600.0)


def test_ideal_track_has_zero_irregularity() -> None:
    t = Track(layout_from_segments([Straight(10.0)]))
    smp = t.sample(np.array([0.0, 5.0, 20.0]))
    np.testing.assert_array_equal(smp.y_irr, 0.0)
    assert t.length == 10.0
    assert isinstance(smp, TrackSample) and smp.n == 3


def test_grid_spacing_follows_lambda_min() -> None:
    lay = layout_from_segments([Straight(100.0)])
    p = synthesize_alignment("fra_5", 0, wavelength_min_m=1.0)
    assert Track(lay, p).ds <= 1.0 / 40 + 1e-12
    assert math.isclose(Track(lay).ds, 0.05)
