"""Joint babbling and stick swinging (paper section 5, second and third experiments).

* **Joint babbling** (Figs. 13-14): "the robot moved individually its joints for 25 [sec]". The
  episode is a chain of one-period sine oscillations, each of ONE joint about the start posture
  (shoulder, elbow, shoulder, ...), with amplitudes drawn from the generator passed in; the other
  joint holds still. Every oscillation starts and ends at the centre, so the command is continuous.
  Near a joint limit an oscillation that does not fit both ways shrinks to fit, or, with
  ``BabblingConfig.edge='one_sided'``, swings one way, away from the limit and back.
  :func:`babbling_samples` turns the record into the learning samples the paper feeds every 500 ms:
  the perceived movement ``dtheta`` and the seen displacement ``dr_s`` of the stick tip.
* **Stick swinging** ("we make the robot hold and swing a stick. When the robot accidentally hits
  the target with the tip of the stick, it obtains concurrent tactile and visual information"): the
  shoulder swings sinusoidally about a centre posture while the elbow drifts slowly at random, until
  the palm switches report a number of hits, the caller's judge asks to stop, or time runs out
  (:func:`swing_until_hits`).  :func:`swing_centre` is the experimenter's placement of the target
  in the swing's path.

:class:`BabblingConfig` and :class:`SwingConfig` hold the two movements' parameters (the paper gives
only the 25 s episode).  All randomness comes from the ``np.random.Generator`` given.
"""

from __future__ import annotations

import itertools
from collections.abc import Iterator
from typing import Any, Literal

import numpy as np
from numpy.typing import ArrayLike

from bodyschema.behaviour.paths import start_posture
from bodyschema.behaviour.profiles import interpolate
from bodyschema.behaviour.recording import StepCallback, run_commands
from bodyschema.config import Config, param
from bodyschema.errors import ConfigError
from bodyschema.perception.markers import MarkerTracker

__all__ = [
    "BabblingConfig",
    "SwingConfig",
    "joint_babbling",
    "babbling_samples",
    "swing_commands",
    "swing_centre",
    "swing_until_hits",
]


class BabblingConfig(Config):
    """One joint-babbling episode (paper section 5, third experiment; Figs. 13-14)."""

    duration_s: float = param(
        25.0,
        unit="s",
        paper=25.0,
        doc="length of one episode ('moved individually its joints for 25 sec')"
        "; 0.5-600 s of robot time per episode",
        ge=0.5,
        le=600,
    )
    amplitude_rad: float = param(
        0.35,
        unit="rad",
        doc="largest oscillation amplitude (paper silent; 0.35 rad moves a 0.22 m tip by about 8 cm)"
        "; at most half a turn",
        gt=0,
        le=3.2,
    )
    period_s: float = param(
        2.5,
        unit="s",
        doc="period of one single-joint oscillation (paper silent); 0.2-60 s: at least four control periods",
        ge=0.2,
        le=60,
    )
    margin_rad: float = param(
        0.02,
        unit="rad",
        doc="distance kept from the joint limits (amplitudes shrink to fit); at most 1 rad",
        ge=0,
        le=1,
    )
    edge: Literal["symmetric", "one_sided"] = param(
        "symmetric",
        doc="an oscillation that does not fit both ways about a centre near a joint limit: 'symmetric' "
        "shrinks the sine to the smaller room; 'one_sided' swings away from the limit and back (a "
        "raised cosine with the sine's excursion 2|a| and peak speed, shrunk to the room on that side), "
        "so the postures up to the limit are babbled too (ours; on the development seeds 0-4 it changed "
        "no reach of the bent stick and its J_c error by a little either way, so it is not the default: "
        "see the README)",
    )


