"""Independent references of the feature probes in ``Probes.mo``.

Every function takes the sample times ``t`` [s] of a simulation and returns the expected
value of each compared signal on those times (``np.nan`` where the value is ambiguous:
within ``EPS`` of an event, where a sample may show either side), or a float for a scalar
that the probe measures from its result (``period``). The references are written from the
physics and the Modelica semantics by hand: closed forms, or SciPy ``solve_ivp`` (DOP853,
rtol 1e-12) of the equations written out here. None of them runs the compiler.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence

import numpy as np
from scipy.integrate import quad, solve_ivp
from scipy.linalg import expm
from scipy.special import ellipk

Signals = dict[str, np.ndarray | float]
EPS = 1e-6  # s: samples closer than this to an event are not compared
RTOL, ATOL = 1e-12, 1e-14  # solve_ivp tolerances of the references
G = 9.81  # m/s2, gravity of BouncingBall and Pendulum


def _ivp(rhs: Callable[[float, np.ndarray], Sequence[float]], y0: Sequence[float],
         t: np.ndarray) -> np.ndarray:
    """States of ``y' = rhs(t, y)``, one row per sample (DOP853, rtol 1e-12)."""
    sol = solve_ivp(rhs, (float(t[0]), float(t[-1])), list(y0), method="DOP853", t_eval=t,
                    rtol=RTOL, atol=ATOL)
    if not sol.success:
        raise RuntimeError(f"reference integration failed: {sol.message}")
    return sol.y.T


def _near(t: np.ndarray, events: Sequence[float], eps: float = EPS) -> np.ndarray:
    """True where a sample lies within ``eps`` of one of ``events``."""
    if len(events) == 0:
        return np.zeros(t.shape, dtype=bool)
    ev = np.asarray(events, dtype=float)
    return np.min(np.abs(t[:, None] - ev[None, :]), axis=1) < eps


def _masked(y: np.ndarray, t: np.ndarray, events: Sequence[float]) -> np.ndarray:
    """``y`` with NaN at the samples next to an event."""
    out = np.asarray(y, dtype=float).copy()
    out[_near(t, events)] = np.nan
    return out


def _count(t: np.ndarray, events: Sequence[float]) -> np.ndarray:
    """Number of events strictly before each sample."""
    return np.searchsorted(np.asarray(events, dtype=float), t, side="left").astype(float)


def _last(t: np.ndarray, events: Sequence[float], before: float = -1.0) -> np.ndarray:
    """Time of the last event before each sample (``before`` until the first one)."""
    ev = np.asarray(events, dtype=float)
    k = np.searchsorted(ev, t, side="left")
    return np.where(k > 0, ev[np.maximum(k - 1, 0)], before)


def _on_time(t: np.ndarray, starts: Sequence[float], ends: Sequence[float]) -> np.ndarray:
    """Time spent inside the intervals [starts[k], ends[k]] up to each sample."""
    out = np.zeros_like(t, dtype=float)
    for a, b in zip(starts, ends, strict=True):
        out += np.clip(t - a, 0.0, b - a)
    return out


# ----------------------------------------------------------------------------- scoping


def nested_modifier(t: np.ndarray) -> Signals:
    """m.i.x = exp(-5 t): the modifier's q is NestedModifier.q = 5."""
    return {"m.i.x": np.exp(-5.0 * t)}


def self_binding(t: np.ndarray) -> Signals:
    """c.x = exp(-3 t): c.p is the enclosing p = 3."""
    return {"c.x": np.exp(-3.0 * t)}


def inner_outer(t: np.ndarray) -> Signals:
    """b.fall.v = g t with the inner g = 3.7 m/s2."""
    return {"b.fall.v": 3.7 * t}


def extends_modifier(t: np.ndarray) -> Signals:
    """x' = -4 x + 2, x(0) = 3: x = 0.5 + 2.5 exp(-4 t)."""
    return {"x": 0.5 + 2.5 * np.exp(-4.0 * t)}


