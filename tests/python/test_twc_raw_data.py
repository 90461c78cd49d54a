"""The user's own recordings (issue 21): raw counts and calibrations, units that say what they do,
pose joins across tracker gaps, and nothing decided silently. Every file is generated here."""

from __future__ import annotations

import ast
import json
import shlex
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from taskwrench.cli import main
from taskwrench.twc import gravity_wrench, load_twc, resample
from taskwrench.twc.calibration import read_calibration, scale_calibration
from taskwrench.twc.frames import STANDARD_GRAVITY
from taskwrench.twc.ftlog import POSE_TOLERANCE_FACTOR, read_ft_log

ROOT = Path(__file__).resolve().parents[2]
HEADER = [f"Force {a} (N)" for a in "XYZ"] + [f"Torque {a} (Nm)" for a in "XYZ"]


def _values(n, seed=0):
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.normal(0, 2, (n, 3)), rng.normal(0, 0.1, (n, 3))])


def _csv(path, header, rows, fmt=repr):
    lines = [",".join(header)] + [",".join(fmt(float(v)) for v in r) for r in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def _readme_command(marker: str) -> list[str]:
    """The README's `taskwrench ...` command on the line(s) after the comment ``marker``."""
    text = (ROOT / "README.md").read_text().splitlines()
    start = next(i for i, line in enumerate(text) if marker in line)
    i = next(j for j in range(start, len(text)) if text[j].startswith("taskwrench "))
    command = text[i]
    while command.rstrip().endswith("\\"):
        i += 1
        command = command.rstrip()[:-1] + " " + text[i].split("#", 1)[0]
    words = shlex.split(command.split("  #", 1)[0])
    assert words[0] == "taskwrench"
    return words[1:]


# ------------------------------------------------------------------ raw counts, calibrations
def _counts_bag(path, counts, step_ns=10_000_000):
    pytest.importorskip("rosbags")
    from rosbags.rosbag1 import Writer
    from rosbags.typesys import Stores, get_typestore

    ts = get_typestore(Stores.ROS1_NOETIC)
    T = ts.types
    kind = "geometry_msgs/msg/WrenchStamped"
    with Writer(path) as writer:
        conn = writer.add_connection("/ft_sensor/raw", kind, typestore=ts)
        for i, row in enumerate(counts):
            stamp = 1_700_000_000_000_000_000 + i * step_ns
            time = T["builtin_interfaces/msg/Time"](sec=stamp // 10**9, nanosec=stamp % 10**9)
            header = T["std_msgs/msg/Header"](seq=i, stamp=time, frame_id="ft_sensor")
            vec = T["geometry_msgs/msg/Vector3"]
            wrench = T["geometry_msgs/msg/Wrench"](force=vec(*row[:3]), torque=vec(*row[3:]))
            msg = T[kind](header=header, wrench=wrench)
            writer.write(conn, stamp, ts.serialize_ros1(msg, kind))
    return path


def test_a_bag_of_integer_counts_warns_and_force_scale_gives_newtons(tmp_path, capsys):
    # The README's command for such a bag, and a bag of the counts its scales describe.
    argv = _readme_command("raw sensor counts")
    f_scale = float(argv[argv.index("--force-scale") + 1])
    t_scale = float(argv[argv.index("--torque-scale") + 1])
    newtons = _values(300, seed=4)
    counts = np.round(newtons * np.array([f_scale] * 3 + [t_scale] * 3))
    bag = _counts_bag(tmp_path / argv[2], counts)
    out = tmp_path / "raw.csv"
    assert main(["twc", "convert", str(bag), "--out", str(out)]) == 0
    captured = capsys.readouterr()
    assert "raw sensor counts" in captured.err and "integers" in captured.err
    assert "--calibration" in captured.err and "--force-scale" in captured.err
    assert "assumed: N (geometry_msgs has no unit field)" in captured.out
    np.testing.assert_array_equal(load_twc(out).wrenches, counts)

    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(tmp_path)
        assert main(argv) == 0
    captured = capsys.readouterr()
    assert "raw sensor counts" not in captured.err
    twc = load_twc(tmp_path / argv[argv.index("--out") + 1])
    expected = np.column_stack([counts[:, :3] / f_scale, counts[:, 3:] / t_scale])
    np.testing.assert_allclose(twc.wrenches, expected, rtol=1e-15)
    np.testing.assert_allclose(twc.wrenches, newtons, atol=1 / min(f_scale, t_scale))
    step = twc.metadata.history[-1]
    assert step["calibration"]["matrix"][0][0] == pytest.approx(1 / f_scale)
    assert step["calibration"]["source"].startswith("counts:")


def _ati_xml(path, matrix, force_unit="N", torque_unit="N-mm"):
    axes = "".join(
        f'<Axis Name="{name}" values="{" ".join(repr(float(v)) for v in row)}" max="100"/>'
        for name, row in zip(("Fx", "Fy", "Fz", "Tx", "Ty", "Tz"), matrix)
    )
    path.write_text(
        '<?xml version="1.0" encoding="utf-8"?>\n<FTSensor Serial="FT00001">'
        f'<Calibration PartNumber="SI-40-2" ForceUnits="{force_unit}" '
        f'TorqueUnits="{torque_unit}">{axes}</Calibration></FTSensor>\n'
    )
    return path


def test_a_calibration_matrix_round_trips(tmp_path, capsys):
    rng = np.random.default_rng(7)
    C = np.eye(6) * 3.0 + rng.normal(0, 0.3, (6, 6))
    offset = rng.normal(0, 0.5, 6)
    wrenches = _values(120, seed=8)
    gauges = np.linalg.solve(C, (wrenches - offset).T).T  # what the sensor reported
    log = _csv(tmp_path / "gauges.csv", [f"g{i}" for i in range(6)], gauges)
    table = tmp_path / "cal.csv"
    table.write_text(
        "# a 6x7 calibration: matrix, then the offset\n"
        + "\n".join(",".join(repr(float(v)) for v in [*C[i], offset[i]]) for i in range(6))
        + "\n"
    )
    cal = read_calibration(table)
    np.testing.assert_array_equal(cal.matrix, C)
    np.testing.assert_array_equal(cal.offset, offset)
    out = tmp_path / "w.csv"
    mapping = ",".join(f"{r}={i + 1}" for i, r in enumerate(("fx", "fy", "fz", "tx", "ty", "tz")))
    argv = ["twc", "convert", str(log), "--out", str(out), "--columns", mapping]
    assert main([*argv, "--calibration", str(table)]) == 0
    assert f"calibrated by {table}" in capsys.readouterr().out
    np.testing.assert_allclose(load_twc(out).wrenches, wrenches, atol=1e-12)
    assert load_twc(out).metadata.history[-1]["calibration"]["offset"] == offset.tolist()

    # The same sensor's ATI XML (no offset; torques in N*mm) gives the same numbers in SI.
    xml = _ati_xml(tmp_path / "FT00001.cal", np.vstack([C[:3], C[3:] * 1e3]))
    assert main([*argv, "--force", "--calibration", str(xml)]) == 0
    capsys.readouterr()
    np.testing.assert_allclose(load_twc(out).wrenches, wrenches - offset, atol=1e-9)
    # 6 x 6 without an offset, a header line, spaces as separators.
    plain = tmp_path / "cal.txt"
    plain.write_text(
        "c1 c2 c3 c4 c5 c6\n" + "\n".join(" ".join(repr(float(v)) for v in r) for r in C) + "\n"
    )
    np.testing.assert_array_equal(read_calibration(plain).matrix, C)


@pytest.mark.parametrize(
    "text, needle",
    [
        ("1,2,3,4,5,6\n" * 5, "expected 6 rows"),
        ("1,2,3,4,5\n" * 6, "expected 6 numbers"),
        ("1,2,3,4,5,6\n" * 3 + "1,2,3,4,5,6,7\n" * 3, "like the first row"),
        ("1,2,3,4,5,6\n" * 6, "singular"),
        ("1,2,3,4,5,x\n" * 6, "line 1"),
        ("<FTSensor><Calibration><Axis Name='Fx' values='1 2'/></Calibration></FTSensor>", "Fx"),
        ("<!DOCTYPE x [<!ENTITY a 'b'>]><FTSensor/>", "without a DTD"),
        ("<FTSensor><Calibration", "not well-formed"),
    ],
)
def test_bad_calibration_files_are_refused_by_name(tmp_path, capsys, text, needle):
    path = tmp_path / "cal.csv"
    path.write_text(text)
    with pytest.raises(ValueError, match=needle):
        read_calibration(path)
    log = _csv(tmp_path / "log.csv", ["fx", "fy", "fz", "tx", "ty", "tz"], np.eye(6))
    argv = ["twc", "convert", str(log), "--out", str(tmp_path / "o.csv")]
    assert main([*argv, "--calibration", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("taskwrench: error: --calibration: calibration ")


def test_scales_are_checked_and_come_in_pairs(tmp_path, capsys):
    log = _csv(tmp_path / "log.csv", ["fx", "fy", "fz", "tx", "ty", "tz"], np.eye(6) * 100)
    argv = ["twc", "convert", str(log), "--out", str(tmp_path / "o.csv")]
    for extra, needle in [
        (["--force-scale", "10"], "--torque-scale: counts need both scales"),
        (["--force-scale", "0", "--torque-scale", "1"], "--force-scale: expected counts"),
        (["--force-scale", "1", "--torque-scale", "1", "--force-unit", "N"], "--force-unit"),
        (["--force-unit", "counts"], "--force-scale"),
    ]:
        assert main([*argv, *extra]) == 2
        assert needle in capsys.readouterr().err
    with pytest.raises(ValueError, match="torque_scale"):
        scale_calibration(1.0, float("nan"))


def test_raw_count_suspicions_need_an_assumed_unit(tmp_path, capsys):
    counts = np.round(_values(50, seed=9) * 1000)
    plain = _csv(tmp_path / "plain.csv", ["fx", "fy", "fz", "tx", "ty", "tz"], counts)
    assert main(["twc", "convert", str(plain), "--out", str(tmp_path / "a.csv")]) == 0
    assert "raw sensor counts" in capsys.readouterr().err
    # Newtons from a header: nothing to warn about, even though every value is an integer.
    named = _csv(tmp_path / "named.csv", HEADER, counts)
    assert main(["twc", "convert", str(named), "--out", str(tmp_path / "b.csv")]) == 0
    assert "raw sensor counts" not in capsys.readouterr().err
    # Large forces with an assumed unit are suspect too.
    big = _csv(tmp_path / "big.csv", ["fx", "fy", "fz", "tx", "ty", "tz"], _values(20) * 3000)
    assert main(["twc", "convert", str(big), "--out", str(tmp_path / "c.csv")]) == 0
    assert "above 2000 N" in capsys.readouterr().err


# ------------------------------------------------------------------ units
@pytest.mark.parametrize(
    "unit, factor", [("kN", 1e3), ("kgf", STANDARD_GRAVITY), ("mN", 1e-3), ("lbf", 4.4482216152605)]
)
def test_force_units_by_option_and_by_header(tmp_path, capsys, unit, factor):
    w = _values(10, seed=1)
    plain = _csv(tmp_path / "plain.csv", ["fx", "fy", "fz", "tx", "ty", "tz"], w)
    out = tmp_path / "o.csv"
    assert main(["twc", "convert", str(plain), "--out", str(out), "--force-unit", unit]) == 0
    assert "force: option" in capsys.readouterr().out
    np.testing.assert_allclose(load_twc(out).wrenches[:, :3], w[:, :3] * factor, rtol=1e-15)
    header = [f"Force {a} ({unit})" for a in "XYZ"] + [f"Torque {a} (Nm)" for a in "XYZ"]
    named = _csv(tmp_path / "named.csv", header, w)
    assert main(["twc", "convert", str(named), "--out", str(out), "--force"]) == 0
    assert "force: header" in capsys.readouterr().out
    np.testing.assert_allclose(load_twc(out).wrenches[:, :3], w[:, :3] * factor, rtol=1e-15)


def test_an_override_that_contradicts_the_header_is_noticed(tmp_path, capsys):
    w = _values(10, seed=2)
    named = _csv(tmp_path / "named.csv", HEADER, w)
    out = tmp_path / "o.csv"
    assert main(["twc", "convert", str(named), "--out", str(out), "--force-unit", "mN"]) == 0
    err = capsys.readouterr().err
    assert "taskwrench: notice: --force-unit mN overrides the header's unit 'N'" in err
    np.testing.assert_allclose(load_twc(out).wrenches[:, :3], w[:, :3] * 1e-3, rtol=1e-15)
    # The same unit in another spelling is no contradiction.
    argv = ["twc", "convert", str(named), "--out", str(out), "--force"]
    assert main([*argv, "--torque-unit", "N*m"]) == 0
    assert "notice" not in capsys.readouterr().err
    # A header unit that is unknown is rescued by the option its refusal names.
    header = [f"Force {a} (kip)" for a in "XYZ"] + [f"Torque {a} (Nm)" for a in "XYZ"]
    odd = _csv(tmp_path / "odd.csv", header, w)
    assert main(["twc", "convert", str(odd), "--out", str(out), "--force"]) == 2
    err = capsys.readouterr().err
    assert "unknown force unit 'kip'" in err and "--force-unit" in err
    assert (
        main(["twc", "convert", str(odd), "--out", str(out), "--force", "--force-unit", "N"]) == 0
    )
    assert "overrides the header's unit 'kip'" in capsys.readouterr().err


# ------------------------------------------------------------------ the pose join
def _forque_log(path, gap_every=40, gap=0.2, n=400):
    """A fork log with a 100 Hz tracker that drops out for ``gap`` s every ``gap_every`` rows;
    wrench rows at 100 Hz throughout, 3 ms after the tracker's clock."""
    t0 = 1_700_000_000.0
    tw = t0 + np.arange(n) * 0.01 + 0.003
    rpy = np.column_stack([np.linspace(0, 0.6, n), np.linspace(0, -0.4, n), np.zeros(n)])
    rpy[:50] = 0.0
    tracked = np.ones(n, dtype=bool)
    dropped = int(round(gap / 0.01)) - 1
    for start in range(60, n - dropped, gap_every):
        tracked[start : start + dropped] = False
    # The pose a wrench row gets: the nearest tracked one (what the join will pick).
    tp = t0 + np.flatnonzero(tracked) * 0.01
    nearest = np.flatnonzero(tracked)[np.abs(tw[:, None] - tp[None, :]).argmin(axis=1)]
    weight = gravity_wrench(
        Rotation.from_euler("xyz", rpy[nearest]).as_matrix(), 0.1, (0, 0, 0.05), (0, 0, 0)
    )
    header = ["Time (sec)"] + HEADER + [f"Forktip Pose {a} (rad)" for a in ("Roll", "Pitch", "Yaw")]
    lines = [",".join(header)]
    for i in range(n):
        if tracked[i]:
            lines.append(
                ",".join([repr(t0 + i * 0.01)] + [""] * 6 + [repr(float(v)) for v in rpy[i]])
            )
        lines.append(
            ",".join([repr(float(tw[i]))] + [repr(float(v)) for v in weight[i]] + [""] * 3)
        )
    path.write_text("\n".join(lines) + "\n")
    return weight


def test_the_readme_fork_command_works_on_a_log_with_tracker_gaps(tmp_path, capsys):
    weight = _forque_log(tmp_path / "fork.csv")
    argv = _readme_command("instrumented-tool log")
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(tmp_path)
        assert main(argv) == 0
    text = capsys.readouterr().out
    assert f"({POSE_TOLERANCE_FACTOR:g} x the pose rows' median interval 10 ms)" in text
    assert "largest pose gap 0.2 s" in text
    twc = load_twc(tmp_path / argv[argv.index("--out") + 1])
    assert len(twc) == len(weight) and twc.metadata.gravity == "removed"
    np.testing.assert_allclose(twc.wrenches, 0.0, atol=1e-9)  # the weight at the joined poses
    record = twc.metadata.extra["log"]
    assert record["pose_tolerance"] == pytest.approx(POSE_TOLERANCE_FACTOR * 0.01)


def test_a_pose_gap_too_long_names_the_option_the_gap_and_a_value_that_works(tmp_path, capsys):
    _forque_log(tmp_path / "fork.csv", gap=0.6, gap_every=100)
    out = tmp_path / "o.csv"
    argv = ["twc", "convert", str(tmp_path / "fork.csv"), "--out", str(out), "--mass", "0.1"]
    argv += ["--com", "0", "0", "0.05"]
    assert main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith("taskwrench: error: --pose-tolerance: ")
    assert "largest gap is 0.6 s" in err[0]
    value = err[0].split("; --pose-tolerance ", 1)[1].split(" ", 1)[0]
    log = read_ft_log(tmp_path / "fork.csv")
    assert log["pose_gap_max"] == pytest.approx(0.6)
    assert float(value) >= log["pose_tolerance_needed"]
    assert main([*argv, "--pose-tolerance", value]) == 0
    capsys.readouterr()


# ------------------------------------------------------------------ nothing silent
def test_allow_unsorted_reports_and_records(tmp_path, capsys):
    w = _values(20, seed=3)
    t = np.arange(20) * 0.01
    t[[5, 6]] = t[[6, 5]]
    t[[12, 15]] = t[[15, 12]]
    log = _csv(tmp_path / "log.csv", ["t", *HEADER], np.column_stack([t, w]))
    out = tmp_path / "o.csv"
    assert main(["twc", "convert", str(log), "--out", str(out)]) == 2
    assert "--allow-unsorted" in capsys.readouterr().err
    assert main(["twc", "convert", str(log), "--out", str(out), "--allow-unsorted"]) == 0
    assert "--allow-unsorted: sorted by time, 4 rows moved" in capsys.readouterr().out
    assert load_twc(out).metadata.extra["log"]["reordered_rows"] == 4
    np.testing.assert_array_equal(load_twc(out).timestamps, np.sort(t))


def test_pose_none_lists_no_pose_columns(tmp_path, capsys):
    _forque_log(tmp_path / "fork.csv")
    out = tmp_path / "o.csv"
    assert (
        main(["twc", "convert", str(tmp_path / "fork.csv"), "--out", str(out), "--pose", "none"])
        == 0
    )
    text = capsys.readouterr().out
    assert "roll" not in text and "Roll" not in text and "orientation:" not in text
    columns = load_twc(out).metadata.extra["log"]["columns"]
    assert set(columns) == {"t", "fx", "fy", "fz", "tx", "ty", "tz"}


def test_sample_rates_are_stored_as_measured(tmp_path, capsys):
    w = _values(301, seed=5)
    log = _csv(tmp_path / "tool.csv", ["fx", "fy", "fz", "tx", "ty", "tz"], w)
    out = tmp_path / "tool.npz"
    assert main(["twc", "convert", str(log), "--out", str(out), "--rate", "100"]) == 0
    assert load_twc(out).metadata.sample_rate == 100.0
    t = 12.5 + np.arange(301) / 100.0  # a clock whose float steps are not exactly 0.01
    timed = _csv(
        tmp_path / "timed.csv", ["t", "fx", "fy", "fz", "tx", "ty", "tz"], np.column_stack([t, w])
    )
    assert main(["twc", "convert", str(timed), "--out", str(out), "--force"]) == 0
    capsys.readouterr()
    rate = load_twc(out).metadata.sample_rate
    assert rate == 100.0 and float(f"{rate:.6g}") == rate
    # A resample is no time series: no sample rate, the source's kept under another key.
    for method in ("stratified", "kde", "subsample"):
        new = resample(load_twc(out), 50, seed=1, method=method)
        assert new.metadata.sample_rate is None
        assert new.metadata.extra["source_sample_rate"] == 100.0
    saved = tmp_path / "r.csv"
    resample(load_twc(out), 50, seed=1).save(saved)
    doc = json.loads(saved.with_name("r.csv.json").read_text())
    assert doc["sample_rate"] is None and doc["extra"]["source_sample_rate"] == 100.0


# ------------------------------------------------------------------ the package's imports
def _imports(path: Path, package: str) -> set[str]:
    """Modules of ``package`` that a module imports, at any level of its code."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module == package:
                found.update(f"{package}.{alias.name}" for alias in node.names)
            elif node.module.startswith(package + "."):
                found.add(node.module)
        elif isinstance(node, ast.Import):
            found.update(a.name for a in node.names if a.name.startswith(package + "."))
    return found


def test_no_module_of_twc_imports_a_module_that_imports_it_back():
    package = "taskwrench.twc"
    folder = ROOT / "python" / "taskwrench" / "twc"
    modules = {f"{package}.{p.stem}": p for p in folder.glob("*.py") if p.stem != "__init__"}
    graph = {
        m: {d for d in _imports(p, package) if d in modules and d != m} for m, p in modules.items()
    }

    def reach(start):
        seen, stack = set(), [start]
        while stack:
            for d in graph[stack.pop()]:
                if d not in seen:
                    seen.add(d)
                    stack.append(d)
        return seen

    circles = sorted(m for m in modules if m in reach(m))
    assert circles == []
    # The leaf the array checks live in imports no other module of the package.
    assert graph[f"{package}.arrays"] == set()
