"""Physics tests of the traction drive (RailCoSim.TractionDrive and its induction machine).

References are independent of the code under test:

- the induction machine's steady-state torque from the T equivalent circuit with complex
  impedances (per-phase rms phasors), computed here from table 3-2 of the thesis;
- the speed controller's static droop characteristic T = K_dc*(w* - w), K_dc = T_nom/(droop*w_base),
  from its design values (0.1 % droop at 2860 N.m and 3000 rpm);
- the power balance of the drive, which closes only if every loss is computed from the same
  currents that carry the power.

The drive FMU is stepped exactly as the co-simulation master will step it (1 ms communication
steps, DOPRI5 at tolerance 1e-6), with the wheelset emulated in Python by one inertia and a
load torque.
"""

from __future__ import annotations

import math
import re
from ctypes import byref
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi2 import (
    FMU2Slave,
    defaultCallbacks,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.validation import validate_fmu

# thesis table 3-2 (motor) and table A-1 (vehicle), written out independently of the Modelica
RS, RR = 6.97e-3, 4.718e-3
LLS, LLR, LM = 0.0205e-3, 0.3027e-3, 8.46e-3
POLE_PAIRS = 2
B_FRICTION = 0.08
J_MOTOR = 2.1
R0 = 0.4575
RATIO = 1.8
ETA_GEAR = 0.98  # the drive's default gear efficiency (a choice, not a thesis value)
M_AXLE = (34000 + 2 * 3000 + 4 * 1400) / 4  # vehicle mass per axle
J_WHEELSET = 140.0
T_NOM = 900e3 / (3000 * 2 * math.pi / 60)  # thesis eq. 3-60
K_DROOP = 2860 / (0.001 * 314.159)  # speed-controller static gain from its design values

COMM_STEP = 1e-3
TOLERANCE = 1e-6


# --------------------------------------------------------------------------- references


def equivalent_circuit_torque(v_hat: float, f_e: float, slip: float) -> tuple[float, float]:
    """Air-gap torque and stator current amplitude of the T equivalent circuit.

    Per-phase rms phasors: Z = Rs + jX_ls + jX_m || (Rr/s + jX_lr); the air-gap power
    3*|I_r|^2*Rr/s divided by the synchronous mechanical speed w_e/p is the torque.
    """
    w_e = 2 * math.pi * f_e
    v = v_hat / math.sqrt(2)
    z_m = 1j * w_e * LM
    z_r = RR / slip + 1j * w_e * LLR
    z = RS + 1j * w_e * LLS + z_m * z_r / (z_m + z_r)
    i_s = v / z
    i_r = i_s * z_m / (z_m + z_r)
    torque = 3 * abs(i_r) ** 2 * (RR / slip) / (w_e / POLE_PAIRS)
    return torque, math.sqrt(2) * abs(i_s)


# --------------------------------------------------------------------------- drive harness


@dataclass
class DriveRun:
    t: np.ndarray
    omega_wheel: np.ndarray
    out: dict[str, np.ndarray]
    omega_wheel_ref: float
    internal_steps: int


OUTPUTS = (
    "tau_wheel",
    "P_elec",
    "P_mech_wheel",
    "P_loss_motor",
    "P_loss_inverter",
    "P_loss_gear",
    "P_loss_supply",
    "T_em",
    "T_ref",
    "omega_m",
    "i_s",
    "V_dc",
    "W_stored",
)


def run_drive(
    fmu: str,
    v_ref: float,
    load_before: float,
    load_after: float,
    t_step: float,
    t_end: float,
) -> DriveRun:
    """Step the drive FMU against a Python wheelset: J*dw/dt = tau_wheel - T_load(t).

    The inertia is the axle's share of the vehicle mass at the rolling radius plus the
    wheelset spin inertia plus the rotor inertia referred through the gear (the FMU does not
    carry the rotor inertia). Explicit Euler in the master with the FMU's output of the step
    start (Jacobi-style coupling).
    """
    md = read_model_description(fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    messages: list[str] = []

    def logger(env, instance, status, category, message):
        messages.append(message.decode("utf-8", "replace"))

    callbacks = fmi2CallbackFunctions()
    callbacks.logger = fmi2CallbackLoggerTYPE(logger)
    callbacks.allocateMemory = defaultCallbacks.allocateMemory
    callbacks.freeMemory = defaultCallbacks.freeMemory
    try:
        from fmpy.logging import addLoggerProxy

        addLoggerProxy(byref(callbacks))
    except Exception:  # pragma: no cover - proxy only formats printf arguments
        pass
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=extract(fmu),
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="axle1",
    )
    slave.instantiate(callbacks=callbacks, loggingOn=True)
    j_wheel = M_AXLE * R0**2 + J_WHEELSET + RATIO**2 * J_MOTOR
    w_ref = v_ref / R0
    w = w_ref
    u_vr = [vr["omega_wheel"], vr["v_ref"]]
    y_vr = [vr[n] for n in OUTPUTS]
    n = round(t_end / COMM_STEP)
    ts = np.empty(n + 1)
    ws = np.empty(n + 1)
    ys = np.empty((n + 1, len(OUTPUTS)))
    try:
        slave.setupExperiment(tolerance=TOLERANCE, startTime=0.0)
        slave.setReal([vr["tau_wheel_init"]], [load_before])
        slave.enterInitializationMode()
        slave.setReal(u_vr, [w, v_ref])
        slave.exitInitializationMode()
        for k in range(n + 1):
            t = k * COMM_STEP
            slave.setReal(u_vr, [w, v_ref])
            y = slave.getReal(y_vr)
            ts[k], ws[k], ys[k] = t, w, y
            if k == n:
                break
            slave.doStep(t, COMM_STEP)
            load = load_before if t < t_step else load_after
            w += COMM_STEP * (y[0] - load) / j_wheel
        slave.terminate()
    finally:
        slave.freeInstance()
    steps = [int(m.group(1)) for s in messages if (m := re.search(r"\((\d+) steps", s))]
    return DriveRun(
        t=ts,
        omega_wheel=ws,
        out={name: ys[:, i] for i, name in enumerate(OUTPUTS)},
        omega_wheel_ref=w_ref,
        internal_steps=steps[-1] if steps else -1,
    )


@pytest.fixture(scope="module")
def drive_fmu(build_model):
    return str(build_model("RailCoSim.TractionDrive").fmu)


@pytest.fixture(scope="module")
def motoring_run(drive_fmu) -> DriveRun:
    """50 m/s, wheel load 1500 N.m stepping to 4500 N.m (0.9 of nominal) at t = 1 s."""
    return run_drive(drive_fmu, 50.0, 1500.0, 4500.0, t_step=1.0, t_end=9.0)


@pytest.fixture(scope="module")
def braking_run(drive_fmu) -> DriveRun:
    """60 m/s, the wheelset pushes (downhill): wheel load -1000 -> -3500 N.m, regenerating."""
    return run_drive(drive_fmu, 60.0, -1000.0, -3500.0, t_step=1.0, t_end=9.0)


# --------------------------------------------------------------------------- 1. machine


SLIPS = [0.002, 0.005, 0.01, 0.02, -0.002, -0.005, -0.01, -0.02]


@pytest.fixture(scope="module")
def machine_fmu(build_model):
    return str(build_model("TractionTests.MachineSteadyState").fmu)


def _machine_final(fmu: str, slip: float, frame: float) -> dict[str, float]:
    res = simulate_fmu(
        fmu,
        start_values={"slip": slip, "frame": frame, "V_hat": 500.0, "f_e": 75.0},
        stop_time=1.5,
        output_interval=0.01,
        relative_tolerance=1e-8,
        output=["T_em", "i_s", "P_in", "P_loss", "P_shaft"],
    )
    return {name: float(res[name][-1]) for name in res.dtype.names}


@pytest.mark.parametrize("slip", SLIPS)
def test_machine_torque_matches_equivalent_circuit(machine_fmu, slip):
    final = _machine_final(machine_fmu, slip, frame=1.0)
    t_ref, i_ref = equivalent_circuit_torque(500.0, 75.0, slip)
    assert math.copysign(1, final["T_em"]) == math.copysign(1, slip)
    assert final["T_em"] == pytest.approx(t_ref, rel=0.01)
    assert final["i_s"] == pytest.approx(i_ref, rel=0.01)
    # machine's own power balance in steady state
    assert final["P_in"] - final["P_loss"] - final["P_shaft"] == pytest.approx(
        0.0, abs=1e-6 * abs(final["P_in"])
    )


@pytest.mark.parametrize("slip", [0.01, -0.01])
def test_machine_torque_is_frame_independent(machine_fmu, slip):
    """Same machine in the stator-fixed frame (sinusoidal dq voltages)."""
    final = _machine_final(machine_fmu, slip, frame=0.0)
    t_ref, _ = equivalent_circuit_torque(500.0, 75.0, slip)
    assert final["T_em"] == pytest.approx(t_ref, rel=0.01)


# --------------------------------------------------------------------------- 2. speed


def test_speed_held_after_load_step(motoring_run):
    r = motoring_run
    err = (r.omega_wheel - r.omega_wheel_ref) / r.omega_wheel_ref
    after = r.t >= 1.0
    assert np.max(np.abs(err[after])) < 0.005
    # the load is carried: wheel torque settles on the new load
    assert r.out["tau_wheel"][-1] == pytest.approx(4500.0, rel=2e-3)
    # steady-state error is the designed droop: w_m* - w_m = T_em/K_dc
    droop_error = -r.out["T_em"][-1] / K_DROOP / (RATIO * r.omega_wheel_ref)
    assert err[-1] == pytest.approx(droop_error, rel=0.02)
    # torque reference inside the +-150 % limit and met by the machine
    assert np.max(np.abs(r.out["T_ref"])) <= 1.5 * T_NOM + 1e-6
    assert r.out["T_em"][-1] == pytest.approx(r.out["T_ref"][-1], rel=1e-3)


def test_speed_held_while_regenerating(braking_run):
    r = braking_run
    err = (r.omega_wheel - r.omega_wheel_ref) / r.omega_wheel_ref
    assert np.max(np.abs(err[r.t >= 1.0])) < 0.005
    assert r.out["tau_wheel"][-1] == pytest.approx(-3500.0, rel=2e-3)
    assert err[-1] > 0  # overspeed on the droop line when braking


def _gear_wheel_torque(t_shaft: float) -> float:
    """Documented gear characteristic (w > 0): eta*ratio*T motoring, (2 - eta)*ratio*T braking."""
    return RATIO * (ETA_GEAR if t_shaft >= 0 else 2 - ETA_GEAR) * t_shaft


def test_four_drives_on_one_vehicle_share_load(drive_fmu):
    """Four instances of the FMU drive one car through linear creep; wheel radii differ.

    With pure integrators the four speed errors could not all vanish (the radii differ), so
    the integrators would have no unique equilibrium. With the droop each drive has the static
    characteristic T_em = K_dc*(w* - w_m); the co-simulation must settle on the unique
    equilibrium of that characteristic, the gear, linear creep and the running resistance,
    computed here independently with fsolve.
    """
    from scipy.optimize import fsolve

    v_ref, f_res = 50.0, 20e3
    radii = R0 * (1 + np.array([0.5e-3, -0.5e-3, 0.25e-3, -0.25e-3]))
    k_creep = 2 * 15e6  # two wheels, f33 of table A-1 [N per unit creepage]
    m_car = 34000 + 2 * 3000 + 4 * 1400
    j_wheel = J_WHEELSET + RATIO**2 * J_MOTOR
    w_ref_m = RATIO * v_ref / R0

    md = read_model_description(drive_fmu)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    unzip = extract(drive_fmu)
    slaves = []
    for i in range(4):
        s = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzip,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=f"axle{i + 1}",
        )
        s.instantiate()
        s.setupExperiment(tolerance=TOLERANCE, startTime=0.0)
        s.setReal([vr["tau_wheel_init"]], [f_res * R0 / 4])
        slaves.append(s)
    v = v_ref
    w = v_ref / radii
    u_vr = [vr["omega_wheel"], vr["v_ref"]]
    y_vr = [vr["tau_wheel"], vr["T_em"]]
    n_sub = 10  # creep time constant J*v/(k*r^2) is about 1.2 ms: sub-step the mechanics
    h = COMM_STEP / n_sub
    t_end = 8.0
    n = round(t_end / COMM_STEP)
    err_max = 0.0
    try:
        for i, s in enumerate(slaves):
            s.enterInitializationMode()
            s.setReal(u_vr, [w[i], v_ref])
            s.exitInitializationMode()
        for k in range(n):
            tau = np.empty(4)
            for i, s in enumerate(slaves):
                s.setReal(u_vr, [w[i], v_ref])
                tau[i] = s.getReal(y_vr)[0]
                s.doStep(k * COMM_STEP, COMM_STEP)
            for _ in range(n_sub):
                force = k_creep * (w * radii - v) / v
                w = w + h * (tau - force * radii) / j_wheel
                v = v + h * (force.sum() - f_res) / m_car
            err_max = max(err_max, float(np.max(np.abs(w * R0 / v_ref - 1))))
        tau = np.array([s.getReal(y_vr)[0] for s in slaves])
        t_em = np.array([s.getReal(y_vr)[1] for s in slaves])
        for s in slaves:
            s.terminate()
    finally:
        for s in slaves:
            s.freeInstance()

    def residual(z):
        ws, vv = z[:4], z[4]
        t_em_ref = K_DROOP * (w_ref_m - RATIO * ws)
        tau_ref = np.array(
            [
                _gear_wheel_torque(t - B_FRICTION * RATIO * wi)
                for t, wi in zip(t_em_ref, ws, strict=True)
            ]
        )
        f = k_creep * (ws * radii - vv) / vv
        return np.r_[(tau_ref - f * radii) / 1e3, (f.sum() - f_res) / 1e3]

    z = fsolve(residual, np.r_[v_ref / radii, v_ref], xtol=1e-12)
    t_em_ref = K_DROOP * (w_ref_m - RATIO * z[:4])
    assert err_max < 0.005
    np.testing.assert_allclose(t_em, t_em_ref, rtol=0, atol=5e-3 * T_NOM)
    assert tau.sum() == pytest.approx(f_res * R0, rel=0.01)  # radii within 0.05 % of r0
    # all four drive (no axle brakes against the others) for these radius differences
    assert (tau > 0).all()


