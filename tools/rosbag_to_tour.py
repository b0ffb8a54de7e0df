#!/usr/bin/env python3
"""Convert a ROS bag's sonar ranges and odometry into a placelearn recorded tour (CSV).

The output is the file `placelearn learn tour.csv` reads (docs/recorded-tour.md): the
recorded-readings columns case_id,scan_id,x_m,y_m,heading_deg,sensor,range_m,place plus
odometry_dx_m,odometry_dy_m.

Input: a ROS 1 bag (.bag) or a ROS 2 bag folder, read with the `rosbags` package
(`pip install rosbags`; no ROS installation needed), holding
  * `sensor_msgs/Range` messages, one per transducer reading, on one topic or on many; the
    transducer index is the last integer in the message's `header.frame_id` (`sonar_3`), or in
    the topic name when the frame has none (`/sonar/3`), or given by `--sensor NAME=INDEX`;
  * `nav_msgs/Odometry` messages on `--odom` (default /odom): the pose in a world-aligned frame.

Stops: the robot stands still to scan. A stop is a run of odometry poses within `--still-m`
(default 0.05 m) of the run's first pose lasting at least `--min-stop-s` (default 2 s); each stop
becomes one case. Readings taken while the robot moves are dropped. Inside a stop the readings
are grouped into ring scans: a new scan starts when a transducer repeats; a scan's pose is the
odometry pose nearest in time to its first reading, its heading the robot's yaw plus
`--heading-offset-deg` (sensor 0's bearing from the robot's +x axis). Ranges outside the
message's [min_range, max_range], or not finite, are written as `--max-range-m` ("no echo");
ranges above it are clipped to it.

Odometry columns: the displacement of each stop's first scan from the previous stop's first
scan, in the odometry frame (placelearn assumes world-aligned grids, i.e. a compass). The place
column is empty (the tour is learned without evaluation) unless `--place NAME` labels every stop.

The conversion itself (`convert`) works on plain lists, so it is tested without a bag
(tools/test_rosbag_to_tour.py, which also writes and reads a synthetic ROS 1 bag when rosbags is
installed).
"""

from __future__ import annotations

import argparse
import csv
import math
import re
import sys
from dataclasses import dataclass
from pathlib import Path

COLUMNS = [
    "case_id",
    "scan_id",
    "x_m",
    "y_m",
    "heading_deg",
    "sensor",
    "range_m",
    "place",
    "odometry_dx_m",
    "odometry_dy_m",
]


@dataclass
class Pose:
    """An odometry pose: time (s), position (m), yaw (rad)."""

    t: float
    x: float
    y: float
    yaw: float


@dataclass
class RangeReading:
    """One sonar reading: time (s), transducer index, range and the message's valid interval."""

    t: float
    sensor: int
    range_m: float
    min_range_m: float = 0.0
    max_range_m: float = math.inf


def stops_of(poses: list[Pose], still_m: float, min_stop_s: float) -> list[tuple[float, float]]:
    """The [start, end) times of the stops: runs of poses within still_m of the run's first pose
    lasting at least min_stop_s, each until the next pose (the first that moved)."""
    stops = []
    i = 0
    while i < len(poses):
        j = i
        while (
            j + 1 < len(poses)
            and math.hypot(poses[j + 1].x - poses[i].x, poses[j + 1].y - poses[i].y) <= still_m
        ):
            j += 1
        if poses[j].t - poses[i].t >= min_stop_s:
            # Until the robot is seen moving again.
            stops.append((poses[i].t, poses[j + 1].t if j + 1 < len(poses) else math.inf))
        i = j + 1
    return stops


def nearest_pose(poses: list[Pose], t: float) -> Pose:
    """The pose nearest in time to t (poses sorted by time)."""
    lo, hi = 0, len(poses) - 1
    while lo < hi:
        mid = (lo + hi) // 2
        if poses[mid].t < t:
            lo = mid + 1
        else:
            hi = mid
    candidates = [poses[k] for k in (lo - 1, lo) if 0 <= k < len(poses)]
    return min(candidates, key=lambda p: abs(p.t - t))


