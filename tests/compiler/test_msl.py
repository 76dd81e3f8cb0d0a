"""The Modelica Standard Library from MODELICAPATH (skipped when the MSL is not installed).

Set RAILCOSIM_MSL_DIR to the folder holding ``Modelica/`` (MSL v4.1.0, with ``Complex.mo``
and ``ModelicaServices/``) and, for the reference comparison, RAILCOSIM_MSL_REFERENCE to
the MAP-LIB reference results (the folder holding ``Modelica/<...>/<Name>/<Name>.csv``).
Neither is part of the repository; CI runs without them.
"""

from __future__ import annotations

import contextlib
import os
import re
from pathlib import Path

import fmpy
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from railcosim.compiler import BuildError, build_fmu, conformance

MSL = Path(os.environ["RAILCOSIM_MSL_DIR"]) if os.environ.get("RAILCOSIM_MSL_DIR") else None
REF = (
    Path(os.environ["RAILCOSIM_MSL_REFERENCE"])
    if os.environ.get("RAILCOSIM_MSL_REFERENCE")
    else None
)
pytestmark = pytest.mark.skipif(
    MSL is None or not (MSL / "Modelica" / "package.mo").is_file(),
    reason="the Modelica Standard Library is not installed: set RAILCOSIM_MSL_DIR to the "
    "folder holding Modelica/package.mo (MSL v4.1.0)",
)

REQUIRED = [
    "Modelica.Mechanics.Rotational.Examples.First",
    "Modelica.Electrical.Analog.Examples.ChuaCircuit",
    "Modelica.Mechanics.Translational.Examples.Damper",
    "Modelica.Blocks.Examples.PID_Controller",
]

USER_MODEL = """model UseMSL "First-order lag of the MSL driven by a constant"
  Modelica.Blocks.Continuous.FirstOrder lag(T = 0.5, k = 2,
    initType = Modelica.Blocks.Types.Init.InitialOutput, y_start = 0) "Lag";
  Modelica.Blocks.Sources.Constant one(k = 1) "Input";
equation
  connect(one.y, lag.u);
  annotation (experiment(StopTime = 2));
end UseMSL;
"""


def test_user_model_with_msl_blocks_matches_the_closed_form(tmp_path, monkeypatch):
    monkeypatch.setenv("MODELICAPATH", str(MSL))
    src = tmp_path / "src"
    src.mkdir()
    (src / "UseMSL.mo").write_text(USER_MODEL)
    fmu = build_fmu("UseMSL", [src], tmp_path / "out").fmu
    res = fmpy.simulate_fmu(str(fmu), stop_time=2.0, output_interval=0.01, output=["lag.y"])
    exact = 2.0 * (1.0 - np.exp(-res["time"] / 0.5))  # T y' = k u - y, y(0) = 0
    assert np.max(np.abs(res["lag.y"] - exact)) < 1e-6


@pytest.mark.parametrize("name", REQUIRED)
def test_required_example_verifies_or_is_refused_with_a_place(name, tmp_path, monkeypatch):
    """Either the example matches the reference, or the build refuses it naming a place."""
    monkeypatch.delenv("MODELICAPATH", raising=False)
    try:
        fmu = build_fmu(name, [], tmp_path / "out", libraries=[MSL]).fmu
    except BuildError as exc:
        msg = str(exc)
        assert re.search(r"\.mo:\d+", msg), f"refusal without a file:line: {msg[:500]}"
        assert name in msg or "model '" in msg
        return
    examples = conformance.discover_examples(MSL / "Modelica", name)
    (ex,) = [e for e in examples if e.name == name]
    if REF is None:
        pytest.skip("set RAILCOSIM_MSL_REFERENCE to compare with the reference results")
    # the output grid and tolerance the reference was computed with (as the bench does)
    ex.experiment.update(conformance.reference_settings(REF, name))
    try:
        ref = conformance.read_reference(REF, name)
    except OSError as exc:
        pytest.skip(f"no reference result for {name} under {REF}: {exc}")
    res = fmpy.simulate_fmu(
        str(fmu), start_time=ex.start, stop_time=ex.stop, output_interval=ex.interval,
        step_size=ex.interval, relative_tolerance=ex.tolerance, output=ref.signals,
    )
    for s in ref.signals:
        chk = conformance.compare_signal(
            s, ref.time, ref.columns[s], res["time"], res[s], ex.interval
        )
        assert chk.ok, chk


