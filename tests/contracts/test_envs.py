"""Every registered environment works with the clients people use (like dm_control's suite test).

Parametrised over :data:`bodyschema.envs.ENV_IDS`, so an environment added later is covered without
anyone remembering to: Gymnasium's checker; ``AsyncVectorEnv`` under ``fork`` (Linux's default) and
``spawn`` and ``SyncVectorEnv``, each stepping a few hundred steps with a timeout that fails instead of
hanging; ``RecordVideo``; the same seed giving the same trajectory; ``gym.make(env.spec)``; pickling
(cloudpickle, as Ray needs); and a process that renders without closing anything exiting with an
empty stderr.
"""

from __future__ import annotations

import multiprocessing
import subprocess
import sys
import textwrap
from pathlib import Path

import cloudpickle
import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import bodyschema
from bodyschema.envs import ENV_IDS

gym.register_envs(bodyschema)

IDS = sorted(ENV_IDS)
VECTOR_STEPS = 200
TIMEOUT_S = 240


def _tree_equal(a: object, b: object) -> bool:
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(_tree_equal(a[k], b[k]) for k in a)
    return bool(np.array_equal(np.asarray(a), np.asarray(b)))


def _run_in_subprocess(code: str, timeout: float = TIMEOUT_S) -> subprocess.CompletedProcess[str]:
    """Run ``code`` in a fresh interpreter; a hang is a failure after ``timeout`` seconds, not a freeze."""
    try:
        return subprocess.run(
            [sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, timeout=timeout
        )
    except subprocess.TimeoutExpired as exc:
        pytest.fail(f"timed out after {timeout} s (a hang):\n{exc.stdout or ''}\n{exc.stderr or ''}")


@pytest.mark.parametrize("env_id", IDS)
def test_gymnasium_checker(env_id: str) -> None:
    env = gym.make(env_id, render_mode="rgb_array")
    try:
        check_env(env.unwrapped)
    finally:
        env.close()


@pytest.mark.parametrize("env_id", IDS)
@pytest.mark.parametrize("mode", ["sync", "async-fork", "async-spawn"])
def test_vector_envs_step_without_hanging(env_id: str, mode: str) -> None:
    if mode == "async-fork" and "fork" not in multiprocessing.get_all_start_methods():
        pytest.skip("no fork on this platform")
    vectorization, context = (mode.split("-") + [""])[:2] if mode != "sync" else ("sync", "")
    kwargs = f"vector_kwargs={{'context': {context!r}}}" if context else ""
    done = _run_in_subprocess(f"""
        import gymnasium as gym, numpy as np, bodyschema
        gym.register_envs(bodyschema)
        envs = gym.make_vec({env_id!r}, num_envs=2, vectorization_mode={vectorization!r}, {kwargs})
        envs.action_space.seed(0)
        obs, _ = envs.reset(seed=0)
        for _ in range({VECTOR_STEPS}):
            obs, reward, term, trunc, _ = envs.step(envs.action_space.sample())
        assert np.all(np.isfinite(reward))
        envs.close()
        print("stepped", {VECTOR_STEPS})
    """)
    assert done.returncode == 0 and f"stepped {VECTOR_STEPS}" in done.stdout, done.stderr[-3000:]


@pytest.mark.parametrize("env_id", IDS)
def test_a_forked_child_renders_what_the_parent_renders(env_id: str) -> None:
    """A body made and rendered in the parent renders the same frame in a forked child."""
    if "fork" not in multiprocessing.get_all_start_methods():
        pytest.skip("no fork on this platform")
    done = _run_in_subprocess(f"""
        import multiprocessing as mp, gymnasium as gym, numpy as np, bodyschema
        gym.register_envs(bodyschema)
        env = gym.make({env_id!r}, render_mode="rgb_array")
        env.reset(seed=0)
        parent = env.render()

        def child(q):
            q.put(env.render())

        ctx = mp.get_context("fork")
        q = ctx.Queue()
        p = ctx.Process(target=child, args=(q,))
        p.start()
        frame = q.get(timeout=120)
        p.join(timeout=60)
        assert p.exitcode == 0
        assert frame.shape == parent.shape and frame.std() > 0
        assert np.abs(frame.astype(int) - parent.astype(int)).mean() < 1.0
        again = env.render()  # the parent still renders after the fork
        assert np.array_equal(again, parent)
        env.close()
        print("same frame")
    """)
    assert done.returncode == 0 and "same frame" in done.stdout, done.stderr[-3000:]


@pytest.mark.parametrize("env_id", IDS)
def test_record_video(env_id: str, tmp_path: Path) -> None:
    pytest.importorskip("moviepy")
    env = gym.wrappers.RecordVideo(
        gym.make(env_id, render_mode="rgb_array"), str(tmp_path), episode_trigger=lambda i: True,
        disable_logger=True,
    )
    try:
        env.reset(seed=0)
        for _ in range(5):
            env.step(env.action_space.sample())
    finally:
        env.close()
    videos = list(tmp_path.glob("*.mp4"))
    assert videos and videos[0].stat().st_size > 0


@pytest.mark.parametrize("env_id", IDS)
def test_same_seed_same_trajectory(env_id: str) -> None:
    def trajectory() -> list[object]:
        env = gym.make(env_id)
        try:
            env.action_space.seed(7)
            obs, _ = env.reset(seed=3)
            out = [obs]
            for _ in range(20):
                obs, reward, *_ = env.step(env.action_space.sample())
                out += [obs, reward]
            return out
        finally:
            env.close()

    a, b = trajectory(), trajectory()
    assert all(_tree_equal(x, y) for x, y in zip(a, b, strict=True))


@pytest.mark.parametrize("env_id", IDS)
def test_make_from_spec_and_pickle(env_id: str) -> None:
    env = gym.make(env_id)
    try:
        again = gym.make(env.spec)
        assert again.spec is not None and again.spec.id == env_id
        again.close()
        env.reset(seed=1)
        copy = cloudpickle.loads(cloudpickle.dumps(env))
        try:
            action = env.action_space.sample()
            a = env.step(action)[0]
            b = copy.step(action)[0]
            assert _tree_equal(a, b)  # the copy continues from the same state
        finally:
            copy.close()
    finally:
        env.close()


@pytest.mark.parametrize("env_id", IDS)
def test_rendering_without_closing_exits_silently(env_id: str) -> None:
    done = _run_in_subprocess(f"""
        import gymnasium as gym, bodyschema
        gym.register_envs(bodyschema)
        env = gym.make({env_id!r}, render_mode="rgb_array")
        env.reset(seed=0)
        env.render()
        print("rendered")
    """)
    assert done.returncode == 0 and "rendered" in done.stdout
    assert done.stderr == "", done.stderr
