#!/usr/bin/env python3
"""Tests of rosbag_to_tour.py: the conversion on a synthetic message list, and, when the
`rosbags` package is installed, a synthetic ROS 1 bag written and read back; when a built
placelearn binary is found (target/debug or target/release, or $PLACELEARN), `placelearn learn`
runs on the converted tour. Run: python3 tools/test_rosbag_to_tour.py"""

import csv
import importlib.util
import math
import os
import struct
import subprocess
import sys
import tempfile
import unittest
from pathlib import Path

sys.path.insert(0, str(Path(__file__).parent))
import rosbag_to_tour as rt  # noqa: E402

ROOM = (0.0, 0.0, 6.0, 4.0)  # a walled rectangle, metres
STOPS = [(1.5, 1.0), (4.5, 1.2), (3.0, 3.0), (1.4, 1.1)]


def wall_range(x, y, bearing):
    """Distance from (x, y) along bearing to the rectangle's walls."""
    c, s = math.cos(bearing), math.sin(bearing)
    out = []
    if c > 1e-12:
        out.append((ROOM[2] - x) / c)
    if c < -1e-12:
        out.append((ROOM[0] - x) / c)
    if s > 1e-12:
        out.append((ROOM[3] - y) / s)
    if s < -1e-12:
        out.append((ROOM[1] - y) / s)
    return min(out)


def synthetic_log(scans_per_stop=10):
    """Odometry at 10 Hz and 16-sonar ring scans while standing at each stop, driving between."""
    poses, readings = [], []
    t = 0.0
    for k, (x, y) in enumerate(STOPS):
        yaw = 0.3 * k
        for i in range(scans_per_stop):
            poses.append(rt.Pose(t, x, y, yaw))
            for sensor in range(16):
                bearing = yaw + sensor * 2 * math.pi / 16
                r = wall_range(x + 0.225 * math.cos(bearing), y + 0.225 * math.sin(bearing), bearing)
                r = struct.unpack("f", struct.pack("f", r))[0]  # as a float32 message holds it
                readings.append(rt.RangeReading(t + 0.001 * sensor, sensor, r, 0.0, 6.0))
            t += 0.3
        if k + 1 < len(STOPS):  # drive to the next stop in ten steps, no sonar
            nx, ny = STOPS[k + 1]
            for j in range(1, 10):
                poses.append(rt.Pose(t, x + (nx - x) * j / 10, y + (ny - y) * j / 10, yaw))
                t += 0.2
    return poses, readings


class ConvertTest(unittest.TestCase):
    def test_stops_scans_and_odometry(self):
        poses, readings = synthetic_log()
        rows = rt.convert(poses, readings, min_stop_s=2.0)
        self.assertEqual(rows[0], rt.COLUMNS)
        cases = {}
        for r in rows[1:]:
            cases.setdefault(r[0], []).append(r)
        self.assertEqual(len(cases), len(STOPS))
        for k, (x, y) in enumerate(STOPS):
            rs = cases[str(k)]
            self.assertEqual(len(rs), 10 * 16)
            self.assertAlmostEqual(float(rs[0][2]), x)
            if k > 0:
                px, py = STOPS[k - 1]
                self.assertAlmostEqual(float(rs[0][8]), x - px)
                self.assertAlmostEqual(float(rs[0][9]), y - py)
        self.assertEqual(len({r[1] for r in rows[1:]}), 10 * len(STOPS))

    def test_invalid_ranges_become_no_echo_and_bad_input_is_refused(self):
        poses, readings = synthetic_log(8)
        readings[0].range_m = float("nan")
        readings[1].range_m = 9.0
        rows = rt.convert(poses, readings)
        self.assertEqual(rows[1][6], "6.477000")
        self.assertEqual(rows[2][6], "6.477000")
        with self.assertRaises(ValueError):
            rt.convert([], readings)
        with self.assertRaisesRegex(ValueError, "no stops"):
            rt.convert(poses, readings, min_stop_s=100.0)
        readings[3].sensor = 16
        with self.assertRaisesRegex(ValueError, "allowed 0 to 15"):
            rt.convert(poses, readings)


