"""A decision record as a ROS 2 bag (MCAP storage) for Foxglove or ``ros2 bag play``: ``bt-vla export``.

The bag holds the instruction and the decision record (``std_msgs/String``, the record as JSON), the
planned trajectory (``trajectory_msgs/JointTrajectory``), all at the start, and ``sensor_msgs/JointState``
samples of the planned motion at the playback's 30 Hz, stamped as the motion would run. It is written with
the ``rosbags`` library (pure Python; no ROS installation needed): a rosbag2 folder with
``metadata.yaml`` and one ``.mcap`` file.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from bt_vla.errors import BtVlaError
from bt_vla.ros_messages import TOPICS, Trajectory, split_seconds


def bag_folder(path: Path) -> Path:
    """``out`` stays ``out``; ``out.mcap`` becomes the folder ``out`` (holding ``out.mcap``)."""
    return path.with_suffix("") if path.suffix == ".mcap" else path


def write_bag(path: Path, record: dict[str, Any], trajectory: Trajectory, start_ns: int | None = None) -> Path:
    """Write the bag to the folder ``bag_folder(path)``; returns the ``.mcap`` file written."""
    try:
        from rosbags.rosbag2 import Writer
        from rosbags.rosbag2.enums import StoragePlugin
        from rosbags.typesys import Stores, get_typestore
    except ImportError as exc:
        raise BtVlaError("--bag needs rosbags: pip install 'bt-vla[ros]'") from exc
    folder = bag_folder(path)
    if folder.exists():
        raise BtVlaError(f"{folder}: already exists; a bag is written to a new folder")
    if not folder.parent.is_dir():
        raise BtVlaError(f"{folder}: --bag needs a folder name in an existing folder")
    store = get_typestore(Stores.ROS2_HUMBLE)
    types = store.types
    t0 = time.time_ns() if start_ns is None else start_ns

    def stamp(offset_s: float) -> Any:  # in integer nanoseconds: a float of epoch seconds loses the last digits
        sec, nanosec = divmod(t0 + round(offset_s * 1e9), 1_000_000_000)
        return types["builtin_interfaces/msg/Time"](sec=sec, nanosec=nanosec)

    def header(offset_s: float) -> Any:
        return types["std_msgs/msg/Header"](stamp=stamp(offset_s), frame_id="")

    empty = np.zeros(0, dtype=np.float64)
    string = types["std_msgs/msg/String"]
    points = [
        types["trajectory_msgs/msg/JointTrajectoryPoint"](
            positions=np.array(p.positions, dtype=np.float64),
            velocities=empty,
            accelerations=empty,
            effort=empty,
            time_from_start=types["builtin_interfaces/msg/Duration"](*split_seconds(p.time_from_start_s)),
        )
        for p in trajectory.points
    ]
    planned = types["trajectory_msgs/msg/JointTrajectory"](
        header=header(0.0), joint_names=list(trajectory.joint_names), points=points
    )
    try:
        writer = Writer(folder, version=8, storage_plugin=StoragePlugin.MCAP)
        writer.open()
        try:
            connections = {
                key: writer.add_connection(topic, msgtype, typestore=store) for key, (topic, msgtype) in TOPICS.items()
            }

            def put(key: str, message: Any, offset_s: float = 0.0) -> None:
                msgtype = TOPICS[key][1]
                writer.write(connections[key], t0 + round(offset_s * 1e9), store.serialize_cdr(message, msgtype))

            put("instruction", string(data=str(record.get("instruction", ""))))
            put("decision", string(data=json.dumps(record)))
            put("trajectory", planned)
            for p in trajectory.points:
                state = types["sensor_msgs/msg/JointState"](
                    header=header(p.time_from_start_s),
                    name=list(trajectory.joint_names),
                    position=np.array(p.positions, dtype=np.float64),
                    velocity=empty,
                    effort=empty,
                )
                put("joint_states", state, p.time_from_start_s)
        finally:
            writer.close()
    except OSError as exc:
        raise BtVlaError(f"{folder}: cannot write the bag: {exc.strerror or exc}") from exc
    return next(folder.glob("*.mcap"))