def test_chua_circuit_matches_an_independent_solution(tmp_path):
    """ChuaCircuit (its reference CSV is a large file that may be absent) against the same
    circuit written out here as three ODEs and solved by SciPy (DOP853, rtol 1e-12).

    Nodes: A = L.p = C2.p = G.p, B = G.n = C1.p = Nr.p; L.n -- Ro -- ground.
    C1 v1' = G (v2 - v1) - f(v1),  C2 v2' = -iL - G (v2 - v1),  L iL' = v2 - Ro iL,
    f: Chua's piecewise-linear resistor (Ga inside |v| < Ve, Gb outside).
    The circuit is chaotic, so the comparison stops at 1000 s (of the 50000 s experiment).
    """
    ga, gb, ve, g, ind, ro, c1, c2 = -0.757576, -0.409091, 1.0, 0.565, 18.0, 12.5e-3, 10.0, 100.0

    def f(v: float) -> float:
        if v < -ve:
            return gb * (v + ve) - ga * ve
        return gb * (v - ve) + ga * ve if v > ve else ga * v

    def rhs(_t: float, x: np.ndarray) -> list[float]:
        v1, v2, i = x
        return [(g * (v2 - v1) - f(v1)) / c1, (-i - g * (v2 - v1)) / c2, (v2 - ro * i) / ind]

    stop = 1000.0
    t = np.arange(0.0, stop + 0.5, 1.0)
    sol = solve_ivp(rhs, (0.0, stop), [4.0, 0.0, 0.0], t_eval=t, method="DOP853",
                              rtol=1e-12, atol=1e-12)
    name = "Modelica.Electrical.Analog.Examples.ChuaCircuit"
    fmu = build_fmu(name, [], tmp_path / "out", libraries=[MSL]).fmu
    res = fmpy.simulate_fmu(str(fmu), stop_time=stop, output_interval=1.0, step_size=1.0,
                            relative_tolerance=1e-9, output=["C1.v", "C2.v", "L.i"])
    for k, signal in enumerate(["C1.v", "C2.v", "L.i"]):
        exact = sol.y[k]
        assert np.max(np.abs(res[signal] - exact)) < 1e-6 * np.ptp(exact), signal


def _pid_controller_by_hand(t_out: np.ndarray) -> dict[str, np.ndarray]:
    """``Modelica.Blocks.Examples.PID_Controller`` written out here as six ODEs (SciPy).

    Plant: inertia1 (J1 = 1 kg m2) driven by the controller torque y, spring-damper
    (c = 1e4 N m/rad, d = 100 N m s/rad) to inertia2 (J2 = 2 kg m2) with a constant
    accelerating load torque of 10 N m: J1 w1' = y + tau_s, J2 w2' = 10 - tau_s,
    tau_s = c phi_rel + d w_rel. Set point: the integral ws of a KinematicPTP acceleration
    (+1 on [0.5, 1.5), 0 until 0.5 + pi/2, -1 for one more second; qd_max = qdd_max = 1,
    deltaq = pi/2). LimPID as PI (k = 100, Ti = 0.1, Ni = 0.1, |y| <= 12):
    u = k (ws - w1 + xI), y = clamp(u), Ti xI' = ws - w1 + (y - u)/(k Ni) (anti-windup).
    Initial values from the example's initial equations (steady state of the PI integrator,
    der(w_rel) = 0, a1 = 0, phi1 = 0, w_rel = 0): phi_rel = 10/c, xI = -10/k.
    """
    j1, j2, c, d, load = 1.0, 2.0, 1e4, 100.0, 10.0
    k, ti, ni, ymax = 100.0, 0.1, 0.1, 12.0
    edges = [0.0, 0.5, 1.5, 0.5 + np.pi / 2, 1.5 + np.pi / 2, float(t_out[-1])]
    accel = [0.0, 1.0, 0.0, -1.0, 0.0]

    def rhs(_t: float, x: np.ndarray, a: float) -> list[float]:
        _phi1, w1, phir, wr, xi, _ws = x
        u = k * (x[5] - w1 + xi)
        y = min(max(u, -ymax), ymax)
        tau_s = c * phir + d * wr
        a1 = (y + tau_s) / j1
        return [w1, a1, wr, (load - tau_s) / j2 - a1, (x[5] - w1 + (y - u) / (k * ni)) / ti, a]

    x = np.array([0.0, 0.0, load / c, 0.0, -load / k, 0.0])
    out = np.zeros((6, t_out.size))
    for lo, hi, a in zip(edges[:-1], edges[1:], accel, strict=True):
        sol = solve_ivp(rhs, (lo, hi), x, args=(a,), method="Radau", rtol=1e-11, atol=1e-13,
                        dense_output=True, max_step=0.01)
        sel = (t_out >= lo) & (t_out <= hi)
        out[:, sel] = sol.sol(t_out[sel])
        x = sol.y[:, -1]
    names = ["inertia1.phi", "inertia1.w", "spring.phi_rel", "spring.w_rel", "PI.I.y",
             "integrator.y"]
    return dict(zip(names, out, strict=True))


