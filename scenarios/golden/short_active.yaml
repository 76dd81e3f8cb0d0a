# Golden run (tests/golden/short_active): the same curve entry as short_passive with
# active steering (pure-rolling reference), about 3.5 s simulated. Changing this file
# changes the golden trace: regenerate with `python -m railcosim.golden.regenerate --reason ...`.
name: golden_short_active
system: ../../orchestrator/active.ssd
parameters:
  vehicle: {lambda: 0.15}
  steering: {lambda: 0.15}
track:
  segments:
    - {type: straight, duration_s: 1}
    - {type: transition, duration_s: 1.5}
    - {type: curve, duration_s: 2, radius_m: 1000, cant_mm: 150, direction: left}
operation: {speed_kmh: 120}
steering: {mode: active, strategy: pure_rolling}
master: {step_s: 0.001, stop_time_s: 3.5}
outputs: {decimation: 10}