def convert(
    poses: list[Pose],
    readings: list[RangeReading],
    *,
    sonar_count: int = 16,
    max_range_m: float = 6.477,
    still_m: float = 0.05,
    min_stop_s: float = 2.0,
    heading_offset_deg: float = 0.0,
    place: str = "",
) -> list[list[str]]:
    """The rows of the recorded tour (header first) from odometry poses and sonar readings."""
    if not poses:
        raise ValueError("no odometry messages: cannot place the readings")
    poses = sorted(poses, key=lambda p: p.t)
    readings = sorted(readings, key=lambda r: r.t)
    for r in readings:
        if not 0 <= r.sensor < sonar_count:
            raise ValueError(
                f"transducer index {r.sensor} at t = {r.t:.3f} s: allowed 0 to {sonar_count - 1} "
                f"(--sonar-count {sonar_count})"
            )
    rows: list[list[str]] = [COLUMNS]
    case_id = scan_id = 0
    previous_first = None
    for start, end in stops_of(poses, still_m, min_stop_s):
        inside = [r for r in readings if start <= r.t < end]
        if not inside:
            continue
        scans: list[list[RangeReading]] = [[]]
        for r in inside:
            if any(s.sensor == r.sensor for s in scans[-1]):
                scans.append([])
            scans[-1].append(r)
        first = nearest_pose(poses, scans[0][0].t)
        dx, dy = (0.0, 0.0) if previous_first is None else (
            first.x - previous_first.x,
            first.y - previous_first.y,
        )
        previous_first = first
        for scan in scans:
            pose = nearest_pose(poses, scan[0].t)
            heading = math.degrees(pose.yaw) + heading_offset_deg
            for r in scan:
                valid = math.isfinite(r.range_m) and r.min_range_m <= r.range_m <= r.max_range_m
                rng = min(r.range_m, max_range_m) if valid else max_range_m
                rows.append(
                    [
                        str(case_id),
                        str(scan_id),
                        f"{pose.x:.6f}",
                        f"{pose.y:.6f}",
                        f"{heading:.6f}",
                        str(r.sensor),
                        f"{max(rng, 0.0):.6f}",
                        place,
                        repr(dx),
                        repr(dy),
                    ]
                )
            scan_id += 1
        case_id += 1
    if case_id == 0:
        raise ValueError(
            f"no stops: the robot never stood still (within {still_m} m for {min_stop_s} s) "
            "while sonar readings came in; try --still-m or --min-stop-s"
        )
    return rows


def yaw_of(q) -> float:
    """The yaw of a quaternion message (rotation about z)."""
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def sensor_index(name: str, topic: str, given: dict[str, int]) -> int:
    """The transducer index of a Range message from its frame id or topic."""
    for key in (name, topic):
        if key in given:
            return given[key]
    for key in (name, topic):
        found = re.findall(r"\d+", key or "")
        if found:
            return int(found[-1])
    raise ValueError(
        f"cannot tell the transducer of frame {name!r} on topic {topic!r}: give --sensor NAME=INDEX"
    )


def read_bag(path: Path, odom_topic: str, given: dict[str, int]):
    """The odometry poses and sonar readings of a bag (ROS 1 file or ROS 2 folder)."""
    from rosbags.highlevel import AnyReader
    from rosbags.typesys import Stores, get_typestore

    poses, readings = [], []
    with AnyReader([path], default_typestore=get_typestore(Stores.ROS1_NOETIC)) as reader:
        ranges = [c for c in reader.connections if c.msgtype == "sensor_msgs/msg/Range"]
        odoms = [c for c in reader.connections if c.topic == odom_topic]
        if not ranges:
            raise ValueError(f"{path}: no sensor_msgs/Range messages")
        if not odoms:
            topics = ", ".join(sorted({c.topic for c in reader.connections}))
            raise ValueError(f"{path}: no messages on {odom_topic} (topics: {topics}); see --odom")
        for conn, stamp, raw in reader.messages(connections=ranges + odoms):
            msg = reader.deserialize(raw, conn.msgtype)
            t = stamp * 1e-9
            if conn.msgtype == "sensor_msgs/msg/Range":
                readings.append(
                    RangeReading(
                        t,
                        sensor_index(msg.header.frame_id, conn.topic, given),
                        float(msg.range),
                        float(msg.min_range),
                        float(msg.max_range),
                    )
                )
            else:
                p = msg.pose.pose
                poses.append(Pose(t, p.position.x, p.position.y, yaw_of(p.orientation)))
    return poses, readings


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("bag", type=Path, help="ROS 1 .bag file or ROS 2 bag folder")
    parser.add_argument("-o", "--output", type=Path, required=True, help="recorded tour CSV")
    parser.add_argument("--odom", default="/odom", help="nav_msgs/Odometry topic (/odom)")
    parser.add_argument("--sensor", action="append", default=[], metavar="NAME=INDEX",
                        help="transducer index of a frame id or topic (repeatable)")
    parser.add_argument("--sonar-count", type=int, default=16)
    parser.add_argument("--max-range-m", type=float, default=6.477,
                        help="placelearn's sonar.max_range_m (6.477)")
    parser.add_argument("--still-m", type=float, default=0.05)
    parser.add_argument("--min-stop-s", type=float, default=2.0)
    parser.add_argument("--heading-offset-deg", type=float, default=0.0)
    parser.add_argument("--place", default="", help="label every stop with this place")
    a = parser.parse_args(argv)
    given = {}
    for item in a.sensor:
        name, _, index = item.rpartition("=")
        if not name or not index.isdigit():
            parser.error(f"--sensor {item!r}: expected NAME=INDEX")
        given[name] = int(index)
    try:
        poses, readings = read_bag(a.bag, a.odom, given)
        rows = convert(poses, readings, sonar_count=a.sonar_count, max_range_m=a.max_range_m,
                       still_m=a.still_m, min_stop_s=a.min_stop_s,
                       heading_offset_deg=a.heading_offset_deg, place=a.place)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    with open(a.output, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)
    stops = len({r[0] for r in rows[1:]})
    print(f"wrote {len(rows) - 1} readings of {stops} stops to {a.output}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
