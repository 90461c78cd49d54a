"""ROS 1 and ROS 2 bags of wrenches, written here with rosbags' own writers, read back exactly."""

from __future__ import annotations

import hashlib
import shutil

import numpy as np
import pytest
from conftest import require
from scipy.spatial.transform import Rotation

from taskwrench.cli import main
from taskwrench.twc import load_twc, read_wrench_bag, transform_wrenches

require("rosbags")  # a test dependency: an import failure here is a setup error
from rosbags.typesys import Stores, get_types_from_msg, get_typestore  # noqa: E402

STAMPED = "geometry_msgs/msg/WrenchStamped"
BARE = "geometry_msgs/msg/Wrench"
TF = "tf2_msgs/msg/TFMessage"
N = 500
T0 = 1_700_000_000_123_456_789  # ns
SENSOR_Q = Rotation.from_euler("xyz", [0.3, -0.2, 0.9]).as_quat()  # x, y, z, w
SENSOR_P = np.array([0.01, -0.02, 0.05])


def _store(ros):
    ts = get_typestore(Stores.ROS1_NOETIC if ros == 1 else Stores.ROS2_HUMBLE)
    if TF not in ts.types:
        ts.register(get_types_from_msg("geometry_msgs/TransformStamped[] transforms", TF))
    return ts


def _header(ts, stamp_ns, frame):
    T = ts.types
    time = T["builtin_interfaces/msg/Time"](sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9)
    extra = {"seq": 0} if "seq" in T["std_msgs/msg/Header"].__dataclass_fields__ else {}
    return T["std_msgs/msg/Header"](stamp=time, frame_id=frame, **extra)


def _wrench(ts, row, stamp_ns=None, frame="ft_sensor"):
    T = ts.types
    vec = T["geometry_msgs/msg/Vector3"]
    wrench = T[BARE](force=vec(*row[:3]), torque=vec(*row[3:]))
    if stamp_ns is None:
        return wrench
    return T[STAMPED](header=_header(ts, stamp_ns, frame), wrench=wrench)


def _tf(ts, parent, child, quat, trans):
    T = ts.types
    transform = T["geometry_msgs/msg/Transform"](
        translation=T["geometry_msgs/msg/Vector3"](*trans),
        rotation=T["geometry_msgs/msg/Quaternion"](*quat),
    )
    st = T["geometry_msgs/msg/TransformStamped"](
        header=_header(ts, 0, parent), child_frame_id=child, transform=transform
    )
    return T[TF](transforms=[st])


def _write(path, ros, topics, storage="sqlite3"):
    """topics: {name: (msgtype, [(receive time ns, message), ...])}."""
    ts = _store(ros)
    if ros == 1:
        from rosbags.rosbag1 import Writer

        writer, serialize = Writer(path), ts.serialize_ros1
    else:
        from rosbags.rosbag2 import StoragePlugin, Writer

        plugin = StoragePlugin.MCAP if storage == "mcap" else StoragePlugin.SQLITE3
        writer, serialize = Writer(path, version=9, storage_plugin=plugin), ts.serialize_cdr
    with writer:
        for name, (msgtype, msgs) in topics.items():
            conn = writer.add_connection(name, msgtype, typestore=ts)
            for t, msg in msgs:
                writer.write(conn, t, serialize(msg, msgtype))
    return path


def _values(seed=0):
    return np.random.default_rng(seed).normal(size=(N, 6)) * [3, 3, 3, 0.1, 0.1, 0.1]


def _stamps():
    return [T0 + i * 10_000_000 for i in range(N)]  # 100 Hz


def _standard_bag(tmp_path, ros, storage="sqlite3", name=None):
    ts = _store(ros)
    w = _values()
    msgs = [(s + 777, _wrench(ts, w[i], s)) for i, s in enumerate(_stamps())]
    static = [(T0, _tf(ts, "tool", "ft_sensor", SENSOR_Q, SENSOR_P))]
    path = tmp_path / (name or {1: "ft.bag", 2: f"ft_{storage}"}[ros])
    _write(path, ros, {"/ft/wrench": (STAMPED, msgs), "/tf_static": (TF, static)}, storage)
    return path, w


KINDS = [(1, "sqlite3"), (2, "sqlite3"), (2, "mcap")]
IDS = ["ros1", "ros2-db3", "ros2-mcap"]