def redeclare_component(t: np.ndarray) -> Signals:
    """h.out = 3 t (the ramp that replaced the constant 2)."""
    return {"h.out": 3.0 * t}


def parameter_expression(t: np.ndarray, a: float = 2.0) -> Signals:
    """x = exp(-c t) with c = (a^2 + 1)/a (2.5 for a = 2)."""
    return {"x": np.exp(-(a**2 + 1.0) / a * t)}


def tuned_parameter_expression(t: np.ndarray) -> Signals:
    """a set to 1 at initialization: c = (1 + 1)/1 = 2, x = exp(-2 t)."""
    return parameter_expression(t, a=1.0)


# ----------------------------------------------------------------------------- initialization


def momentum_start(t: np.ndarray) -> Signals:
    """p' = -d p/m, p(0) = 4 (m = 2, d = 1): p = 4 exp(-t/2), v = p/m, s = int v."""
    p = 4.0 * np.exp(-t / 2.0)
    return {"p": p, "v": p / 2.0, "s": 4.0 * (1.0 - np.exp(-t / 2.0))}


def alias_start(t: np.ndarray) -> Signals:
    """y(0) = 2 and y = -x: x = -2 exp(-t), y = 2 exp(-t)."""
    return {"x": -2.0 * np.exp(-t), "y": 2.0 * np.exp(-t)}


def initial_equation(t: np.ndarray) -> Signals:
    """x = 2 exp(-t); y' = x - y with y'(0) = 0, so y(0) = 2: y = (2 + 2 t) exp(-t)."""
    return {"x": 2.0 * np.exp(-t), "y": (2.0 + 2.0 * t) * np.exp(-t)}


# ----------------------------------------------------------------------------- events


def bounce_times(h0: float = 2.0, e: float = 0.7, g: float = G, stop: float = 3.0,
                 ) -> tuple[list[float], list[float]]:
    """Impact times t_k and rebound speeds u_k: t_1 = sqrt(2 h0/g), t_(k+1) = t_k + 2 u_k/g,
    u_k = e^k g t_1."""
    t1 = math.sqrt(2.0 * h0 / g)
    times, speeds = [t1], [e * g * t1]
    while times[-1] <= stop and len(times) < 1000:  # impacts accumulate (Zeno) at t_1 (1+e)/(1-e)
        times.append(times[-1] + 2.0 * speeds[-1] / g)
        speeds.append(e * speeds[-1])
    return times, speeds


def bouncing_ball(t: np.ndarray) -> Signals:
    """Free fall from h0 = 2 m, after impact k: h = u_k s - g s^2/2, v = u_k - g s (s = t - t_k)."""
    times, speeds = bounce_times(stop=float(t[-1]))
    k = np.searchsorted(times, t, side="right") - 1
    tau = np.where(k >= 0, np.asarray(times)[np.maximum(k, 0)], 0.0)
    u = np.where(k >= 0, np.asarray(speeds)[np.maximum(k, 0)], 0.0)
    h0 = np.where(k >= 0, 0.0, 2.0)
    s = t - tau
    h = h0 + u * s - 0.5 * G * s**2
    v = u - G * s
    return {
        "h": h,
        "v": _masked(v, t, times),
        "n": _masked(_count(t, times), t, times),
        "t_hit": _masked(_last(t, times), t, times),
    }


def sample_counter(t: np.ndarray) -> Signals:
    """Ticks at 0.1 k (k = 0, 1, ...): n = k + 1 on [0.1 k, 0.1 (k + 1)); y = int n."""
    k = np.floor(t / 0.1 + 1e-9)
    ticks = 0.1 * np.arange(0, int(t[-1] / 0.1) + 2)
    y = 0.05 * k * (k + 1) + (k + 1) * (t - 0.1 * k)
    return {"n": _masked(k + 1, t, ticks), "y": y}