class SwingConfig(Config):
    """Swinging the held stick until it hits the target (paper section 5, second experiment).

    The defaults are the ones the tool-use experiment was tuned with (the swing functions carried
    0.45 rad and 2 s as their own defaults before, which no experiment used): a slower, smaller
    swing reaches the target near its end, decelerating as a reach arrives.
    """

    amplitude_rad: float = param(
        0.4,
        unit="rad",
        doc="largest shoulder swing amplitude (paper silent); at most half a turn",
        gt=0,
        le=3.2,
    )
    period_s: float = param(4.0, unit="s", doc="swing period (paper silent); 0.5-60 s", ge=0.5, le=60)
    elbow_jitter_rad: float = param(
        0.15,
        unit="rad",
        doc="largest random elbow offset from the centre posture, drawn per swing; at most half a turn",
        ge=0,
        le=3.2,
    )
    move_s: float = param(
        1.0,
        unit="s",
        doc="minimum-jerk move to the centre posture before swinging; 0.05-30 s of robot time",
        ge=0.05,
        le=30,
    )
    after_hit_s: float = param(
        1.5,
        unit="s",
        doc="recording time after the last requested hit; at most 30 s of robot time",
        ge=0,
        le=30,
    )


def _check_limits(limits: np.ndarray) -> np.ndarray:
    lim = np.asarray(limits, dtype=float)
    if lim.shape != (2, 2) or not np.all(lim[:, 0] < lim[:, 1]):
        raise ConfigError(f"joint limits {lim.tolist()}: expected [[lo1, hi1], [lo2, hi2]] rad, lo < hi")
    return lim


def joint_babbling(
    theta0: ArrayLike,
    limits: np.ndarray,
    rng: np.random.Generator,
    config: BabblingConfig | None = None,
    *,
    control_dt: float,
) -> np.ndarray:
    """Commands of one joint-babbling episode: individual sine oscillations of each joint in turn.

    Args:
        theta0: Centre posture (the current command), shape (2,), rad.
        limits: Joint limits, shape (2, 2), rad.
        rng: Draws each oscillation's amplitude (``U(0.5, 1) * amplitude_rad``) and sign.
        config: Episode length, amplitude, period and limit margin.
        control_dt: Control period, s.

    Returns:
        Commands from ``t = control_dt`` on, shape (round(duration_s / control_dt), 2), rad.

    Raises:
        ConfigError: For joint limits that are not ``lo < hi`` or a control period <= 0.
    """
    cfg = config if config is not None else BabblingConfig()
    lim = _check_limits(limits)
    if control_dt <= 0:
        raise ConfigError(f"babbling control period dt={control_dt} s: must be > 0")
    amplitude_rad, period_s, margin_rad = cfg.amplitude_rad, cfg.period_s, cfg.margin_rad
    n = int(round(cfg.duration_s / control_dt))
    t = np.arange(1, n + 1) * control_dt
    seg = np.floor(t / period_s).astype(int)
    n_seg = int(seg.max()) + 1
    amps = amplitude_rad * rng.uniform(0.5, 1.0, n_seg) * rng.choice([-1.0, 1.0], n_seg)
    centre = np.clip(np.asarray(theta0, dtype=float), lim[:, 0], lim[:, 1])
    out = np.repeat(centre[None, :], n, axis=0)
    joint = seg % 2
    phase = 2 * np.pi * (t - seg * period_s) / period_s
    wave = np.sin(phase)
    lift = (1.0 - np.cos(phase)) / 2.0  # 0 -> 1 -> 0
    for j in range(2):
        lo, hi = lim[j, 0] + margin_rad, lim[j, 1] - margin_rad
        below, above = max(0.0, centre[j] - lo), max(0.0, hi - centre[j])
        room = min(below, above)  # amplitude that fits both ways
        a = amps[seg]
        move = np.clip(a, -room, room) * wave
        if cfg.edge == "one_sided":
            # what does not fit both ways swings to the roomier side: excursion 2|a|, within its room
            away = 1.0 if above >= below else -1.0
            span = np.minimum(2.0 * np.abs(a), max(below, above))
            move = np.where(np.abs(a) > room, away * span * lift, move)
        out[:, j] = np.where(joint == j, centre[j] + move, centre[j])
    return out


