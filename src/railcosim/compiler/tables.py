"""The MSL table blocks (``CombiTimeTable``, ``CombiTable1Ds``/``1Dv``) as expressions.

The Modelica Standard Library implements its table blocks with external C functions
(``ModelicaStandardTables_*``) on an external object. The embedded compiler has no C
sources of the library; rumoca evaluates the table object at build time (rows, columns,
smoothness and extrapolation, in the export's ``external_tables``), and this module
writes the interpolation as a CasADi expression of the abscissa instead, following the
documented behaviour of the blocks (MSL 4.1 ``Modelica.Blocks.Types.Smoothness`` and
``Extrapolation``; ``Modelica.Blocks.Sources.CombiTimeTable``):

* rows ``(x_i, y_i)``, ``x`` non-decreasing; a repeated abscissa is a jump: at
  ``x = x_k`` the later row holds (right-continuous);
* inside ``[x_0, x_{n-1})`` the interval ``x_i <= x < x_{i+1}``;
  ``LinearSegments`` interpolates linearly, ``ConstantSegments`` holds ``y_i``;
* outside: ``HoldLastPoint`` holds the first/last row, ``LastTwoPoints`` continues the
  line through the first/last two rows (for both smoothness kinds), ``Periodic`` repeats
  ``[x_0, x_{n-1}]`` (``x_0 + (x - x_0) mod T``), ``NoExtrapolation`` is an error (an
  assertion of the model);
* a table of one row is constant.

The Akima and monotone spline kinds (``ContinuousDerivative``,
``MonotoneContinuousDerivative1/2``, ``ModifiedContinuousDerivative``) are refused by
the caller, as are tables read from files and the 2-D table.

Interval tests are plain comparisons (no events) unless the caller passes a ``switch``
factory: then each breakpoint in ``events`` is an event switch (``x >= x_k``), located by
the runtime, as the time events of ``CombiTimeTable``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import casadi as ca

LINEAR, AKIMA, CONSTANT, FRITSCH_BUTLAND, STEFFEN, MAKIMA = 1, 2, 3, 4, 5, 6
HOLD, LAST_TWO, PERIODIC, NO_EXTRAPOLATION = 1, 2, 3, 4
SMOOTHNESS = {1: "LinearSegments", 2: "ContinuousDerivative", 3: "ConstantSegments",
              4: "MonotoneContinuousDerivative1", 5: "MonotoneContinuousDerivative2",
              6: "ModifiedContinuousDerivative"}
EXTRAPOLATION = {1: "HoldLastPoint", 2: "LastTwoPoints", 3: "Periodic", 4: "NoExtrapolation"}
SUPPORTED_SMOOTHNESS = (LINEAR, CONSTANT)


@dataclass(frozen=True)
class Table:
    """One table object: its rows, the table columns of its outputs (1-based, the first
    column being the abscissa), and its interpolation settings."""

    rows: tuple[tuple[float, ...], ...]
    columns: tuple[int, ...]
    smoothness: int
    extrapolation: int

    @property
    def abscissa(self) -> list[float]:
        return [r[0] for r in self.rows]

    def ordinate(self, icol: int) -> list[float]:
        """Values of output ``icol`` (1-based index into ``columns``)."""
        col = self.columns[icol - 1] - 1
        return [r[col] for r in self.rows]

    def jumps(self) -> list[float]:
        """Abscissae where the table is discontinuous: a repeated abscissa, and every
        breakpoint after the first for constant segments."""
        xs = self.abscissa
        if self.smoothness == CONSTANT:
            return sorted(set(xs[1:]))
        return sorted({xs[k] for k in range(1, len(xs)) if xs[k] == xs[k - 1]})

    def problem(self) -> str | None:
        """Why this table cannot be evaluated here (None: it can)."""
        if not self.rows or len(self.rows[0]) < 2:
            return "an empty table"
        if self.smoothness not in SUPPORTED_SMOOTHNESS:
            name = SMOOTHNESS.get(self.smoothness, str(self.smoothness))
            return (f"table smoothness {name} (only LinearSegments and ConstantSegments "
                    "are supported)")
        if self.extrapolation not in EXTRAPOLATION:
            return f"table extrapolation {self.extrapolation}"
        xs = self.abscissa
        if any(b < a for a, b in zip(xs, xs[1:], strict=False)):
            return "a table whose first column is not non-decreasing"
        if any(xs[k] == xs[k + 1] == xs[k + 2] for k in range(len(xs) - 2)):
            return "a table with an abscissa repeated more than twice"
        if any(not 1 <= c <= len(self.rows[0]) for c in self.columns):
            return f"table columns {list(self.columns)} outside 1..{len(self.rows[0])}"
        if self.extrapolation == PERIODIC and len(xs) > 1 and xs[-1] == xs[0]:
            return "a periodic table of period 0"
        return None


def _line(x: Any, x0: float, x1: float, y0: float, y1: float) -> Any:
    """The line through (x0, y0), (x1, y1) at x; y1 if the abscissae coincide."""
    if x1 == x0:
        return ca.SX(y1)
    return y0 + (y1 - y0) * (x - x0) / (x1 - x0)


def value(table: Table, icol: int, x: Any,
          switch: Callable[[float], Any] | None = None,
          events: frozenset[float] = frozenset()) -> tuple[Any, Any | None]:
    """Output ``icol`` of ``table`` at ``x`` (an SX); and, for ``NoExtrapolation``, the
    condition (an SX, >= 0.5 when true) that ``x`` lies in the table range, else None.

    ``switch(x_k)`` returns an event switch that is 1 where ``x >= x_k``; it is used for
    the breakpoints in ``events`` (others are plain comparisons)."""
    xs, ys = table.abscissa, table.ordinate(icol)
    n = len(xs)
    if n == 1:
        return ca.SX(ys[0]), None

    def at_least(xk: float) -> Any:  # 1 where x >= xk
        if switch is not None and xk in events:
            return switch(xk)
        return x >= xk

    if table.extrapolation == PERIODIC:
        period = xs[-1] - xs[0]
        x = xs[0] + (x - xs[0]) - ca.floor((x - xs[0]) / period) * period
        at_least_inner: Callable[[float], Any] = lambda xk: x >= xk  # noqa: E731
    else:
        at_least_inner = at_least

    # inside: fold the intervals from the last one down (zero-length intervals skipped:
    # the comparison with the repeated abscissa selects the later row)
    intervals = [k for k in range(n - 1) if xs[k + 1] > xs[k]]
    if not intervals:  # every abscissa equal: the last row
        inside: Any = ca.SX(ys[-1])
    else:
        def segment(k: int) -> Any:
            if table.smoothness == CONSTANT:
                return ca.SX(ys[k])
            return _line(x, xs[k], xs[k + 1], ys[k], ys[k + 1])

        inside = segment(intervals[-1])
        for k in reversed(intervals[:-1]):
            inside = ca.if_else(at_least_inner(xs[k + 1]), inside, segment(k))
        # a jump at the start of the last interval's left end is covered by the fold; a
        # constant table holds its last row from the last abscissa on
        if table.smoothness == CONSTANT:
            inside = ca.if_else(at_least_inner(xs[-1]), ca.SX(ys[-1]), inside)
    if table.extrapolation == PERIODIC:
        return inside, None

    if table.extrapolation == HOLD:
        left, right = ca.SX(ys[0]), ca.SX(ys[-1])
    else:  # LastTwoPoints, and NoExtrapolation (its value outside is never used)
        left = _line(x, xs[0], xs[1], ys[0], ys[1])
        if xs[1] == xs[0]:
            left = ca.SX(ys[0])
        right = _line(x, xs[-2], xs[-1], ys[-2], ys[-1])
    out = ca.if_else(at_least(xs[-1]), right, ca.if_else(at_least(xs[0]), inside, left))
    if table.extrapolation == NO_EXTRAPOLATION:
        return out, ca.logic_and(x >= xs[0], x <= xs[-1])
    return out, None