def pre_fibonacci(t: np.ndarray) -> Signals:
    """Ticks at 0.05 + 0.25 k; after m ticks (a, b) = (F_m, F_(m+1)), F_0 = 0, F_1 = 1."""
    ticks = 0.05 + 0.25 * np.arange(0, int(t[-1] / 0.25) + 2)
    fib = [0, 1]
    while len(fib) < len(ticks) + 3:
        fib.append(fib[-1] + fib[-2])
    m = _count(t, ticks).astype(int)
    fa = np.asarray(fib, dtype=float)[m]
    fb = np.asarray(fib, dtype=float)[m + 1]
    return {"a": _masked(fa, t, ticks), "b": _masked(fb, t, ticks)}


def edge_counter(t: np.ndarray) -> Signals:
    """sin(3 t) > 0.4 rises at (asin 0.4 + 2 pi k)/3 and falls at (pi - asin 0.4 + 2 pi k)/3."""
    n = int(t[-1] * 3 / (2 * np.pi)) + 2
    k = np.arange(n)
    up = (np.arcsin(0.4) + 2 * np.pi * k) / 3
    down = (np.pi - np.arcsin(0.4) + 2 * np.pi * k) / 3
    both = np.sort(np.concatenate([up, down]))
    return {
        "b": _masked((np.sin(3 * t) > 0.4).astype(float), t, both),
        "rises": _masked(_count(t, up), t, up),
        "t_rise": _masked(_last(t, up), t, up),
    }


def change_counter(t: np.ndarray) -> Signals:
    """x = cos 2t, w = -2 sin 2t; cos 2t = 0.2 at acos(0.2)/2 + pi k and pi - acos(0.2)/2 + pi k."""
    n = int(t[-1] / np.pi) + 2
    k = np.arange(n)
    a = np.arccos(0.2) / 2
    crossings = np.sort(np.concatenate([a + np.pi * k, np.pi - a + np.pi * k]))
    return {
        "x": np.cos(2 * t),
        "w": -2 * np.sin(2 * t),
        "b": _masked((np.cos(2 * t) > 0.2).astype(float), t, crossings),
        "changes": _masked(_count(t, crossings), t, crossings),
        "t_change": _masked(_last(t, crossings), t, crossings),
    }


def elsewhen_priority(t: np.ndarray) -> Signals:
    """k = 0 before 0.3 s, 1 on (0.3, 0.7), 11 after 0.7 s (the first branch has priority)."""
    k = np.where(t < 0.3, 0.0, np.where(t < 0.7, 1.0, 11.0))
    return {"x": t.copy(), "k": _masked(k, t, [0.3, 0.7])}


def when_initial(t: np.ndarray) -> Signals:
    """a = 4 and n = 1 from initialization on; x = 4 t."""
    return {"a": np.full_like(t, 4.0), "n": np.ones_like(t), "x": 4.0 * t}


def noevent_guard(t: np.ndarray) -> Signals:
    """y = sqrt(max(sin 3t, 0)); x = int |sin 5s| = (2k + 1 - cos(5t - k pi))/5, k = [5t/pi]."""
    k = np.floor(5 * t / np.pi)
    return {
        "s": np.sin(3 * t),
        "y": np.sqrt(np.maximum(np.sin(3 * t), 0.0)),
        "x": (2 * k + 1 - np.cos(5 * t - k * np.pi)) / 5,
    }


def smooth_poly(t: np.ndarray) -> Signals:
    """x = t, y = (t - 0.5)^2 after 0.5 s (else 0), z = (t - 0.5)^3/3 after 0.5 s."""
    d = np.maximum(t - 0.5, 0.0)
    return {"x": t.copy(), "y": d**2, "z": d**3 / 3}


def time_event(t: np.ndarray) -> Signals:
    """At 0.5 s: y 0 -> 1, z = 1 + t -> 2 (1 + 0.5) = 3, then 3 + (t - 0.5); x = max(t - 0.5, 0)."""
    z = np.where(t < 0.5, 1 + t, 3 + (t - 0.5))
    return {
        "y": _masked((t > 0.5).astype(float), t, [0.5]),
        "x": np.maximum(t - 0.5, 0.0),
        "z": _masked(z, t, [0.5]),
    }


