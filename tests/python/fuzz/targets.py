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
DEEP = {"xml": b"<a>" * 100_000, "json": b"[" * 100_000}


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
            data[at:at] = rng.choice(TOKENS)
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
    return {
        "urdf": (ASSETS / "hands" / "barrett_bh8_280.urdf").read_bytes(),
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


def _ftlog(folder: Path, data: bytes, ctx: dict) -> Any:
    from taskwrench.twc.ftlog import read_ft_log

    return read_ft_log(_write(folder, "log.csv", data))


def _contacts(folder: Path, data: bytes, ctx: dict) -> Any:
    from taskwrench.io import load_contacts

    return load_contacts(_write(folder, "contacts.json", data))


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
}
# Seeds that come from a prepared context (files written by the package itself).
CONTEXT_SEED = {
    "urdf": "urdf",
    "hand_sidecar": "sidecar",
    "twc_csv": "csv",
    "twc_sidecar": "sidecar",
    "twc_npz": "npz",
    "mjcf_hand": "mjcf",
}


def case_rng(seed: int, target: str, case: int) -> random.Random:
    return random.Random(f"taskwrench-fuzz:{seed}:{target}:{case}")


def make_case(target: Target, ctx: dict, seed: int, case: int) -> bytes:
    rng = case_rng(seed, target.name, case)
    base = ctx[CONTEXT_SEED[target.name]] if target.name in CONTEXT_SEED else target.seed(rng)
    return mutate(base, rng, target.kind)
