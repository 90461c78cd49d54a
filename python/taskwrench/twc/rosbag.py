"""Wrenches from ROS bags: ROS 1 ``.bag`` files and ROS 2 bags (sqlite3 ``.db3``, ``.mcap``).

Read with ``rosbags`` (pure Python, the ``rosbag`` extra). A topic of
``geometry_msgs/msg/WrenchStamped`` gives header stamps as timestamps and its ``frame_id``; a
topic of bare ``geometry_msgs/msg/Wrench`` gives the bag's receive times. The static transforms
on ``/tf_static`` give the sensor frame's pose in a named object frame.

Bags are untrusted input: anything the reader or the deserialiser raises on a damaged bag
becomes a ValueError naming the file.
"""

from __future__ import annotations

import math
from array import array
from collections import deque
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

from taskwrench._extras import import_extra
from taskwrench._quaternion import to_rotation
from taskwrench.twc.arrays import moved_rows, time_order

__all__ = ["BAG_SUFFIXES", "WRENCH_TYPES", "is_bag", "read_wrench_bag", "wrench_topics"]

WRENCH_TYPES = ("geometry_msgs/msg/WrenchStamped", "geometry_msgs/msg/Wrench")
TF_TYPE = "tf2_msgs/msg/TFMessage"
BAG_SUFFIXES = (".bag", ".db3", ".mcap")
MAX_MESSAGES = 10_000_000  # bounds memory: 10 M messages take 640 MB of doubles here
_WHAT = "ROS bag"


def is_bag(path: str | Path) -> bool:
    """Whether ``path`` names a bag: a ``.bag``/``.db3``/``.mcap`` file or a ROS 2 bag folder."""
    p = Path(path)
    if p.is_dir():
        return (p / "metadata.yaml").is_file()
    return p.suffix.lower() in BAG_SUFFIXES


def _rosbags() -> Any:
    highlevel = import_extra("rosbags.highlevel", "rosbag", "reading a ROS bag")
    typesys = import_extra("rosbags.typesys", "rosbag", "reading a ROS bag")
    return highlevel.AnyReader, typesys.get_typestore(typesys.Stores.ROS2_HUMBLE)


class _Bag:
    """An open bag whose every failure is a ValueError naming the file."""

    def __init__(self, path: Path) -> None:
        self.path = path
        if not path.exists():
            raise ValueError(f"{_WHAT}: no such file or folder: {path}")
        if path.is_file() and path.stat().st_size == 0:
            raise ValueError(f"{_WHAT}: {path} is empty")
        AnyReader, typestore = _rosbags()
        try:
            self.reader = AnyReader([path], default_typestore=typestore)
            self.reader.open()
        except Exception as error:  # a damaged bag may fail anywhere in the parser
            raise self._error(error) from None

    def _error(self, error: BaseException, during: str = "open") -> ValueError:
        text = str(error).strip() or type(error).__name__
        return ValueError(
            f"{_WHAT}: {self.path}: not a readable ROS 1 or ROS 2 bag ({during} failed: {text})"
        )

    def topics(self) -> dict[str, tuple[str, int]]:
        out: dict[str, tuple[str, int]] = {}
        for c in self.reader.connections:
            kind, count = out.get(c.topic, (c.msgtype, 0))
            if kind != c.msgtype:
                kind = f"{kind} and {c.msgtype}"
            out[c.topic] = (kind, count + (c.msgcount or 0))
        return out

    def messages(self, topic: str) -> Iterator[tuple[int, Any]]:
        conns = [c for c in self.reader.connections if c.topic == topic]
        try:
            for count, (conn, stamp, raw) in enumerate(self.reader.messages(connections=conns)):
                if count >= MAX_MESSAGES:
                    raise ValueError(f"more than {MAX_MESSAGES} messages on {topic}")
                yield stamp, self.reader.deserialize(raw, conn.msgtype)
        except Exception as error:
            raise self._error(error, f"reading {topic}") from None

    def close(self) -> None:
        try:
            self.reader.close()
        except Exception:  # closing a damaged bag must not hide the first error
            return

    def __enter__(self) -> _Bag:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def wrench_topics(path: str | Path) -> dict[str, tuple[str, int]]:
    """The topics of a bag with their message type and count: {topic: (msgtype, count)}."""
    with _Bag(Path(path)) as bag:
        return bag.topics()