def boolean_if(t: np.ndarray) -> Signals:
    """x = sin 2t > 0.5 on (pi/12, 5 pi/12) + pi k; y = time spent there."""
    k = np.arange(int(t[-1] / np.pi) + 2)
    starts, ends = np.pi / 12 + np.pi * k, 5 * np.pi / 12 + np.pi * k
    edges = np.concatenate([starts, ends])
    return {
        "x": np.sin(2 * t),
        "w": 2 * np.cos(2 * t),
        "b": _masked((np.sin(2 * t) > 0.5).astype(float), t, edges),
        "y": _on_time(t, starts, ends),
    }


def hysteresis(t: np.ndarray) -> Signals:
    """u = sin 3t; on from (asin 0.8 + 2 pi k)/3 to (pi - asin 0.2 + 2 pi k)/3; y = time on."""
    k = np.arange(int(t[-1] * 3 / (2 * np.pi)) + 2)
    starts = (np.arcsin(0.8) + 2 * np.pi * k) / 3
    ends = (np.pi - np.arcsin(0.2) + 2 * np.pi * k) / 3
    on = np.zeros_like(t)
    for a, b in zip(starts, ends, strict=True):
        on[(t > a) & (t < b)] = 1.0
    return {
        "u": np.sin(3 * t),
        "on": _masked(on, t, np.concatenate([starts, ends])),
        "y": _on_time(t, starts, ends),
    }


# ----------------------------------------------------------------------------- built-ins


def atan2_probe(t: np.ndarray) -> Signals:
    """y = atan2(sin 3t, cos 3t - 0.3), z = atan2(-2 t - 0.1, -1) (numpy's arctan2)."""
    return {"y": np.arctan2(np.sin(3 * t), np.cos(3 * t) - 0.3),
            "z": np.arctan2(-2 * t - 0.1, -1.0)}


def mod_rem_div(t: np.ndarray) -> Signals:
    """mod(-7.5, 2) = 0.5, rem(-7.5, 2) = -1.5, div(-7.5, 2) = -3 (toward zero); Integer
    div(-7, 2) = -3, mod(-7, 2) = 1, rem(-7, 2) = -1; x = (0.5 - 1.5 - 3) t."""
    one = np.ones_like(t)
    return {"y_mod": 0.5 * one, "y_rem": -1.5 * one, "y_div": -3.0 * one, "k_div": -3.0 * one,
            "k_mod": 1.0 * one, "k_rem": -1.0 * one, "x": -4.0 * t}


def mod_of_time(t: np.ndarray) -> Signals:
    """mod(x, y) = x - floor(x/y) y, rem(x, y) = x - trunc(x/y) y, div(x, y) = trunc(x/y)."""
    a, b = 3 * t - 1, 2.5 - 3 * t
    jumps_a = (0.7 * np.arange(-3, 12) + 1) / 3  # 3 t - 1 = 0.7 k
    jumps_b = (2.5 - 0.7 * np.arange(-12, 5)) / 3  # 2.5 - 3 t = 0.7 k
    return {
        "y_mod": _masked(a - np.floor(a / 0.7) * 0.7, t, jumps_a),
        "y_rem": _masked(b - np.trunc(b / 0.7) * 0.7, t, jumps_b),
        "y_div": _masked(np.trunc(a / 0.7), t, jumps_a),
    }


def floor_ceil(t: np.ndarray) -> Signals:
    """floor, ceil, integer (= floor) of 2.3t - 0.71; s = m(m - 1)/6 + m(t - m/3), m = floor(3t)."""
    arg = 2.3 * t - 0.71
    jumps = (np.arange(-1, 8) + 0.71) / 2.3
    m = np.floor(3 * t)
    return {
        "f": _masked(np.floor(arg), t, jumps),
        "c": _masked(np.ceil(arg), t, jumps),
        "k": _masked(np.floor(arg), t, jumps),
        "s": m * (m - 1) / 6 + m * (t - m / 3),
    }


