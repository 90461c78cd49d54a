"""Fuzz targets: a valid seed input per target, a seeded mutator, and the call that must either
succeed or refuse with ValueError (TypeError too, for wrong argument types in the core API).

Everything here is deterministic in (seed, target, case): ``make_case`` rebuilds the exact input
of any case from those three values, so a failure can be replayed alone.
"""

from __future__ import annotations

import json
import random
import struct
from collections.abc import Callable
from pathlib import Path
from typing import Any

ASSETS = Path(__file__).resolve().parents[3] / "assets"

# --- valid seeds ------------------------------------------------------------------------------

BOX_V = [(x, y, z) for z in (-1, 1) for y in (-1, 1) for x in (-1, 1)]
BOX_F = [
    (0, 2, 3, 1),
    (4, 5, 7, 6),
    (0, 1, 5, 4),
    (2, 6, 7, 3),
    (0, 4, 6, 2),
    (1, 3, 7, 5),
]  # quads, outward


def ply_ascii() -> bytes:
    lines = [
        "ply",
        "format ascii 1.0",
        "comment fuzz seed",
        f"element vertex {len(BOX_V)}",
        "property float x",
        "property float y",
        "property float z",
        "property uchar red",
        "property uchar green",
        "property uchar blue",
        f"element face {len(BOX_F)}",
        "property list uchar int vertex_indices",
        "end_header",
    ]
    lines += [f"{x} {y} {z} {255 * (z > 0)} 0 {255 * (z < 0)}" for x, y, z in BOX_V]
    lines += ["4 " + " ".join(map(str, f)) for f in BOX_F]
    return ("\n".join(lines) + "\n").encode()


def ply_binary(big: bool = False) -> bytes:
    order = ">" if big else "<"
    head = (
        "ply\nformat binary_{}_endian 1.0\nelement vertex {}\nproperty double x\n"
        "property double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
        "property uchar blue\nelement face {}\nproperty list uchar int vertex_indices\n"
        "end_header\n"
    ).format("big" if big else "little", len(BOX_V), 2 * len(BOX_F))
    body = b"".join(struct.pack(order + "dddBBB", *v, 10, 20, 30) for v in BOX_V)
    for a, b, c, d in BOX_F:
        body += struct.pack(order + "Biii", 3, a, b, c) + struct.pack(order + "Biii", 3, a, c, d)
    return head.encode() + body


def _triangles() -> list[tuple[int, int, int]]:
    return [t for a, b, c, d in BOX_F for t in ((a, b, c), (a, c, d))]


def stl_ascii() -> bytes:
    out = ["solid box"]
    for t in _triangles():
        out += ["facet normal 0 0 0", "outer loop"]
        out += ["vertex {} {} {}".format(*BOX_V[i]) for i in t]
        out += ["endloop", "endfacet"]
    return ("\n".join(out + ["endsolid box"]) + "\n").encode()


def stl_binary() -> bytes:
    tris = _triangles()
    body = b"".join(
        struct.pack("<12fH", 0, 0, 0, *[c for i in t for c in BOX_V[i]], 0) for t in tris
    )
    return b"fuzz seed".ljust(80, b" ") + struct.pack("<I", len(tris)) + body


def obj_text() -> bytes:
    lines = ["# fuzz seed", "o box"]
    lines += ["v {} {} {} 1 0 0".format(*v) for v in BOX_V]
    lines += ["vt 0 0", "vt 1 0", "vt 1 1", "vn 0 0 1"]
    lines += ["f " + " ".join(f"{i + 1}/{k % 3 + 1}/1" for k, i in enumerate(f)) for f in BOX_F]
    return ("\n".join(lines) + "\n").encode()


def small_twc(folder: Path) -> Any:
    import numpy as np

    from taskwrench.twc import TaskWrenchCluster

    rng = np.random.default_rng(0)
    w = rng.normal(size=(12, 6)) * [1, 1, 1, 0.05, 0.05, 0.05]
    return TaskWrenchCluster(w, timestamps=np.arange(12) * 0.01, task="fuzz", object="box")


def ft_log() -> bytes:
    rows = ["t,fx,fy,fz,tx,ty,tz,qx,qy,qz,qw"]
    rows += [f"{0.01 * i:.2f},{i % 3}.5,-0.25,{i}.0,0.01,0.02,-0.03,0,0,0,1" for i in range(12)]
    return ("\n".join(rows) + "\n").encode()