def _choose_topic(p: Path, topics: dict[str, tuple[str, int]], topic: str | None) -> str:
    listing = ", ".join(f"{t} ({k}, {n} messages)" for t, (k, n) in sorted(topics.items()))
    wrench = [t for t, (k, _) in topics.items() if k in WRENCH_TYPES]
    if topic is None:
        if len(wrench) == 1:
            return wrench[0]
        if not wrench:
            raise ValueError(
                f"{_WHAT}: {p}: no topic of type {' or '.join(WRENCH_TYPES)}; found "
                f"{listing or 'no topics'}"
            )
        raise ValueError(
            f"{_WHAT}: {p}: {len(wrench)} wrench topics ({', '.join(sorted(wrench))}); choose "
            "one with --topic"
        )
    if topic not in topics:
        raise ValueError(f"--topic: {p} has no topic {topic!r}; found {listing or 'no topics'}")
    kind = topics[topic][0]
    if kind not in WRENCH_TYPES:
        raise ValueError(
            f"--topic: {topic} in {p} has type {kind}; expected {' or '.join(WRENCH_TYPES)}"
        )
    return topic


def read_wrench_bag(
    path: str | Path,
    topic: str | None = None,
    *,
    frames: str | None = None,
    allow_unsorted: bool = False,
) -> dict[str, Any]:
    """Read the wrench messages of one topic of a ROS 1 or ROS 2 bag.

    Parameters
    ----------
    path : path
        A ROS 1 ``.bag``, a ROS 2 bag folder (with ``metadata.yaml``), or a ROS 2 ``.db3`` or
        ``.mcap`` storage file.
    topic : str, optional
        The topic to read; without it, the bag's one wrench topic.
    frames : str, optional
        An object frame: the static transform from the messages' ``frame_id`` to it is looked up
        on ``/tf_static`` (chains of transforms included) and returned.
    allow_unsorted : bool
        Sort by stamp instead of refusing header stamps that go back in time.

    Returns
    -------
    dict
        ``wrenches`` (N, 6) float (N and N*m, the sensor frame, as published), ``timestamps``
        (N,) s (header stamps, or the bag's receive times for bare Wrench messages or stamps
        that are all zero), ``topic``, ``msgtype``, ``frame_id`` (str or None),
        ``stamp_source`` ("header" or "receive"), and with ``frames``: ``sensor_rotation``
        (3, 3), the sensor axes in the object frame, and ``sensor_translation`` (3,) m;
        ``reordered``: messages moved by ``allow_unsorted``.

    Raises
    ------
    ValueError
        Not a bag, a damaged or truncated bag, no or several wrench topics without ``topic``,
        a topic of another type, an empty topic, messages in more than one frame, stamps that
        go back in time, or no static transform between the frames.
    """
    p = Path(path)
    with _Bag(p) as bag:
        topics = bag.topics()
        name = _choose_topic(p, topics, topic)
        kind = topics[name][0]
        stamped = kind == WRENCH_TYPES[0]
        # Packed doubles, not lists of Python floats: eight bytes a value however long the bag.
        rows = array("d")
        header_t = array("d")
        receive_t = array("d")
        frame_ids: set[str] = set()
        for stamp, msg in bag.messages(name):
            wrench = msg.wrench if stamped else msg
            rows.extend(
                (
                    wrench.force.x,
                    wrench.force.y,
                    wrench.force.z,
                    wrench.torque.x,
                    wrench.torque.y,
                    wrench.torque.z,
                )
            )
            receive_t.append(stamp * 1e-9)
            if stamped:
                header_t.append(msg.header.stamp.sec + msg.header.stamp.nanosec * 1e-9)
                frame_ids.add(msg.header.frame_id)
        if not rows:
            raise ValueError(f"{_WHAT}: {p}: topic {name} has no messages")
        transform = None
        if frames is not None:
            transform = _static_transform(bag, p, frame_ids, frames)
    wrenches = np.frombuffer(rows, dtype=float).reshape(-1, 6).copy()
    if not np.all(np.isfinite(wrenches)):
        i = int(np.flatnonzero(~np.all(np.isfinite(wrenches), axis=1))[0])
        raise ValueError(
            f"{_WHAT}: {p}: {name} message {i}: expected finite values, got NaN or inf"
        )
    source = "header" if stamped and any(header_t) else "receive"
    times = np.frombuffer(header_t if source == "header" else receive_t, dtype=float).copy()
    order = time_order(
        times,
        allow_unsorted,
        lambda i: (
            f"{_WHAT}: {p}: {name} message {i}: {source} stamp {float(times[i])!r} s is "
            f"before the previous message's {float(times[i - 1])!r} s; pass --allow-unsorted to sort "
            "by stamp"
        ),
    )
    reordered = moved_rows(order)
    if order is not None:
        times, wrenches = times[order], wrenches[order]
    if len(frame_ids) > 1:
        raise ValueError(
            f"{_WHAT}: {p}: {name} has messages in frames {', '.join(sorted(frame_ids))}; "
            "expected one sensor frame"
        )
    out: dict[str, Any] = {
        "wrenches": wrenches,
        "timestamps": times,
        "topic": name,
        "msgtype": kind,
        "frame_id": next(iter(frame_ids)) if frame_ids else None,
        "stamp_source": source,
        "messages": len(wrenches),
        "reordered": reordered,
    }
    if transform is not None:
        out["sensor_rotation"], out["sensor_translation"] = transform
    return out


