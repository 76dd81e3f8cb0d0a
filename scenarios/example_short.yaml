# Short example (about 4 s simulated): 1 s straight, 1 s transition, 2 s curve
# R = 1000 m with 150 mm cant at 120 km/h (cant deficiency 63 mm), passive.
name: example_short
system: ../orchestrator/passive.ssd
parameters:
  vehicle: {lambda: 0.15}
track:
  segments:
    - {type: straight, duration_s: 1}
    - {type: transition, duration_s: 1}
    - {type: curve, duration_s: 2, radius_m: 1000, cant_mm: 150, direction: left}
operation: {speed_kmh: 120}
steering: {mode: passive}
master: {step_s: 0.001}
outputs: {decimation: 10}