# --------------------------------------------------------------------------- 3. energy


def _balance(r: DriveRun) -> tuple[float, float]:
    o = {k: v[-1] for k, v in r.out.items()}
    losses = o["P_loss_motor"] + o["P_loss_inverter"] + o["P_loss_gear"] + o["P_loss_supply"]
    mech = o["tau_wheel"] * r.omega_wheel[-1]
    return o["P_elec"] - mech - losses, o["P_elec"]


@pytest.mark.parametrize("case", ["motoring_run", "braking_run"])
def test_steady_state_power_balance(case, request):
    r = request.getfixturevalue(case)
    residual, p_elec = _balance(r)
    assert abs(residual) < 0.005 * abs(p_elec)
    assert r.out["P_loss_gear"].min() >= 0.0
    assert r.out["P_loss_motor"].min() > 0.0
    assert r.out["P_loss_inverter"].min() > 0.0
    if case == "braking_run":
        assert p_elec < 0  # regenerated power returned to the supply
    # the motor loss is at least the stator copper loss 3/2*Rs*i_s^2 plus the friction loss
    o = {k: v[-1] for k, v in r.out.items()}
    assert o["P_loss_motor"] > 1.5 * RS * o["i_s"] ** 2 + B_FRICTION * o["omega_m"] ** 2


