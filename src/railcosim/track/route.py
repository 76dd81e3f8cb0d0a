"""Route files: measured or designed track geometry as a CSV table.

Format (UTF-8, comma separated, one header line)::

    distance_m,curvature_1_per_m,cant_m,grade
    0,0,0,0
    50,0,0,0
    110,0.001,0.15,0.002

- ``distance_m``: arc length s [m], strictly increasing, first row 0;
- ``curvature_1_per_m``: kappa [1/m], > 0 for a left-hand curve;
- ``cant_m``: superelevation h [m], signed like the curvature (> 0 raises
  the right rail), |h| < 1.5 m;
- ``grade``: gradient angle [rad], > 0 uphill. The fourth column may instead
  be ``grade_permille`` [per mille], converted to rad as atan(x / 1000).

Values are interpolated linearly between rows (so a constant-radius curve
needs a row at each end, and a clothoid is exactly one row-to-row span).
Blank lines and lines starting with ``#`` are ignored. Errors name the file,
the line and the column.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from .balance import CONTACT_SPACING_M
from .errors import RouteFileError
from .geometry import Layout

__all__ = ["ROUTE_COLUMNS", "read_route_csv", "write_route_csv"]

#: Required header (the last column may also be ``grade_permille``).
ROUTE_COLUMNS = ("distance_m", "curvature_1_per_m", "cant_m", "grade")


def read_route_csv(path: str | Path, gauge_m: float = CONTACT_SPACING_M) -> Layout:
    """Read a route CSV file into an exact piecewise-linear :class:`Layout`."""
    path = Path(path)
    name = str(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise RouteFileError(name, None, None, "route file not found") from None
    except (OSError, UnicodeDecodeError) as exc:
        raise RouteFileError(name, None, None, f"cannot read route file: {exc}") from None

    rows: list[tuple[int, list[str]]] = []
    for lineno, fields in enumerate(csv.reader(text.splitlines()), start=1):
        if not fields or all(not f.strip() for f in fields) or fields[0].lstrip().startswith("#"):
            continue
        rows.append((lineno, [f.strip() for f in fields]))
    if not rows:
        raise RouteFileError(
            name,
            None,
            None,
            "empty route file; expected the header "
            f"'{','.join(ROUTE_COLUMNS)}' and at least two rows",
        )

    header_line, header = rows[0]
    allowed_last = ("grade", "grade_permille")
    expected = ",".join(ROUTE_COLUMNS)
    if len(header) != 4 or tuple(header[:3]) != ROUTE_COLUMNS[:3] or header[3] not in allowed_last:
        bad = next(
            (
                (i, h)
                for i, h in enumerate(header)
                if i >= 4 or (i < 3 and h != ROUTE_COLUMNS[i]) or (i == 3 and h not in allowed_last)
            ),
            (len(header), None),
        )
        col = f"column {bad[0] + 1} ('{bad[1]}')" if bad[1] is not None else "a missing column"
        raise RouteFileError(
            name,
            header_line,
            None,
            f"bad header '{','.join(header)}' ({col}); expected '{expected}' "
            "(last column 'grade' in rad or 'grade_permille')",
        )
    permille = header[3] == "grade_permille"

    data = rows[1:]
    if len(data) < 2:
        raise RouteFileError(
            name, None, None, f"expected at least two data rows after the header, got {len(data)}"
        )
    values = np.empty((len(data), 4))
    for r, (lineno, fields) in enumerate(data):
        if len(fields) != 4:
            raise RouteFileError(
                name, lineno, None, f"expected 4 comma-separated values, got {len(fields)}"
            )
        for c, field in enumerate(fields):
            try:
                v = float(field)
            except ValueError:
                raise RouteFileError(
                    name, lineno, header[c], f"expected a number, got '{field}'"
                ) from None
            if not math.isfinite(v):
                raise RouteFileError(
                    name, lineno, header[c], f"expected a finite number, got '{field}'"
                )
            values[r, c] = v
        if r == 0 and values[0, 0] != 0.0:
            raise RouteFileError(
                name,
                lineno,
                "distance_m",
                f"expected 0 in the first row (s starts at 0), got {fields[0]}",
            )
        if r > 0 and values[r, 0] <= values[r - 1, 0]:
            raise RouteFileError(
                name,
                lineno,
                "distance_m",
                f"expected strictly increasing distances, got {fields[0]} after "
                f"{values[r - 1, 0]:g} (line {data[r - 1][0]})",
            )
        if abs(values[r, 2]) >= gauge_m:
            raise RouteFileError(
                name, lineno, "cant_m", f"expected |cant| < {gauge_m} m, got {fields[2]}"
            )
        if permille:
            values[r, 3] = math.atan(values[r, 3] / 1000.0)
        if abs(values[r, 3]) >= 0.2:
            raise RouteFileError(
                name,
                lineno,
                header[3],
                f"expected |grade| < 0.2 rad (200 per mille), got {fields[3]}",
            )

    s, k, h, g = values.T
    return Layout(
        start=s[:-1].copy(),
        length_=np.diff(s),
        kappa0=k[:-1].copy(),
        kappa1=k[1:].copy(),
        cant0=h[:-1].copy(),
        cant1=h[1:].copy(),
        grade0=g[:-1].copy(),
        grade1=g[1:].copy(),
        gauge_m=gauge_m,
    )


def write_route_csv(
    path: str | Path,
    distance_m: Sequence[float] | np.ndarray,
    curvature_1_per_m: Sequence[float] | np.ndarray,
    cant_m: Sequence[float] | np.ndarray,
    grade: Sequence[float] | np.ndarray,
) -> Path:
    """Write a route CSV (grade in rad) that :func:`read_route_csv` reads back exactly."""
    path = Path(path)
    cols = [np.asarray(c, dtype=float) for c in (distance_m, curvature_1_per_m, cant_m, grade)]
    if len({len(c) for c in cols}) != 1:
        raise ValueError(
            "write_route_csv: expected columns of equal length, got "
            + ", ".join(str(len(c)) for c in cols)
        )
    with path.open("w", encoding="utf-8", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(ROUTE_COLUMNS)
        for row in zip(*cols, strict=True):
            w.writerow([repr(float(v)) for v in row])
    return path
