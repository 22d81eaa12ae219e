"""Figures and the video of a run folder; they only read what the run recorded."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from adverbnav.plan import Plan

__all__ = ["speed_plot", "top_view", "write_video"]


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def top_view(
    path: Path,
    sim: Any,
    rows: list[list[Any]],
    leg_switches: list[tuple[float, float]],
    failures: list[tuple[float, float, str]],
) -> None:
    """The world from above, the true trajectory coloured by speed, leg switches, failures."""
    plt = _pyplot()
    image, extent = sim.world.top_view()
    data = np.array([r[:5] for r in rows], dtype=float) if rows else np.zeros((0, 5))
    fig, ax = plt.subplots(figsize=(8, 8), dpi=110)
    ax.imshow(image, extent=extent, origin="upper")
    if len(data):
        pad = 15.0
        ax.set_xlim(max(extent[0], data[:, 1].min() - pad), min(extent[1], data[:, 1].max() + pad))
        ax.set_ylim(max(extent[2], data[:, 2].min() - pad), min(extent[3], data[:, 2].max() + pad))
        points = ax.scatter(data[:, 1], data[:, 2], c=data[:, 4], s=4, cmap="viridis", vmin=0)
        fig.colorbar(points, ax=ax, shrink=0.7, label="true speed (m/s)")
    for i, (x, y) in enumerate(leg_switches):
        ax.plot(x, y, marker="D", color="white", markeredgecolor="black", markersize=8)
        ax.annotate(
            f"leg {i + 2}", (x, y), textcoords="offset points", xytext=(6, 6), color="white"
        )
    for x, y, kind in failures:
        ax.plot(x, y, marker="X", color="red", markersize=12)
        ax.annotate(kind, (x, y), textcoords="offset points", xytext=(6, -12), color="red")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title("Top view: trajectory coloured by speed")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def speed_plot(path: Path, rows: list[list[Any]], plan: Plan) -> None:
    """True and estimated speed over time with the leg's cap and the navigator's cap."""
    plt = _pyplot()
    data = np.array([r[:17] for r in rows], dtype=float) if rows else np.zeros((0, 17))
    fig, ax = plt.subplots(figsize=(9, 4), dpi=110)
    if len(data):
        t = data[:, 0]
        ax.plot(t, data[:, 4], label="true speed", color="black")
        ax.plot(t, data[:, 9], label="estimated speed", color="tab:blue", alpha=0.7)
        ax.step(t, data[:, 16], where="post", label="leg speed (from the plan)", color="tab:red")
        ax.step(
            t,
            data[:, 15],
            where="post",
            label="cap given to the MPC",
            color="tab:orange",
            alpha=0.6,
        )
        for k in np.flatnonzero(np.diff(data[:, 14]) != 0):
            ax.axvline(t[k + 1], color="gray", linestyle=":")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("speed (m/s)")
    ax.set_title(f"Speed and caps over {len(plan.legs)} leg(s)")
    ax.legend(loc="upper right", fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def write_video(path: Path, frames: list[np.ndarray], fps: int) -> Path:
    """MP4 through imageio-ffmpeg; a GIF beside it is the fallback if ffmpeg fails."""
    import imageio.v2 as imageio

    try:
        with imageio.get_writer(
            path, fps=fps, codec="libx264", macro_block_size=8, quality=6
        ) as writer:
            for frame in frames:
                writer.append_data(frame)
        return path
    except (RuntimeError, OSError, ValueError):
        gif = path.with_suffix(".gif")
        imageio.mimsave(gif, frames[::2], duration=2.0 / fps)
        if path.exists():
            path.unlink()
        return gif