def test_energy_closes_over_transient(motoring_run):
    """Integrated over the run, input = sinks + stored-energy change (trapezoidal sums)."""
    r = motoring_run
    o = r.out
    sinks = (o["P_loss_motor"] + o["P_loss_inverter"] + o["P_loss_gear"] + o["P_loss_supply"]) + o[
        "tau_wheel"
    ] * r.omega_wheel
    e_in = np.trapezoid(o["P_elec"], r.t)
    e_out = np.trapezoid(sinks, r.t) + (o["W_stored"][-1] - o["W_stored"][0])
    assert e_in - e_out == pytest.approx(0.0, abs=1e-3 * e_in)


def test_drive_cost_is_one_internal_step_per_communication_step(motoring_run):
    r = motoring_run
    n = len(r.t) - 1
    assert 0 < r.internal_steps <= 2 * n  # wall time per step is measured in bench/, not here


# --------------------------------------------------------------------------- 4./5. FMU


def test_interface_names_units_causality(drive_fmu):
    md = read_model_description(drive_fmu)
    by_name = {v.name: v for v in md.modelVariables}
    expected = {
        "omega_wheel": ("input", "rad/s"),
        "v_ref": ("input", "m/s"),
        "tau_wheel": ("output", "N.m"),
        "P_elec": ("output", "W"),
        "P_loss_motor": ("output", "W"),
        "P_loss_inverter": ("output", "W"),
        "P_loss_gear": ("output", "W"),
        "T_em": ("output", "N.m"),
        "omega_m": ("output", "rad/s"),
        "i_s": ("output", "A"),
    }
    for name, (causality, unit) in expected.items():
        assert name in by_name, name
        v = by_name[name]
        assert v.causality == causality, name
        assert v.unit == unit, name
        assert v.description, name
    for name, value in {"r0": 0.4575, "gear_ratio": 1.8}.items():
        assert by_name[name].causality == "parameter"
        assert float(by_name[name].start) == pytest.approx(value)
    assert by_name["eta_gear"].causality == "parameter"
    assert by_name["J_referred"].unit == "kg.m2"
    assert md.coSimulation is not None


def test_inspect_cli_lists_interface(drive_fmu):
    from railcosim.inspect_fmu import describe_fmu

    text = describe_fmu(Path(drive_fmu))
    for name, causality, unit in [
        ("omega_wheel", "input", "rad/s"),
        ("v_ref", "input", "m/s"),
        ("tau_wheel", "output", "N.m"),
        ("P_elec", "output", "W"),
        ("i_s", "output", "A"),
    ]:
        assert re.search(
            rf"^\s+{name}\s+{causality}\s+\S+\s+Real\s+{re.escape(unit)}\s", text, re.M
        )


def test_validate_fmu(drive_fmu):
    assert validate_fmu(drive_fmu) == []
