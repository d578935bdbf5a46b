"""The tool-use experiment (paper: "Adaptive body schema for robotic tool-use"); see :mod:`.protocol`."""

from bodyschema.experiments.tool_use.protocol import SPEC, ToolUseConfig, run

__all__ = ["SPEC", "ToolUseConfig", "run"]
