"""Independent reference solutions (scipy) of the compiler test models.

Each function integrates the same equations as the Modelica model in
``models/CompilerTests.mo``, written out by hand, with DOP853 at rtol 1e-12.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

RTOL, ATOL = 1e-12, 1e-14


def _ivp(f, x0, t):
    sol = solve_ivp(f, (t[0], t[-1]), x0, method="DOP853", t_eval=t, rtol=RTOL, atol=ATOL)
    assert sol.success, sol.message
    return sol.y.T


def first_order(t, k=2.0, T=0.5, u=1.5, x0=0.25):
    """Closed form of T x' = k u - x."""
    x = k * u + (x0 - k * u) * np.exp(-(t - t[0]) / T)
    return {"x": x, "y": 2 * x}


def rotational_chain(t, tau=10.0, J1=2.0, J2=0.5, c=200.0, d=3.0):
    def f(_, s):
        phi1, w1, phi2, w2, phi_rel = s
        torque = c * phi_rel + d * (w2 - w1)
        return [w1, (tau + torque) / J1, w2, -torque / J2, w2 - w1]

    y = _ivp(f, [0, 0, 0, 0, 0], t)
    return {
        "j1.phi": y[:, 0],
        "j1.w": y[:, 1],
        "j2.phi": y[:, 2],
        "j2.w": y[:, 3],
        "sd.phi_rel": y[:, 4],
        "w2": y[:, 3],
    }


def mass_chain(t, m=(1.0, 2.0, 3.0, 4.0), c=50.0, d=0.4):
    m = np.asarray(m)
    n = len(m)

    def forces(x):
        f = np.empty(n + 1)
        f[0] = c * x[0]
        f[1:n] = c * (x[1:] - x[:-1])
        f[n] = -c * x[-1]
        return f

    def rhs(_, s):
        x, v = s[:n], s[n:]
        f = forces(x)
        return np.concatenate([v, (f[1:] - f[:-1] - d * v) / m])

    y = _ivp(rhs, [0.1, 0, -0.05, 0.02, 0, 0, 0, 0], t)
    out = {f"x[{i + 1}]": y[:, i] for i in range(n)}
    out.update({f"v[{i + 1}]": y[:, n + i] for i in range(n)})
    energy = []
    for row in y:
        f = forces(row[:n])
        energy.append(0.5 * np.sum(m * row[n:] ** 2) + 0.5 * np.sum(f**2) / c)
    out["energy"] = np.array(energy)
    return out


def function_algorithm(t, a=(0.5, 1.0, 0.2)):
    def soft_limit(x, lim=10.0):
        if x > lim:
            return lim + 0.1 * (x - lim)
        if x < -lim:
            return -lim + 0.1 * (x + lim)
        return x

    def f(_, s):
        x, v = s
        damping = a[0] + a[1] * v + a[2] * v**2
        return [v, -4 * x - damping * v + soft_limit(x)]

    y = _ivp(f, [1.0, 0.0], t)
    return {"x": y[:, 0], "v": y[:, 1]}