def test_pid_controller_matches_an_independent_solution(tmp_path):
    """PID_Controller against the hand-written SciPy model above, on the reference's grid
    (4 s, 5000 intervals, tolerance 1e-6: the MAP-LIB settings). Agreement within 1e-4 of
    each signal's range (the bench allows 1e-3); where the Dymola reference is present it
    is checked against the same SciPy solution (within 3e-4), so a disagreement says who
    is wrong. Measured: FMU vs SciPy at most 3.1e-5 of the range (spring.w_rel), Dymola vs
    SciPy at most 5.9e-5 (spring.w_rel)."""
    name = "Modelica.Blocks.Examples.PID_Controller"
    fmu = build_fmu(name, [], tmp_path / "out", libraries=[MSL]).fmu
    t = np.linspace(0.0, 4.0, 5001)
    exact = _pid_controller_by_hand(t)
    res = fmpy.simulate_fmu(str(fmu), stop_time=4.0, output_interval=0.0008, step_size=0.0008,
                            relative_tolerance=1e-6, output=list(exact))
    for s, x in exact.items():
        sim = np.interp(t, res["time"], res[s])
        assert np.max(np.abs(sim - x)) < 1e-4 * np.ptp(x), s
    if REF is None:
        return
    with contextlib.suppress(OSError):
        ref = conformance.read_reference(REF, name)
        keep = np.append(np.diff(ref.time) > 0, True)  # last row of a repeated time stamp
        at_ref = _pid_controller_by_hand(ref.time[keep])
        for s, x in at_ref.items():
            r = ref.columns[s]
            # Dymola's own error (DASSL, tolerance 1e-6) is up to 6e-5 of the range here
            assert np.max(np.abs(x - r[keep])) < 3e-4 * np.ptp(r), f"reference {s}"


