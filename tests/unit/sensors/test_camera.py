"""The camera sensor: one per named camera of any model; its renderer belongs to one process."""

from __future__ import annotations

import pickle

import numpy as np
import pytest

import bodyschema._mujoco as gl
from bodyschema._mujoco import mujoco
from bodyschema.errors import ConfigError, SensorError
from bodyschema.sensors.camera import Camera

XML = """
<mujoco>
  <visual><headlight ambient=".4 .4 .4"/><global offwidth="64" offheight="48"/></visual>
  <worldbody>
    <light pos="0 -1 1" dir="0 1 -1"/>
    <geom type="sphere" size=".3" rgba="1 0 0 1"/>
    <geom type="box" size=".1 .1 .1" pos=".4 0 0" rgba="0 0 1 1" group="3"/>
    <camera name="front" pos="0 -2 0" xyaxes="1 0 0 0 0 1"/>
  </worldbody>
</mujoco>
"""


@pytest.fixture()
def scene() -> tuple[object, object]:
    model = mujoco.MjModel.from_xml_string(XML)
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    return model, data


def test_frame_segmentation_and_scene_option(scene: tuple[object, object]) -> None:
    model, data = scene
    with Camera(model, "front", 64, 48) as cam:
        frame = cam.frame(data)
        seg = cam.segmentation(data)
    assert frame.shape == (48, 64, 3) and frame.dtype == np.uint8 and frame[..., 0].max() > 200
    assert seg.shape == (48, 64, 2) and (seg[..., 0] >= 0).any()
    opt = mujoco.MjvOption()
    opt.geomgroup[3] = 1  # show the hidden box
    with Camera(model, "front", 64, 48, scene_option=opt) as shown:
        blue = shown.frame(data)[..., 2].astype(int) - frame[..., 2].astype(int)
    assert blue.max() > 100


def test_bad_camera_or_size_is_a_config_error(scene: tuple[object, object]) -> None:
    model, _ = scene
    with pytest.raises(ConfigError, match="cameras: \\['front'\\]"):
        Camera(model, "side", 64, 48)
    with pytest.raises(ConfigError, match="offscreen buffer"):
        Camera(model, "front", 640, 480)


def test_released_camera_renders_the_same_frame_again(scene: tuple[object, object]) -> None:
    model, data = scene
    cam = Camera(model, "front", 64, 48)
    first = cam.frame(data)
    gl.release_all()  # what the fork hook does
    assert cam._renderer is None
    assert np.array_equal(cam.frame(data), first)
    cam.close()


def test_camera_pickles_without_its_renderer(scene: tuple[object, object]) -> None:
    model, data = scene
    opt = mujoco.MjvOption()
    opt.geomgroup[3] = 1
    cam = Camera(model, "front", 64, 48, scene_option=opt)
    frame = cam.frame(data)
    copy = pickle.loads(pickle.dumps(cam))
    assert copy._renderer is None and copy.scene_option.geomgroup[3] == 1
    assert np.array_equal(copy.frame(data), frame)
    cam.close()
    copy.close()


def test_a_child_forked_with_a_live_display_refuses_in_one_line(
    scene: tuple[object, object], monkeypatch: pytest.MonkeyPatch
) -> None:
    model, data = scene
    monkeypatch.setattr(gl, "_forked_with_display", True)
    with pytest.raises(SensorError) as err:
        Camera(model, "front", 64, 48).frame(data)
    text = str(err.value)
    assert "\n" not in text and "spawn" in text