@pytest.mark.parametrize("ros, storage", KINDS, ids=IDS)
def test_exact_round_trip_of_500_stamped_messages(tmp_path, ros, storage):
    path, w = _standard_bag(tmp_path, ros, storage)
    log = read_wrench_bag(path)
    assert log["topic"] == "/ft/wrench" and log["msgtype"] == STAMPED
    assert log["frame_id"] == "ft_sensor" and log["stamp_source"] == "header"
    assert log["messages"] == N
    np.testing.assert_array_equal(log["wrenches"], w)
    expected = [s // 10**9 + (s % 10**9) * 1e-9 for s in _stamps()]
    np.testing.assert_array_equal(log["timestamps"], expected)
    if ros == 2:
        # The storage file alone reads the same as the bag folder.
        (db,) = [p for p in path.iterdir() if p.suffix in (".db3", ".mcap")]
        np.testing.assert_array_equal(read_wrench_bag(db)["wrenches"], w)


@pytest.mark.parametrize("ros, storage", KINDS, ids=IDS)
def test_convert_with_static_frames_in_one_command(tmp_path, capsys, ros, storage):
    path, w = _standard_bag(tmp_path, ros, storage)
    out = tmp_path / "twc.csv"
    assert main(["twc", "convert", str(path), "--out", str(out), "--frames", "tool"]) == 0
    text = capsys.readouterr().out
    assert "topic /ft/wrench" in text and "500 messages" in text and "'ft_sensor'" in text
    twc = load_twc(out)
    R = Rotation.from_quat(SENSOR_Q).as_matrix()
    np.testing.assert_allclose(twc.wrenches, transform_wrenches(w, R, SENSOR_P), atol=1e-12)
    meta = twc.metadata
    assert meta.frame == "object"  # the named TF frame is the cluster's object frame
    assert meta.extra["ros"] == {
        "topic": "/ft/wrench",
        "msgtype": STAMPED,
        "frame_id": "ft_sensor",
        "messages": N,
        "stamps": "header",
        "reordered_messages": 0,
        "object_frame": "tool",
    }
    assert meta.sample_rate == pytest.approx(100.0)
    # Without --frames the wrenches stay as published.
    plain = tmp_path / "plain.npz"
    assert main(["twc", "convert", str(path), "--out", str(plain), "--bias-first", "0.5"]) == 0
    tared = load_twc(plain)
    np.testing.assert_allclose(tared.wrenches, w - w[:50].mean(axis=0), atol=1e-12)
    capsys.readouterr()


def test_a_chain_of_static_transforms_is_composed(tmp_path):
    ts = _store(2)
    w = _values(1)[:20]
    msgs = [(s, _wrench(ts, w[i], s, frame="/ft_link")) for i, s in enumerate(_stamps()[:20])]
    qa = Rotation.from_euler("z", 0.5).as_quat()
    qb = Rotation.from_euler("x", -0.3).as_quat()
    static = [
        (T0, _tf(ts, "tool", "flange", qa, [0.0, 0.0, 0.1])),
        (T0, _tf(ts, "flange", "ft_link", qb, [0.02, 0.0, 0.0])),
    ]
    path = _write(tmp_path / "chain", 2, {"/w": (STAMPED, msgs), "/tf_static": (TF, static)})
    log = read_wrench_bag(path, frames="tool")
    Ra, Rb = Rotation.from_quat(qa).as_matrix(), Rotation.from_quat(qb).as_matrix()
    np.testing.assert_allclose(log["sensor_rotation"], Ra @ Rb, atol=1e-15)
    np.testing.assert_allclose(log["sensor_translation"], Ra @ [0.02, 0, 0] + [0, 0, 0.1])
    # And the other way round: the sensor frame as the parent of the object frame.
    inv = read_wrench_bag(path, frames="ft_link")
    np.testing.assert_allclose(inv["sensor_rotation"], np.eye(3))


@pytest.mark.parametrize("ros", [1, 2])
def test_bare_wrench_messages_use_receive_times(tmp_path, ros):
    ts = _store(ros)
    w = _values(2)
    msgs = [(s, _wrench(ts, w[i])) for i, s in enumerate(_stamps())]
    path = _write(tmp_path / ("bare.bag" if ros == 1 else "bare"), ros, {"/wrench": (BARE, msgs)})
    log = read_wrench_bag(path)
    np.testing.assert_array_equal(log["wrenches"], w)
    np.testing.assert_array_equal(log["timestamps"], np.asarray(_stamps()) * 1e-9)
    assert log["frame_id"] is None and log["stamp_source"] == "receive"


def _sha_tree(path):
    files = sorted(path.rglob("*")) if path.is_dir() else [path]
    return [hashlib.sha256(p.read_bytes()).hexdigest() for p in files if p.is_file()]


def test_topic_choice_and_wrong_types(tmp_path, capsys):
    ts = _store(1)
    w = _values(3)[:10]
    msgs = [(s, _wrench(ts, w[i], s)) for i, s in enumerate(_stamps()[:10])]
    imu = ts.types["std_msgs/msg/String"](data="hello")
    path = _write(
        tmp_path / "two.bag",
        1,
        {
            "/left/wrench": (STAMPED, msgs),
            "/right/wrench": (STAMPED, msgs),
            "/chatter": ("std_msgs/msg/String", [(T0, imu)]),
        },
    )
    before = _sha_tree(path)
    with pytest.raises(
        ValueError, match=r"2 wrench topics \(/left/wrench, /right/wrench\); choose"
    ):
        read_wrench_bag(path)
    np.testing.assert_array_equal(read_wrench_bag(path, "/right/wrench")["wrenches"], w)
    with pytest.raises(ValueError, match="/chatter in .* has type std_msgs/msg/String; expected"):
        read_wrench_bag(path, "/chatter")
    with pytest.raises(ValueError, match=r"no topic '/nope'; found /chatter \(std_msgs/msg/String"):
        read_wrench_bag(path, "/nope")
    with pytest.raises(ValueError, match="no /tf_static topic"):
        read_wrench_bag(path, "/left/wrench", frames="tool")
    out = tmp_path / "o.csv"
    assert main(["twc", "convert", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "--topic" in err
    assert main(["twc", "convert", str(path), "--out", str(out), "--topic", "/left/wrench"]) == 0
    assert main(["twc", "convert", str(path), "--out", str(out), "--force", "--rate", "100"]) == 2
    assert "--rate: applies to CSV logs" in capsys.readouterr().err
    assert _sha_tree(path) == before
    only_chatter = _write(
        tmp_path / "chat.bag", 1, {"/chatter": ("std_msgs/msg/String", [(T0, imu)])}
    )
    with pytest.raises(ValueError, match="no topic of type geometry_msgs/msg/WrenchStamped"):
        read_wrench_bag(only_chatter)


def test_empty_topic_and_bad_stamps(tmp_path):
    ts = _store(2)
    empty = _write(tmp_path / "empty", 2, {"/ft": (STAMPED, [])})
    with pytest.raises(ValueError, match="topic /ft has no messages"):
        read_wrench_bag(empty)
    w = _values(4)[:3]
    back = [(T0, _wrench(ts, w[0], T0 + 2_000_000)), (T0 + 1, _wrench(ts, w[1], T0 + 10**6))]
    path = _write(tmp_path / "back", 2, {"/ft": (STAMPED, back)})
    with pytest.raises(ValueError, match="message 1: header stamp .* before .* --allow-unsorted"):
        read_wrench_bag(path)
    log = read_wrench_bag(path, allow_unsorted=True)
    np.testing.assert_array_equal(log["wrenches"], w[[1, 0]])
    frames = [(T0, _wrench(ts, w[0], T0, "a")), (T0 + 1, _wrench(ts, w[1], T0 + 1, "b"))]
    path = _write(tmp_path / "frames", 2, {"/ft": (STAMPED, frames)})
    with pytest.raises(ValueError, match="messages in frames a, b"):
        read_wrench_bag(path)


@pytest.mark.parametrize("ros, storage", KINDS, ids=IDS)
def test_truncated_and_damaged_bags_are_value_errors(tmp_path, ros, storage):
    path, _ = _standard_bag(tmp_path, ros, storage)
    data_file = path if path.is_file() else next(p for p in path.iterdir() if p.suffix != ".yaml")
    data = data_file.read_bytes()
    cuts = [0, 16, len(data) // 3, len(data) // 2]
    if data_file.suffix != ".db3":
        # ROS 1 and MCAP end in an index and a magic; SQLite pages past the data may go unread.
        cuts.append(len(data) - 40)
    for cut in cuts:
        copy = tmp_path / "copy"
        if path.is_dir():
            shutil.rmtree(copy, ignore_errors=True)
            shutil.copytree(path, copy)
            target = copy / data_file.name
        else:
            target = copy.with_suffix(".bag")
            copy = target
        target.write_bytes(data[:cut])
        with pytest.raises(
            ValueError, match=r"(not a readable ROS 1 or ROS 2 bag|is empty)"
        ) as info:
            read_wrench_bag(copy)
        assert copy.name in str(info.value)
    # A seeded mutation pass: damaged bytes give a ValueError or a read, never anything else.
    rng = np.random.default_rng(7)
    for _ in range(25):
        mutated = bytearray(data)
        for j in rng.integers(0, len(data), size=int(rng.integers(1, 12))):
            mutated[j] = int(rng.integers(256))
        target = tmp_path / ("m" + data_file.suffix)
        target.write_bytes(bytes(mutated))
        try:
            read_wrench_bag(target)
        except ValueError as error:
            assert target.name in str(error)


def test_not_a_bag(tmp_path, capsys):
    fake = tmp_path / "log.bag"
    fake.write_text("t,fx,fy,fz,tx,ty,tz\n0,1,2,3,4,5,6\n")
    with pytest.raises(ValueError, match="log.bag: not a readable ROS 1 or ROS 2 bag"):
        read_wrench_bag(fake)
    folder = tmp_path / "nobag"
    folder.mkdir()
    with pytest.raises(ValueError, match="nobag: not a readable"):
        read_wrench_bag(folder)
    with pytest.raises(ValueError, match="no such file or folder"):
        read_wrench_bag(tmp_path / "missing.bag")
    assert main(["twc", "convert", str(fake), "--out", str(tmp_path / "o.csv")]) == 2
    assert capsys.readouterr().err.startswith("taskwrench: error: ROS bag:")
