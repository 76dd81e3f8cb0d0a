"""Co-simulation master: SSP system structures, FMU instances, coupling, power bonds."""

from .master import ConnectionCheckError, Master, MasterSettings, RunResult, VariableStep
from .signals import VehicleTrackInputs
from .slave import FMUError
from .ssp import SystemStructureError, read_ssd

__all__ = [
    "ConnectionCheckError",
    "FMUError",
    "Master",
    "MasterSettings",
    "RunResult",
    "SystemStructureError",
    "VariableStep",
    "VehicleTrackInputs",
    "read_ssd",
]