def placelearn_binary():
    env = os.environ.get("PLACELEARN")
    if env:
        return Path(env)
    root = Path(__file__).resolve().parent.parent
    target = Path(os.environ.get("CARGO_TARGET_DIR", root / "target"))
    for profile in ("release", "debug"):
        p = target / profile / "placelearn"
        if p.exists():
            return p
    return None


@unittest.skipUnless(importlib.util.find_spec("rosbags"), "rosbags not installed")
class BagTest(unittest.TestCase):
    def test_a_ros1_bag_converts_and_learns(self):
        from rosbags.rosbag1 import Writer
        from rosbags.typesys import Stores, get_typestore

        store = get_typestore(Stores.ROS1_NOETIC)
        T = store.types
        Time = T["builtin_interfaces/msg/Time"]
        Header = T["std_msgs/msg/Header"]
        poses, readings = synthetic_log()
        with tempfile.TemporaryDirectory() as d:
            bag = Path(d) / "synthetic.bag"
            with Writer(bag) as w:
                sonars = {
                    s: w.add_connection(f"/sonar_{s}", "sensor_msgs/msg/Range", typestore=store)
                    for s in range(16)
                }
                odom = w.add_connection("/odom", "nav_msgs/msg/Odometry", typestore=store)
                events = [(p.t, "odom", p) for p in poses] + [(r.t, "sonar", r) for r in readings]
                for seq, (t, kind, m) in enumerate(sorted(events, key=lambda e: e[0])):
                    ns = int(round(t * 1e9)) + 1
                    stamp = Time(sec=ns // 10**9, nanosec=ns % 10**9)
                    if kind == "sonar":
                        msg = T["sensor_msgs/msg/Range"](
                            header=Header(seq=seq, stamp=stamp, frame_id=f"sonar_{m.sensor}"),
                            radiation_type=0, field_of_view=0.436, min_range=m.min_range_m,
                            max_range=m.max_range_m, range=m.range_m)
                        w.write(sonars[m.sensor], ns,
                                store.serialize_ros1(msg, "sensor_msgs/msg/Range"))
                    else:
                        q = T["geometry_msgs/msg/Quaternion"](
                            x=0.0, y=0.0, z=math.sin(m.yaw / 2), w=math.cos(m.yaw / 2))
                        pose = T["geometry_msgs/msg/PoseWithCovariance"](
                            pose=T["geometry_msgs/msg/Pose"](
                                position=T["geometry_msgs/msg/Point"](x=m.x, y=m.y, z=0.0),
                                orientation=q),
                            covariance=__import__("numpy").zeros(36))
                        twist = T["geometry_msgs/msg/TwistWithCovariance"](
                            twist=T["geometry_msgs/msg/Twist"](
                                linear=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0),
                                angular=T["geometry_msgs/msg/Vector3"](x=0.0, y=0.0, z=0.0)),
                            covariance=__import__("numpy").zeros(36))
                        msg = T["nav_msgs/msg/Odometry"](
                            header=Header(seq=seq, stamp=stamp, frame_id="odom"),
                            child_frame_id="base_link", pose=pose, twist=twist)
                        w.write(odom, ns, store.serialize_ros1(msg, "nav_msgs/msg/Odometry"))
            out = Path(d) / "tour.csv"
            self.assertEqual(rt.main([str(bag), "-o", str(out)]), 0)
            with open(out) as f:
                rows = list(csv.reader(f))
            self.assertEqual(rows, rt.convert(poses, readings))
            binary = placelearn_binary()
            if binary is None:
                self.skipTest("no placelearn binary built")
            done = subprocess.run([str(binary), "learn", str(out)], capture_output=True, text=True)
            self.assertEqual(done.returncode, 0, done.stderr)
            self.assertIn("places found:", done.stdout)
            self.assertIn("not evaluated", done.stdout)


if __name__ == "__main__":
    unittest.main()
