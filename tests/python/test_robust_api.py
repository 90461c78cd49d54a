"""The core API's arguments: every odd value gets a typed error naming the argument, nothing
aborts the interpreter, and extreme values give the right numbers, not silently wrong ones."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest

import taskwrench as tw
from taskwrench import _core


def ring(n: int = 4) -> _core.Contacts:
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    d = np.column_stack([np.cos(a), np.sin(a), np.zeros(n)])
    d[:, 2] = np.where(np.arange(n) % 2, 0.3, -0.3)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    return _core.Contacts(0.03 * d, -d, 0.8)


def test_torque_scale_of_the_wrong_type_is_a_named_type_error() -> None:
    with pytest.raises(TypeError, match=r"torque_scale: expected a real number, got str '1'"):
        _core.GraspWrenchSpace(ring(), torque_scale="1")
    with pytest.raises(TypeError, match="torque_scale"):
        _core.primitive_wrenches(ring(), (0, 0, 0), torque_scale=b"1")
    with pytest.raises(TypeError, match="k: expected a real number, got bool"):
        _core.GraspWrenchSpace(ring()).coverage(np.zeros((1, 6)), True)


@pytest.mark.parametrize("value", [2**31, 2**63, 10**400, -(2**64)])
def test_huge_integers_name_the_argument_and_the_range(value: int) -> None:
    with pytest.raises(ValueError, match=r"cone_edges: expected an integer >= 3 and <= "):
        _core.GraspWrenchSpace(ring(), cone_edges=value)
    with pytest.raises(ValueError, match=r"threads: expected an integer >= 0 and <= 2147483647"):
        _core.resolve_threads(value)
    with pytest.raises(ValueError, match="index: expected an integer >= 0 and <= 3"):
        ring().cone_edges(value)


def test_floats_and_strings_for_integers_are_type_errors() -> None:
    with pytest.raises(TypeError, match=r"cone_edges: expected an integer .* got float 8.0"):
        _core.GraspWrenchSpace(ring(), cone_edges=8.0)
    with pytest.raises(TypeError, match="cone_edges"):
        _core.GraspWrenchSpace(ring(), cone_edges="8")
    assert _core.GraspWrenchSpace(ring(), cone_edges=np.int64(6)).cone_edges == 6


def test_hull_size_guard_refuses_big_sets_and_is_configurable() -> None:
    big = _core.Contacts(np.random.default_rng(0).normal(size=(10_000, 3)), np.ones((10_000, 3)))
    with pytest.raises(ValueError, match=r"max_hull_points = 512 .* 10000 x 8 = 80000"):
        _core.GraspWrenchSpace(big)
    with pytest.raises(ValueError, match=r"1 x 100000 = 100000"):
        _core.GraspWrenchSpace(ring(1), cone_edges=100_000)
    # Below the guard, and with the guard raised, the same set builds.
    g = _core.GraspWrenchSpace(ring(4), cone_edges=8, max_hull_points=32)
    assert g.force_closure
    with pytest.raises(ValueError, match="max_hull_points = 31"):
        _core.GraspWrenchSpace(ring(4), cone_edges=8, max_hull_points=31)
    with pytest.raises(ValueError, match="max_hull_points"):
        tw.evaluate_grasps([big], np.zeros((1, 6)), 1.0)


def test_uniform_huge_weights_give_the_unweighted_coverage() -> None:
    g = _core.GraspWrenchSpace(ring(4))
    w = np.random.default_rng(1).normal(size=(200, 6)) * [1, 1, 1, 0.02, 0.02, 0.02]
    plain = g.coverage(w, 1.0)
    assert 0.0 < plain < 1.0  # the case can tell 1.0 from the right answer
    assert g.coverage(w, 1.0, weights=np.full(200, 1e308)) == pytest.approx(plain, abs=1e-12)
    assert g.coverage(w, 1.0, weights=np.full(200, 5e-324)) == pytest.approx(plain, abs=1e-12)
    curve = g.coverage_curve(w, [0.5, 1.0, 2.0], weights=np.full(200, 1e308))
    np.testing.assert_allclose(curve, g.coverage_curve(w, [0.5, 1.0, 2.0]), atol=1e-12)


def test_huge_normals_are_unit_normals_and_tiny_ones_are_refused() -> None:
    d = np.array([[0.6, 0.0, 0.8], [0.0, -1.0, 0.0]])
    c = _core.Contacts(np.zeros((2, 3)), 1e308 * d)
    np.testing.assert_allclose(c.normals, d, atol=1e-15)
    c = _core.Contacts(np.zeros((2, 3)), 1e308 * d, tangents=1e308 * np.array([[1, 0, 0]] * 2))
    assert np.all(np.isfinite(c.tangents))
    with pytest.raises(ValueError, match="normals: expected non-zero vectors"):
        _core.Contacts(np.zeros((1, 3)), np.array([[0.0, 0.0, 1e-300]]))


def test_a_thread_count_the_process_cannot_start_never_aborts() -> None:
    # Under an address-space limit most of 1000 threads cannot start: the pool clamps the request
    # and runs with the threads it got; the interpreter must not abort.
    code = textwrap.dedent(
        """
        import resource, numpy as np
        import taskwrench as tw
        from taskwrench import _core
        resource.setrlimit(resource.RLIMIT_AS, (1 << 31, 1 << 31))
        d = np.array([[1.0, 0, 0], [-1, 0, 0], [0, 1, 0], [0, -1, 0]])
        sets = [_core.Contacts(0.03 * d, -d, 0.8)] * 64
        out = tw.evaluate_grasps(sets, np.zeros((3, 6)), 1.0, threads=1000)
        print(len(out["Q"]), out["threads"] <= 256)
        """
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["64", "True"]


def test_out_of_memory_is_a_value_error_and_a_memory_error() -> None:
    assert issubclass(_core.OutOfMemoryError, ValueError)
    assert issubclass(_core.OutOfMemoryError, MemoryError)
    # The array fits under the limit; the copies the native layout makes of it do not.
    code = textwrap.dedent(
        """
        import resource, numpy as np
        from taskwrench import _core
        size = int(open("/proc/self/statm").read().split()[0]) * resource.getpagesize()
        big = np.ones((10_000_000, 6))
        resource.setrlimit(resource.RLIMIT_AS, (size + (900 << 20),) * 2)
        try:
            _core.Disturbances(big)
        except ValueError as e:
            print(type(e).__name__)
        """
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["OutOfMemoryError"]


def test_ctrl_c_during_a_large_hull_raises_keyboard_interrupt_and_exits_cleanly() -> None:
    # 64 contacts x 8 edges: a hull of seconds. The watcher returns KeyboardInterrupt while the
    # detached worker finishes; the interpreter then exits normally with the worker still running.
    code = textwrap.dedent(
        """
        import numpy as np
        from taskwrench import _core
        d = np.random.default_rng(0).normal(size=(64, 3))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        c = _core.Contacts(0.05 * d, -d, 0.6)
        print("start", flush=True)
        try:
            _core.GraspWrenchSpace(c)
            print("finished")
        except KeyboardInterrupt:
            print("interrupted")
        """
    )
    proc = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
    )
    assert proc.stdout.readline().strip() == "start"
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=300)
    assert proc.returncode == 0, err
    assert out.split() == ["interrupted"]