def babbling_samples(
    record: dict[str, Any], *, every_s: float, point: str = "stick_tip"
) -> dict[str, np.ndarray]:
    """Learning samples of a babbling record at a fixed interval (paper: every 500 ms).

    The sampling stage; :func:`bodyschema.models.jacobian_learner.babbling_pairs` then forms the
    perceptron's ``(J_h^-1 dr, dtheta)`` pairs from sampled angles and seen positions.

    Args:
        record: A record of :func:`~bodyschema.behaviour.recording.run_commands`.
        every_s: Sampling interval, s (the paper's 500 ms is ``JacobianLearnerConfig.period_s``).
        point: Which seen marker moves (``"stick_tip"`` or ``"hand"``).

    Returns:
        ``{"t": (N,), "theta": (N, 2) rad at the start of each interval, "theta_mid": (N, 2) rad
        at its middle, "dtheta": (N, 2) rad (commanded, the efference copy), "dr": (N, 2) m seen
        displacement}``; intervals with an unseen marker are dropped. Over a 500 ms interval the
        posture changes by up to ~0.3 rad, so ``J_h`` is best evaluated at ``theta_mid`` when
        forming ``J_h^-1 dr`` (measured: 1.3% vs 5% error in the least-squares ``J_c`` of one
        25 s episode).
    """
    t = np.asarray(record["t"], dtype=float)
    if len(t) < 2:
        empty = {k: np.zeros((0, 2)) for k in ("theta", "theta_mid", "dtheta", "dr")}
        return empty | {"t": np.zeros(0)}
    dt = float(np.median(np.diff(t)))
    k = max(1, int(round(every_s / dt)))
    # sample at the steps whose vision exists, stepping k control periods
    pos = np.asarray(record["vision"][point], dtype=float)
    th = np.asarray(record["theta_cmd"], dtype=float)
    idx = np.arange(k - 1, len(t), k)
    a, b = idx[:-1], idx[1:]
    dr = pos[b] - pos[a]
    ok = np.all(np.isfinite(dr), axis=1)
    return {
        "t": t[a][ok],
        "theta": th[a][ok],
        "theta_mid": (0.5 * (th[a] + th[b]))[ok],
        "dtheta": (th[b] - th[a])[ok],
        "dr": dr[ok],
    }


def swing_commands(
    theta_center: ArrayLike,
    limits: np.ndarray,
    rng: np.random.Generator,
    config: SwingConfig | None = None,
    *,
    control_dt: float,
) -> Iterator[np.ndarray]:
    """An endless stream of swing commands: the shoulder swings, the elbow drifts at random.

    Each swing (one period) draws a new shoulder amplitude ``U(0.6, 1) * amplitude_rad`` and a new
    elbow offset ``U(-1, 1) * elbow_jitter_rad``, blended smoothly from the previous one.

    Args:
        theta_center: Centre posture, shape (2,), rad.
        limits: Joint limits, shape (2, 2), rad.
        rng: Random generator.
        config: Amplitude, period and elbow jitter of the swing.
        control_dt: Control period, s.

    Yields:
        Commands, shape (2,), rad, within the limits.
    """
    cfg = config if config is not None else SwingConfig()
    amplitude_rad, period_s, elbow_jitter_rad = cfg.amplitude_rad, cfg.period_s, cfg.elbow_jitter_rad
    lim = _check_limits(limits)
    c = np.asarray(theta_center, dtype=float)
    k = 0
    amp_prev, amp = 0.0, amplitude_rad * rng.uniform(0.6, 1.0)
    el_prev, el = 0.0, elbow_jitter_rad * rng.uniform(-1.0, 1.0)
    steps = max(2, int(round(period_s / control_dt)))
    while True:
        i = k % steps
        if i == 0 and k > 0:
            amp_prev, amp = amp, amplitude_rad * rng.uniform(0.6, 1.0)
            el_prev, el = el, elbow_jitter_rad * rng.uniform(-1.0, 1.0)
        w = 0.5 - 0.5 * np.cos(np.pi * (i + 1) / steps)  # smooth blend within the swing
        a = (1 - w) * amp_prev + w * amp
        e = (1 - w) * el_prev + w * el
        tt = (k + 1) * control_dt
        q = np.array([c[0] + a * np.sin(2 * np.pi * tt / period_s), c[1] + e])
        yield np.clip(q, lim[:, 0], lim[:, 1])
        k += 1