def contacts_json() -> bytes:
    doc = {
        "points": [[0.02, 0, 0], [-0.02, 0, 0], [0, 0.02, 0]],
        "normals": [[-1, 0, 0], [1, 0, 0], [0, -1, 0]],
        "friction": 0.5,
    }
    return json.dumps(doc).encode()


def ft_header() -> bytes:
    """A logger's header line (units in the names, a counter, a quaternion) and, on the second
    line, an explicit role mapping for the column mapper."""
    header = (
        "Sample,Time [ms],Force X (N),Force Y (N),Force Z (N),Torque X (N*mm),Torque Y (N*mm),"
        "Torque Z (N*mm),qx,qy,qz,qw"
    )
    return (header + "\nt=Time [ms],fz=5\n").encode()


def calibration_table() -> bytes:
    """A vendor's 6 x 7 calibration: a comment, a header, the matrix and its offset column."""
    rows = ["# FT00001, counts to N and N*m", "c1,c2,c3,c4,c5,c6,offset"]
    for i in range(6):
        rows.append(
            ",".join(f"{(3.0 if j == i else 0.01 * (i - j)):.3f}" for j in range(6)) + ",0.5"
        )
    return ("\n".join(rows) + "\n").encode()


def calibration_xml() -> bytes:
    """ATI's calibration XML: one Axis per output, six gauge coefficients each."""
    axes = "".join(
        f'<Axis Name="{n}" values="{" ".join("2.5" if j == i else "-0.125" for j in range(6))}" '
        'max="100" scale="1"/>'
        for i, n in enumerate(("Fx", "Fy", "Fz", "Tx", "Ty", "Tz"))
    )
    return (
        '<?xml version="1.0" encoding="utf-8"?><FTSensor Serial="FT1"><Calibration '
        f'ForceUnits="N" TorqueUnits="N-mm">{axes}</Calibration></FTSensor>'
    ).encode()


def sweep_toml() -> bytes:
    """A one-pair sweep spec on bundled files (absolute paths: the case runs in a temp folder)."""
    objects, tasks = ASSETS / "objects", ASSETS / "tasks"
    lines = [
        'name = "fuzz"',
        'hands = ["barrett"]',
        'objectives = ["coverage", "epsilon"]',
        "seeds = [0, 1]",
        "",
        "[plan]",
        "site_spacing = 0.02",
        "max_candidates = 30",
        "top = 2",
        "",
        "[[pairs]]",
        'name = "pencil_writing"',
        f'object = "{objects / "pencil.ply"}"',
        f'task = "{tasks / "pencil_writing.csv"}"',
        f'regions = "{objects / "pencil.regions.json"}"',
        "shift_to_com = true",
        "",
        "[validate]",
        "trials = 2",
    ]
    return ("\n".join(lines) + "\n").encode()


# --- the mutator ------------------------------------------------------------------------------

