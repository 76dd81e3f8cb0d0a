"""Helpers for scenario tests: write YAML files into a temporary folder."""

from __future__ import annotations

import textwrap
from collections.abc import Callable
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ROOT / "scenarios"

VALID = """\
name: case_a
system: sys/active.ssd
fmus:
  vehicle: fmus/Vehicle.fmu
parameters:
  vehicle: {lambda: 0.15}
  steering: {lambda: 0.15}
track:
  segments:
    - {type: straight, duration_s: 2}
    - {type: transition, duration_s: 3}
    - {type: curve, duration_s: 14, radius_m: 1000, cant_mm: 150, direction: left}
    - {type: transition, duration_s: 3}
    - {type: straight, length_m: 50}
  grade_permille: 0
  irregularity: {spectrum: ore_b176_low, seed: 1, wavelength_min_m: 3, wavelength_max_m: 120}
operation: {cant_deficiency_mm: 85}
steering: {mode: active, strategy: pure_rolling}
master: {step_s: 0.001, stop_time_s: null, coupling: gauss_seidel, extrapolation: 0,
         iterations: 1, variable_step: null}
outputs: {dir: null, decimation: 10}
"""


@pytest.fixture
def write(tmp_path: Path) -> Callable[[str, str], Path]:
    def _write(name: str, text: str) -> Path:
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(textwrap.dedent(text))
        return path

    return _write
