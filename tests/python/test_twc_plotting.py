"""Figures: files are PNGs, and coverage colouring agrees with the gauge (eq. 9)."""

from __future__ import annotations

import numpy as np
import pytest

import taskwrench as tw
from taskwrench.examples import pencil_pinch, pencil_writing_disturbances
from taskwrench.twc import TaskWrenchCluster, faithfulness, subsample
from taskwrench.twc.plotting import (
    COVERED,
    UNCOVERED,
    plot_coverage,
    plot_projections,
    plot_q_k,
    plot_qq,
)

PNG = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def pencil():
    return TaskWrenchCluster(pencil_writing_disturbances(400, seed=3))


def test_figures_are_written_as_png(pencil, tmp_path):
    for name, fig in [
        ("qq_u.png", lambda p: plot_qq(pencil, "uniform", path=p)),
        ("qq_s.png", lambda p: plot_qq(pencil, subsample(pencil, 100), path=p)),
        ("proj.png", lambda p: plot_projections(pencil, path=p)),
        (
            "qk.png",
            lambda p: plot_q_k(
                faithfulness(pencil, subsample(pencil, 100), [pencil_pinch(-0.05)], k=2.0), p
            ),
        ),
    ]:
        fig(tmp_path / name)
        assert (tmp_path / name).read_bytes()[:8] == PNG


def test_coverage_colours_follow_the_gauge(pencil, tmp_path):
    gws = tw.GraspWrenchSpace(pencil_pinch(-0.05))
    k = 1.5
    fig = plot_coverage(pencil, gws, k, path=tmp_path / "cov.png")
    covered = gws.gauge(pencil.disturbances) <= k
    assert 0 < covered.sum() < len(pencil)  # both colours appear
    ax = fig.axes[0]
    counts = {line.get_color(): len(line.get_xdata()) for line in ax.lines}
    assert counts == {COVERED: int(covered.sum()), UNCOVERED: int((~covered).sum())}
    blue = next(line for line in ax.lines if line.get_color() == COVERED)
    np.testing.assert_array_equal(blue.get_xdata(), pencil.wrenches[covered, 0])
    assert f"Q({k:.3g}) = {gws.coverage(pencil.disturbances, k):.4f}" in fig._suptitle.get_text()


def test_plot_arguments_are_checked(pencil):
    gws = tw.GraspWrenchSpace(pencil_pinch(-0.05), center=(0, 0, 0.01))
    with pytest.raises(ValueError, match="center"):
        plot_coverage(pencil, gws, 1.0)
    with pytest.raises(ValueError, match="both"):
        plot_projections(pencil, gws=gws)
