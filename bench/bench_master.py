"""Benchmark: co-simulation master overhead per FMU per macro step, and thesis-case wall time.

Usage: .venv/bin/python bench/bench_master.py [--steps N] [--instances K]

1. Overhead: K instances of the tiny CompilerTests.FirstOrder FMU chained output -> input
   in an SSP system, stepped by the master for N macro steps. The time of the same doStep
   calls made directly (no transfer, no bookkeeping) is subtracted; what remains, divided by
   K*N, is the master's overhead per FMU per macro step (target: <= 20 us).
2. The passive and active railcosim systems (VehicleDynamics + 4 TractionDrive
   [+ 4 SteeringDrive]) on a synthetic 1000 m curve: wall time per simulated second.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path
from types import SimpleNamespace

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

from railcosim.build import build_fmu  # noqa: E402
from railcosim.cosim import Master, MasterSettings, VehicleTrackInputs, read_ssd  # noqa: E402


class NoSignals:
    names: list[str] = []

    def bind(self, master) -> None:
        pass

    def update(self, t, h, values) -> None:
        pass


def chain_ssd(fmu: Path, k: int, folder: Path) -> Path:
    comps, conns = [], []
    for i in range(k):
        comps.append(
            f'<ssd:Component name="c{i}" type="application/x-fmu-sharedlibrary" source="{fmu}">'
            '<ssd:Connectors><ssd:Connector name="u" kind="input"/>'
            '<ssd:Connector name="y" kind="output"/></ssd:Connectors></ssd:Component>'
        )
        if i:
            conns.append(
                f'<ssd:Connection startElement="c{i - 1}" startConnector="y" '
                f'endElement="c{i}" endConnector="u"/>'
            )
    text = (
        '<?xml version="1.0"?><ssd:SystemStructureDescription '
        'xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" version="1.0" '
        f'name="chain"><ssd:System name="chain"><ssd:Elements>{"".join(comps)}</ssd:Elements>'
        f"<ssd:Connections>{''.join(conns)}</ssd:Connections></ssd:System>"
        "</ssd:SystemStructureDescription>"
    )
    path = folder / "chain.ssd"
    path.write_text(text)
    return path


def overhead(steps: int, k: int) -> None:
    out = Path(tempfile.mkdtemp(prefix="railcosim-bench-"))
    fmu = build_fmu("CompilerTests.FirstOrder", [ROOT / "tests" / "build" / "models"], out).fmu
    master = Master(read_ssd(chain_ssd(fmu, k, out)), NoSignals(), MasterSettings(step=1e-3))
    master.initialize()
    t0 = time.perf_counter()
    master.run(steps * 1e-3)
    t_master = time.perf_counter() - t0
    # the same doStep calls without the master's transfer and bookkeeping
    slaves = [inst.slave for inst in master.order]
    t0 = time.perf_counter()
    for n in range(steps):
        t = 1e-3 * (steps + n)
        for s in slaves:
            s.do_step(t, 1e-3)
    t_raw = time.perf_counter() - t0
    master.close()
    per_step = t_master / steps * 1e6
    per_fmu = (t_master - t_raw) / (steps * k) * 1e6
    print(
        f"chain of {k} FirstOrder FMUs, {steps} steps: {per_step:.1f} us per macro step, "
        f"doStep alone {t_raw / steps * 1e6:.1f} us, master overhead {per_fmu:.2f} us per FMU "
        "per macro step"
    )


class Ramp:
    def sample(self, pos, out=None):
        f = np.clip((pos - 40.0) / 100.0, 0.0, 1.0)
        z = np.zeros_like(pos)
        return SimpleNamespace(kappa=f / 1000.0, phi=0.1 * f, grade=z, y_irr=z)


def thesis_case(seconds: float) -> None:
    v = 141 / 3.6
    tau = (837 + 15.97 * v + 0.928 * v * v) * 0.4575 / 4
    for kind in ("passive", "active"):
        params = {"vehicle": {"v0": v}}
        for i in range(1, 5):
            params[f"traction{i}"] = {"tau_wheel_init": tau}
        master = Master(
            read_ssd(ROOT / "orchestrator" / f"{kind}.ssd"),
            VehicleTrackInputs(Ramp(), v, 1.0 if kind == "active" else 0.0),
            MasterSettings(step=1e-3),
            parameters=params,
        )
        master.initialize()
        t0 = time.perf_counter()
        res = master.run(seconds)
        wall = time.perf_counter() - t0
        master.close()
        print(
            f"{kind:8s} system: {seconds:.0f} s simulated in {wall:.2f} s wall "
            f"({wall / seconds:.3f} s per simulated s, {wall / res.steps * 1e6:.0f} us per "
            f"macro step, {len(master.order)} FMUs)"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20000)
    parser.add_argument("--instances", type=int, default=9)
    parser.add_argument("--seconds", type=float, default=24.0)
    args = parser.parse_args()
    if not (ROOT / "fmus" / "VehicleDynamics.fmu").exists():
        sys.exit("build the FMUs first: railcosim build")
    overhead(args.steps, args.instances)
    thesis_case(args.seconds)


if __name__ == "__main__":
    main()
