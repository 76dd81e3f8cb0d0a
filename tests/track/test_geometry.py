"""Track geometry: transitions, curvature/cant ramps, heading, signs, errors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from railcosim.track import (
    Curve,
    Straight,
    Track,
    TrackError,
    Transition,
    layout_from_segments,
)

R, H, LS, LT, LC = 1000.0, 0.150, 50.0, 80.0, 200.0


def _layout(direction: str = "left"):
    return layout_from_segments(
        [
            Straight(LS),
            Transition(LT),
            Curve(LC, radius=R, cant=H, direction=direction),
            Transition(LT),
            Straight(LS),
        ]
    )


def test_length_and_knots() -> None:
    lay = _layout()
    assert lay.length == pytest.approx(2 * LS + 2 * LT + LC)
    np.testing.assert_allclose(lay.knots, [0, 50, 130, 330, 410, 460])


def test_linear_ramps_through_transition() -> None:
    lay = _layout()
    s = np.linspace(LS, LS + LT, 101)
    kappa, cant, grade = lay.evaluate(s)
    xi = (s - LS) / LT
    np.testing.assert_allclose(kappa, xi / R, atol=1e-15)
    np.testing.assert_allclose(cant, xi * H, atol=1e-15)
    np.testing.assert_array_equal(grade, 0.0)
    # exit transition ramps down again
    s = np.linspace(LS + LT + LC, LS + 2 * LT + LC, 101)
    kappa, cant, _ = lay.evaluate(s)
    xi = 1.0 - (s - (LS + LT + LC)) / LT
    np.testing.assert_allclose(kappa, xi / R, atol=1e-15)
    np.testing.assert_allclose(cant, xi * H, atol=1e-15)


def test_curvature_and_cant_continuous_on_the_sampling_grid() -> None:
    track = Track(_layout(), ds=0.05)
    s = np.arange(-5.0, track.length + 5.0, 0.01)
    smp = track.sample(s)
    # the largest slope is 1/(R LT) for kappa, H/(G LT) for phi: the step between
    # neighbours must not exceed slope * 0.01 m (no jumps anywhere)
    assert np.max(np.abs(np.diff(smp.kappa))) <= 1.0 / (R * LT) * 0.01 * (1 + 1e-9)
    dphi_max = np.max(np.abs(np.diff(smp.phi)))
    assert dphi_max <= (math.asin(H / 1.5) / LT) * 0.01 * 1.01
    # in the curve body: constant values
    mid = track.sample(np.array([LS + LT + 1.0, LS + LT + LC / 2, LS + LT + LC - 1.0]))
    np.testing.assert_allclose(mid.kappa, 1.0 / R, rtol=1e-12)
    np.testing.assert_allclose(mid.phi, math.asin(H / 1.5), rtol=1e-12)


def test_heading_change_equals_analytic_value() -> None:
    # straight-transition-curve-transition-straight: each clothoid turns by
    # LT / (2 R), the circular arc by LC / R
    lay = _layout()
    expected = (LC + LT) / R
    assert lay.heading(lay.length) == pytest.approx(expected, rel=1e-12)
    # heading at the end of the entry clothoid: LT / (2R); mid-clothoid: x^2 / (2 R LT)
    assert lay.heading(LS + LT) == pytest.approx(LT / (2 * R), rel=1e-12)
    assert lay.heading(LS + LT / 2) == pytest.approx((LT / 2) ** 2 / (2 * R * LT), rel=1e-12)
    # and the integral of the sampled curvature (trapezoid on a fine grid)
    track = Track(lay, ds=0.05)
    s = np.linspace(0.0, track.length, 200001)
    k = track.sample(s).kappa
    assert np.sum(0.5 * (k[1:] + k[:-1]) * np.diff(s)) == pytest.approx(expected, rel=1e-6)


def test_right_hand_curve_has_negative_curvature_and_cant_angle() -> None:
    track = Track(_layout("right"))
    smp = track.sample(np.array([LS + LT + LC / 2]))
    assert smp.kappa[0] == pytest.approx(-1.0 / R)
    assert smp.phi[0] == pytest.approx(-math.asin(H / 1.5))
    assert _layout("right").heading(2 * LS + 2 * LT + LC) == pytest.approx(-(LC + LT) / R)


def test_reverse_curve_through_one_transition() -> None:
    lay = layout_from_segments(
        [
            Curve(100, radius=500, cant=0.1),
            Transition(60),
            Curve(100, radius=800, cant=0.05, direction="right"),
        ]
    )
    kappa, cant, _ = lay.evaluate(np.array([100.0, 130.0, 160.0]))
    np.testing.assert_allclose(kappa, [1 / 500, 0.5 * (1 / 500 - 1 / 800), -1 / 800])
    np.testing.assert_allclose(cant, [0.1, 0.025, -0.05])


def test_grade_default_and_per_segment() -> None:
    lay = layout_from_segments([Straight(100), Straight(100, grade=0.004)], grade=-0.001)
    _, _, grade = lay.evaluate(np.array([50.0, 150.0]))
    np.testing.assert_allclose(grade, [-0.001, 0.004])


@pytest.mark.parametrize(
    ("segments", "fragment"),
    [
        ([Straight(0.0)], "segment 0 (straight): length: expected a finite length > 0 m"),
        (
            [Straight(10), Curve(10, radius=-300)],
            "segment 1 (curve): radius: expected a radius > 0",
        ),
        ([Curve(10, radius=300, cant=2.0)], "segment 0 (curve): cant: expected 0 <= cant < 1.5"),
        ([Straight(1), Transition(5), Transition(5)], "segment 2 (transition): follows another"),
        ([Curve(10, radius=300, direction="up")], "direction: expected 'left' or 'right'"),
        ([], "expected at least one segment"),
    ],
)
def test_layout_errors_name_segment_field_and_expectation(segments, fragment: str) -> None:
    with pytest.raises(TrackError, match=None) as exc:
        layout_from_segments(segments)
    assert fragment in str(exc.value)
