"""What the benchmarks share: the median wall time of a call (scripts in this folder import it)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable

__all__ = ["median_time"]


def median_time(fn: Callable[[], object], repeats: int = 20) -> float:
    """Median wall time of ``repeats`` calls of ``fn``, s (the median: robust to a busy machine)."""
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return statistics.median(out)