def _static_transform(
    bag: _Bag, p: Path, frame_ids: set[str], target: str
) -> tuple[np.ndarray, np.ndarray]:
    if len(frame_ids) != 1 or not next(iter(frame_ids)):
        raise ValueError(
            f"--frames: a static transform needs the messages' frame_id; {p} has "
            f"{'none' if not frame_ids or not any(frame_ids) else ', '.join(sorted(frame_ids))}"
        )
    sensor = next(iter(frame_ids)).lstrip("/")
    target = target.lstrip("/")
    topics = bag.topics()
    tf_topics = [t for t, (k, _) in topics.items() if k == TF_TYPE and t.endswith("tf_static")]
    if not tf_topics:
        raise ValueError(f"--frames: {p} has no /tf_static topic to take the transform from")
    # Edges parent -> child carry the child's pose in the parent (the TF convention).
    edges: dict[str, list[tuple[str, np.ndarray, np.ndarray]]] = {}
    for t in tf_topics:
        for _, msg in bag.messages(t):
            for tf in msg.transforms:
                parent = tf.header.frame_id.lstrip("/")
                child = tf.child_frame_id.lstrip("/")
                q = tf.transform.rotation
                v = tf.transform.translation
                where = f"--frames: {p}: /tf_static {parent} -> {child}"
                trans = np.array([v.x, v.y, v.z], dtype=float)
                if not np.all(np.isfinite(trans)):
                    raise ValueError(
                        f"{where}: expected a finite translation, got {trans.tolist()}"
                    )
                # geometry_msgs/Quaternion names its fields: read them by name, scalar first.
                wxyz = np.array([q.w, q.x, q.y, q.z], dtype=float)
                R = to_rotation(wxyz, f"{where}: rotation").as_matrix()
                edges.setdefault(parent, []).append((child, R, trans))
                edges.setdefault(child, []).append((parent, R.T, -R.T @ trans))
    if target == sensor:
        return np.eye(3), np.zeros(3)
    # Breadth first from the object frame, composing poses in the object frame.
    seen = {target: (np.eye(3), np.zeros(3))}
    queue = deque([target])
    while queue:
        frame = queue.popleft()
        R_of, p_of = seen[frame]
        for child, R, trans in edges.get(frame, []):
            if child in seen:
                continue
            seen[child] = (R_of @ R, R_of @ trans + p_of)
            if child == sensor:
                R_os, p_os = seen[child]
                if not math.isclose(np.linalg.det(R_os), 1.0, abs_tol=1e-6):
                    raise ValueError(f"--frames: {p}: the composed transform is not a rotation")
                return R_os, p_os
            queue.append(child)
    known = sorted(edges)
    raise ValueError(
        f"--frames: {p}: no chain of static transforms from {sensor} to {target}; "
        f"/tf_static has the frames {', '.join(known) or 'none'}"
    )
