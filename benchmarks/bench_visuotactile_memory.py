"""Speed of the visuo-tactile memory: learning four bare-hand episodes (Fig. 11) and one recall.

Run ``python benchmarks/bench_visuotactile_memory.py``.  Four synthetic 3.6 s approaches at the
memory's 20 Hz (60, 90, 240 and 270 deg, touch at 2 s) are learned by a fresh memory, then the first
is recalled; the median wall time of 5 such rounds is printed (the vectorised NNN keeps it well under
a second on a 2-core machine).
"""

from __future__ import annotations

import numpy as np
from benchtools import median_time

from bodyschema.models.visuotactile_memory import VisuotactileMemory

DT = 0.05
DIRECTIONS = ((60.0, (1, 0)), (90.0, (1, 0)), (240.0, (0, 1)), (270.0, (0, 1)))


def _episodes(seed: int = 4) -> list[tuple[np.ndarray, ...]]:
    rng = np.random.default_rng(seed)
    out = []
    for deg, switches in DIRECTIONS:
        t = np.arange(0.0, 3.6, DT)
        d = 0.03 + (rng.uniform(0.08, 0.15) - 0.03) * (1.0 - np.clip(t / 2.0, 0.0, 1.0)) ** 1.5
        d = d + rng.normal(0.0, 0.001, len(t))
        phi = np.deg2rad(deg) + rng.normal(0.0, 0.05, len(t))
        touch = np.zeros((len(t), 2))
        touch[t >= 2.0 - 1e-9] = switches
        out.append((t, d, phi, touch))
    return out


def main() -> None:
    episodes = _episodes()

    def learn_and_recall() -> None:
        mem = VisuotactileMemory()
        for t, d, phi, touch in episodes:
            mem.learn_episode(t, d, phi, touch)
        mem.recall(episodes[0][0], episodes[0][3])

    s = median_time(learn_and_recall, repeats=5)
    print(f"four episodes learned and one recall: {s:.3f} s (median of 5)")


if __name__ == "__main__":
    main()
