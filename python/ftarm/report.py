"""HTML reports, each one self-contained file (the plots embedded as PNG data, the 3-D scene as
an inline page, no external URL):

- `run_report(result, path)`: a finished run (`ftarm run -o DIR` writes DIR/report.html): the
  scenario, the 3-D scene, the metrics and events, and plots of the joint errors, the tool's
  deviation (as Fig. 10), each faulty actuator's estimated fault against the injected one, the
  dose rate at the tool and the dose accumulated, the dose at each joint's actuator, and the
  events on the time axis;
- `files_report(title, paths, path)`: the tables (markdown) and figures (PNG) an experiment
  wrote (`ftarm reproduce` writes DIR/report.html).

The plots are drawn with matplotlib, a dependency of the package.
"""

from __future__ import annotations

import base64
import html
import io
from pathlib import Path
from typing import Any

import numpy as np

from . import _core
from .errors import InputError

_STYLE = """
body { font: 14px/1.45 system-ui, sans-serif; margin: 24px auto; max-width: 1100px; color: #0f172a; }
h1 { font-size: 22px; } h2 { font-size: 17px; margin-top: 28px; border-bottom: 1px solid #cbd5e1; }
table { border-collapse: collapse; margin: 8px 0; } td, th { border: 1px solid #cbd5e1; padding: 3px 8px; }
th { background: #f1f5f9; text-align: left; } td.num { text-align: right; font-variant-numeric: tabular-nums; }
img { max-width: 100%; } pre { background: #f8fafc; padding: 8px; overflow-x: auto; font-size: 12px; }
iframe { width: 100%; height: 560px; border: 1px solid #cbd5e1; }
.status { font-weight: bold; }
"""


def _subplots(rows: int = 1, figsize=(9, 3.4), **kw):
    """A figure and its axes, without pyplot (no global state, and quicker to import)."""
    try:
        from matplotlib.figure import Figure
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("ftarm's reports need matplotlib: pip install matplotlib") from e
    fig = Figure(figsize=figsize)
    return fig, fig.subplots(rows, 1, **kw)


def figure_html(fig, alt: str) -> str:
    """A matplotlib figure as an embedded PNG."""
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=85)
    data = base64.b64encode(buf.getvalue()).decode()
    return f'<img alt="{html.escape(alt)}" src="data:image/png;base64,{data}">'


def png_html(path: Path) -> str:
    """A PNG file as an embedded image."""
    data = base64.b64encode(Path(path).read_bytes()).decode()
    return f'<img alt="{html.escape(Path(path).stem)}" src="data:image/png;base64,{data}">'


