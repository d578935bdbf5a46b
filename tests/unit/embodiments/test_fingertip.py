"""The fingertip embodiment: its wrist, force sensor, penetration field and elastic-foundation contact."""

from __future__ import annotations

import numpy as np
import pytest

from bodyschema.config import apply_overrides
from bodyschema.embodiments.fingertip import JOINTS, Fingertip, FingertipConfig, PadConfig
from bodyschema.embodiments.touch_rig import TouchRig
from bodyschema.errors import ConfigError, InputError
from bodyschema.sensors.tactile_array import TactileArray, TactileArrayConfig


@pytest.fixture(scope="module")
def finger() -> Fingertip:
    return Fingertip()


def rig_of(finger: Fingertip, seed: int = 0, **config: float) -> TouchRig:
    array = TactileArray(
        finger.grid_u, finger.grid_v, TactileArrayConfig(**config), np.random.default_rng(seed)
    )
    return TouchRig(finger, array)


def test_model_names_and_readings(finger: Fingertip) -> None:
    """All six wrist joints and the F/T sensor are named; readings have their shapes and are finite."""
    m = finger.model
    assert [m.joint(j).name for j in JOINTS] == list(JOINTS)
    assert m.sensor("wrist_force").dim[0] == 3 and m.sensor("wrist_torque").dim[0] == 3
    finger.reset()
    finger.move(finger.command())  # settle in the air
    assert finger.encoders().shape == (6,) and np.all(np.isfinite(finger.encoders()))
    assert finger.wrist_wrench().shape == (6,)
    assert abs(finger.normal_force()) < 0.02  # tared: no contact, no force
    assert finger.penetration_field().shape == (len(finger.grid_v), len(finger.grid_u))
    assert not finger.penetration_field().any()


def test_press_reaches_the_standard_force(finger: Fingertip) -> None:
    """Pressing at the paper's 13 N on any cone height gives 13 N at the wrist sensor."""
    for r in (0.011, 0.02, 0.029):
        finger.reset(finger.standard_pose(r))
        assert finger.press(13.0) == pytest.approx(13.0, abs=0.1)
        assert finger.penetration_field().max() == pytest.approx(finger.contact_depth(), rel=0.02)


def test_pressure_integral_matches_force_sensor(finger: Fingertip) -> None:
    """After one calibration press, the array's pressure integral tracks the F/T normal force within
    3 % (median within 1 %) over 10-30 mm cones, 3-18 N and tilted pads, and the calibration finds
    the pad's own modulus."""
    rig = rig_of(finger)
    rig.start(0.02, 0.0, 0.0, 13.0)
    modulus = 13.0 / (finger.penetration_field().sum() * rig.array.cell_area)
    assert modulus == pytest.approx(finger.pad.modulus, rel=0.01)
    rig.array.calibrate(modulus)
    rel = []
    for r in (0.011, 0.016, 0.021, 0.026, 0.029):
        for f, tilt in ((3.0, 0.0), (8.0, 0.05), (13.0, -0.05), (18.0, 0.0)):
            t = rig.start(r, tilt, -tilt, f)
            rel.append(abs(t.force_ef - t.force_ft) / t.force_ft)
            c = finger.command()
            c[2] -= 2e-4  # a micro-movement keeps them together
            c[4] += 0.02
            finger.move(c)
            t = rig.sense()
            rel.append(abs(t.force_ef - t.force_ft) / t.force_ft)
    assert np.median(rel) < 0.01 and max(rel) < 0.03


def test_point_contact_ignores_the_contact_area() -> None:
    """MuJoCo's plain point contact (``contact="point"``) carries the same force at the same depth on
    a sharp and a flat cone, unlike the elastomer: the foundation contact is what makes them agree."""
    finger = Fingertip(FingertipConfig(pad=PadConfig(contact="point")))
    rel = []
    for r in (0.011, 0.029):
        finger.reset(finger.standard_pose(r))
        f_ft = finger.press(13.0)
        rel.append(finger.foundation_force(finger.penetration_field()) / f_ft)
    assert rel[1] / rel[0] > 1.25  # 30 mm carries > 25 % more at the same force/depth law


def test_same_commands_same_trajectory() -> None:
    """Two fingertips given the same commands follow the same trajectory bit for bit."""
    out = []
    for _ in range(2):
        f = Fingertip()
        f.reset(f.standard_pose(0.015))
        f.press(10.0)
        f.move(f.command() + np.array([0, 0, -1e-4, 0, 0.02, -0.01]))
        out.append(np.concatenate([f.encoders(), f.wrist_wrench()]))
    assert np.array_equal(out[0], out[1])


def test_bad_requests_raise_clear_errors(finger: Fingertip) -> None:
    """A radius the scene lacks, a force above the sensor's range or a pose off the wrist's range fail."""
    rig = rig_of(finger)
    with pytest.raises(InputError, match="not in the scene"):
        finger.standard_pose(0.040)
    with pytest.raises(InputError, match="sensor's range"):
        rig.start(0.02, 0.0, 0.0, 25.0)
    with pytest.raises(InputError, match="outside the wrist's range"):
        finger.move(np.array([0.0, 0.0, 0.1, 0.0, 2.0, 0.0]))