def sign_probe(t: np.ndarray) -> Signals:
    """y = sign(t - 0.35) (sign(0) = 0); z = int sign(cos 4s) ds = asin(sin 4t)/4."""
    return {"y": _masked(np.sign(t - 0.35), t, [0.35]), "z": np.arcsin(np.sin(4 * t)) / 4}


def semi_linear(t: np.ndarray) -> Signals:
    """y = 2 sin 2t where sin 2t >= 0, else -sin 2t; z = 1.5 H + 0.5 S with S = int sin 2s =
    (1 - cos 2t)/2, H = int |sin 2s| = (2 k + 1 - cos(2t - k pi))/2, k = floor(2t/pi)."""
    s2 = np.sin(2 * t)
    k = np.floor(2 * t / np.pi)
    big_s = (1 - np.cos(2 * t)) / 2
    big_h = (2 * k + 1 - np.cos(2 * t - k * np.pi)) / 2
    return {"y": np.where(s2 >= 0, 2 * s2, -s2), "z": 1.5 * big_h + 0.5 * big_s}


def homotopy(t: np.ndarray) -> Signals:
    """Real root of x^3 + x = u, u = 1 + t (Cardano: x = cbrt(q + sqrt D) + cbrt(q - sqrt D),
    q = u/2, D = q^2 + 1/27)."""
    u = 1 + t
    q = u / 2
    d = np.sqrt(q**2 + 1.0 / 27.0)
    return {"u": u, "x": np.cbrt(q + d) + np.cbrt(q - d)}


def min_max_vector(t: np.ndarray) -> Signals:
    """max/min of {sin 2t, cos 2t, 0.3}; m2 = max(sin 2t, 0.5) + min(cos 2t, -0.2)."""
    v = np.stack([np.sin(2 * t), np.cos(2 * t), np.full_like(t, 0.3)])
    return {
        "vmax": v.max(axis=0),
        "vmin": v.min(axis=0),
        "m2": np.maximum(np.sin(2 * t), 0.5) + np.minimum(np.cos(2 * t), -0.2),
    }


def sum_product(t: np.ndarray) -> Signals:
    """v = (1 + t, 2 - t, 3 + 2 t): sum = 6 + 2 t, product, sum of squares."""
    v = [1 + t, 2 - t, 3 + 2 * t]
    return {"s": 6 + 2 * t, "p": v[0] * v[1] * v[2], "q": v[0] ** 2 + v[1] ** 2 + v[2] ** 2}


def cross_matrix(t: np.ndarray) -> Signals:
    """a = (1, t, 2), b = (t, -1, 3): a x b = (3t + 2, 2t - 3, -1 - t^2); A a = (7 + 2t, 16 + 5t);
    A A' t = [14 32; 32 77] t; a.b = 6; transpose(A) entries."""
    a_mat = np.array([[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]])
    out: Signals = {
        "c[1]": 3 * t + 2, "c[2]": 2 * t - 3, "c[3]": -1 - t**2,
        "y[1]": 7 + 2 * t, "y[2]": 16 + 5 * t,
        "M[1,1]": 14 * t, "M[1,2]": 32 * t, "M[2,1]": 32 * t, "M[2,2]": 77 * t,
        "s": np.full_like(t, 6.0),
    }
    for i in range(3):
        for j in range(2):
            out[f"At[{i + 1},{j + 1}]"] = np.full_like(t, a_mat[j, i])
    return out


def size_end(t: np.ndarray) -> Signals:
    """x[i] = exp(-i t); x[end] = exp(-4 t); w[end - 1] = 3; n t = size(x, 1) t = 4 t."""
    out: Signals = {f"x[{i}]": np.exp(-i * t) for i in range(1, 5)}
    out.update({"last": np.exp(-4 * t), "wl": np.full_like(t, 3.0), "nt": 4 * t, "mt": 4 * t})
    return out