def table_html(rows: list[list[Any]], header: list[str]) -> str:
    """A table; numbers right-aligned."""

    def cell(v: Any) -> str:
        if isinstance(v, (int, float, np.floating)) and not isinstance(v, bool):
            return f'<td class="num">{html.escape(f"{v:.6g}")}</td>'
        return f"<td>{html.escape(str(v))}</td>"

    head = "".join(f"<th>{html.escape(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(cell(v) for v in r) + "</tr>" for r in rows)
    return f"<table><tr>{head}</tr>{body}</table>"


def markdown_html(text: str) -> str:
    """The markdown ftarm writes (headings, pipe tables, paragraphs) as HTML."""
    out, table = [], []

    def flush() -> None:
        if table:
            cells = [[c.strip() for c in line.strip().strip("|").split("|")] for line in table]
            rows = [r for r in cells if not all(set(c) <= set("-: ") for c in r)]
            head = "".join(f"<th>{html.escape(c)}</th>" for c in rows[0])
            body = "".join("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in r) + "</tr>" for r in rows[1:])
            out.append(f"<table><tr>{head}</tr>{body}</table>")
            table.clear()

    for line in text.splitlines():
        if line.strip().startswith("|"):
            table.append(line)
            continue
        flush()
        if line.startswith("#"):
            level = min(len(line) - len(line.lstrip("#")) + 1, 4)
            out.append(f"<h{level}>{html.escape(line.lstrip('#').strip())}</h{level}>")
        elif line.strip():
            out.append(f"<p>{html.escape(line)}</p>")
    flush()
    return "\n".join(out)


def page(title: str, body: str) -> str:
    """One self-contained HTML page."""
    return (
        f'<!DOCTYPE html><html><head><meta charset="utf-8"><title>{html.escape(title)}</title>'
        f"<style>{_STYLE}</style></head><body><h1>{html.escape(title)}</h1>{body}</body></html>"
    )


def _event_lines(ax, events: list[dict[str, Any]]) -> None:
    for e in events:
        if e["kind"] in ("detected", "isolated", "replanned", "fault_onset"):
            style = {"fault_onset": ":", "detected": "--", "isolated": "-.", "replanned": "-"}[e["kind"]]
            ax.axvline(e["t"], color="0.55", lw=0.8, ls=style)


def run_figures(result, robot, scene) -> tuple[list[tuple[str, Any]], dict[str, float]]:
    """The run's plots, (title, matplotlib Figure) pairs, and the dose at the tool (Sv) and its
    peak rate (Sv/h)."""
    sim = result.sim
    # At most about 800 samples a line: enough for a figure 9 in wide, and quick to draw.
    keep = np.unique(np.linspace(0, len(sim.t) - 1, min(len(sim.t), 800)).round().astype(int))
    t = np.asarray(sim.t)[keep]
    series = {k: np.asarray(getattr(sim, k))[keep] for k in ("q", "q_ref", "tool", "tool_ref", "fault_estimate", "tau_actual", "tau_command") if np.asarray(getattr(sim, k)).size}
    names = robot.joint_names
    events = result.events
    figs = []

    fig, ax = _subplots(figsize=(9, 3.6))
    err = np.abs(series["q"] - series["q_ref"]) + 1e-9
    for j in range(err.shape[1]):
        ax.semilogy(t, err[:, j], lw=0.9, label=names[j])
    _event_lines(ax, events)
    ax.set_xlabel("t (s)")
    ax.set_ylabel("|q - q_ref| (rad)")
    ax.legend(fontsize=7, ncol=3)
    ax.set_title("Joint tracking errors (the events: onset dotted, detection dashed, isolation dash-dot, replan solid)")
    figs.append(("Joint errors", fig))

    fig, axes = _subplots(3, figsize=(9, 5.4), sharex=True)
    dev = 1e3 * (series["tool"] - series["tool_ref"])
    for a, ax in enumerate(axes):
        ax.plot(t, dev[:, a], lw=0.9)
        _event_lines(ax, events)
        ax.set_ylabel(f"{'xyz'[a]} (mm)")
    axes[-1].set_xlabel("t (s)")
    axes[0].set_title("Tool deviation from the reference (as Fig. 10)")
    figs.append(("Tool deviation", fig))

    # Each joint whose actuator fault was diagnosed: the monitor's estimate against the torque
    # the fault took from (or added to) the command, tau_actual - tau_command.
    actuator = sorted(
        {names.index(e["joint"]) for e in events if e["kind"] == "fault_onset" and e.get("joint") in names}
    )
    estimate = series.get("fault_estimate", np.zeros(0))
    if actuator and estimate.size:
        fig, axes = _subplots(len(actuator), figsize=(9, 2.4 * len(actuator)), sharex=True, squeeze=False)
        injected = series["tau_actual"] - series["tau_command"]
        for ax, j in zip(axes[:, 0], actuator):
            ax.plot(t, injected[:, j], lw=1.2, label="injected (tau_actual - tau_command)")
            ax.plot(t, estimate[:, j], lw=0.9, label="estimated (the monitor)")
            _event_lines(ax, events)
            ax.set_ylabel(f"{names[j]}\n(N m)")
        axes[0, 0].legend(fontsize=7)
        axes[-1, 0].set_xlabel("t (s)")
        axes[0, 0].set_title("Fault torque: estimated against injected")
        figs.append(("Fault estimate", fig))

    # The dose from every sample; drawn at the kept ones.
    t_all = np.asarray(sim.t)
    rate_all = np.atleast_1d(scene.dose_rate(np.asarray(sim.tool)))
    dose_all = np.concatenate([[0.0], np.cumsum(0.5 * (rate_all[1:] + rate_all[:-1]) * np.diff(t_all))]) / 3600.0
    rate, dose = rate_all[keep], dose_all[keep]
    fig, ax = _subplots(figsize=(9, 3.2))
    ax.plot(t, rate, lw=1.0, color="tab:red")
    ax.set_ylabel("dose rate at the tool (Sv/h)", color="tab:red")
    ax2 = ax.twinx()
    ax2.plot(t, 1e3 * dose, lw=1.0, color="tab:blue")
    ax2.set_ylabel("accumulated (mSv)", color="tab:blue")
    ax.set_xlabel("t (s)")
    ax.set_title(f"Radiation at the tool: {1e3 * dose[-1]:.3f} mSv over the run")
    figs.append(("Dose", fig))

    fig, ax = _subplots(figsize=(9, 2.8))
    kinds = list(dict.fromkeys(e["kind"] for e in events))
    for e in events:
        y = kinds.index(e["kind"])
        ax.plot([e["t"]], [y], "o", color="tab:red" if e["kind"] in ("detected", "isolated") else "tab:blue")
        if e.get("joint"):
            ax.annotate(e["joint"].replace("_joint", ""), (e["t"], y), fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.set_yticks(range(len(kinds)), kinds, fontsize=7)
    ax.set_xlim(0, t[-1])
    ax.set_xlabel("t (s)")
    ax.set_title("Diagnosis and supervisor events")
    figs.append(("Events", fig))
    # Fixed margins: a layout engine would double the time to draw them.
    for _, f in figs:
        f.subplots_adjust(left=0.14, right=0.9, top=0.9, bottom=0.14 if len(f.axes) < 3 else 0.08, hspace=0.35)
    return figs, {"dose": float(dose_all[-1]), "peak_dose_rate": float(rate_all.max())}


def run_report_html(result, *, scenario=None, robot=None, scene=None, scene_page: str | None = None) -> str:
    """A finished run's report as one HTML page (see `run_report`); `scene_page`: the run's
    3-D page (`viewer.run_html`) when it is already drawn."""
    from . import viewer

    if scenario is None:
        scenario = result.scenario
    robot = robot or scenario.robot()
    scene = scene or scenario.scene()
    m = result.metrics
    parts = [
        f'<p class="status">{html.escape(m["status"])}'
        + (f": {html.escape(m['reason'])}" if m["reason"] else "")
        + "</p>",
        f"<p>{html.escape(' '.join(scenario.description.split()))}</p>",
    ]
    rows = [
        ["tool error to the goal (mm)", 1e3 * m["position_error"]],
        ["tool orientation error (rad)", m["rotation_error"]],
        ["duration (s)", m["duration"]],
        ["first plan (ms)", 1e3 * (m["first_plan_time"] or 0.0)],
        ["replans (ms)", ", ".join(f"{1e3 * x:.2f}" for x in m["replan_times"]) or "none"],
        ["peak torque / limit", max(m["peak_torque_share"])],
        ["saturated ticks", m["saturated_ticks"]],
        ["false alarms", m["false_alarms"]],
    ]
    figures, dose = run_figures(result, robot, scene)
    rows += [["dose at the tool (mSv)", 1e3 * dose["dose"]], ["peak dose rate at the tool (Sv/h)", dose["peak_dose_rate"]]]
    parts.append("<h2>Metrics</h2>" + table_html(rows, ["metric", "value"]))
    faults = [
        [
            f["joint"],
            f["onset"],
            f["diagnosed_as"] or "-",
            "-" if f["detection_delay"] is None else 1e3 * f["detection_delay"],
            "-" if f["isolation_delay"] is None else 1e3 * f["isolation_delay"],
        ]
        for f in m["faults"]
    ]
    # The dose where the damage happens: each joint's actuator, and the tool.
    per_point = _core.dose_per_point(_core.CollisionWorld(robot, scene), scene, result.sim.t, result.sim.q)
    parts.append(
        "<h2>Dose per joint</h2>"
        + table_html([[name, 1e3 * d] for name, d in per_point.items()], ["actuator (joint frame) or tool", "dose (mSv)"])
    )
    if faults:
        parts.append(
            "<h2>Faults</h2>"
            + table_html(faults, ["joint", "onset (s)", "diagnosed as", "detected after (ms)", "isolated after (ms)"])
        )
    if scene_page is None:
        scene_page = viewer.run_html(result, robot, scene, scenario=scenario)
    parts.append("<h2>The run in 3-D</h2>" + viewer.iframe(scene_page, height=560))
    parts.append("<h2>Plots</h2>" + "".join(f"<h3>{html.escape(title)}</h3>" + figure_html(f, title) for title, f in figures))
    events = [[e["t"], e["kind"], e.get("joint", ""), e["detail"]] for e in result.events]
    parts.append("<h2>Events</h2>" + table_html(events, ["t (s)", "event", "joint", "detail"]))
    parts.append("<h2>The scenario as run</h2><pre>" + html.escape(scenario.to_toml()) + "</pre>")
    return page(f"ftarm run: {scenario.name}", "".join(parts))


def run_report(result, path, *, scenario=None, robot=None, scene=None, scene_page: str | None = None) -> Path:
    """Write a finished run's report (one self-contained HTML file); returns its path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(run_report_html(result, scenario=scenario, robot=robot, scene=scene, scene_page=scene_page))
    return path


def files_report(title: str, paths: list[Path], path) -> Path:
    """A report of the files an experiment wrote: its markdown tables and PNG figures, in
    order (CSV files are listed by name); returns its path."""
    parts = []
    for p in paths:
        p = Path(p)
        if p.suffix == ".md":
            parts.append(markdown_html(p.read_text()))
        elif p.suffix == ".png":
            parts.append(f"<h2>{html.escape(p.stem)}</h2>" + png_html(p))
        elif p.suffix == ".csv":
            parts.append(f"<p>Data: {html.escape(p.name)}</p>")
        else:
            raise InputError(f"paths: cannot report a {p.suffix} file ({p})")
    out = Path(path)
    out.write_text(page(title, "".join(parts)))
    return out