def dead_band(t, m=1.0, k=1e4, gap=0.01, F0=0.0, x0=0.0, v0=0.5):
    """Piecewise-linear oscillator, integrated regime by regime with exact event restarts."""

    def regime(x, v):
        if x > gap or (x == gap and v > 0):
            return 1
        if x < -gap or (x == -gap and v < 0):
            return -1
        return 0

    def rhs_for(r):
        def f(_, s):
            x, v = s
            force = -k * (x - gap) if r == 1 else (-k * (x + gap) if r == -1 else 0.0)
            return [v, (force + F0) / m]

        return f

    def event(offset, direction):
        def e(_, s):
            return s[0] - offset

        e.terminal, e.direction = True, direction
        return e

    # events that end each regime, and the regime entered
    exits = {
        0: [(event(gap, 1), 1), (event(-gap, -1), -1)],
        1: [(event(gap, -1), 0)],
        -1: [(event(-gap, 1), 0)],
    }
    t0, state = t[0], np.array([x0, v0])
    out = np.empty((len(t), 2))
    filled = 0
    r = regime(*state)
    while filled < len(t):
        teval = t[filled:]
        events = [e for e, _ in exits[r]]
        sol = solve_ivp(
            rhs_for(r),
            (t0, t[-1]),
            state,
            method="DOP853",
            rtol=RTOL,
            atol=ATOL,
            events=events,
            dense_output=True,
        )
        t_end = sol.t[-1]
        mask = teval <= t_end
        if mask.any():
            out[filled : filled + mask.sum()] = sol.sol(teval[mask]).T
        filled += int(mask.sum())
        if sol.status != 1:
            break
        fired = next(i for i, te in enumerate(sol.t_events) if len(te))
        t0, state = t_end, sol.y[:, -1].copy()
        r = exits[r][fired][1]
    x = out[:, 0]
    fc = np.where(x > gap, -k * (x - gap), np.where(x < -gap, -k * (x + gap), 0.0))
    return {"x": out[:, 0], "v": out[:, 1], "F_contact": fc}


def extends_record(t, m=2.0, k=18.0, d=0.3, scale=1.5):
    y = _ivp(lambda _, s: [s[1], (-scale * k * s[0] - d * s[1]) / m], [1.0, 0.0], t)
    return {"x": y[:, 0], "v": y[:, 1], "force": scale * k * y[:, 0]}


def initial_equations(t, a=3.0, b=1.5, x20=0.7):
    x3_0 = 2 * a
    x1_0 = (b + 0.1 * x20) / a

    def f(_, s):
        x1, x2, x3 = s
        return [b - a * x1 + 0.1 * x2, -x2 + x3, -0.5 * x3]

    y = _ivp(f, [x1_0, x20, x3_0], t)
    return {"x1": y[:, 0], "x2": y[:, 1], "x3": y[:, 2]}


def nonlinear_algebraic(t, c=1.0):
    def z_of(x):
        return brentq(lambda z: z**3 + c * z - x, -10, 10, xtol=1e-15, rtol=1e-15)

    y = _ivp(lambda _, s: [-z_of(s[0])], [2.0], t)
    return {"x": y[:, 0], "z": np.array([z_of(v) for v in y[:, 0]])}


def contact_oscillator(t, m, k=400.0, gap=0.1, f=2.0):
    """One-sided contact: m y'' = f - k (y - gap) for y > gap, else f; from rest at y = 0."""

    def make(contact):
        def rhs(_, s):
            force = -k * (s[0] - gap) if contact else 0.0
            return [s[1], (f + force) / m]

        return rhs

    def crossing(direction):
        def e(_, s):
            return s[0] - gap

        e.terminal, e.direction = True, direction
        return e

    out = np.empty((len(t), 2))
    filled, t0, state, contact = 0, t[0], np.array([0.0, 0.0]), False
    while filled < len(t):
        sol = solve_ivp(
            make(contact),
            (t0, t[-1]),
            state,
            method="DOP853",
            rtol=RTOL,
            atol=ATOL,
            events=[crossing(-1 if contact else 1)],
            dense_output=True,
        )
        teval = t[filled:]
        mask = teval <= sol.t[-1]
        if mask.any():
            out[filled : filled + mask.sum()] = sol.sol(teval[mask]).T
        filled += int(mask.sum())
        if sol.status != 1:
            break
        t0, state, contact = sol.t[-1], sol.y[:, -1].copy(), not contact
    force = np.where(out[:, 0] > gap, -k * (out[:, 0] - gap), 0.0)
    return out[:, 0], force


def component_array(t):
    res = {}
    total = np.zeros_like(t)
    for i, m in enumerate((1.0, 2.0, 3.0, 4.0), start=1):
        y, force = contact_oscillator(t, m)
        res[f"y_out[{i}]"] = y
        res[f"osc[{i}].y"] = y
        total += force
    res["F_total"] = total
    return res
