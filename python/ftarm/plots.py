"""Figures of the fault-tolerance benchmark, as the paper draws them (matplotlib, optional:
``pip install ftarm[plot]``).

- Fig. 9: each joint's tracking error |q - q_ref| (rad) over time, one panel per joint (numbered
  from 1 at the base, as in the paper), a line per controller, the faults' onsets marked;
- Fig. 10: the tool's deviation from where the reference puts it, x, y and z (mm), one panel per
  axis.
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
        raise ImportError("ftarm's figures need matplotlib: pip install ftarm[plot]") from e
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