TOKENS = [
    b"0",
    b"-1",
    b"1",
    b"3",
    b"nan",
    b"NaN",
    b"inf",
    b"-inf",
    b"1e308",
    b"-1e308",
    b"1e-320",
    b"2147483648",
    b"4294967296",
    b"18446744073709551616",
    b"9" * 400,
    b"\n",
    b"\n\n",
    b"\r\n",
    b" ",
    b"\t",
    b"\x00",
    b"\xff\xfe",
    b"\xc3\x28",
    b"<",
    b">",
    b"/>",
    b'"',
    b"'",
    b"{",
    b"}",
    b"[",
    b"]",
    b",",
    b":",
    b"#",
    b"end_header\n",
    b"element vertex 4294967295\n",
    b"element face 2147483647\n",
    b"property list uchar int vertex_indices\n",
    b"property list int int vertex_indices\n",
    b"0\n",
    b"3 0 0 0\n",
    b"0 \n",
    b"255 ",
    b"format binary_big_endian 1.0\n",
    b"format binary_little_endian 1.0\n",
    b"format ascii 1.0\n",
    b"solid ",
    b"facet normal 0 0 0\n",
    b"f 1 2\n",
    b"f 0 0 0\n",
    b"f -100 1 2\n",
    b"v 1e308 1e308 1e308\n",
    b"mtllib x.mtl\n",
    b"<link name='x'/>",
    b'<box size="nan nan nan"/>',
    b'<origin xyz="1e400 0 0"/>',
    b"&amp;",
    b"&#0;",
    b"<!--",
    b"-->",
    b"<![CDATA[",
    b"null",
    b"true",
    b"[]",
    b"{}",
    b'"x"',
    b"1" * 40,
    b'"#00ff00"',
    b'"+x"',
    b'"-z"',
    b"\xef\xbb\xbf",
]
DEEP = {"xml": b"<a>" * 100_000, "json": b"[" * 100_000, "toml": b"a = " + b"[" * 100_000}
# Tokens of one kind only, drawn with the shared ones (the other kinds' cases stay as they were).
KIND_TOKENS = {
    "toml": [
        b"=",
        b" = ",
        b"[[pairs]]\n",
        b"[plan]\n",
        b"[validate]\n",
        b'"""',
        b"'" * 3,
        b"\\u0000",
        b"hands = []\n",
        b"seeds = [-1]\n",
        b"seeds = [1e400]\n",
        b"top = 99999999999999999999\n",
        b'objectives = ["nope"]\n',
        b"unknown = 1\n",
        b"1979-05-27T07:32:00Z",
        b"{ a = 1 }",
        b'"../../../../etc/passwd"',
    ],
    "header": [
        b"Force X (N)",
        b"Torque Z [N*mm]",
        b"time_ns",
        b"fx=",
        b"t=0",
        b"fz=99",
        b"qw",
        b"roll (deg)",
        b"(lbf)",
    ],
}


def mutate(seed: bytes, rng: random.Random, kind: str) -> bytes:
    data = bytearray(seed)
    if rng.random() < 0.02 and kind in DEEP:  # the deep-nesting class, now and then
        at = rng.randrange(len(data) + 1)
        return bytes(data[:at] + DEEP[kind] + data[at:])
    for _ in range(rng.choice((1, 1, 2, 3, 4, 8))):
        op = rng.randrange(11)
        n = len(data)
        at = rng.randrange(n + 1)
        if op == 0 and n:  # flip a bit
            i = rng.randrange(n)
            data[i] ^= 1 << rng.randrange(8)
        elif op == 1 and n:  # set a byte
            data[rng.randrange(n)] = rng.choice((0, 0x0A, 0x0D, 0x20, 0xFF, rng.randrange(256)))
        elif op == 2:  # insert a token
            data[at:at] = rng.choice(TOKENS + KIND_TOKENS.get(kind, []))
        elif op == 3 and n:  # delete a range
            data[at : at + rng.randrange(1, 64)] = b""
        elif op == 4 and n:  # duplicate a range
            j = rng.randrange(n)
            data[at:at] = data[j : j + rng.randrange(1, 128)]
        elif op == 5 and n:  # truncate
            del data[rng.randrange(n) :]
        elif op == 6:  # replace a number with a token
            digits = [i for i, c in enumerate(data) if 48 <= c <= 57]
            if digits:
                i = rng.choice(digits)
                j = i
                while j < n and (48 <= data[j] <= 57 or data[j] in b".-e"):
                    j += 1
                data[i:j] = rng.choice(TOKENS[:18])
        elif op == 7:  # blank lines
            nl = [i for i, c in enumerate(data) if c == 0x0A]
            if nl:
                i = rng.choice(nl)
                data[i:i] = b"\n" * rng.randrange(1, 4)
        elif op == 8:  # swap or repeat a line
            lines = bytes(data).split(b"\n")
            if len(lines) > 2:
                i, j = rng.randrange(len(lines)), rng.randrange(len(lines))
                if rng.random() < 0.5:
                    lines[i], lines[j] = lines[j], lines[i]
                else:
                    lines.insert(i, lines[j])
                data = bytearray(b"\n".join(lines))
        elif op == 9 and n:  # random bytes
            data[at:at] = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 16)))
        elif op == 10 and n >= 4:  # overwrite 4 bytes with an extreme integer
            i = rng.randrange(n - 3)
            data[i : i + 4] = struct.pack("<I", rng.choice((0, 0xFFFFFFFF, 0x7FFFFFFF, 0x80000000)))
    return bytes(data)


