"""Tolerance tubes around a reference trace (pure numpy, no files).

A :class:`Tube` ``(abs_tol, rel_tol, dt)`` around the reference samples
``(t_i, r_i)`` is, at each reference time ``t_i``::

    env_lo(t_i) = min  r(s),  env_hi(t_i) = max r(s)   over s in [t_i - dt, t_i + dt]
    w(t_i)      = abs_tol + rel_tol * max |r(s)|        over the same window
    lower(t_i)  = env_lo(t_i) - w(t_i),  upper(t_i) = env_hi(t_i) + w(t_i)

where ``r(s)`` is the reference interpolated linearly (so the window's edges
count as well as the samples inside it; the window is clipped to the
reference's time span). ``dt = 0`` gives the plain pointwise tube
``|x - r| <= abs_tol + rel_tol * |r|``. With ``dt > 0`` the tube tolerates a
time shift of up to ``dt`` of the whole trace: any ``x(t) = r(t + s)`` with
``|s| <= dt`` lies inside the envelope, which is what keeps tubes of
oscillating signals narrow in amplitude yet robust to a small phase drift.
The window is clipped to the reference's time span: within ``dt`` of either
end the reference cannot know the values beyond it, so there a shifted run
is checked against the part of the window that exists. The golden runs start
in equilibrium, so in practice only their last ``dt`` seconds are affected.

A sample ``x_i`` of the run (interpolated onto ``t_i``) passes if it is
finite and ``lower_i <= x_i <= upper_i``. Its *normalised deviation* is the
distance outside the envelope in units of the widening::

    dev_i = max(env_lo_i - x_i, x_i - env_hi_i, 0) / w_i

so ``dev <= 1`` passes, ``dev = 0`` means inside the reference's own
min/max over the window, and NaN/Inf gives ``dev = inf``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = ["Tube", "TubeBounds", "deviation", "tube_bounds"]

FloatArray = NDArray[np.float64]


@dataclass(frozen=True)
class Tube:
    """Tube parameters of one signal: ``abs_tol`` (> 0, signal units), ``rel_tol``
    (>= 0, fraction of the reference magnitude), ``dt`` (>= 0 s, time-shift tolerance).
    ``why`` is free text documenting the choice (kept in golden.json)."""

    abs_tol: float
    rel_tol: float = 0.0
    dt: float = 0.0
    why: str = ""

    def __post_init__(self) -> None:
        for name, low, strict in (
            ("abs_tol", 0.0, True),
            ("rel_tol", 0.0, False),
            ("dt", 0.0, False),
        ):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float):
                raise ValueError(f"tube {name} must be a number, got {value!r}")
            if not math.isfinite(value) or (value <= low if strict else value < low):
                relation = ">" if strict else ">="
                raise ValueError(f"tube {name} must be finite and {relation} {low}, got {value!r}")
        if not isinstance(self.why, str):
            raise ValueError(f"tube why must be a string, got {self.why!r}")

    def to_json(self) -> dict[str, float | str]:
        return asdict(self)

    @classmethod
    def from_json(cls, data: object, where: str) -> Tube:
        """Tube from its golden.json form; ``where`` prefixes error messages."""
        if not isinstance(data, dict):
            raise ValueError(
                f"{where}: expected an object {{abs_tol, rel_tol, dt, why}}, got {data!r}"
            )
        unknown = sorted(set(data) - {"abs_tol", "rel_tol", "dt", "why"})
        if unknown:
            raise ValueError(f"{where}: unknown keys {unknown}; expected abs_tol, rel_tol, dt, why")
        if "abs_tol" not in data:
            raise ValueError(f"{where}: missing abs_tol (a number > 0)")
        try:
            return cls(
                abs_tol=data["abs_tol"],
                rel_tol=data.get("rel_tol", 0.0),
                dt=data.get("dt", 0.0),
                why=data.get("why", ""),
            )
        except ValueError as exc:
            raise ValueError(f"{where}: {exc}") from None


@dataclass(frozen=True)
class TubeBounds:
    """The tube evaluated at the reference times (arrays of equal length)."""

    t: FloatArray
    ref: FloatArray
    env_lo: FloatArray
    env_hi: FloatArray
    width: FloatArray  # the widening w_i (> 0)

    @property
    def lower(self) -> FloatArray:
        return self.env_lo - self.width

    @property
    def upper(self) -> FloatArray:
        return self.env_hi + self.width


def _check_reference(t: FloatArray, ref: FloatArray) -> None:
    if t.ndim != 1 or ref.shape != t.shape:
        raise ValueError(
            f"reference times and values must be 1-D arrays of equal length, "
            f"got shapes {t.shape} and {ref.shape}"
        )
    if t.size == 0:
        raise ValueError("reference has no samples")
    if not np.all(np.isfinite(t)) or not np.all(np.isfinite(ref)):
        raise ValueError("reference times and values must be finite")
    if t.size > 1 and not np.all(np.diff(t) > 0):
        raise ValueError("reference times must be strictly increasing")


def tube_bounds(t: ArrayLike, ref: ArrayLike, tube: Tube) -> TubeBounds:
    """Evaluate ``tube`` around the reference ``(t, ref)`` at every reference time."""
    t = np.asarray(t, dtype=np.float64)
    ref = np.asarray(ref, dtype=np.float64)
    _check_reference(t, ref)
    if tube.dt == 0.0:
        env_lo = ref.copy()
        env_hi = ref.copy()
        mag = np.abs(ref)
    else:
        left = np.clip(t - tube.dt, t[0], t[-1])
        right = np.clip(t + tube.dt, t[0], t[-1])
        edge_l = np.interp(left, t, ref)
        edge_r = np.interp(right, t, ref)
        # samples strictly inside (left, right): indices lo[i] .. hi[i]-1
        lo = np.searchsorted(t, left, side="right")
        hi = np.searchsorted(t, right, side="left")
        env_lo = np.minimum(edge_l, edge_r)
        env_hi = np.maximum(edge_l, edge_r)
        mag = np.maximum(np.abs(edge_l), np.abs(edge_r))
        for i in range(t.size):
            if hi[i] > lo[i]:
                window = ref[lo[i] : hi[i]]
                env_lo[i] = min(env_lo[i], window.min())
                env_hi[i] = max(env_hi[i], window.max())
                mag[i] = max(mag[i], np.abs(window).max())
    width = tube.abs_tol + tube.rel_tol * mag
    return TubeBounds(t=t, ref=ref, env_lo=env_lo, env_hi=env_hi, width=width)


def deviation(bounds: TubeBounds, x: ArrayLike) -> FloatArray:
    """Normalised deviation of the samples ``x`` (at ``bounds.t``); > 1 is a violation,
    ``inf`` for a non-finite sample."""
    x = np.asarray(x, dtype=np.float64)
    if x.shape != bounds.t.shape:
        raise ValueError(
            f"expected {bounds.t.size} samples at the reference times, got shape {x.shape}"
        )
    with np.errstate(invalid="ignore"):
        outside = np.maximum(np.maximum(bounds.env_lo - x, x - bounds.env_hi), 0.0)
        dev = outside / bounds.width
    dev[~np.isfinite(x)] = np.inf
    return dev