@pytest.mark.parametrize(
    "obj",
    [
        '<geom name="block" type="box" size="0.02 0.02 0.01" pos="0 0 0.04" class="object"/>',
        '<geom name="ball" type="sphere" size="0.02" pos="0 0 0.03" class="object"/>',
        '<geom name="bar" type="capsule" size="0.01 0.02" pos="0 0 0.04" euler="1.5708 0 0" class="object"/>',
    ],
    ids=["box", "sphere", "capsule-by-rays"],
)
def test_any_mjcf_object_can_be_touched(obj: str) -> None:
    """Boxes, spheres and other geoms give a penetration field whose integral follows the F/T force."""
    f = Fingertip(objects_xml=obj)
    f.reset(np.array([0.0, 0.0, 0.0515, 0.0, 0.0, 0.0]))
    force = f.press(6.0)
    pen = f.penetration_field()
    assert force == pytest.approx(6.0, abs=0.1)
    assert pen.max() == pytest.approx(f.contact_depth(), rel=0.05)
    assert (pen > 0).sum() > 20
    f.move(f.command(), duration_s=0.02)
    assert f.foundation_force(f.penetration_field()) == pytest.approx(f.normal_force(), rel=0.03)


def test_penetration_field_loses_no_overlap_to_its_speed_ups() -> None:
    """The field (computed only on pad points near the contact, against nearby hull faces) equals
    the overlap computed at every pad point against the whole geom, for cones at tilted poses and
    for other geom types."""
    cases = [("", (r, th, al)) for r, th, al in ((0.011, 0.1, -0.1), (0.029, -0.1, 0.12))]
    cases += [
        (f'<geom name="o" type="{kind}" size="{size}" pos="0 0 0.04" {rot} class="object"/>', None)
        for kind, size, rot in (
            ("box", "0.02 0.02 0.01", 'euler="0.1 0.2 0.3"'),
            ("capsule", "0.01 0.02", 'euler="1.5708 0 0"'),
            ("ellipsoid", "0.03 0.02 0.01", 'euler="0 0.3 0"'),
        )
    ]
    for xml, cone in cases:
        f = Fingertip(objects_xml=xml)
        if cone is None:
            f.reset(np.array([0.0, 0.0, 0.0515, 0.0, 0.1, -0.1]))
        else:
            pose = f.standard_pose(cone[0])
            pose[4] += cone[1]
            pose[5] += cone[2]
            f.reset(pose)
        f.press(8.0)
        field = f.penetration_field()
        touched = {int(g) for c in f.data.contact[: f.data.ncon] for g in c.geom} - {f.model.geom("pad").id}
        pts, nin = f.grid_points_world()
        full = np.zeros(len(pts))
        for gid in touched:
            full = np.maximum(
                full, f.field.geom_penetration(gid, pts, nin, f.data.geom_xpos[gid].copy(), 1.0)
            )
        assert (field > 0).sum() > 20
        assert np.array_equal(field.ravel(), full)


def test_step_advances_time_and_renews_the_field(finger: Fingertip) -> None:
    """step(n) advances robot time by n timesteps and the penetration field is read anew afterwards
    (the finger sinks under its servo's command, so a cached field would be stale)."""
    finger.reset(finger.standard_pose(0.02))
    finger.press(8.0)
    cmd = finger.command()
    cmd[2] -= 2e-4
    finger.data.ctrl[:6] = cmd  # a new set-point, then raw physics steps
    before, t0 = finger.penetration_field(), finger.time
    finger.step(25)
    assert finger.time == pytest.approx(t0 + 25 * finger.timestep)
    assert finger.penetration_field().max() > before.max() + 5e-5
    assert finger.steps_for(finger.settle_s) == 30


def test_camera_frame_shows_the_finger(finger: Fingertip) -> None:
    """The side camera shows the finger's geoms (group 3, hidden by MuJoCo's default scene option):
    the elastomer's orange appears in the frame, and only where the finger is."""
    finger.reset(finger.standard_pose(0.02))
    img = finger.camera_frame().astype(int)
    assert img.shape == (240, 320, 3)
    orange = (img[..., 0] > img[..., 2] + 60) & (img[..., 0] > 120)
    assert 200 < orange.sum() < 0.2 * img.shape[0] * img.shape[1]


def test_config_bounds_are_checked() -> None:
    """A timestep above 5 ms or an unknown pad contact model is refused with the key named."""
    with pytest.raises(ConfigError, match="timestep"):
        apply_overrides(FingertipConfig(), ["timestep=0.01"])
    with pytest.raises(ConfigError, match="pad.contact"):
        apply_overrides(FingertipConfig(), ["pad.contact=rigid"])