def test_noise_densities_match_the_closed_forms(tmp_path):
    """Blocks.Examples.Noise.Densities: u = time - 10 through the three density blocks.

    Uniform on [-4, 4]: 1/8 inside, 0 outside; normal (mu = 0, sigma = 2):
    exp(-u^2/8)/(2 sqrt(2 pi)); Weibull (lambda = 3, k = 1.5): (k/lambda)(u/lambda)^(k-1)
    exp(-(u/lambda)^k) for u >= 0, else 0. (On the annotation's 0.02 s grid two signals
    seemed to disagree with the reference: its 0.01 s samples beside the jump of the
    uniform density at t = 6 s and the square-root kink of the Weibull density at t = 10 s
    were compared with a linear interpolation of the coarser output.)
    """
    name = "Modelica.Blocks.Examples.Noise.Densities"
    fmu = build_fmu(name, [], tmp_path / "out", libraries=[MSL]).fmu
    sig = ["uniformDensity_y", "normalDensity_y", "weibullDensity_y"]
    res = fmpy.simulate_fmu(str(fmu), stop_time=20.0, output_interval=0.01, step_size=0.01,
                            output=sig)
    u = res["time"] - 10.0
    up = np.maximum(u, 0.0)
    exact = {
        "uniformDensity_y": np.where(np.abs(u) <= 4.0, 1.0 / 8.0, 0.0),
        "normalDensity_y": np.exp(-(u**2) / 8.0) / (2.0 * np.sqrt(2.0 * np.pi)),
        "weibullDensity_y": np.where(u >= 0, 0.5 * (up / 3.0) ** 0.5 * np.exp(-((up / 3) ** 1.5)),
                                     0.0),
    }
    inner = np.abs(np.abs(u) - 4.0) > 1e-9  # the uniform density's jumps at u = -4 and 4
    for s in sig:
        keep = inner if s == "uniformDensity_y" else slice(None)
        assert np.max(np.abs(res[s][keep] - exact[s][keep])) < 1e-12, s


def _controlled_temperature_switch_times() -> list[float]:
    """Switching instants of Thermal.HeatTransfer.Examples.ControlledTemperature written out
    by hand: C dT/dt = P - G (T - TAmb), P = R_a i^2 with R_a = R (1 + alpha (T - T_ref)),
    i = V/(R_a + Ron) with the switch closed (controller output true), V/(1/Goff + R_a)
    open; the on-off controller (bandwidth 2 K) turns on below ref - 1 and off at ref + 1,
    ref = 25 degC, ramping to 50 degC over 2..8 s. DOP853 at 1e-12 with located events."""
    C, G, TAmb, V, R, alpha, Ron, Goff = 1.0, 0.1, 293.15, 10.0, 10.0, 1 / 255, 1e-5, 1e-5

    def ref(t):
        return 25 + 25 * np.clip((t - 2) / 6, 0, 1)

    def rhs(_, s, on):
        Ra = R * (1 + alpha * (s[0] - 293.15))
        i = V / (Ra + Ron) if on else V / (1 / Goff + Ra)
        return [(Ra * i * i - G * (s[0] - TAmb)) / C]

    t, T, on, times = 0.0, TAmb, True, []
    while t < 10.0:
        def event(tt, s, on, _on=on):
            return (s[0] - 273.15) - (ref(tt) + (1 if _on else -1))

        event.terminal = True
        stop = next(b for b in (2.0, 8.0, 10.0) if b > t + 1e-12)
        sol = solve_ivp(rhs, (t, stop), [T], args=(on,), events=event, method="DOP853",
                        rtol=1e-12, atol=1e-12)
        t, T = sol.t[-1], sol.y[0, -1]
        if sol.status == 1:
            on = not on
            times.append(t)
    return times


def test_controlled_temperature_hysteresis_matches_an_independent_solution(tmp_path):
    """The MSL OnOffController (y = pre(y) and u < ref + b/2 or u < ref - b/2: a Boolean
    through its own pre()) switches where the hand-written model above does, within 2e-4 s
    at every one of its 18 switchings (the FMU's output grid is 1e-4 s). The Dymola
    reference drifts 1.3 ms late by the 13th (t = 7.56 s), which the bench reports as a
    verify failure of onOffController.y."""
    name = "Modelica.Thermal.HeatTransfer.Examples.ControlledTemperature"
    fmu = build_fmu(name, [], tmp_path / "out", libraries=[MSL]).fmu
    res = fmpy.simulate_fmu(str(fmu), stop_time=10.0, output_interval=1e-4,
                            relative_tolerance=1e-9, output=["onOffController.y"])
    y = res["onOffController.y"]
    ours = res["time"][1:][np.diff(y) != 0]
    exact = _controlled_temperature_switch_times()
    assert len(ours) == len(exact) == 18
    assert np.max(np.abs(ours - np.array(exact))) < 2e-4