# --- targets ----------------------------------------------------------------------------------


class Target:
    """One fuzz target: ``prepare(folder)`` once per worker, ``run(folder, data)`` per case."""

    def __init__(
        self,
        name: str,
        kind: str,
        seed: Callable[[random.Random], bytes] | None,
        run: Callable[[Path, bytes, dict], Any],
        prepare: Callable[[Path], dict] | None = None,
        allowed: tuple[type[BaseException], ...] = (ValueError,),
    ) -> None:
        self.name, self.kind, self.seed, self.run_case = name, kind, seed, run
        self.prepare = prepare or (lambda folder: {})
        self.allowed = allowed


def _write(folder: Path, name: str, data: bytes) -> Path:
    p = folder / name
    p.write_bytes(data)
    return p


def _mesh(ext: str) -> Callable[[Path, bytes, dict], Any]:
    def run(folder: Path, data: bytes, ctx: dict) -> Any:
        from taskwrench import _core

        return _core.load_mesh(str(_write(folder, "case." + ext, data)))

    return run


def _prepare_hand(folder: Path) -> dict:
    # The palm plate's mesh by its absolute path, so the copy loads in any folder.
    palm = "barrett_bh8_280_palm.ply"
    urdf = (ASSETS / "hands" / "barrett_bh8_280.urdf").read_text()
    assert f'filename="{palm}"' in urdf
    urdf = urdf.replace(f'filename="{palm}"', f'filename="{ASSETS / "hands" / palm}"')
    return {
        "urdf": urdf.encode(),
        "sidecar": (ASSETS / "hands" / "barrett_bh8_280.hand.json").read_bytes(),
    }


def _hand(which: str) -> Callable[[Path, bytes, dict], Any]:
    def run(folder: Path, data: bytes, ctx: dict) -> Any:
        from taskwrench import _core

        urdf = _write(folder, "hand.urdf", data if which == "urdf" else ctx["urdf"])
        side = _write(folder, "hand.hand.json", data if which == "sidecar" else ctx["sidecar"])
        return _core.load_hand(str(urdf), str(side))

    return run


def _prepare_regions(folder: Path) -> dict:
    from taskwrench import _core

    return {"mesh": _core.load_mesh(str(ASSETS / "objects" / "pencil.ply"))}


def _regions(folder: Path, data: bytes, ctx: dict) -> Any:
    from taskwrench import _core

    return _core.load_thumb_regions(ctx["mesh"], str(_write(folder, "pencil.regions.json", data)))


def _prepare_twc(folder: Path) -> dict:
    twc = small_twc(folder)
    csv_path = twc.save(folder / "seed.csv")
    npz_path = twc.save(folder / "seed.npz")
    return {
        "csv": Path(csv_path).read_bytes(),
        "sidecar": Path(str(csv_path) + ".json").read_bytes(),
        "npz": Path(npz_path).read_bytes(),
    }


def _twc(which: str) -> Callable[[Path, bytes, dict], Any]:
    def run(folder: Path, data: bytes, ctx: dict) -> Any:
        from taskwrench.twc import load_twc

        if which == "npz":
            return load_twc(_write(folder, "case.npz", data))
        csv = _write(folder, "case.csv", data if which == "csv" else ctx["csv"])
        _write(folder, "case.csv.json", data if which == "sidecar" else ctx["sidecar"])
        return load_twc(csv)

    return run


def _prepare_mjcf(folder: Path) -> dict:
    from taskwrench.example_hands import write_capsule_hand_mjcf

    return {"mjcf": write_capsule_hand_mjcf(folder / "seed").read_bytes()}


def _mjcf(folder: Path, data: bytes, ctx: dict) -> Any:
    from taskwrench.planning.models import load_hand_kinematics

    return load_hand_kinematics(_write(folder, "hand.xml", data))


def _sweep_hand_files(folder: Path, data: bytes, ctx: dict) -> Any:
    from taskwrench.sweep.hands import hand_files

    # The same bytes as an MJCF hand (includes, assets) and as a URDF (collision meshes).
    return hand_files(_write(folder, "hand.xml", data), None), hand_files(
        _write(folder, "hand.urdf", data), None
    )


