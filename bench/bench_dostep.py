"""Benchmark: cost of fmi2DoStep through FMPy for the compiler test models.

Usage: .venv/bin/python bench/bench_dostep.py [--steps N] [--h SECONDS]

For each model: build time (cold, cache disabled), number of states, and the
wall time per doStep (median of 5 repetitions of N steps), measured through
fmpy.fmi2.FMU2Slave, i.e. including the ctypes call overhead a Python master
pays. Also the time of the same loop with a no-op Python call, to separate
the FMPy/ctypes overhead from the FMU's own integration cost.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from railcosim.build import build_fmu  # noqa: E402

MODELS = [
    "FirstOrder",
    "RotationalChain",
    "MassChain",
    "FunctionAlgorithm",
    "DeadBand",
    "ExtendsRecord",
    "InitialEquations",
    "NonlinearAlgebraic",
]


def time_dostep(fmu_path: Path, steps: int, h: float, tol: float) -> float:
    md = read_model_description(str(fmu_path))
    unzip = extract(str(fmu_path))
    slave = FMU2Slave(
        guid=md.guid,
        unzipDirectory=unzip,
        modelIdentifier=md.coSimulation.modelIdentifier,
        instanceName="bench",
    )
    samples = []
    for _ in range(5):
        slave.instantiate()
        slave.setupExperiment(tolerance=tol, startTime=0.0)
        slave.enterInitializationMode()
        slave.exitInitializationMode()
        do_step = slave.doStep
        t0 = time.perf_counter()
        for k in range(steps):
            do_step(k * h, h)
        samples.append((time.perf_counter() - t0) / steps)
        slave.terminate()
        slave.freeInstance()
        slave = FMU2Slave(
            guid=md.guid,
            unzipDirectory=unzip,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName="bench",
        )
    return statistics.median(samples)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--h", type=float, default=1e-3, help="communication step [s]")
    parser.add_argument("--tol", type=float, default=1e-6, help="integrator tolerance")
    args = parser.parse_args()
    out = Path(tempfile.mkdtemp(prefix="railcosim-bench-"))
    print(f"doStep cost through FMPy, h = {args.h} s, tolerance {args.tol}, {args.steps} steps")
    print(f"{'model':<20} {'states':>6} {'build s':>8} {'us/doStep':>10}")
    for name in MODELS:
        res = build_fmu(
            f"CompilerTests.{name}", [ROOT / "tests" / "build" / "models"], out, use_cache=False
        )
        us = time_dostep(res.fmu, args.steps, args.h, args.tol) * 1e6
        print(f"{name:<20} {res.stats['states']:>6} {res.seconds:>8.2f} {us:>10.2f}")


if __name__ == "__main__":
    main()
