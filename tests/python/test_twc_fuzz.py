"""A seeded mutation pass over the cluster and F/T log readers: only ValueError may come out.

Each reader is pure Python (the CSV and JSON modules, numpy's NPZ reader), so a bad file cannot
take the process down; what this checks is that every failure is the promised ValueError naming
the file, whatever the damage. The longer campaign across every loader of the package is the
fuzz target's job; this one keeps these readers honest in every test run.
"""

from __future__ import annotations

import numpy as np
import pytest

from taskwrench.examples import pencil_writing_disturbances
from taskwrench.twc import TaskWrenchCluster, load_twc, read_ft_log, sidecar_path

CASES = 120


def _mutate(data: bytes, rng: np.random.Generator) -> bytes:
    buf = bytearray(data)
    for _ in range(int(rng.integers(1, 8))):
        op = rng.integers(5)
        j = int(rng.integers(len(buf) or 1))
        if op == 0 and buf:
            buf[j % len(buf)] = int(rng.integers(256))
        elif op == 1:
            buf[j:j] = rng.choice([b",", b"\n", b'"', b"nan", b"1e999", b"{", b"[", b"9" * 50])
        elif op == 2:
            del buf[j : j + int(rng.integers(1, 40))]
        elif op == 3:
            buf[j:j] = buf[j : j + int(rng.integers(1, 200))] * int(rng.integers(1, 5))
        else:
            buf = buf[:j]
    return bytes(buf)


@pytest.fixture(scope="module")
def originals(tmp_path_factory):
    folder = tmp_path_factory.mktemp("orig")
    w = pencil_writing_disturbances(40, seed=9)
    twc = TaskWrenchCluster(w, timestamps=np.arange(40) * 0.01, labels=np.arange(40) % 2)
    twc.save(folder / "c.csv")
    twc.save(folder / "c.npz")
    log = "Time (sec),Force X (N),Force Y (N),Force Z (N),Torque X (Nm),Torque Y (Nm),Torque Z (Nm),qx,qy,qz,qw\n"
    for i, r in enumerate(w):
        log += f"{i * 0.01!r}," + ",".join(repr(float(v)) for v in r) + ",0,0,0,1\n"
        log += f"{i * 0.01 + 0.005!r},,,,,,,0,0,0.6,0.8\n"
    (folder / "log.csv").write_text(log)
    return {
        "csv": (folder / "c.csv").read_bytes(),
        "json": sidecar_path(folder / "c.csv").read_bytes(),
        "npz": (folder / "c.npz").read_bytes(),
        "log": log.encode(),
    }


@pytest.mark.parametrize("target", ["csv", "json", "npz", "log"])
def test_mutated_files_give_value_errors_only(tmp_path, originals, target):
    rng = np.random.default_rng(["csv", "json", "npz", "log"].index(target) + 100)
    refused = 0
    for case in range(CASES):
        folder = tmp_path / str(case)
        folder.mkdir()
        csv_bytes, json_bytes = originals["csv"], originals["json"]
        if target == "csv":
            csv_bytes = _mutate(csv_bytes, rng)
        elif target == "json":
            json_bytes = _mutate(json_bytes, rng)
        if target in ("csv", "json"):
            path = folder / "c.csv"
            path.write_bytes(csv_bytes)
            # Without the digest the mutated CSV is parsed, not just refused as a mismatch.
            side = (
                json_bytes
                if target == "json" or case % 2
                else json_bytes.replace(b'"data"', b'"_data"')
            )
            sidecar_path(path).write_bytes(side)
            read = load_twc
        elif target == "npz":
            path = folder / "c.npz"
            path.write_bytes(_mutate(originals["npz"], rng))
            read = load_twc
        else:
            path = folder / "log.csv"
            path.write_bytes(_mutate(originals["log"], rng))
            read = read_ft_log
        try:
            read(path)
        except ValueError as error:
            refused += 1
            assert path.name in str(error) or sidecar_path(path).name in str(error), str(error)
    assert refused > CASES // 4  # the mutations do damage; most files are refused


def test_mutation_helper_is_seeded():
    a = _mutate(b"fx,fy\n1,2\n" * 5, np.random.default_rng(1))
    assert a == _mutate(b"fx,fy\n1,2\n" * 5, np.random.default_rng(1))
    assert a != _mutate(b"fx,fy\n1,2\n" * 5, np.random.default_rng(2))
