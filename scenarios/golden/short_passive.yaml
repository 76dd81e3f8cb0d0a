# Golden run (tests/golden/short_passive): passive vehicle entering a curve, about
# 3.5 s simulated. 1 s straight, 1.5 s transition, 2 s curve R = 1000 m with 150 mm
# cant at 120 km/h (cant deficiency 63 mm), conicity 0.15. Changing this file changes
# the golden trace: regenerate with `python -m railcosim.golden.regenerate --reason ...`.
name: golden_short_passive
system: ../../orchestrator/passive.ssd
parameters:
  vehicle: {lambda: 0.15}
track:
  segments:
    - {type: straight, duration_s: 1}
    - {type: transition, duration_s: 1.5}
    - {type: curve, duration_s: 2, radius_m: 1000, cant_mm: 150, direction: left}
operation: {speed_kmh: 120}
steering: {mode: passive}
master: {step_s: 0.001, stop_time_s: 3.5}
outputs: {decimation: 10}
