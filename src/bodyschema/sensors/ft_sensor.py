"""The wrist force/torque sensor's normal force as its hardware reports it (paper 001, Fig. 9).

The paper monitors contact forces with a Lord 30-100 six-axis F/T sensor at the robot's wrist and
gives no figure of its accuracy.  A strain-gauge wrist sensor of that class reports the force with
three imperfections, each a setting of :class:`ForceTorqueConfig`:

* **noise**: white Gaussian noise on every reading (``noise_std_n``);
* **resolution**: the converter's quantum (``resolution_n``);
* **bias drift**: the zero wanders as a random walk (``bias_drift_n_per_sqrt_s`` per square root
  of robot time), which is why a robot tares its sensor when it knows nothing touches it.
  :meth:`ForceTorqueSensor.tare` takes the current reading of an unloaded sensor as its zero; the
  touch rig tares at every fresh start with the finger lifted clear.

``reading = round((force + bias - zero + noise) / resolution) * resolution``.  With every value 0 the
sensor is perfect (the readings are the physics' force).
"""

from __future__ import annotations

import math

import numpy as np

from bodyschema.config import Config, param

__all__ = ["ForceTorqueConfig", "ForceTorqueSensor"]


class ForceTorqueConfig(Config):
    """Noise, resolution and bias drift of the wrist F/T sensor (paper: a Lord 30-100, no figures)."""

    noise_std_n: float = param(
        0.05,
        unit="N",
        ge=0,
        le=2.0,
        doc="white noise of a reading (s.d.); ours: 0.05 N, a strain-gauge wrist sensor of the "
        "Lord 30-100's class and range (about 100 lbf along z); at most 2 N (10 % of the 20 N range)",
    )
    resolution_n: float = param(
        0.1,
        unit="N",
        ge=0,
        le=2.0,
        doc="converter quantum; ours: 0.1 N (about 1/40 lbf, a 12-bit reading over the sensor's range)",
    )
    bias_drift_n_per_sqrt_s: float = param(
        0.01,
        unit="N/sqrt(s)",
        ge=0,
        le=1.0,
        doc="random-walk drift of the zero between tares; ours: 0.01 N per sqrt(s) (0.1 N over 100 s, a "
        "thermal drift of a fraction of a percent of full scale per hour)",
    )


class ForceTorqueSensor:
    """A wrist F/T sensor's normal-force channel.

    Args:
        config: Noise, resolution and drift.
        rng: Generator of the noise and the drift.
    """

    def __init__(self, config: ForceTorqueConfig, rng: np.random.Generator) -> None:
        self.config = config
        self.rng = rng
        self.bias = 0.0
        self.zero = 0.0
        self._time = 0.0

    @property
    def tolerance(self) -> float:
        """The smallest force error a loop on this sensor can tell from its noise, N."""
        return max(self.config.resolution_n, 2.0 * self.config.noise_std_n)

    def _drift(self, time_s: float) -> None:
        dt = max(time_s - self._time, 0.0)
        self._time = max(time_s, self._time)
        if self.config.bias_drift_n_per_sqrt_s > 0 and dt > 0:
            self.bias += (
                self.config.bias_drift_n_per_sqrt_s * math.sqrt(dt) * float(self.rng.standard_normal())
            )

    def read(self, force: float, time_s: float) -> float:
        """The reported normal force for the physics' ``force`` (N) at robot time ``time_s`` (s), N."""
        self._drift(time_s)
        c = self.config
        value = force + self.bias - self.zero
        if c.noise_std_n > 0:
            value += c.noise_std_n * float(self.rng.standard_normal())
        if c.resolution_n > 0:
            value = round(value / c.resolution_n) * c.resolution_n
        return float(value)

    def tare(self, time_s: float) -> None:
        """Take the current (unloaded) reading as zero: the bias so far is removed, not the noise."""
        self._drift(time_s)
        self.zero = self.bias

    def close(self) -> None:
        """Nothing to release; lets a body attach it."""
