"""Human-like reaching for the person demonstrator: minimum-jerk hand paths solved by mink.

A person's hand moves along a smooth, slightly curved path with a bell-shaped speed profile.
Flash and Hogan (1985, J. Neurosci. 5:1688) showed that such paths minimise the integrated squared
jerk; a path through a via point is then two quintics that meet at the via point with continuous
velocity, acceleration, jerk and snap (:func:`min_jerk_via`), the via time chosen to minimise the
cost.  How long a movement takes follows Fitts' law in Shannon's form, ``T = a + b log2(1 + D / W)``
(:func:`fitts_duration`); how far its end scatters follows Schmidt's law (1979, Psychol. Rev.
86:415): the effective target width grows with the mean speed ``D / T`` (:func:`endpoint_scatter`),
so faster movements scatter more.

The joint angles come from inverse kinematics on the person's own arms (:class:`PersonIK`), with
mink, the maintained differential IK library for MuJoCo (a quadratic programme per step: a frame
task on the hand's grasp point, a light task keeping the posture it starts from, joint limits).
A movement is solved ahead, sample by sample along its path (:meth:`PersonIK.plan`), and then
played to the position servos.
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

# isort: off
from bodyschema._mujoco import load_model  # first: it sets MUJOCO_GL before mink imports mujoco
import mink

# isort: on
from bodyschema.embodiments.person_mjcf import ARM_JOINTS, HANDS, REST_POSTURE

__all__ = [
    "min_jerk_via",
    "min_jerk",
    "fitts_duration",
    "endpoint_scatter",
    "PersonIK",
    "person_ik",
    "palm_down",
    "FITTS_A",
    "FITTS_B",
    "FITTS_WIDTH",
]

FITTS_A = 0.25  # Fitts intercept [s] (reaches to a cup: about 0.2-0.3 s)
FITTS_B = 0.17  # Fitts slope [s/bit]: a 0.3 m reach to a 4 cm object takes about 0.8 s
FITTS_WIDTH = 0.04  # target width of Fitts' index: the objects' size [m]
IK_DT = 0.02  # time step of the sampled plan [s]
_K = np.arange(6)  # powers of a quintic's terms
# _FALL[d, k]: the factor d/dt^d brings to t^k, k (k-1) ... (k-d+1) (0 for k < d)
_FALL = np.array(
    [[np.prod(np.arange(k - d + 1, k + 1)) if k >= d else 0.0 for k in range(6)] for d in range(6)]
)


def min_jerk(p0: np.ndarray, p1: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Minimum-jerk points from ``p0`` to ``p1`` (at rest at both ends) at phases ``s`` in [0, 1].

    Returns:
        Points, shape (len(s), D) for ``p0``, ``p1`` of shape (D,).
    """
    s = np.clip(np.asarray(s, float), 0.0, 1.0)[:, None]
    return p0 + (p1 - p0) * (10 * s**3 - 15 * s**4 + 6 * s**5)


def _via_coefficients(p0: np.ndarray, pv: np.ndarray, p1: np.ndarray, tv: float) -> np.ndarray:
    """Quintic coefficients (2, 6, D) of the two segments meeting at phase ``tv``."""

    def row(t: float, d: int) -> np.ndarray:
        return _FALL[d] * t ** np.maximum(_K - d, 0)

    a = np.zeros((12, 12))
    b = np.zeros((12, len(p0)))
    eqs = [(0, 0.0, 0, p0), (0, 0.0, 1, 0), (0, 0.0, 2, 0), (0, tv, 0, pv)]
    eqs += [(1, 1.0, 0, p1), (1, 1.0, 1, 0), (1, 1.0, 2, 0), (1, tv, 0, pv)]
    for i, (seg, t, d, v) in enumerate(eqs):
        a[i, 6 * seg : 6 * seg + 6] = row(t, d)
        b[i] = v
    for j, d in enumerate(range(1, 5)):  # continuity of velocity, acceleration, jerk, snap
        a[8 + j, :6], a[8 + j, 6:] = row(tv, d), -row(tv, d)
    return np.linalg.solve(a, b).reshape(2, 6, -1)


def min_jerk_via(
    p0: np.ndarray, pv: np.ndarray, p1: np.ndarray, s: np.ndarray, grid: int = 11
) -> tuple[np.ndarray, float]:
    """The minimum-jerk path from ``p0`` through ``pv`` to ``p1``, at phases ``s`` in [0, 1].

    At rest at both ends; the via phase minimises the integrated squared jerk over a grid in
    [0.25, 0.75] (Flash and Hogan's via-point solution).

    Args:
        p0, pv, p1: Start, via and end points, shape (D,).
        s: Phases, shape (N,).
        grid: Via phases tried.

    Returns:
        ``(points (N, D), via phase)``.
    """
    p0, pv, p1 = (np.asarray(v, float) for v in (p0, pv, p1))
    tt = np.linspace(0.0, 1.0, 201)
    best: tuple[float, float, np.ndarray] | None = None
    for tv in np.linspace(0.25, 0.75, grid):
        c = _via_coefficients(p0, pv, p1, float(tv))
        jerk = np.where(tt[:, None] < tv, _poly(c[0], tt, 3), _poly(c[1], tt, 3))
        cost = float(np.sum(jerk**2))
        if best is None or cost < best[0]:
            best = (cost, float(tv), c)
    assert best is not None
    _, tv, c = best
    s = np.clip(np.asarray(s, float), 0.0, 1.0)
    return np.where(s[:, None] < tv, _poly(c[0], s, 0), _poly(c[1], s, 0)), tv


