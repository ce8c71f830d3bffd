"""Figures of the fault-tolerance benchmark, as the paper draws them (matplotlib).

- Fig. 9: each joint's tracking error |q - q_ref| (rad) over time, one panel per joint (numbered
  from 1 at the base, as in the paper), a line per controller, the faults' onsets marked;
- Fig. 10: the tool's deviation from where the reference puts it, x, y and z (mm), one panel per
  axis;
- Figs. 7-8 of the planners: the tool point's deviation from the straight line between its
  start and goal, and its accumulated travel, over the motion's normalised time, one panel per
  scene (see `ftarm.reproduce`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from .errors import InputError


def _pyplot():
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("ftarm's figures need matplotlib: pip install matplotlib") from e
    return plt


def _check_runs(runs: dict[str, Any]) -> None:
    if not isinstance(runs, dict) or not runs:
        raise InputError(f"runs: expected a non-empty dict of name -> SimResult, got {runs!r}")


def _mark_faults(ax, faults: list[dict[str, Any]]) -> None:
    for k, f in enumerate(faults):
        onset = f.get("onset", 0.0)  # simulate's default onset
        if not np.isfinite(onset):
            raise InputError(f"faults[{k}].onset: expected a finite time, got {onset!r}")
        ax.axvline(onset, color="0.6", lw=0.8, ls="--")


def tracking_error_figure(runs: dict[str, Any], faults: list[dict[str, Any]] | None = None):
    """Fig. 9 from SimResults by controller name; returns the matplotlib Figure."""
    _check_runs(runs)
    plt = _pyplot()
    first = next(iter(runs.values()))
    dof = first.q.shape[1]
    fig, axes = plt.subplots(dof, 1, figsize=(8, 1.6 * dof), sharex=True)
    for j, ax in enumerate(np.atleast_1d(axes)):
        for name, r in runs.items():
            ax.semilogy(r.t, np.abs(r.q[:, j] - r.q_ref[:, j]) + 1e-7, lw=0.8, label=name)
        _mark_faults(ax, faults or [])
        ax.set_ylabel(f"joint {j + 1}\n|e| (rad)")
    np.atleast_1d(axes)[0].legend(fontsize=7, ncol=2)
    np.atleast_1d(axes)[-1].set_xlabel("t (s)")
    fig.suptitle("Tracking error per joint (Fig. 9)")
    fig.tight_layout()
    return fig


def tool_deviation_figure(runs: dict[str, Any], faults: list[dict[str, Any]] | None = None):
    """Fig. 10 from SimResults by controller name; returns the matplotlib Figure."""
    _check_runs(runs)
    plt = _pyplot()
    fig, axes = plt.subplots(3, 1, figsize=(8, 6), sharex=True)
    for a, ax in enumerate(axes):
        for name, r in runs.items():
            ax.plot(r.t, 1e3 * (r.tool[:, a] - r.tool_ref[:, a]), lw=0.8, label=name)
        _mark_faults(ax, faults or [])
        ax.set_ylabel(f"{'xyz'[a]} deviation (mm)")
    axes[0].legend(fontsize=7, ncol=2)
    axes[-1].set_xlabel("t (s)")
    fig.suptitle("Tool deviation (Fig. 10)")
    fig.tight_layout()
    return fig


def save_fault_tolerance_figures(runs: dict[str, Any], directory: str | Path, faults=None) -> list[Path]:
    """Both figures as PNG files in `directory`; returns their paths."""
    _check_runs(runs)
    plt = _pyplot()
    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, make in (("fig9_tracking_error.png", tracking_error_figure), ("fig10_tool_deviation.png", tool_deviation_figure)):
        fig = make(runs, faults)
        path = out / name
        fig.savefig(path, dpi=120)
        plt.close(fig)
        paths.append(path)
    return paths


def save_path_figure(curves: dict[str, dict[str, Any]], figure: str, directory: str | Path) -> Path:
    """Fig. 7 (`figure="fig7"`: path deviation) or Fig. 8 ("fig8": motion length) from
    `ftarm.reproduce.scene_paths()["curves"]`, as a PNG in `directory`; returns its path."""
    if figure not in ("fig7", "fig8"):
        raise InputError(f"figure: expected 'fig7' or 'fig8', got {figure!r}")
    if not isinstance(curves, dict) or not curves:
        raise InputError("curves: expected the curves of at least one scene")
    plt = _pyplot()
    fig, axes = plt.subplots(1, len(curves), figsize=(5 * len(curves), 3.6), squeeze=False)
    for k, (ax, (scene, by_planner)) in enumerate(zip(axes[0], curves.items())):
        for planner, (s, deviation, length) in by_planner.items():
            ax.plot(s, deviation if figure == "fig7" else length, lw=1.0, label=planner)
        ax.set_title(f"Scenario {k + 1}: {scene}")
        ax.set_xlabel("normalised time")
        ax.set_ylabel("tool deviation from the straight line (m)" if figure == "fig7" else "tool travel (m)")
        ax.legend(fontsize=7)
    fig.suptitle("Path deviation (Fig. 7)" if figure == "fig7" else "Motion length (Fig. 8)")
    fig.tight_layout()
    path = Path(directory) / ("fig7_path_deviation.png" if figure == "fig7" else "fig8_motion_length.png")
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
