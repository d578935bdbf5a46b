"""The cutaneo-motor experiment (paper 001); the package is being split out of one module."""

from bodyschema.experiments.cutaneo_motor.protocol import SPEC, CutaneoMotorConfig, run

__all__ = ["CutaneoMotorConfig", "SPEC", "run"]
