"""Strip-chart rendering of an episode so far (matplotlib's Agg canvas, imported lazily).

No pyplot and no global figure state: each call draws on its own ``Figure`` with an Agg canvas,
so rendering works headless and in worker processes.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

__all__ = ["strip_chart"]


def strip_chart(
    history: Mapping[str, np.ndarray],
    *,
    width_px: int = 800,
    height_px: int = 800,
    title: str = "",
) -> np.ndarray:
    """Draw four stacked panels over time and return an ``(H, W, 3)`` uint8 image.

    Panels: roll rate command vs response (deg/s); normal acceleration command vs response (g);
    sideslip command vs response (deg); surface positions (deg). ``history`` holds 1-D arrays
    ``time_s``, ``p_cmd_deg_s``, ``p_deg_s``, ``nz_cmd_g``, ``nz_g``, ``beta_cmd_deg``,
    ``beta_deg``, ``left_stab_deg``, ``right_stab_deg``, ``rudder_deg``.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    dpi = 100
    fig = Figure(figsize=(width_px / dpi, height_px / dpi), dpi=dpi)
    canvas = FigureCanvasAgg(fig)
    axes = fig.subplots(4, 1, sharex=True)
    t = history["time_s"]
    panels = (
        ("p (deg/s)", (("p_cmd_deg_s", "p cmd", "--"), ("p_deg_s", "p", "-"))),
        ("nz (g)", (("nz_cmd_g", "nz cmd", "--"), ("nz_g", "nz", "-"))),
        ("beta (deg)", (("beta_cmd_deg", "beta cmd", "--"), ("beta_deg", "beta", "-"))),
        (
            "surfaces (deg)",
            (
                ("left_stab_deg", "left stab", "-"),
                ("right_stab_deg", "right stab", "-"),
                ("rudder_deg", "rudder", "-"),
            ),
        ),
    )
    for ax, (ylabel, series) in zip(axes, panels, strict=True):
        for key, label, style in series:
            ax.plot(t, history[key], style, label=label, linewidth=1.0)
        ax.set_ylabel(ylabel)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="upper right", fontsize=7)
    axes[-1].set_xlabel("time (s)")
    if title:
        axes[0].set_title(title, fontsize=9)
    fig.tight_layout()
    canvas.draw()
    image = np.asarray(canvas.buffer_rgba())[..., :3].copy()
    return image
