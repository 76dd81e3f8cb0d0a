"""when/reinit: state events located by the runtime, against analytic solutions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu

from railcosim.compiler import BuildError, UnsupportedModelicaError, build_fmu

EVENTS = Path(__file__).parent / "events"


@pytest.fixture(scope="module")
def fmu(tmp_path_factory):
    out = tmp_path_factory.mktemp("event-fmus")
    built: dict[str, Path] = {}

    def build(name: str) -> Path:
        if name not in built:
            built[name] = build_fmu(f"Events.{name}", [EVENTS], out, frontend="rumoca").fmu
        return built[name]

    return build


def _bounces(h0: float, g: float, e: float, n: int) -> tuple[list[float], list[float]]:
    """Impact times and rebound speeds of a ball dropped from h0 (closed form)."""
    t1 = np.sqrt(2 * h0 / g)
    v1 = g * t1
    times, speeds = [t1], [e * v1]
    for _ in range(1, n):
        times.append(times[-1] + 2 * speeds[-1] / g)
        speeds.append(e * speeds[-1])
    return times, speeds


def test_bouncing_ball_impact_times_within_1e_9_s(fmu):
    g, e, h0 = 9.81, 0.8, 1.0
    times, speeds = _bounces(h0, g, e, 5)
    dt = 1e-3
    res = simulate_fmu(
        str(fmu("BouncingBall")), stop_time=2.7, output_interval=dt, relative_tolerance=1e-10
    )
    t, h, v = res["time"], res["h"], res["v"]
    for tau, vk in zip(times, speeds, strict=True):
        # after the impact the motion is polynomial (exact for the integrator):
        # v(t) = vk - g (t - tau)  ->  the impact time from any sample after it
        j = int(np.searchsorted(t, tau)) + 3
        tau_measured = t[j] - (vk - v[j]) / g
        assert abs(tau_measured - tau) < 1e-9, (tau, tau_measured)
    # and the height between impacts
    k = np.searchsorted(times, t, side="right") - 1
    mask = k >= 0
    tau = np.asarray(times)[k[mask]]
    vk = np.asarray(speeds)[k[mask]]
    expected = vk * (t[mask] - tau) - 0.5 * g * (t[mask] - tau) ** 2
    assert np.max(np.abs(h[mask] - expected)) < 1e-8
    free = ~mask
    assert np.max(np.abs(h[free] - (h0 - 0.5 * g * t[free] ** 2))) < 1e-10


def test_restitution_parameter_is_tunable(fmu):
    g, e = 9.81, 0.5
    times, speeds = _bounces(1.0, g, e, 2)
    res = simulate_fmu(
        str(fmu("BouncingBall")),
        stop_time=1.5,
        output_interval=1e-3,
        relative_tolerance=1e-10,
        start_values={"e": e},
    )
    j = int(np.searchsorted(res["time"], times[1])) + 3
    assert abs(res["time"][j] - (speeds[1] - res["v"][j]) / g - times[1]) < 1e-9


def test_sawtooth_reset_is_exact_and_iterates_to_a_consistent_state(fmu):
    """x > 1 -> reinit(x, 0): after the reset the relation is false again (event iteration)."""
    r = 1.3
    res = simulate_fmu(
        str(fmu("Sawtooth")), stop_time=4.0, output_interval=0.01, relative_tolerance=1e-10
    )
    t = res["time"]
    expected = np.mod(r * t, 1.0)
    # the samples at the resets themselves (r t integer) are either 1 or 0: skip them
    away = np.abs(r * t - np.round(r * t)) > 1e-6
    assert np.max(np.abs(res["x"][away] - expected[away])) < 1e-9


def test_two_reinits_in_one_clause_use_pre_values(fmu):
    res = simulate_fmu(
        str(fmu("TwoClauses")), stop_time=2.0, output_interval=0.25, relative_tolerance=1e-10
    )
    t = res["time"]
    n_events = np.where(t > 0.5 + 1e-9, np.floor((t - 0.5) / 0.5 - 1e-9) + 1, 0)
    assert np.allclose(res["x"], t - 0.5 * n_events, atol=1e-9)
    assert np.allclose(res["y"], 2 * t + 10 * n_events, atol=1e-8)


def test_integer_counter_and_discrete_time_stamp(fmu):
    """when sin(2 pi f t) > 0.5: upward crossings at t = 1/12 + k (f = 1)."""
    res = simulate_fmu(
        str(fmu("CrossingCounter")), stop_time=3.5, output_interval=0.01, relative_tolerance=1e-10
    )
    t = res["time"]
    crossings = 1.0 / 12.0 + np.arange(4)
    count = np.searchsorted(crossings, t, side="left")  # crossings strictly before t
    away = np.min(np.abs(t[:, None] - crossings[None, :]), axis=1) > 1e-6
    assert np.array_equal(res["n"][away], count[away])
    last = np.where(count > 0, crossings[np.maximum(count - 1, 0)], -1.0)
    assert np.max(np.abs(res["t_last"][away] - last[away])) < 1e-9


def _thermostat(t, k=0.5, t_env=10.0, q=8.0, t_low=19.0, t_high=21.0, t0=20.0):
    """Closed form: exponential approach to T_env + Q/k (heating) or T_env, switching at
    the band limits."""
    out_t, out_h = np.empty_like(t), np.empty_like(t)
    start, temp, heating = 0.0, t0, True
    switches = []
    while start <= t[-1]:
        eq = t_env + (q / k if heating else 0.0)
        target = t_high if heating else t_low
        dur = -np.log((target - eq) / (temp - eq)) / k
        sel = (t >= start) & (t < start + dur)
        out_t[sel] = eq + (temp - eq) * np.exp(-k * (t[sel] - start))
        out_h[sel] = 1.0 if heating else 0.0
        start, temp, heating = start + dur, target, not heating
        switches.append(start)
    return out_t, out_h, np.array(switches)


def test_thermostat_when_elsewhen_hysteresis(fmu):
    res = simulate_fmu(
        str(fmu("Thermostat")), stop_time=4.0, output_interval=0.01, relative_tolerance=1e-10
    )
    t = res["time"]
    temp, heating, switches = _thermostat(t)
    away = np.min(np.abs(t[:, None] - switches[None, :]), axis=1) > 1e-6
    assert np.array_equal(res["heating"][away], heating[away])
    assert np.max(np.abs(res["T"][away] - temp[away])) < 1e-8


def test_sample_ticks_including_the_initial_one(fmu):
    res = simulate_fmu(
        str(fmu("Sampled")), stop_time=2.0, output_interval=0.01, relative_tolerance=1e-10,
        output=["y", "s"],
    )
    t = res["time"]
    m = np.floor(t / 0.25 + 1e-9)  # ticks after t = 0 up to t
    away = np.abs(t / 0.25 - np.round(t / 0.25)) > 1e-6
    assert np.array_equal(res["s"][away], (m + 1)[away])
    y = 0.25 * m * (m + 1) / 2 + (m + 1) * (t - 0.25 * m)  # integral of the staircase
    assert np.max(np.abs(res["y"] - y)) < 1e-9


def test_sample_with_an_offset_hits_its_ticks_exactly(fmu):
    res = simulate_fmu(
        str(fmu("SampledOffset")), stop_time=2.0, output_interval=0.05, relative_tolerance=1e-10,
        output=["n", "t_tick"],
    )
    t = res["time"]
    ticks = 0.1 + 0.3 * np.arange(7)
    away = np.min(np.abs(t[:, None] - ticks[None, :]), axis=1) > 1e-6
    count = np.searchsorted(ticks, t, side="right")
    assert np.array_equal(res["n"][away], count[away])
    last = np.where(count > 0, ticks[np.maximum(count - 1, 0)], -1.0)
    assert np.max(np.abs(res["t_tick"][away] - last[away])) < 1e-12


def test_time_events_are_hit_exactly(fmu):
    res = simulate_fmu(
        str(fmu("TimeEvents")), stop_time=1.0, output_interval=0.05, relative_tolerance=1e-10
    )
    t = res["time"]
    assert np.all(np.abs(res["t1"][t > 0.71] - 0.7) < 1e-12)
    assert np.all(res["t1"][t < 0.69] == 0.0)
    x = np.where(t <= 0.35, t, 0.35 + 2 * (t - 0.35))
    x = np.where(t > 0.7, 10 + 2 * (t - 0.7), x)
    away = np.abs(t - 0.7) > 1e-9  # the output at t = 0.7 may show either side
    assert np.max(np.abs(res["x"][away] - x[away])) < 1e-10


def test_time_event_at_an_instant_set_by_a_discrete_variable(fmu):
    """``when time >= (pre(count) + 1)*period`` (the MSL Pulse/Square sources; rumoca calls
    it a time event *deadline*): ticks at 0.3, 0.6, 0.9 s exactly, the pulse
    ``time < T_start + width`` is 1 on [k period, k period + width), so its integral at
    t = 1 s is 4 widths (intervals from 0, 0.3, 0.6, 0.9)."""
    res = simulate_fmu(
        str(fmu("Deadline")), stop_time=1.0, output_interval=0.01, relative_tolerance=1e-10,
        output=["count", "T_start", "y", "e"],
    )
    t = res["time"]
    ticks = np.floor(t / 0.3 + 1e-9)
    away = np.abs(t / 0.3 - np.round(t / 0.3)) > 1e-6
    assert np.array_equal(res["count"][away], ticks[away])
    assert np.max(np.abs(res["T_start"][away] - 0.3 * ticks[away])) < 1e-12
    assert abs(res["e"][-1] - 0.4) < 1e-9
    inside = (t - 0.3 * ticks > 1e-6) & (t - 0.3 * ticks < 0.1 - 1e-6)
    outside = (t - 0.3 * ticks > 0.1 + 1e-6) & away
    assert np.all(res["y"][inside] == 1.0) and np.all(res["y"][outside] == 0.0)


def test_initial_equation_of_a_discrete_variable(fmu, tmp_path):
    """``initial equation pre(tE) = 0.25`` sets the held value (x = t passes 0.5 at
    t = 0.5 s, then tE = 0.5); with ``fixed = true`` as well it is over-determined."""
    res = simulate_fmu(
        str(fmu("InitialDiscrete")), stop_time=1.0, output_interval=0.125,
        relative_tolerance=1e-10, output=["x", "tE"],
    )
    t = res["time"]
    assert np.all(res["tE"][t < 0.49] == 0.25)
    assert np.max(np.abs(res["tE"][t > 0.51] - 0.5)) < 1e-9
    with pytest.raises(BuildError, match=r"Events\.mo:\d+: .*over-determined: 'tE' has fixed"):
        build_fmu("Events.InitialDiscreteFixed", [EVENTS], tmp_path, frontend="rumoca")


def test_when_condition_on_a_self_latching_boolean_is_refused_not_recursed(tmp_path):
    """``a = pre(a) or x > 0.5`` used as ``when pre(a)``: a one-line refusal naming the
    variable and the line (it was a RecursionError)."""
    with pytest.raises(UnsupportedModelicaError, match=r"Events\.mo:\d+: a when-condition on 'a'"):
        build_fmu("Events.SelfLatch", [EVENTS], tmp_path, frontend="rumoca")


def test_edge_and_change_of_a_boolean(fmu):
    res = simulate_fmu(
        str(fmu("EdgeAndChange")),
        stop_time=2.9,
        output_interval=0.01,
        relative_tolerance=1e-10,
        output=["rises", "changes", "b"],
    )
    t = res["time"]
    up = 1.0 / 12.0 + np.arange(3)
    down = 5.0 / 12.0 + np.arange(3)
    both = np.sort(np.concatenate([up, down]))
    away = np.min(np.abs(t[:, None] - both[None, :]), axis=1) > 1e-6
    assert np.array_equal(res["rises"][away], np.searchsorted(up, t[away]))
    assert np.array_equal(res["changes"][away], np.searchsorted(both, t[away]))
    assert np.array_equal(res["b"][away], (np.sin(2 * np.pi * t[away]) > 0.5).astype(float))


def test_change_of_an_unlocatable_integer_is_refused_in_one_line(tmp_path):
    with pytest.raises(UnsupportedModelicaError) as err:
        build_fmu("Events.ChangeOfInteger", [EVENTS], tmp_path, frontend="rumoca",
                  use_cache=False)
    msg = str(err.value)
    assert "Events.mo:" in msg and "change" in msg and "Events.ChangeOfInteger" in msg
    assert "\n" not in msg


def test_when_initial_fires_once_at_initialization(fmu):
    res = simulate_fmu(
        str(fmu("InitialClause")), stop_time=1.0, output_interval=0.1, relative_tolerance=1e-10,
        output=["x", "n"],
    )
    assert np.all(res["n"] == 5)
    assert np.max(np.abs(res["x"] - (3 + res["time"]))) < 1e-12


def test_a_clocked_boolean_sample_holds_the_left_limit_between_ticks(fmu):
    """``y = sample(u, c)`` holds the left limit of u at each tick of c (Modelica 3.5,
    sec. 16.5.1): u = time >= 0.1 steps at t = 0.1, itself a tick of the 20 ms clock, so
    y is false up to the tick at 0.12 and true from then on, constant between ticks. (The
    runtime once made y follow u between ticks and took the value after the step: MSL
    Clocked.BooleanSignals.Sample1 was off by one tick.)"""
    res = simulate_fmu(
        str(fmu("ClockedSample")), stop_time=0.2, output_interval=0.005,
        relative_tolerance=1e-10, output=["y", "u"],
    )
    t = res["time"]
    tick = np.floor(t / 0.02 + 1e-9) * 0.02  # the last tick at or before t
    expected = tick > 0.1 + 1e-9
    assert np.array_equal(res["y"].astype(bool), expected), (t, res["y"])
    assert np.array_equal(res["u"].astype(bool), t >= 0.1 - 1e-12)


def test_periodic_clock_partition_with_previous_sample_and_hold(fmu):
    """Ticks t_k = k/4 (k = 0 at initialization). us_k is the left limit of u at t_k
    (Modelica 3.5, sec. 16.5.1): exp(-t_k), plus 10 only after the step at t = 0.5 (the
    tick at 0.5 still sees the value before the step); y_k = y_(k-1) + us_k / 4, held
    between ticks. Reference: the recurrence evaluated here."""
    res = simulate_fmu(
        str(fmu("ClockedSum")), stop_time=1.6, output_interval=0.05, relative_tolerance=1e-10,
        output=["us", "y", "yh", "x"],
    )
    tk = np.arange(0, 7) * 0.25
    us_k = np.exp(-tk) + np.where(tk > 0.5, 10.0, 0.0)
    y_k = np.cumsum(0.25 * us_k)
    k = np.floor(res["time"] / 0.25 + 1e-9).astype(int)
    assert np.max(np.abs(res["us"] - us_k[k])) < 1e-8
    assert np.max(np.abs(res["y"] - y_k[k])) < 1e-8
    assert np.max(np.abs(res["yh"] - y_k[k])) < 1e-8
    assert np.max(np.abs(res["x"] - np.exp(-res["time"]))) < 1e-8


def test_clock_transfers_read_new_values_at_coincident_ticks(fmu):
    """xs_k = exp(-k/10) at the ticks of c. a = subSample(xs, 3) ticks with every third tick
    of c and takes that tick's new value; b = superSample(xs, 2) ticks every 0.05 s and
    reads the latest xs (new at the coincident ticks); d = shiftSample(xs, 1, 2) ticks at
    0.05 + k/10 with the xs of 0.05 s earlier (0 before its first tick); e counts
    interval(xs) = 0.1 per tick of c. Reference: these closed forms."""
    res = simulate_fmu(
        str(fmu("ClockTransfers")), stop_time=1.0, output_interval=0.025,
        relative_tolerance=1e-10, output=["xs", "a", "b", "d", "e"],
    )
    t = res["time"]
    k = np.floor(t * 10 + 1e-9)  # ticks of c so far, minus one
    xs = np.exp(-k / 10)
    assert np.max(np.abs(res["xs"] - xs)) < 1e-8
    assert np.max(np.abs(res["a"] - np.exp(-3 * np.floor(t / 0.3 + 1e-9) / 10))) < 1e-8
    assert np.max(np.abs(res["b"] - xs)) < 1e-8
    shifted = np.floor((t - 0.05) * 10 + 1e-9)  # ticks of d so far, minus one
    d = np.where(t >= 0.05 - 1e-9, np.exp(-shifted / 10), 0.0)
    assert np.max(np.abs(res["d"] - d)) < 1e-8
    assert np.max(np.abs(res["e"] - 0.1 * (k + 1))) < 1e-9


def test_a_boolean_defined_by_sample_triggers_when_at_each_tick(fmu):
    """trig = sample(0.1, 0.25) is true at the ticks only: n counts them, last holds the
    time of the last one, and trig reads false between ticks (at the output points)."""
    res = simulate_fmu(
        str(fmu("SampleTrigger")), stop_time=1.0, output_interval=0.02,
        relative_tolerance=1e-10, output=["trig", "n", "last"],
    )
    t = res["time"]
    ticks = np.where(t >= 0.1 - 1e-9, np.floor((t - 0.1) / 0.25 + 1e-9) + 1, 0)
    assert np.array_equal(res["n"], ticks)
    last = np.where(ticks > 0, 0.1 + 0.25 * (ticks - 1), -1.0)
    assert np.max(np.abs(res["last"] - last)) < 1e-12
    assert not np.any(res["trig"])


def test_when_clock_equations_use_the_same_ticks_values(fmu):
    """`when c then y = 2*xs; big = xs > 0.5; end when` belongs to c's partition: at each
    tick t_k = k/4 it reads the xs of that tick (not the one before, as a when-equation
    on an event would), y_k = 2 exp(-t_k) and big_k = exp(-t_k) > 0.5."""
    res = simulate_fmu(
        str(fmu("ClockedWhen")), stop_time=1.2, output_interval=0.05,
        relative_tolerance=1e-10, output=["y", "big"],
    )
    tk = np.floor(res["time"] / 0.25 + 1e-9) * 0.25
    assert np.max(np.abs(res["y"] - 2 * np.exp(-tk))) < 1e-8
    assert np.array_equal(res["big"].astype(bool), np.exp(-tk) > 0.5)


def test_a_boolean_defined_through_its_own_pre_keeps_its_hysteresis(fmu):
    """on switches on where u = sin(3 t) rises through 0.8 and off where it falls through
    0.2, and keeps its value in between (read as an algebraic equation it has two
    solutions there, and the solver took on = u > 0.8: off at u = 0.8 already). y is the
    time spent on, from the closed-form switching instants."""
    res = simulate_fmu(
        str(fmu("Hysteresis")), stop_time=5.0, output_interval=0.01, relative_tolerance=1e-10,
        output=["on", "y"],
    )
    t = res["time"]
    period = 2 * np.pi / 3
    on_at = np.arcsin(0.8) / 3 + period * np.arange(3)
    off_at = (np.pi - np.arcsin(0.2)) / 3 + period * np.arange(3)
    on = np.zeros_like(t, dtype=bool)
    y = np.zeros_like(t)
    for a, b in zip(on_at, off_at, strict=True):
        on |= (t > a) & (t < b)
        y += np.clip(t - a, 0, b - a)
    away = np.min(np.abs(t[:, None] - np.concatenate([on_at, off_at])[None, :]), axis=1) > 1e-6
    assert np.array_equal(res["on"].astype(bool)[away], on[away])
    assert np.max(np.abs(res["y"] - y)) < 1e-8


def test_a_boolean_that_never_settles_is_an_error(fmu):
    """b = not pre(b) has no consistent value at any event: initialization stops naming
    the equation instead of choosing one."""
    from fmpy import extract, read_model_description
    from fmpy.fmi1 import FMICallException

    from .test_fmi_runtime import logging_slave

    path = fmu("Toggle")
    # FMU2Slave with a plain logger: simulate_fmu(logger=...) leaves a process-global
    # logger proxy that dangles after the test and crashes later FMU calls
    slave, messages = logging_slave(extract(str(path)), read_model_description(str(path)),
                                    "toggle")
    with pytest.raises(FMICallException):
        slave.init()
    slave.fmu.freeInstance()
    assert any("did not settle" in m and "b = " in m for m in messages), messages


def test_one_when_clause_assigning_several_variables(fmu):
    """a = pre(b), b = pre(a) + pre(b) at the ticks 0.05 + k/4 give the Fibonacci numbers
    (a = F(k), b = F(k + 1) after k ticks); c = a + 10 reads the new a of the same clause."""
    res = simulate_fmu(
        str(fmu("WhenTargets")), stop_time=2.0, output_interval=0.1, relative_tolerance=1e-10,
        output=["a", "b", "c"],
    )
    fib = [0, 1]
    while len(fib) < 20:
        fib.append(fib[-1] + fib[-2])
    k = np.where(res["time"] >= 0.05, np.floor((res["time"] - 0.05) / 0.25 + 1e-9) + 1, 0)
    k = k.astype(int)
    assert np.array_equal(res["a"], np.array(fib)[k])
    assert np.array_equal(res["b"], np.array(fib)[k + 1])
    assert np.array_equal(res["c"], np.where(k > 0, np.array(fib)[k] + 10, 0))


def test_when_clauses_firing_together_read_each_others_new_values(fmu):
    """At t = 0.1 both clauses fire; the equations active at an event are solved together,
    so b = a + 10 = 11 (the new a), not 10 (a before the event: what the update gave when
    each clause read the values before the event)."""
    res = simulate_fmu(
        str(fmu("SimultaneousWhens")), stop_time=1.5, output_interval=0.05,
        relative_tolerance=1e-10, output=["a", "b"],
    )
    t = res["time"]
    assert np.array_equal(res["a"], np.where(t >= 0.1, np.floor(t - 0.1 + 1e-9) + 1, 0))
    assert np.array_equal(res["b"], np.where(t >= 0.1, 11, 0))


@pytest.mark.parametrize("start", [0.0, 0.013])
def test_sample_anchored_at_the_start_time(fmu, start):
    """The ticks of sample(t0 + 1/f, 1/f) with t0 = time at initialization are start +
    k/50 (k >= 1) whatever the start time; x restarts at each and y_last = f x = 1."""
    res = simulate_fmu(
        str(fmu("SampleFromStart")), start_time=start, stop_time=start + 0.1,
        output_interval=0.005, relative_tolerance=1e-10, output=["x", "y_last", "n"],
    )
    since = res["time"] - start
    n = np.floor(since * 50 + 1e-9)
    assert np.array_equal(res["n"], n)
    assert np.max(np.abs(res["x"] - (since - n / 50))) < 1e-9
    assert np.max(np.abs(res["y_last"] - np.where(n > 0, 1.0, 0.0))) < 1e-9


def test_vector_clock_partition_and_subsample_of_a_vector(fmu):
    """y_k = y_(k-1) + 0.25 (1, 2) exp(-t_k) at t_k = k/4; a = subSample(y, 2) holds the y
    of every second tick (the new one at those ticks)."""
    res = simulate_fmu(
        str(fmu("ClockedVector")), stop_time=1.6, output_interval=0.05,
        relative_tolerance=1e-10, output=["y[1]", "y[2]", "a[1]", "a[2]"],
    )
    k = np.floor(res["time"] / 0.25 + 1e-9).astype(int)
    y1 = np.cumsum(0.25 * np.exp(-np.arange(8) * 0.25))
    for j, scale in ((1, 1.0), (2, 2.0)):
        assert np.max(np.abs(res[f"y[{j}]"] - scale * y1[k])) < 1e-8
        assert np.max(np.abs(res[f"a[{j}]"] - scale * y1[2 * (k // 2)])) < 1e-8


def test_event_clock_ticks_at_the_rising_edges_of_its_condition(fmu):
    """Clock(b), b = sin(10 t) > 0.5: ticks at t_k = asin(0.5)/10 + k 2 pi/10; xs = x(t_k)
    = t_k and n counts the ticks."""
    res = simulate_fmu(
        str(fmu("EventClock")), stop_time=2.0, output_interval=0.01,
        relative_tolerance=1e-10, output=["xs", "n"],
    )
    tk = np.arcsin(0.5) / 10 + 2 * np.pi / 10 * np.arange(4)
    n = np.searchsorted(tk, res["time"], side="right")
    assert np.array_equal(res["n"], n)
    xs = np.where(n > 0, tk[np.maximum(n - 1, 0)], 0.0)
    assert np.max(np.abs(res["xs"] - xs)) < 1e-9


def test_a_pre_defined_boolean_does_not_latch_an_intermediate_event_state(fmu):
    """At the rise of u at t = 0.021 the when-clause sets entryTime = time, so y = 0 and
    fire stays false; before the update, y = 0.021 - 0.001 would make fire true for one
    event-iteration pass, and off (through its own pre()) must not latch that: it turns
    off (conducts) only at each firing 0.004 + k/50 and blocks again where s < 0, at
    0.011 + k/50 (the MSL thyristor bridges fired at the natural commutation instead)."""
    res = simulate_fmu(
        str(fmu("ThyristorLatch")), stop_time=0.06, output_interval=1e-4,
        relative_tolerance=1e-10, output=["off", "fire"],
    )
    t = res["time"]
    phase = np.mod(t - 0.004, 0.02)
    conducting = (t >= 0.004) & (phase < 0.007)
    edges = np.concatenate([0.004 + 0.02 * np.arange(3), 0.011 + 0.02 * np.arange(3)])
    away = np.min(np.abs(t[:, None] - edges[None, :]), axis=1) > 2e-4
    assert np.array_equal(res["off"].astype(bool)[away], ~conducting[away])


def test_initial_as_a_value_is_true_only_while_initializing(fmu):
    """``if initial() then 5 else 2`` feeds the initial equation x = y (x(0) = 5) and is 2
    from the end of the initialization on; a Boolean set through initial() and its own
    pre() keeps its value; one that reads initial() alone is false after. When-clauses are
    not active during the initialization (Modelica 3.6, 8.6): atStart's rise there fires
    nothing, its fall at the end of the initialization is an event where ``when not
    atStart`` fires once."""
    res = simulate_fmu(str(fmu("InitialValue")), stop_time=1.0, output_interval=0.1,
                       output=["x", "y", "started", "atStart", "n", "m"])
    assert np.max(np.abs(res["x"] - 5 * np.exp(-res["time"]))) < 1e-7
    assert np.all(res["y"] == 2)
    assert np.all(res["started"]) and not np.any(res["atStart"])
    assert np.all(res["n"] == 0) and np.all(res["m"] == 1)


def test_terminal_fires_when_the_run_ends(fmu):
    """terminal() is false during the run; fmi2Terminate ends it with a last event where
    ``when terminal()`` records x(T) = exp(-T), read after fmi2Terminate."""
    from fmpy import extract, read_model_description

    from .test_fmi_runtime import Slave

    path = str(fmu("TerminalValue"))
    s = Slave(extract(path), read_model_description(path), "terminal")
    s.init()
    for k in range(10):
        s.fmu.doStep(0.1 * k, 0.1)
        x, x_end, flag = s.get("x", "xEnd", "flag")
        assert (x_end, flag) == (-1.0, 0.0)
    s.fmu.terminate()
    x, x_end, flag = s.get("x", "xEnd", "flag")
    assert abs(x - np.exp(-1.0)) < 1e-7 and x_end == x and flag == 1.0
    s.fmu.freeInstance()
