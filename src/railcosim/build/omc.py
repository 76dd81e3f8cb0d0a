"""OpenModelica backend: ``buildModelFMU(model, version="2.0", fmuType="cs")`` via omc."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from .errors import ToolchainError
from .fmu import BuildResult, model_identifier
from .pymoca_workarounds import source_files

NOT_INSTALLED = (
    "OpenModelica's compiler 'omc' is not installed (not found on PATH); "
    "use the default embedded compiler (--compiler embedded) or install OpenModelica"
)


def omc_available() -> bool:
    return shutil.which("omc") is not None


def build_fmu_omc(model_name: str, sources: list[Path], out_dir: Path) -> BuildResult:
    """Build ``model_name`` with OpenModelica into ``out_dir/<id>.fmu`` (FMI 2.0 CS)."""
    omc = shutil.which("omc")
    if omc is None:
        raise ToolchainError(NOT_INSTALLED)
    t0 = time.perf_counter()
    out_dir.mkdir(parents=True, exist_ok=True)
    files = source_files(sources)
    package_roots = sorted(
        {
            f
            for f in files
            if f.name == "package.mo" and not (f.parent.parent / "package.mo").exists()
        }
    )
    loads = [p for p in package_roots] or files
    with tempfile.TemporaryDirectory(prefix="railcosim-omc-") as tmp:
        script = Path(tmp) / "build.mos"
        lines = [f'loadFile("{p.resolve().as_posix()}"); getErrorString();' for p in loads]
        lines.append(
            f'buildModelFMU({model_name}, version="2.0", fmuType="cs", '
            f'fileNamePrefix="{model_identifier(model_name)}"); getErrorString();'
        )
        script.write_text("\n".join(lines) + "\n")
        proc = subprocess.run(
            [omc, str(script)], cwd=tmp, capture_output=True, text=True, check=False
        )
        produced = Path(tmp) / f"{model_identifier(model_name)}.fmu"
        if proc.returncode != 0 or not produced.exists():
            raise ToolchainError(
                f"omc failed to build {model_name} (exit {proc.returncode}):\n"
                f"{proc.stdout[-4000:]}\n{proc.stderr[-2000:]}"
            )
        target = out_dir / produced.name
        shutil.copyfile(produced, target)
    return BuildResult(model_name, target, False, time.perf_counter() - t0, {"compiler": "omc"})