def swing_centre(
    l1: float,
    l_eff: float,
    target_xy: ArrayLike,
    limits: np.ndarray,
    offset_rad: float,
) -> np.ndarray | None:
    """A swing centre from which the shoulder swing sweeps a point at ``l_eff`` across the target.

    This is the experimenter's placement of the target in the swing's path (the robot knows neither
    the stick nor where it will hit): the posture that puts the point at the target, turned at the
    shoulder by ``offset_rad`` so the swing does not start in contact. Swing amplitudes above
    ``offset_rad`` then reach the target.

    Args:
        l1: Upper-arm length, m.
        l_eff: Distance of the swinging point along the forearm (``l2 + stick``), m.
        target_xy: Target, shape (2,), m.
        limits: Joint limits, shape (2, 2), rad.
        offset_rad: Shoulder offset from the touching posture, rad (its sign is tried first).

    Returns:
        The centre posture, shape (2,), rad, or ``None`` if the target is out of reach.
    """
    lim = _check_limits(limits)
    th = start_posture(l1, l_eff, target_xy, lim)
    if th is None:
        return None
    for off in (offset_rad, -offset_rad):
        cand = th + np.array([off, 0.0])
        if lim[0, 0] <= cand[0] <= lim[0, 1]:
            return cand
    return None


def swing_until_hits(
    arm: Any,
    tracker: MarkerTracker | None,
    rng: np.random.Generator,
    config: SwingConfig | None = None,
    *,
    control_dt: float,
    max_time_s: float,
    theta_center: ArrayLike | None = None,
    n_hits: int | None = 1,
    on_step: StepCallback | None = None,
) -> dict[str, Any]:
    """Swing the (stick-holding) arm until the palm switches report ``n_hits`` hits.

    A hit is a rising edge of either switch (any contact that presses a pad: the robot does not
    know which point touched). The run goes on ``config.after_hit_s`` after the last hit, stops when
    ``on_step`` asks, or stops at ``max_time_s``.

    Args:
        arm: The embodiment.
        tracker: Marker tracker (vision recorded when given).
        rng: Random generator for the swings.
        config: The swing (amplitude, period, elbow jitter, initial move, time after the last hit).
        control_dt: Control period, s.
        max_time_s: Longest swing, s of robot time.
        theta_center: Centre posture, rad (default: the current command); the arm first moves
            there smoothly in ``config.move_s`` (see :func:`swing_centre` for one that sweeps a
            target).
        n_hits: Hits to collect (``None``: swing until ``on_step`` asks to stop or time runs out).
        on_step: Extra per-step callback (e.g. a :class:`~bodyschema.behaviour.hit_judge.HitJudge`).

    Returns:
        The record of :func:`~bodyschema.behaviour.recording.run_commands` plus ``hit_indices``
        (steps of the rising edges, (H,) int) and ``hit_switch`` (which switch rose, (H,) int).
    """
    cfg = config if config is not None else SwingConfig()
    start = arm.joint_angles()
    centre = start if theta_center is None else np.asarray(theta_center, float)
    swing = swing_commands(centre, arm.joint_limits, rng, cfg, control_dt=control_dt)
    n_move = max(1, int(round(cfg.move_s / control_dt)))
    move = interpolate(start, centre, np.arange(1, n_move + 1) / n_move)  # minimum-jerk move to the centre
    cmds = itertools.chain(iter(move), swing)
    n_max = int(round(max_time_s / control_dt))
    state: dict[str, Any] = {"prev": np.zeros(2, bool), "hits": [], "which": [], "stop_at": None}

    def _cb(k: int, sample: dict[str, Any], frame: np.ndarray | None) -> bool:
        sw = np.asarray(sample["switches"], bool)
        rise = sw & ~state["prev"]
        state["prev"] = sw
        if rise.any() and state["stop_at"] is None:
            state["hits"].append(k)
            state["which"].append(int(np.argmax(rise)))
            if n_hits is not None and len(state["hits"]) >= n_hits:
                state["stop_at"] = k + int(round(cfg.after_hit_s / control_dt))
        stop = bool(on_step(k, sample, frame)) if on_step is not None else False
        return stop or (state["stop_at"] is not None and k >= state["stop_at"])

    def _limited() -> Iterator[np.ndarray]:
        for i, q in enumerate(cmds):
            if i >= n_max:
                return
            yield q

    rec = run_commands(arm, _limited(), tracker=tracker, control_dt=control_dt, on_step=_cb)
    rec["hit_indices"] = np.asarray(state["hits"], dtype=int)
    rec["hit_switch"] = np.asarray(state["which"], dtype=int)
    return rec
