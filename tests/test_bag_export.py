"""bt-vla export --bag: a ROS 2 bag (MCAP storage) written with rosbags and read back: topics, types, values."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tests.conftest import run_cli

rosbags = pytest.importorskip("rosbags")


@pytest.fixture(scope="module")
def place(engine, kitchen):
    return engine.run("put the red cup on the tray", kitchen).to_dict()


def _read(folder):
    from rosbags.rosbag2 import Reader
    from rosbags.typesys import Stores, get_typestore

    store = get_typestore(Stores.ROS2_HUMBLE)
    out: dict[str, list] = {}
    with Reader(folder) as reader:
        types = {c.topic: c.msgtype for c in reader.connections}
        for connection, stamp, raw in reader.messages():
            out.setdefault(connection.topic, []).append((stamp, store.deserialize_cdr(raw, connection.msgtype)))
    return types, out


def test_the_bag_holds_instruction_record_trajectory_and_joint_states(tmp_path, place):
    record = tmp_path / "record.json"
    record.write_text(json.dumps(place))
    proc = run_cli("export", str(record), "--bag", str(tmp_path / "place.mcap"))
    assert proc.returncode == 0, proc.stderr
    folder = tmp_path / "place"
    assert sorted(p.name for p in folder.iterdir()) == ["metadata.yaml", "place.mcap"]
    assert "bag written to" in proc.stderr and "joint states over 4.2 s" in proc.stderr
    types, messages = _read(folder)
    assert types == {
        "/bt_vla/instruction": "std_msgs/msg/String",
        "/bt_vla/decision": "std_msgs/msg/String",
        "/bt_vla/planned_trajectory": "trajectory_msgs/msg/JointTrajectory",
        "/joint_states": "sensor_msgs/msg/JointState",
    }
    assert messages["/bt_vla/instruction"][0][1].data == "put the red cup on the tray"
    assert json.loads(messages["/bt_vla/decision"][0][1].data)["plan"] == place["plan"]
    ((_, trajectory),) = messages["/bt_vla/planned_trajectory"]
    states = messages["/joint_states"]
    names = list(trajectory.joint_names)
    assert names[:7] == [f"panda_joint{i}" for i in range(1, 8)] and "panda_finger_joint1" in names
    assert len(trajectory.points) == len(states) == 127
    arm = [names.index(f"panda_joint{i}") for i in range(1, 8)]
    np.testing.assert_allclose(states[0][1].position[arm], place["start"]["q"]["arm"], atol=1e-9)
    np.testing.assert_allclose(states[-1][1].position[arm], place["plan"][-1]["q"], atol=1e-4)
    np.testing.assert_allclose(trajectory.points[-1].positions, states[-1][1].position)
    last = trajectory.points[-1].time_from_start
    assert last.sec + last.nanosec * 1e-9 == pytest.approx(4.2)
    # the joint states are stamped as the motion would run: 30 Hz over the plan
    t0 = states[0][0]
    assert (states[-1][0] - t0) / 1e9 == pytest.approx(4.2) and (states[1][0] - t0) / 1e9 == pytest.approx(1 / 30)
    header = states[5][1].header.stamp
    assert header.sec * 10**9 + header.nanosec == states[5][0]


def test_export_errors_exit_2(tmp_path, place):
    record = tmp_path / "record.json"
    record.write_text(json.dumps(place))
    (tmp_path / "taken").mkdir()
    cases = [
        (["export", str(record), "--bag", str(tmp_path / "taken")], "needs a new folder name"),
        (["export", str(record), "--bag", str(tmp_path / "no" / "bag")], "needs a new folder name"),
        (["export", str(tmp_path / "missing.json"), "--bag", str(tmp_path / "b")], "missing.json"),
    ]
    for args, message in cases:
        proc = run_cli(*args)
        assert proc.returncode == 2 and message in proc.stderr, (args, proc.stderr)
