"""The PyBullet PR2 kitchen: kinematics against the reference, food physics, actions, determinism, scenarios."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

pytest.importorskip("pybullet")

from cookbot.executive.run import settle  # noqa: E402
from cookbot.hal import HardwareFault, MotionStatus  # noqa: E402
from cookbot.hal.sim.backend import POSES, SimBackend, camera_size  # noqa: E402
from cookbot.hal.sim.food import Butter, Egg, Onion, Pan, Water  # noqa: E402
from cookbot.lab.scenarios import SCENARIOS, record  # noqa: E402
from cookbot.hal.sim.world import Kitchen, mirrored  # noqa: E402
from cookbot.media import checked_frames, open_recording  # noqa: E402

# shared/reference/pr2_kinematics.md, section 6: right arm, torso 0.10 m, poses in base_link.
REFERENCE = {
    "C1": ((0, 0, 0, 0, 0, 0, 0), (0.951000, -0.188000, 0.839675), (0, 0, 0, 1)),
    "C2": ((-0.5, 0.3, -1.0, -1.2, 0.8, -0.9, 0.5), (0.662387, -0.218453, 1.010112),
           (0.220450, -0.529195, 0.372856, 0.729611)),
    "C3": ((0.4, -0.2, 0.0, -0.5, -1.5, -0.3, 1.57), (0.727565, 0.198357, 1.239595),
           (0.049981, -0.340726, 0.333171, 0.877727)),
    "C4": ((-1.5, 1.0, -2.0, -2.0, 3.0, -1.8, -2.5), (0.273965, -0.408486, 0.407038),
           (-0.157352, 0.554662, -0.236006, 0.782235)),
    "C5": ((-0.023593, 1.10728, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436), (0.009273, 0.031214, 0.555091),
           (0.024774, 0.770562, -0.577789, 0.267919)),
}
BASE_LINK_HEIGHT = 0.051


@pytest.fixture(scope="module")
def kitchen():
    k = Kitchen({"pot", "pan", "butter", "broccoli", "spatula"})
    yield k
    k.close()


def same_rotation(q1, q2):
    return abs(abs(float(np.dot(q1, q2))) - 1.0) < 1e-5  # the reference gives 6 decimals


@pytest.mark.parametrize("name", sorted(REFERENCE))
def test_right_and_left_arm_forward_kinematics_match_the_reference(kitchen, name):
    q, position, orientation = REFERENCE[name]
    kitchen.set_joint("torso_lift_joint", 0.10)
    kitchen.set_arm("r", q)
    kitchen.set_arm("l", mirrored(q))
    got, rotation = kitchen.link_pose("r_gripper_tool_frame")
    assert np.allclose(got - [0, 0, BASE_LINK_HEIGHT], position, atol=1e-6)
    assert same_rotation(rotation, orientation)
    left, _ = kitchen.link_pose("l_gripper_tool_frame")
    assert np.allclose(left - [0, 0, BASE_LINK_HEIGHT], np.array(position) * [1, -1, 1], atol=1e-6)
    kitchen.set_joint("torso_lift_joint", 0.3)


def test_head_camera_frame_matches_the_reference(kitchen):
    kitchen.set_joint("torso_lift_joint", 0.10)
    for pan_tilt, position, orientation in (((0, 0), (0.06913, 0.03, 1.335725), (-0.5, 0.5, -0.5, 0.5)),
                                            ((0.5, 0.6), (0.08441, 0.11694, 1.27720),
                                             (-0.76072, 0.45125, -0.23803, 0.40127))):
        kitchen.set_joint("head_pan_joint", pan_tilt[0])
        kitchen.set_joint("head_tilt_joint", pan_tilt[1])
        got, rotation = kitchen.link_pose("wide_stereo_optical_frame")
        assert np.allclose(got - [0, 0, BASE_LINK_HEIGHT], position, atol=1e-5)
        assert abs(abs(float(np.dot(rotation, orientation))) - 1) < 1e-4
    kitchen.set_joint("torso_lift_joint", 0.3)


def test_joint_names_and_limits_are_the_pr2s(kitchen):
    p = kitchen.p
    limits = {p.getJointInfo(kitchen.robot, i)[1].decode(): p.getJointInfo(kitchen.robot, i)[8:10]
              for i in range(p.getNumJoints(kitchen.robot))}
    assert limits["r_shoulder_pan_joint"] == pytest.approx((-2.285398, 0.714602))
    assert limits["l_shoulder_pan_joint"] == pytest.approx((-0.714602, 2.285398))
    assert limits["r_elbow_flex_joint"] == pytest.approx((-2.3213, 0.0))
    assert limits["torso_lift_joint"] == pytest.approx((0.0, 0.33))
    assert limits["head_tilt_joint"] == pytest.approx((-0.471238, 1.39626))
    for side in "rl":
        for part in ("shoulder_pan", "shoulder_lift", "upper_arm_roll", "elbow_flex", "forearm_roll",
                     "wrist_flex", "wrist_roll"):
            assert f"{side}_{part}_joint" in limits


def run_for(model_step, seconds, dt=0.5):
    for i in range(int(seconds / dt)):
        model_step(dt, i * dt)


def test_water_heats_plateaus_at_boiling_loses_mass_and_cools_when_off():
    water = Water(mass=1.5, temperature=20.0)
    run_for(lambda dt, t: water.step(dt, 1300.0, t), 60)
    assert 28 < water.temperature < 34  # about 1300 W / 6779 J/K * 60 s = 11.5 K, less losses
    run_for(lambda dt, t: water.step(dt, 1300.0, t), 900)
    assert water.temperature == 100.0 and water.boil_started_at is not None
    assert water.mass < 1.5 and water.bubbles == pytest.approx(1.0)
    mass = water.mass
    run_for(lambda dt, t: water.step(dt, 0.0, t), 300)
    assert water.temperature < 97 and water.mass == mass and water.bubbles < 0.5


def test_bubbles_appear_near_boiling_before_the_rolling_boil():
    assert Water(temperature=60).bubbles == 0.0
    assert 0 < Water(temperature=95).bubbles < 0.5


def test_butter_warms_then_melts_at_its_melting_point():
    pan, butter = Pan(temperature=20.0), Butter(mass=0.04, temperature=8.0)
    melt_curve = []
    for i in range(400):
        drawn = butter.step(0.5, pan, i * 0.5)
        pan.step(0.5, 800.0, drawn)
        melt_curve.append(butter.melted)
    assert melt_curve[20] == 0.0  # flat while the butter warms up
    assert butter.melted == 1.0 and butter.melted_at is not None
    assert np.all(np.diff(melt_curve) >= 0)


def test_egg_white_sets_early_and_then_changes_little():
    pan, egg = Pan(temperature=150.0), Egg(temperature=8.0)
    opacity = []
    for i in range(240):
        pan.step(0.5, 800.0, egg.step(0.5, pan, i * 0.5))
        opacity.append(egg.opacity)
    assert opacity[10] < 0.2 and egg.set_at is not None and egg.set_at < 60
    assert opacity[-1] - opacity[len(opacity) // 2] < 0.05


def test_onion_browns_gradually_and_faster_when_stirred():
    def brown(stirred):
        pan, onion = Pan(temperature=140.0), Onion()
        for i in range(1200):
            pan.step(0.5, 1300.0, onion.step(0.5, pan, i * 0.5, stirred))
        return onion.browning

    assert 0.3 < brown(False) < brown(True)


def test_robot_actions_and_their_failures():
    backend = SimBackend(seed=1)
    try:
        robot, kitchen = backend.robot, backend.kitchen
        start = backend.clock.now()
        motion = robot.pick("broccoli_sieve", "right")
        assert motion.status is MotionStatus.RUNNING and backend.clock.now() == start  # started, not waited for
        settle(backend, motion, 60)
        assert robot.hands.held["right"] == "broccoli_sieve" and backend.clock.now() > start  # motions take time
        tool = kitchen.link_pose("r_gripper_tool_frame")[0]
        assert np.linalg.norm(kitchen.position("broccoli_sieve") - tool) < 0.1  # carried
        settle(backend, robot.place("broccoli_sieve", "pot", "right"), 60)
        assert kitchen.contents.broccoli.in_water and robot.hands.held["right"] is None
        assert kitchen.florets_in is None  # put in, not poured out
        with pytest.raises(HardwareFault, match="does not hold"):
            settle(backend, robot.place("broccoli_sieve", "pan", "right"), 60)
        with pytest.raises(HardwareFault, match="no 'wok'"):
            settle(backend, robot.pick("wok", "right"), 60)
        kitchen.place("spatula", (2.0, 0.0, 0.9))
        with pytest.raises(HardwareFault, match="cannot reach"):
            settle(backend, robot.pick("spatula", "left"), 60)
        settle(backend, robot.stir("pan", 2, "right"), 60)
        settle(backend, robot.safe_pose(), 60)
        assert np.allclose(kitchen.arm("r"), (-0.023593, 1.10728, -1.5566882, -2.124408, -1.4175, -1.8417, 0.21436))
        with pytest.raises(HardwareFault, match="unknown pose"):
            settle(backend, robot.move_to("dance", "right"), 60)
    finally:
        backend.kitchen.close()


def test_the_grippers_pour_and_stir_by_what_the_arm_does():
    """Pouring is a wrist roll over a vessel with the sieve held; a stir is a full turn of the held spatula."""
    backend = SimBackend(seed=2)
    try:
        robot, kitchen = backend.robot, backend.kitchen
        stirs = []
        stir = kitchen.stir
        kitchen.stir = lambda: (stirs.append(kitchen.now), stir())
        settle(backend, robot.stir("pan", 2, "left"), 60)
        assert stirs == []  # nothing held: the empty gripper turns in the air
        settle(backend, robot.pick("broccoli_sieve", "right"), 60)
        settle(backend, robot.place("broccoli_sieve", "pot", "right"), 60)
        settle(backend, robot.pick("broccoli_sieve", "right"), 60)
        assert kitchen.florets_in is None and not kitchen.contents.broccoli.in_water
        settle(backend, robot.pour("broccoli_sieve", "pan", "right"), 60)
        assert kitchen.florets_in == "pan"
        settle(backend, robot.pick("spatula", "left"), 60)
        settle(backend, robot.stir("pan", 3, "left"), 60)
        assert len(stirs) == 3
    finally:
        backend.kitchen.close()


def test_a_cancelled_motion_stops_where_it_is_and_the_safe_pose_cancels_what_runs():
    backend = SimBackend(seed=1)
    try:
        robot, kitchen, clock = backend.robot, backend.kitchen, backend.clock
        before = np.array(kitchen.arm("r"))
        motion = robot.move_to("ready", "right")
        clock.sleep_until(0.5)
        motion.cancel()
        stopped = np.array(kitchen.arm("r"))
        clock.sleep_until(3.0)
        assert motion.status is MotionStatus.CANCELLED and np.allclose(kitchen.arm("r"), stopped)
        assert not np.allclose(stopped, before) and not np.allclose(stopped, POSES["ready"], atol=0.05)
        left = robot.move_to("ready", "left")
        clock.sleep_until(3.5)
        settle(backend, robot.safe_pose(), 30)
        assert left.status is MotionStatus.CANCELLED
        assert np.allclose(kitchen.arm("l"), mirrored(POSES["safe"])) and np.allclose(kitchen.arm("r"), POSES["safe"])
    finally:
        backend.kitchen.close()


def test_the_camera_looks_where_it_is_told_not_where_a_name_suggests():
    backend = SimBackend(seed=0)
    try:
        kitchen, camera = backend.kitchen, backend.camera
        head = lambda: (kitchen.joint("head_pan_joint"), kitchen.joint("head_tilt_joint"))  # noqa: E731
        camera.watch("water_boiling", "pan")  # the name says water; the step says pan
        at_pan = head()
        kitchen.aim_head(kitchen.position("pan"))
        assert head() == at_pan and at_pan[0] < 0  # the pan stands to the robot's right
        camera.watch("butter_melted", "pot")
        assert head()[0] > 0
        camera.watch("butter_melted", None)  # nothing said: the head stays as it is
        assert head()[0] > 0
        with pytest.raises(HardwareFault, match="'egg' looks at 'wok', but there is no 'wok' in this kitchen"):
            camera.watch("egg", "wok")
    finally:
        backend.kitchen.close()


def test_the_head_camera_renders_one_and_a_half_times_the_encoders_size_at_most_the_recordings():
    assert [camera_size(size) for size in (None, 96, 32, 150, 224)] == [224, 144, 48, 224, 224]
    for frame_size, side in ((96, 144), (None, 224)):
        backend = SimBackend(seed=0, frame_size=frame_size)
        try:
            backend.camera.watch("water_boiling", "pot")
            image = backend.camera.read().image
            assert image.shape == (side, side, 3) and image.dtype == np.uint8
        finally:
            backend.kitchen.close()


def test_bodies_put_away_are_transparent_and_drawn_again_when_shown():
    kitchen = Kitchen({"pot"})
    try:
        alpha = lambda body: kitchen.p.getVisualShapeData(body, physicsClientId=kitchen.client)[0][7][3]  # noqa: E731
        kitchen.aim_head(kitchen.position("pot"))
        cold = kitchen.render(144)
        assert {alpha(body) for body in kitchen.bubbles + kitchen.steam} == {0.0}  # none in use: not drawn
        water = kitchen.contents.water
        water.temperature, water.boiling_for = 100.0, 60.0  # a rolling boil: every bubble and the steam
        boiling = kitchen.render(144)
        assert {alpha(body) for body in kitchen.bubbles + kitchen.steam} == {1.0}
        water.temperature, water.boiling_for = 20.0, 0.0
        assert np.array_equal(kitchen.render(144), cold) and not np.array_equal(boiling, cold)
    finally:
        kitchen.close()


def test_a_sim_run_renders_for_its_recognizers_encoder():
    pytest.importorskip("open_clip")
    from cookbot.cli import build_parser
    from cookbot.cli.recipes import _backend
    from cookbot.recipe.loader import load_recipe
    from cookbot.runner import load_watchers

    recipe = Path(__file__).resolve().parents[1] / "recipes" / "broccoli.yaml"
    args = build_parser().parse_args(["run", str(recipe), "--backend", "sim"])
    loaded = load_recipe(recipe)
    watchers = load_watchers(loaded)
    assert {w.frame_size for w in watchers.values()} == {96}  # openclip:cookbot-sim takes 96 x 96, no crop
    backend = _backend(args, loaded, watchers, None)
    try:
        assert backend.camera.size == 144
    finally:
        backend.kitchen.close()


def test_nothing_grasped_when_the_gripper_closes_on_nothing():
    backend = SimBackend(seed=2)
    try:
        with pytest.raises(HardwareFault, match="nothing grasped: the right gripper closed on nothing at 'pot'"):
            settle(backend, backend.robot.pick("pot", "right"), 60)  # reachable, but it has no handle to close on
        assert backend.robot.hands.held["right"] is None
    finally:
        backend.kitchen.close()


def frames_of(folder):
    return [f.image() for f in checked_frames(open_recording(folder))]


def test_same_seed_same_recording_other_seed_other_recording(tmp_path):
    a = record("egg_frying", 5, tmp_path / "a", size=48, fps=4)
    b = record("egg_frying", 5, tmp_path / "b", size=48, fps=4)
    c = record("egg_frying", 6, tmp_path / "c", size=48, fps=4)
    frames_a, frames_b, frames_c = frames_of(a), frames_of(b), frames_of(c)
    assert len(frames_a) == len(frames_b) and all(np.array_equal(x, y) for x, y in zip(frames_a, frames_b))
    assert (a / "meta.yaml").read_text() == (b / "meta.yaml").read_text()
    assert not np.array_equal(frames_a[0], frames_c[0])


@pytest.mark.parametrize("scenario", sorted(SCENARIOS))
def test_each_scenario_changes_visibly_with_its_state(tmp_path, scenario):
    folder = record(scenario, 0, tmp_path / scenario, size=64, fps=2)
    meta = yaml.safe_load((folder / "meta.yaml").read_text())
    frames = frames_of(folder)
    stamps = [f.timestamp for f in checked_frames(open_recording(folder))]
    assert meta["t_data"] is not None and stamps[-1] > meta["t_data"]
    colour = [frame.reshape(-1, 3).mean(axis=0) for frame in frames]  # stirring moves pieces, not colour
    change = np.linalg.norm(colour[-1] - colour[0])
    flicker = np.linalg.norm(colour[1] - colour[0])
    assert change > 1.0 and change > 3 * flicker, (change, flicker)
    if scenario == "onion_stir_frying":
        assert meta.get("fps") is None and 2.9 < np.median(np.diff(stamps)) < 5.1  # one frame per stir


def test_sim_record_cli_and_a_recipe_on_the_sim_backend(tmp_path):
    result = subprocess.run([sys.executable, "-m", "cookbot.cli", "sim", "record", "--scenario", "butter_melting",
                             "--seed", "3", "--out", str(tmp_path / "butter"), "--size", "32"],
                            capture_output=True, text=True, timeout=300)
    assert result.returncode == 0, result.stderr
    assert "t_data" in result.stdout and (tmp_path / "butter" / "meta.yaml").exists()
    again = subprocess.run([sys.executable, "-m", "cookbot.cli", "sim", "record", "--scenario", "butter_melting",
                            "--out", str(tmp_path / "butter")], capture_output=True, text=True, timeout=300)
    assert again.returncode == 2 and "not empty" in again.stderr

    recipe = tmp_path / "r.yaml"
    recipe.write_text("name: heat and move\nsteps:\n  - stove: {burner: front_left, power: high}\n"
                      "  - robot: {do: pick, object: broccoli_sieve}\n"
                      "  - robot: {do: place, object: broccoli_sieve, into: pot}\n"
                      "  - wait: 2min\n  - robot: {do: pick, object: spatula, arm: left}\n")
    log = tmp_path / "run.jsonl"
    run = subprocess.run([sys.executable, "-m", "cookbot.cli", "run", str(recipe), "--backend", "sim", "--log",
                          str(log)], capture_output=True, text=True, timeout=300)
    events = [json.loads(line) for line in log.read_text().splitlines()]
    truths = [e for e in events if e["event"] == "sim_truth"]
    assert run.returncode == 0, run.stderr + run.stdout
    assert truths[-1]["water_temperature"] > truths[0]["water_temperature"] + 10
    assert truths[-1]["burners"]["front_left"] == "high"

    recipe.write_text("name: reach too far\nsteps:\n  - stove: {burner: front_right, power: high}\n"
                      "  - robot: {do: pick, object: broccoli_sieve, arm: left}\n")
    run = subprocess.run([sys.executable, "-m", "cookbot.cli", "run", str(recipe), "--backend", "sim", "--log",
                          str(log)], capture_output=True, text=True, timeout=300)
    events = [json.loads(line) for line in log.read_text().splitlines()]
    assert run.returncode == 1 and events[-1]["outcome"] == "failed" and "cannot reach" in events[-1]["reason"]
    assert [e["device"] for e in events if e["event"] == "safe_stop"][-2:] == ["stove", "robot"]
