"""style.measured_layout (issue 14): the one-column figures placed without constrained
layout keep every decoration on the figure, where constrained layout would put the axes.

Expected values: constrained layout's own placement of the same figure (drawn at
savefig's resolution, as the report's figures were before), and the figure's edges: a
tick label or axis label past them would be clipped in the PDF.
"""

from __future__ import annotations

import io

import pytest

from bopreport.report.style import _new_figure, _style, measured_layout

LABELS = ["Fluid.kinematic_viscosity (\u03c1 +0.43)", "Components.loss_factor (\u03c1 +0.79)", "x"]


def _figure(layout: str | None, panels: int):
    with _style():
        fig = _new_figure(1.2 + 1.4 * panels, layout=layout)
        axes = fig.subplots(panels, 1, squeeze=False)[:, 0]
        for ax in axes:
            ax.barh(range(3), [1.0, 2.0, 3.0])
            ax.set_yticks(range(3), LABELS)
            ax.set_title("Scenario 1: close, no pipe in the bore (free ram)")
            ax.set_xlabel("seal time [s]")
        top = axes[0].secondary_xaxis("top")
        top.set_xlabel("regulator set point [psi]")
        if layout is None:
            measured_layout(fig, axes)
        else:
            fig.savefig(io.BytesIO(), format="svg")  # constrained layout runs on save
    return fig, axes


@pytest.mark.parametrize("panels", [1, 2])
def test_decorations_stay_on_the_figure(panels: int) -> None:
    fig, axes = _figure(None, panels)
    with _style():
        fig.set_dpi(200)
        renderer = fig.canvas.get_renderer()
        width, height = fig.bbox.width, fig.bbox.height
        for ax in axes:
            tight = ax.get_tightbbox(renderer)
            assert tight.x0 >= 0 and tight.y0 >= 0
            assert tight.x1 <= width and tight.y1 <= height
        if panels == 2:  # the lower panel's title clears the upper panel's x labels
            upper = axes[0].get_tightbbox(renderer)
            lower = axes[1].get_tightbbox(renderer)
            assert lower.y1 <= upper.y0


@pytest.mark.parametrize("panels", [1, 2])
def test_where_constrained_layout_puts_the_axes(panels: int) -> None:
    measured = [ax.get_position().bounds for ax in _figure(None, panels)[1]]
    constrained = [ax.get_position().bounds for ax in _figure("constrained", panels)[1]]
    for m, c in zip(measured, constrained, strict=True):
        assert m == pytest.approx(c, abs=0.01)