def _ftlog(folder: Path, data: bytes, ctx: dict) -> Any:
    from taskwrench.twc.ftlog import read_ft_log

    return read_ft_log(_write(folder, "log.csv", data))


def _contacts(folder: Path, data: bytes, ctx: dict) -> Any:
    from taskwrench.io import load_contacts

    return load_contacts(_write(folder, "contacts.json", data))


def _bag_header(T: Any, ros: int, i: int, frame: str) -> Any:
    stamp = T["builtin_interfaces/msg/Time"](sec=1, nanosec=10_000_000 * i)
    extra = {"seq": i} if ros == 1 else {}
    return T["std_msgs/msg/Header"](**extra, stamp=stamp, frame_id=frame)


def _prepare_bags(folder: Path) -> dict:
    """A ROS 1 bag and a ROS 2 MCAP file of stamped wrenches with a static transform, written by
    rosbags' own writers."""
    from rosbags.rosbag1 import Writer as Writer1
    from rosbags.rosbag2 import StoragePlugin
    from rosbags.rosbag2 import Writer as Writer2
    from rosbags.typesys import Stores, get_types_from_msg, get_typestore

    out = {}
    for ros, name in ((1, "seed.bag"), (2, "seed_mcap")):
        ts = get_typestore(Stores.ROS1_NOETIC if ros == 1 else Stores.ROS2_HUMBLE)
        if "tf2_msgs/msg/TFMessage" not in ts.types:  # not in every store's built-in set
            msgdef = "geometry_msgs/TransformStamped[] transforms"
            ts.register(get_types_from_msg(msgdef, "tf2_msgs/msg/TFMessage"))
        T = ts.types
        vec, stamped, tf_type = (
            T["geometry_msgs/msg/Vector3"],
            "geometry_msgs/msg/WrenchStamped",
            "tf2_msgs/msg/TFMessage",
        )

        path = folder / name
        if ros == 1:
            writer, serialize = Writer1(path), ts.serialize_ros1
        else:
            writer = Writer2(path, version=9, storage_plugin=StoragePlugin.MCAP)
            serialize = ts.serialize_cdr
        with writer:
            conn = writer.add_connection("/ft", stamped, typestore=ts)
            tf = writer.add_connection("/tf_static", tf_type, typestore=ts)
            for i in range(8):
                wrench = T["geometry_msgs/msg/Wrench"](
                    force=vec(0.5 * i, -1.0, 2.0), torque=vec(0.01, 0.0, -0.02)
                )
                msg = T[stamped](header=_bag_header(T, ros, i, "ft"), wrench=wrench)
                writer.write(conn, 1_000_000_000 + 10_000_000 * i, serialize(msg, stamped))
            transform = T["geometry_msgs/msg/TransformStamped"](
                header=_bag_header(T, ros, 0, "tool"),
                child_frame_id="ft",
                transform=T["geometry_msgs/msg/Transform"](
                    translation=vec(0.0, 0.0, 0.05),
                    rotation=T["geometry_msgs/msg/Quaternion"](x=0.0, y=0.0, z=0.0, w=1.0),
                ),
            )
            tf_msg = T[tf_type](transforms=[transform])
            writer.write(tf, 1_000_000_000, serialize(tf_msg, tf_type))
        files = [path] if ros == 1 else sorted(path.glob("*.mcap"))
        out["ros1" if ros == 1 else "ros2"] = files[0].read_bytes()
    return out


def _bag(which: str) -> Callable[[Path, bytes, dict], Any]:
    def run(folder: Path, data: bytes, ctx: dict) -> Any:
        from taskwrench.twc.rosbag import read_wrench_bag

        path = _write(folder, "case.bag" if which == "ros1" else "case.mcap", data)
        return read_wrench_bag(path, frames="tool")

    return run


def _sweep_spec(folder: Path, data: bytes, ctx: dict) -> Any:
    from taskwrench.sweep.spec import load_spec

    return load_spec(_write(folder, "spec.toml", data))


def _calibration(name: str) -> Callable[[Path, bytes, dict], Any]:
    def run(folder: Path, data: bytes, ctx: dict) -> Any:
        from taskwrench.twc.calibration import read_calibration

        cal = read_calibration(_write(folder, name, data))
        return cal.apply([[float(i == j) for j in range(6)] for i in range(6)])

    return run


