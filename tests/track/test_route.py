"""Route CSV files: round trip, interpolation, and error messages."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from railcosim.track import (
    Curve,
    RouteFileError,
    Straight,
    Track,
    Transition,
    layout_from_segments,
    read_route_csv,
    write_route_csv,
)


def test_round_trip_reproduces_a_segment_layout(tmp_path: Path) -> None:
    lay = layout_from_segments(
        [
            Straight(40),
            Transition(60),
            Curve(100, radius=750, cant=0.12, direction="right"),
            Transition(60),
            Straight(40),
        ],
        grade=0.003,
    )
    f = write_route_csv(
        tmp_path / "route.csv",
        lay.knots,
        *[
            np.append(q0, q1[-1])
            for q0, q1 in (
                (lay.kappa0, lay.kappa1),
                (lay.cant0, lay.cant1),
                (lay.grade0, lay.grade1),
            )
        ],
    )
    back = read_route_csv(f)
    s = np.linspace(-1.0, lay.length + 1.0, 3001)
    for a, b in zip(lay.evaluate(s), back.evaluate(s), strict=True):
        np.testing.assert_allclose(a, b, atol=1e-15)
    assert back.length == lay.length


def test_linear_interpolation_between_rows_and_permille(tmp_path: Path) -> None:
    f = tmp_path / "r.csv"
    f.write_text(
        "# comment line\ndistance_m,curvature_1_per_m,cant_m,grade_permille\n"
        "0,0,0,0\n\n100,0.002,0.1,5\n"
    )
    track = Track(read_route_csv(f))
    smp = track.sample(np.array([25.0, 100.0, 150.0]))
    np.testing.assert_allclose(smp.kappa, [0.0005, 0.002, 0.002])
    np.testing.assert_allclose(smp.phi, np.arcsin(np.array([0.025, 0.1, 0.1]) / 1.5))
    np.testing.assert_allclose(smp.grade[1:], math.atan(0.005))


def _write(tmp_path: Path, text: str) -> Path:
    f = tmp_path / "bad.csv"
    f.write_text(text)
    return f


@pytest.mark.parametrize(
    ("text", "fragment"),
    [
        (
            "distance,curvature_1_per_m,cant_m,grade\n0,0,0,0\n1,0,0,0\n",
            ":1: bad header 'distance,curvature_1_per_m,cant_m,grade' (column 1 ('distance')); "
            "expected 'distance_m,curvature_1_per_m,cant_m,grade'",
        ),
        ("distance_m,curvature_1_per_m,cant_m\n0,0,0\n1,0,0\n", "(a missing column)"),
        (
            "distance_m,curvature_1_per_m,cant_m,grade\n0,0,0,0\n10,0,0,0\n10,0,0,0\n",
            ":4: column 'distance_m': expected strictly increasing distances, "
            "got 10 after 10 (line 3)",
        ),
        (
            "distance_m,curvature_1_per_m,cant_m,grade\n0,0,0,0\n10,0,abc,0\n",
            ":3: column 'cant_m': expected a number, got 'abc'",
        ),
        (
            "distance_m,curvature_1_per_m,cant_m,grade\n0,0,0,0\n10,0,0\n",
            ":3: expected 4 comma-separated values, got 3",
        ),
        (
            "distance_m,curvature_1_per_m,cant_m,grade\n5,0,0,0\n10,0,0,0\n",
            ":2: column 'distance_m': expected 0 in the first row",
        ),
        ("distance_m,curvature_1_per_m,cant_m,grade\n0,0,0,0\n", "expected at least two data rows"),
        (
            "distance_m,curvature_1_per_m,cant_m,grade\n0,0,0,0\n10,0,1.6,0\n",
            ":3: column 'cant_m': expected |cant| < 1.5 m",
        ),
        ("", "empty route file"),
    ],
)
def test_errors_name_file_line_and_column(tmp_path: Path, text: str, fragment: str) -> None:
    f = _write(tmp_path, text)
    with pytest.raises(RouteFileError) as exc:
        read_route_csv(f)
    msg = str(exc.value)
    assert msg.startswith(str(f))
    assert fragment in msg


def test_missing_file(tmp_path: Path) -> None:
    with pytest.raises(RouteFileError, match="route file not found"):
        read_route_csv(tmp_path / "nope.csv")