def _poly(c: np.ndarray, t: np.ndarray, d: int) -> np.ndarray:
    """The ``d``-th derivative of the quintic with coefficients ``c`` (6, D) at ``t`` (N,): (N, D)."""
    return (_FALL[d] * np.asarray(t, float)[:, None] ** np.maximum(_K - d, 0)) @ c


def fitts_duration(distance: float, width: float = FITTS_WIDTH) -> float:
    """Time [s] of a reach over ``distance`` [m] to a target ``width`` [m] wide (Fitts, Shannon form)."""
    return FITTS_A + FITTS_B * float(np.log2(1.0 + max(distance, 0.0) / width))


def endpoint_scatter(distance: float, duration: float, reference: float) -> float:
    """Standard deviation of a reach's end point [m] by Schmidt's law, ``k D / T``.

    ``k`` is set so that a nominal 0.3 m reach (of :func:`fitts_duration`) scatters by ``reference``.
    """
    k = reference * fitts_duration(0.3) / 0.3
    return k * max(distance, 0.0) / max(duration, 1e-3)


def palm_down(forward: np.ndarray) -> np.ndarray:
    """The hand's orientation (3, 3) with its palm down and fingers along horizontal ``forward`` (2,)."""
    x = np.array([forward[0], forward[1], 0.0])
    x /= np.linalg.norm(x)
    z = np.array([0.0, 0.0, 1.0])
    return np.column_stack([x, np.cross(z, x), z])


class PersonIK:
    """Inverse kinematics on the person's own arms (a model of its arms alone, world frame).

    Args:
        xml: The person's kinematic MJCF (``body.person.kinematic_xml()``).
    """

    def __init__(self, xml: str) -> None:
        self.model = load_model(xml)
        self.config = mink.Configuration(self.model)
        m = self.model
        self.qadr = {
            h: np.array([m.jnt_qposadr[m.joint(f"person_{h[0]}_{j}").id] for j in ARM_JOINTS]) for h in HANDS
        }
        self.tasks = {
            h: mink.FrameTask(
                f"person_{h[0]}_grasp", "site", position_cost=1.0, orientation_cost=0.15, lm_damping=1e-3
            )
            for h in HANDS
        }
        self.posture = mink.PostureTask(m, cost=0.02)
        self.limits = [mink.ConfigurationLimit(m, min_distance_from_limits=0.02)]
        self._site = {h: m.site(f"person_{h[0]}_grasp").id for h in HANDS}
        self._rest = np.zeros(m.nq)  # the arm that does not move rests (its angles matter to no task)
        for h in HANDS:
            self._rest[self.qadr[h]] = REST_POSTURE

    def forward(self, hand: str, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Grasp point (3,) [m] and hand orientation (3, 3) of ``hand`` at arm angles ``q`` (7,)."""
        full = self._rest.copy()
        full[self.qadr[hand]] = q
        self.config.update(full)
        d = self.config.data
        sid = self._site[hand]
        return d.site_xpos[sid].copy(), d.site_xmat[sid].reshape(3, 3).copy()

    def plan(
        self, hand: str, q0: np.ndarray, points: np.ndarray, rots: np.ndarray, iters: int = 2
    ) -> np.ndarray:
        """Joint angles (N, 7) [rad] along a hand path: ``points`` (N, 3) [m], orientations (N, 3, 3).

        Each sample starts from the previous solution (``q0`` first) and takes ``iters`` IK steps;
        the posture task keeps the arm near its posture at the start (the least joint motion).
        """
        full = self._rest.copy()
        full[self.qadr[hand]] = q0
        self.config.update(full)
        self.posture.set_target(full)
        task = self.tasks[hand]
        out = np.zeros((len(points), 7))
        for i, (p, r) in enumerate(zip(points, rots, strict=True)):
            task.set_target(mink.SE3.from_rotation_and_translation(mink.SO3.from_matrix(r), p))
            for _ in range(iters):
                v = mink.solve_ik(self.config, [task, self.posture], IK_DT, "daqp", 1e-3, limits=self.limits)
                v[np.setdiff1d(np.arange(self.model.nv), self.qadr[hand])] = 0.0
                self.config.integrate_inplace(v, IK_DT)
            out[i] = self.config.q[self.qadr[hand]]
        return out


@lru_cache(maxsize=8)
def person_ik(xml: str) -> PersonIK:
    """The IK of the person described by ``xml`` (one per person, built once and reused)."""
    return PersonIK(xml)
