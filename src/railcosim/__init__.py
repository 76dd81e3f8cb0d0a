"""railcosim: co-simulation of rail vehicles with wheelset active steering."""

__version__ = "0.1.0"