def array_constructors(t: np.ndarray) -> Signals:
    """fill(2t, 3), zeros(2), ones(2) t, cat(1, {t, 2t}, {3, 4t}), fill(t, 2, 2) + identity(2);
    total = 19 t + 5."""
    z = np.zeros_like(t)
    return {
        "f[1]": 2 * t, "f[3]": 2 * t, "z[1]": z, "z[2]": z, "o[1]": t, "o[2]": t,
        "c[1]": t, "c[2]": 2 * t, "c[3]": z + 3, "c[4]": 4 * t,
        "M[1,1]": t + 1, "M[1,2]": t, "M[2,1]": t, "M[2,2]": t + 1,
        "total": 19 * t + 5,
    }


# ----------------------------------------------------------------------------- language


def enumeration_if(t: np.ndarray) -> Signals:
    """Gear.mid selects x' = -2 x: x = exp(-2 t)."""
    return {"x": np.exp(-2 * t)}


def component_array_each(t: np.ndarray) -> Signals:
    """d[i].x = 2 exp(-i t) (each start 2, p = {1, 2, 3})."""
    return {f"d[{i}].x": 2 * np.exp(-i * t) for i in (1, 2, 3)}


def for_equations(t: np.ndarray) -> Signals:
    """Chain y1' = -y1, yi' = y(i-1) - yi from (1, 0, 0, 0): yi = t^(i-1)/(i-1)! exp(-t)."""
    return {f"y[{i}]": t ** (i - 1) / math.factorial(i - 1) * np.exp(-t) for i in range(1, 5)}


def for_connect(t: np.ndarray) -> Signals:
    """C T' = K T with C = diag(1, 2, 3), K = [-2 2 0; 2 -3 1; 0 1 -1], T(0) = (1, 0, 0):
    T = expm(C^-1 K t) T(0)."""
    c = np.diag([1.0, 2.0, 3.0])
    k = np.array([[-2.0, 2.0, 0.0], [2.0, -3.0, 1.0], [0.0, 1.0, -1.0]])
    a = np.linalg.solve(c, k)
    temps = np.array([expm(a * ti) @ [1.0, 0.0, 0.0] for ti in t])
    out: Signals = {f"cap[{i + 1}].T": temps[:, i] for i in range(3)}
    out["g[1].a.Q"] = 2.0 * (temps[:, 0] - temps[:, 1])
    return out


def der_of_product(t: np.ndarray) -> Signals:
    """(x (1 + t))' = -x: x' = -2 x/(1 + t), x = (1 + t)^-2; 2 z' = -z: z = exp(-t/2)."""
    return {"x": (1 + t) ** -2, "z": np.exp(-t / 2)}


def block_feedback(t: np.ndarray) -> Signals:
    """y' = 2 (3 - 1.5 y), y(0) = 0: y = 2 (1 - exp(-3 t))."""
    y = 2 * (1 - np.exp(-3 * t))
    return {"integ.y": y, "add.y": 3 - 1.5 * y}


def record_parameter(t: np.ndarray) -> Signals:
    """m x'' = -c x with m = 2, c = 8, x(0) = 1: x = cos 2t, v = -2 sin 2t."""
    return {"x": np.cos(2 * t), "v": -2 * np.sin(2 * t)}


def record_constructor(t: np.ndarray) -> Signals:
    """m = 1, c = 9: x = cos 3t, v = -3 sin 3t."""
    return {"x": np.cos(3 * t), "v": -3 * np.sin(3 * t)}


def function_for(t: np.ndarray) -> Signals:
    """y = 1 - 2 t + t^2/2 + t^3/4; s = t - t^2 + t^3/6 + t^4/16."""
    return {"y": 1 - 2 * t + 0.5 * t**2 + 0.25 * t**3, "s": t - t**2 + t**3 / 6 + t**4 / 16}


def function_while(t: np.ndarray) -> Signals:
    """y = sqrt(1 + t)."""
    return {"y": np.sqrt(1 + t)}


def function_if_no_else(t: np.ndarray) -> Signals:
    """y = sin 4t clamped to [-0.3, 0.6]."""
    return {"y": np.clip(np.sin(4 * t), -0.3, 0.6)}


def algorithm_section(t: np.ndarray) -> Signals:
    """x = exp(-t), y = 2 x, z = max(y - 1, 0)."""
    x = np.exp(-t)
    return {"x": x, "y": 2 * x, "z": np.maximum(2 * x - 1, 0.0)}


