"""The package version (the bottom layer, so every module may read it)."""

__version__ = "0.1.0"
