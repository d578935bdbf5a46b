"""One seed in, named independent random streams out.

A run has one integer seed.  It enters once, through :class:`numpy.random.SeedSequence`, and every
consumer asks for its own stream by name (``"body"``, ``"protocol"``, ``"model"``, ``"sensor"``, ...).
Streams are keyed by a stable hash of the name, so adding a new stream never shifts the numbers of
the existing ones, and no code anywhere touches NumPy's global random state.

Example:
    >>> streams = RngStreams(seed=3)
    >>> a = streams["sensor"].normal(size=2)
    >>> b = RngStreams(seed=3)["sensor"].normal(size=2)
    >>> bool((a == b).all())
    True
"""

from __future__ import annotations

import zlib

import numpy as np

from bodyschema.errors import ConfigError

__all__ = ["RngStreams", "stream"]


def _key(name: str) -> int:
    return zlib.crc32(name.encode("utf-8"))


def stream(seed: int, name: str) -> np.random.Generator:
    """Return the generator named ``name`` of run ``seed``.

    Args:
        seed: The run seed (a non-negative integer).
        name: The stream's name; the same (seed, name) always gives the same sequence.

    Returns:
        A fresh :class:`numpy.random.Generator` (PCG64) at the start of that stream.
    """
    if int(seed) < 0:
        raise ConfigError(f"seed must be a non-negative integer, got {seed}")
    ss = np.random.SeedSequence(entropy=int(seed), spawn_key=(_key(name),))
    return np.random.Generator(np.random.PCG64(ss))


class RngStreams:
    """Lazily created, cached named streams of one run seed.

    ``streams[name]`` returns the same generator object each time within one run, so a consumer
    that draws repeatedly continues its own sequence; ``streams.fresh(name)`` restarts it.

    Args:
        seed: The run seed.
    """

    def __init__(self, seed: int) -> None:
        if int(seed) < 0:
            raise ConfigError(f"seed must be a non-negative integer, got {seed}")
        self.seed = int(seed)
        self._cache: dict[str, np.random.Generator] = {}

    def __getitem__(self, name: str) -> np.random.Generator:
        if name not in self._cache:
            self._cache[name] = stream(self.seed, name)
        return self._cache[name]

    def fresh(self, name: str) -> np.random.Generator:
        """A new generator at the start of stream ``name`` (not cached)."""
        return stream(self.seed, name)

    def child(self, name: str) -> RngStreams:
        """Streams of a sub-component, derived from this seed and ``name``.

        Useful for repeated sub-experiments (trial ``k``) that each need their own named streams.
        """
        sub = RngStreams.__new__(RngStreams)
        sub.seed = int(stream(self.seed, "child:" + name).integers(0, 2**63 - 1))
        sub._cache = {}
        return sub