TABLE_X = [0.0, 0.5, 1.5, 2.0, 3.0]
TABLE_Y = [1.0, 3.0, -1.0, 0.0, 2.0]


def table_interpolation(t: np.ndarray) -> Signals:
    """y = np.interp(3 t - 0.5, xs, ys) (clamped); area = int y (quad between the kinks)."""
    def y(s: float) -> float:
        return float(np.interp(3 * s - 0.5, TABLE_X, TABLE_Y))

    kinks = [(x + 0.5) / 3 for x in TABLE_X]
    area = np.array([quad(y, 0.0, ti, points=[k for k in kinks if 0 < k < ti] or None,
                          epsabs=1e-13, epsrel=1e-13)[0] if ti > 0 else 0.0 for ti in t])
    return {"y": np.interp(3 * t - 0.5, TABLE_X, TABLE_Y), "area": area}


def rc_circuit(t: np.ndarray) -> Signals:
    """Thevenin: 8 V behind 80 Ohm into 1 mF: vC = 8 (1 - exp(-t/0.08)); i_R = (10 - vC)/100,
    i_load = vC/400, i_C = 0.1 exp(-t/0.08)."""
    vc = 8 * (1 - np.exp(-t / 0.08))
    return {"c.v": vc, "r.p.i": (10 - vc) / 100, "load.p.i": vc / 400,
            "c.p.i": 0.1 * np.exp(-t / 0.08)}


PENDULUM = {"m": 1.0, "L": 0.8, "g": G, "theta0": 0.1}


def pendulum_period() -> float:
    """Exact period 4 sqrt(L/g) K(sin^2(theta0/2)) (K: complete elliptic integral, parameter m);
    the small-angle 2 pi sqrt(L/g) is shorter by about theta0^2/16 = 6e-4 relative."""
    p = PENDULUM
    return 4 * math.sqrt(p["L"] / p["g"]) * float(ellipk(math.sin(p["theta0"] / 2) ** 2))


def pendulum(t: np.ndarray) -> Signals:
    """theta'' = -(g/L) sin theta from rest at theta0: x = L sin theta, y = -L cos theta,
    (vx, vy) = L theta' (cos theta, sin theta), E = -m g L cos theta0; exact period."""
    p = PENDULUM
    th = _ivp(lambda _, s: [s[1], -p["g"] / p["L"] * math.sin(s[0])], [p["theta0"], 0.0], t)
    theta, omega = th[:, 0], th[:, 1]
    big_l = p["L"]
    return {
        "x": big_l * np.sin(theta),
        "y": -big_l * np.cos(theta),
        "vx": big_l * np.cos(theta) * omega,
        "vy": big_l * np.sin(theta) * omega,
        "E": np.full_like(t, -p["m"] * p["g"] * big_l * math.cos(p["theta0"])),
        "period": pendulum_period(),
    }


def two_mass(t: np.ndarray, f0: float = 1.0, m1: float = 1.0, m2: float = 2.0, c: float = 50.0,
             d: float = 0.5, s0: float = 1.0) -> Signals:
    """m1 v1' = F0 + f, m2 v2' = -f, f = c (s2 - s1 - s0) + d (v2 - v1); s(0) = (0, 1.2), v(0) =
    (0, 0.5) [m, m/s]."""
    def rhs(_: float, y: np.ndarray) -> list[float]:
        s1, v1, s2, v2 = y
        f = c * (s2 - s1 - s0) + d * (v2 - v1)
        return [v1, (f0 + f) / m1, v2, -f / m2]

    y = _ivp(rhs, [0.0, 0.0, 1.2, 0.5], t)
    s1, v1, s2, v2 = y.T
    return {
        "m1.s": s1, "m1.v": v1, "m2.s": s2, "m2.v": v2,
        "sd.s_rel": s2 - s1, "sd.v_rel": v2 - v1,
        "sd.f": c * (s2 - s1 - s0) + d * (v2 - v1),
    }
