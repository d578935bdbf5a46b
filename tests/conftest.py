"""Shared fixtures: the synthetic experiment is registered for every test session."""

from __future__ import annotations

import os
import sys
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
sys.path.insert(0, str(Path(__file__).parent))

import synthetic  # noqa: E402

synthetic.install()
