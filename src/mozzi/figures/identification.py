"""The log and the fitted modes over it: one panel per lateral channel.

Each panel shows a channel less its constant part over the whole log, the
fitted free response (every pole) and the parts of weave and wobble in it,
with the excitation shaded; the figure's data go to a CSV of the same stem.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from mozzi.figures.style import new_figure, save_figure
from mozzi.identification.log_analysis import LogAnalysis
from mozzi.outputs import write_table

#: Axis labels of the lateral channels.
CHANNEL_LABELS: dict[str, str] = {
    "gyro_x": "roll rate gyro_x (rad/s)",
    "gyro_z": "yaw rate gyro_z (rad/s)",
    "acc_y": "lateral specific force acc_y (m/s$^2$)",
    "steer_rad": "steer angle (rad)",
}
MODE_COLOURS = {"weave": "tab:blue", "wobble": "tab:orange"}
#: The time axis ends this many time constants of the slowest identified mode after the
#: start of the free response (the rest of the log is noise); its data CSV holds it all.
SHOWN_TIME_CONSTANTS = 5.0


def shown_time(analysis: LogAnalysis) -> tuple[float, float]:
    """Time range drawn, s: from before the excitation to the slowest mode's decay."""
    log, window = analysis.log, analysis.fit.data.window
    start = float(log.time[window.start])
    rates = [-m.pole.real for m in analysis.fit.modes.values() if m.pole.real < 0.0]
    decayed = (
        start + SHOWN_TIME_CONSTANTS / min(rates)
        if len(rates) == len(analysis.fit.modes)
        else np.inf
    )
    first = max(float(log.time[0]), window.excitation[0] - 0.5)
    return first, float(min(decayed, log.time[window.stop - 1]))


def log_fit_data(analysis: LogAnalysis) -> pd.DataFrame:
    """Time, and per lateral channel the measured, fitted, weave and wobble parts (SI)."""
    data = analysis.fit.data
    log = analysis.log
    start, stop = data.window.start, data.window.stop
    columns: dict[str, np.ndarray] = {"time_s": log.time}
    for k in data.lateral:
        name = data.channels[k]
        columns[f"{name}_measured"] = log[name] - data.constants[k]
        fitted = np.full(log.time.size, np.nan)
        fitted[start:stop] = analysis.fit.amplitudes.fitted[:, k] * data.noise[k]
        columns[f"{name}_fitted"] = fitted
        for mode_name, mode in analysis.fit.modes.items():
            part = np.full(log.time.size, np.nan)
            part[start:stop] = np.real(mode.amplitudes[name] * np.exp(mode.pole * data.time))
            columns[f"{name}_{mode_name}"] = part
    return pd.DataFrame(columns)


def plot_log_fit(analysis: LogAnalysis, title: str = "") -> object:
    """The figure of :func:`log_fit_data`."""
    frame = log_fit_data(analysis)
    data = analysis.fit.data
    names = [data.channels[k] for k in data.lateral]
    fig, axes = new_figure(len(names), 1, figsize=(8.0, 1.9 * len(names) + 0.8), sharex=True)
    axes = np.atleast_1d(axes)
    t = frame["time_s"].to_numpy()
    t0, t1 = data.window.excitation
    for ax, name in zip(axes, names, strict=True):
        ax.axvspan(t0, max(t1, t0 + analysis.log.dt), color="0.85", label="excitation")
        ax.plot(t, frame[f"{name}_measured"], color="0.55", lw=0.6, label="log")
        ax.plot(t, frame[f"{name}_fitted"], color="k", lw=1.0, ls="--", label="fit")
        for mode_name, mode in analysis.fit.modes.items():
            label = f"{mode_name} {mode.frequency_hz:.3g} Hz, \u03b6 = {mode.damping_ratio:.3g}"
            colour = MODE_COLOURS.get(mode_name, "tab:green")
            ax.plot(t, frame[f"{name}_{mode_name}"], color=colour, lw=1.0, label=label)
        ax.set_ylabel(CHANNEL_LABELS.get(name, name))
    fig.legend(*axes[0].get_legend_handles_labels(), loc="outside lower center", ncols=3)
    axes[-1].set_xlabel("time (s)")
    axes[-1].set_xlim(*shown_time(analysis))
    axes[0].set_title(title or f"{Path(analysis.log.source).name} at {analysis.speed:g} m/s")
    return fig, frame


def save_log_fit_figure(
    analysis: LogAnalysis, stem: str | Path, formats: tuple[str, ...] = ("png",), title: str = ""
) -> list[Path]:
    """Save the figure (each format) and its data CSV; returns the paths."""
    fig, frame = plot_log_fit(analysis, title)
    csv = write_table(frame, f"{stem}.csv", "figure")
    return [csv, *(Path(p) for p in save_figure(fig, str(stem), formats))]