def _columns(folder: Path, data: bytes, ctx: dict) -> Any:
    from taskwrench._text import iter_csv_rows
    from taskwrench.twc.columns import (
        angle_unit,
        detect_columns,
        parse_column_map,
        time_unit,
        wrench_units,
    )

    # The header row as the log reader splits it; the second line, if any, is the mapping.
    first, _, mapping = data.partition(b"\n")
    row = next(iter_csv_rows(_write(folder, "header.csv", first + b"\n"), "log"), None)
    if row is None:
        raise ValueError("log: no header line")
    line, header = row
    where = f"log line {line}"
    text = mapping.decode("utf-8").strip() or None  # UnicodeDecodeError is a ValueError
    cmap = detect_columns(header, parse_column_map(text), where)
    units = wrench_units(cmap, None, None, where)
    times = time_unit(cmap, where) if "t" in cmap.index else None
    return cmap.describe(), units, times, angle_unit(cmap, where)


TARGETS: dict[str, Target] = {
    "ply_ascii": Target("ply_ascii", "text", lambda r: ply_ascii(), _mesh("ply")),
    "ply_binary": Target(
        "ply_binary", "binary", lambda r: ply_binary(big=r.random() < 0.3), _mesh("ply")
    ),
    "stl": Target(
        "stl", "binary", lambda r: stl_ascii() if r.random() < 0.5 else stl_binary(), _mesh("stl")
    ),
    "obj": Target("obj", "text", lambda r: obj_text(), _mesh("obj")),
    "urdf": Target("urdf", "xml", None, _hand("urdf"), _prepare_hand),
    "hand_sidecar": Target("hand_sidecar", "json", None, _hand("sidecar"), _prepare_hand),
    "regions_sidecar": Target(
        "regions_sidecar",
        "json",
        lambda r: (ASSETS / "objects" / "pencil.regions.json").read_bytes(),
        _regions,
        _prepare_regions,
    ),
    "twc_csv": Target("twc_csv", "text", None, _twc("csv"), _prepare_twc),
    "twc_sidecar": Target("twc_sidecar", "json", None, _twc("sidecar"), _prepare_twc),
    "twc_npz": Target("twc_npz", "binary", None, _twc("npz"), _prepare_twc),
    "mjcf_hand": Target("mjcf_hand", "xml", None, _mjcf, _prepare_mjcf),
    "ft_log": Target("ft_log", "text", lambda r: ft_log(), _ftlog),
    "contacts_file": Target("contacts_file", "json", lambda r: contacts_json(), _contacts),
    "ros1_bag": Target("ros1_bag", "binary", None, _bag("ros1"), _prepare_bags),
    "ros2_mcap": Target("ros2_mcap", "binary", None, _bag("ros2"), _prepare_bags),
    "sweep_spec": Target("sweep_spec", "toml", lambda r: sweep_toml(), _sweep_spec),
    "ft_columns": Target("ft_columns", "header", lambda r: ft_header(), _columns),
    "calibration_table": Target(
        "calibration_table", "text", lambda r: calibration_table(), _calibration("cal.csv")
    ),
    "sweep_hand_files": Target("sweep_hand_files", "xml", None, _sweep_hand_files, _prepare_mjcf),
    "calibration_xml": Target(
        "calibration_xml", "xml", lambda r: calibration_xml(), _calibration("FT1.cal")
    ),
}
# Seeds that come from a prepared context (files written by the package itself).
CONTEXT_SEED = {
    "urdf": "urdf",
    "hand_sidecar": "sidecar",
    "twc_csv": "csv",
    "twc_sidecar": "sidecar",
    "twc_npz": "npz",
    "mjcf_hand": "mjcf",
    "sweep_hand_files": "mjcf",
    "ros1_bag": "ros1",
    "ros2_mcap": "ros2",
}


def case_rng(seed: int, target: str, case: int) -> random.Random:
    return random.Random(f"taskwrench-fuzz:{seed}:{target}:{case}")


def make_case(target: Target, ctx: dict, seed: int, case: int) -> bytes:
    rng = case_rng(seed, target.name, case)
    base = ctx[CONTEXT_SEED[target.name]] if target.name in CONTEXT_SEED else target.seed(rng)
    return mutate(base, rng, target.kind)
