"""The markers' Kalman tracks: through gaps, past the gate, after a loss, through a rendered occlusion."""

from __future__ import annotations

import numpy as np

from bodyschema.behaviour.calibration import BOARD_HEIGHT_M, calibrate_camera, marker_tracker
from bodyschema.embodiments.planar_arm import PlanarArm
from bodyschema.perception.tracking import MarkerKalman, MarkerTracks, TrackingConfig
from bodyschema.sensors.lens import CameraConfig

DT = 0.05


def _walk(n: int, v: float = 0.2, noise: float = 3e-4, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """``n`` frames of a marker moving at ``v`` m/s along x, and its measurements with noise (m)."""
    t = DT * np.arange(n)
    true = np.c_[0.1 + v * t, np.full(n, 0.05)]
    return t, true + np.random.default_rng(seed).normal(0, noise, true.shape)


def test_a_constant_velocity_marker_is_predicted_through_a_gap():
    """Six unseen frames (0.3 s) of a marker at 0.2 m/s: the constant-velocity prediction stays within
    4 mm of the true path, where the last seen position falls 60 mm behind; one gap is counted."""
    t, z = _walk(60)
    true = np.c_[0.1 + 0.2 * t, np.full(60, 0.05)]
    kf = MarkerKalman(TrackingConfig())
    hidden = range(30, 36)
    out = np.array([kf.update(t[i], np.full(2, np.nan) if i in hidden else z[i]) for i in range(60)])
    err = np.linalg.norm(out[list(hidden)] - true[list(hidden)], axis=1)
    held = np.linalg.norm(z[29] - true[35])
    assert err.max() < 4e-3 < 0.05 < held, (err, held)
    assert kf.counts.coasted == 6 and np.allclose(kf.counts.gaps_s, [7 * DT])
    seen = [i for i in range(60) if i not in hidden]
    assert np.array_equal(out[seen], z[seen])  # seen frames are reported as measured, not smoothed


def test_a_marker_unseen_longer_than_coast_is_lost_and_reacquired_where_it_reappears():
    """Past ``coast_s`` the track reports NaN; the next sighting, anywhere, restarts it there."""
    t, z = _walk(40)
    kf = MarkerKalman(TrackingConfig(coast_s=0.2))
    for i in range(10):
        kf.update(t[i], z[i])
    out = [kf.update(t[i], np.full(2, np.nan)) for i in range(10, 20)]
    assert np.isfinite(out[0]).all() and np.isnan(out[-1]).all()
    assert kf.counts.coasted == 4 and kf.counts.lost == 6  # 0.05 .. 0.2 s after the last sighting
    far = np.array([-0.2, 0.3])
    assert np.array_equal(kf.update(t[20], far), far) and kf.counts.reacquired == 1


def test_the_gate_refuses_one_outlier_and_a_consistent_jump_restarts_the_track():
    """A single measurement 5 cm off the prediction is refused (the prediction is reported); two in a row
    at a new place restart the track there (``reacquire_after=2``)."""
    t, z = _walk(30)
    kf = MarkerKalman(TrackingConfig())
    for i in range(20):
        kf.update(t[i], z[i])
    out = kf.update(t[20], z[20] + [0.0, 0.05])
    assert np.linalg.norm(out - z[20]) < 3e-3 and kf.counts.gated == 1
    kf.update(t[21], z[21])
    jump = z[22] + [0.0, 0.08]
    refused = kf.update(t[22], jump)
    restarted = kf.update(t[23], z[23] + [0.0, 0.08])
    assert np.linalg.norm(refused - jump) > 0.05 and np.array_equal(restarted, z[23] + [0.0, 0.08])
    assert kf.counts.reacquired == 1


def test_the_tracker_follows_a_rendered_marker_through_an_occlusion():
    """The lit scene with the real camera (lens, noise, 30 ms exposure): the hand sweeps at ~0.17 m/s
    under the corner of the held checkerboard, which hides its marker (and partly hides it, and shades
    it) for several frames; the tracks bridge them within 8 mm of MuJoCo's truth, where frame-by-frame
    tracking has nothing and the last sighting falls three times as far behind."""
    with PlanarArm(lens=CameraConfig(), rng=np.random.default_rng(0)) as arm:
        raw = marker_tracker(arm, calibrate_camera(arm))
        tracks = MarkerTracks(raw, lambda: arm.time, TrackingConfig())
        arm.reset(np.radians([50.0, 60.0]), stick=False)
        arm.hide_target()
        arm.place_board((-0.1966, 0.2227, BOARD_HEIGHT_M))  # its corner over the path at 120 deg
        seen_raw, tracked, truth = [], [], []
        q = arm.joint_angles()
        for _ in range(30):  # the shoulder from 50 to 125 deg
            q = q + [1.0 * DT, 0.0]
            arm.move(q, DT)
            frame = arm.camera_frame()
            seen_raw.append(raw.positions(frame)["hand"])
            tracked.append(tracks.positions(frame)["hand"])
            truth.append(arm.true_positions()["hand"])
    seen_raw, tracked, truth = np.array(seen_raw), np.array(tracked), np.array(truth)
    hidden = np.isnan(seen_raw).any(axis=1)
    gap = np.flatnonzero(hidden)
    assert 2 <= len(gap) <= 10 and np.all(np.diff(gap) == 1) and gap[0] >= 5 and gap[-1] < 25, gap
    bridged = ~np.isfinite(seen_raw).all(axis=1) | (np.linalg.norm(tracked - seen_raw, axis=1) > 0)
    err = np.linalg.norm(tracked[bridged] - truth[bridged], axis=1)
    held = np.linalg.norm(seen_raw[gap[0] - 1] - truth[gap[-1]])
    assert np.isfinite(err).all() and err.max() < 8e-3 and held > 3 * err.max(), (err, held)
    c = tracks.counts["hand"]
    assert c.coasted == bridged.sum() >= len(gap) and len(c.gaps_s) == 1 and c.lost == 0


def test_a_marker_gone_while_nobody_looked_is_not_predicted():
    """After a look away longer than ``stale_s`` (the arm placed without vision, babbling at 2 Hz) an
    unseen marker is NaN at once: the track never reports a hidden target where it was."""
    t, z = _walk(10)
    kf = MarkerKalman(TrackingConfig())
    for i in range(10):
        kf.update(t[i], z[i])
    later = t[-1] + 0.5 * np.arange(1, 6)
    assert all(np.isnan(kf.update(s, np.full(2, np.nan))).all() for s in later)
    assert kf.counts.coasted == 0 and kf.counts.lost == 5


def test_the_run_counts_a_bridged_gap_as_an_occlusion_and_a_long_absence_not():
    """``marker_occlusions`` counts gaps between sightings no longer than ``coast_s`` (here 0.25 s
    hidden, and one partly hidden frame); a marker away longer (the target hidden for a trial) is lost
    frames, not an occlusion."""
    from bodyschema.experiments.tool_use.metrics import tracking

    t, z = _walk(60)
    kf = MarkerKalman(TrackingConfig())
    for i in range(60):
        gone = i in range(10, 14) or i in range(30, 50)  # 0.25 s hidden, then 1 s away
        kf.update(t[i], np.full(2, np.nan) if gone else z[i], area=12 if i == 55 else 40)
    m, _ = tracking({"hand": kf.counts}, coast_s=0.5)
    assert m["marker_occlusions"] == {"hand": 2} and np.isclose(m["marker_occlusion_max_s"]["hand"], 0.25)
    assert m["marker_unseen_frames"]["hand"] == 4 + 20 + 1 and m["marker_partial_frames"]["hand"] == 1
    assert m["marker_lost_frames"]["hand"] > 0 and m["marker_reacquisitions"]["hand"] == 1
