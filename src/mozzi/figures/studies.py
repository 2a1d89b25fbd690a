"""Figures of a parameter study: cross-point bands against the paper, the root locus as a band.

- ``crosspoint_bands_<mode>``: per view (a row) and plane of the paper (sections
  4-5), the 5-95 % band of the cross point over the study's samples at each speed
  (a bar), its median (a dot) and the published value (a star);
- ``root_locus_band``: the roots of capsize, weave and wobble along the sweep,
  the median root (a line) and the 5-95 % band of the real part at each speed,
  in the root-locus plane and against speed.

Each figure is written with its data as CSV beside it (same stem).
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from mozzi.centrodes import VIEW_PLANES
from mozzi.figures.style import new_figure, save_figure
from mozzi.outputs import write_table

#: Axis labels of the cross point of each view.
VALUE_LABELS: dict[str, str] = {
    "top": "x ahead of the rear contact (m)",
    "front": "z, SAE (m, positive below the road)",
}
PLANE_NAMES: dict[str, str] = {
    "saddle": "saddle plane",
    "com": "centre-of-mass plane",
    "road": "road plane",
    "rear_contact": "rear-contact plane",
}
#: Colours of the modes of the root-locus band (those of the root-locus figures).
LOCUS_COLOURS: dict[str, str] = {"capsize": "tab:purple", "weave": "tab:blue",
                                 "wobble": "tab:red"}  # fmt: skip
BAND_STYLE = {"lw": 6, "alpha": 0.35, "solid_capstyle": "butt"}
PUBLISHED_STYLE = {"marker": "*", "ms": 11, "mec": "k", "mew": 0.5, "color": "gold", "ls": ""}


def crosspoint_band_stem(mode: str) -> str:
    """File stem of a cross-point band figure, e.g. ``crosspoint_bands_weave``."""
    return f"crosspoint_bands_{mode}"


def _band_panel(ax: object, rows: pd.DataFrame) -> None:
    """Bands, medians and published values of one plane against speed."""
    v = rows["speed_mps"].to_numpy(float)
    for speed, lo, hi in zip(v, rows["q05"], rows["q95"], strict=True):
        ax.plot([speed, speed], [lo, hi], color="tab:blue", **BAND_STYLE)
    ax.plot(v, rows["q50"], "o", color="tab:blue", ms=4, label="median")
    ax.plot(v, rows["published_m"], **PUBLISHED_STYLE, label="published")
    ax.axhline(0.0, color="0.5", lw=0.6)
    ax.set_xticks(v if len(v) else [])
    ax.set_xlim(min(v, default=0) - 5.0, max(v, default=0) + 5.0)


def plot_crosspoint_bands(quantiles: pd.DataFrame, mode: str, title: str) -> object:
    """One figure of a mode: a row per view, a panel per plane, bands against the paper."""
    fig, axes = new_figure(len(VIEW_PLANES), 3, figsize=(9.0, 5.4))
    part = quantiles[quantiles["mode"] == mode]
    for row, (view, planes) in zip(axes, VIEW_PLANES.items(), strict=True):
        for ax, plane in zip(row, planes, strict=True):
            mask = (part["view"] == view) & (part["plane"] == plane)
            _band_panel(ax, part[mask].sort_values("speed_mps"))
            ax.set_title(f"{view} view, {PLANE_NAMES[plane]}", fontsize=9)
        row[0].set_ylabel(VALUE_LABELS[view], fontsize=8)
    for ax in axes[-1]:
        ax.set_xlabel("speed (m/s)")
    axes[0][0].plot([], [], color="tab:blue", **BAND_STYLE, label="5-95 % band")
    axes[0][0].legend(loc="best")
    fig.suptitle(title)
    return fig


def _band_polygon(rows: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    """The band of the real part at the median damped frequency, as a closed polygon."""
    x = np.concatenate([rows["real_q05"].to_numpy(), rows["real_q95"].to_numpy()[::-1]])
    y = np.concatenate([rows["imag_q50"].to_numpy(), rows["imag_q50"].to_numpy()[::-1]])
    return x, y


def plot_root_locus_band(quantiles: pd.DataFrame, title: str) -> object:
    """Root locus (real against imaginary part) and real part against speed, as bands."""
    fig, (locus, real) = new_figure(1, 2, figsize=(9.0, 3.8))
    for mode, colour in LOCUS_COLOURS.items():
        rows = quantiles[quantiles["mode"] == mode].sort_values("speed_mps")
        if rows.empty:
            continue
        x, y = _band_polygon(rows)
        locus.fill(x, y, color=colour, alpha=0.25, lw=0)
        locus.plot(rows["real_q50"], rows["imag_q50"], color=colour, lw=1.2, label=mode)
        v = rows["speed_mps"]
        real.fill_between(v, rows["real_q05"], rows["real_q95"], color=colour, alpha=0.25, lw=0)
        real.plot(v, rows["real_q50"], color=colour, lw=1.2, label=mode)
    locus.axvline(0.0, color="0.3", lw=0.8)
    locus.set_xlabel("real part (1/s)")
    locus.set_ylabel("imaginary part (rad/s)")
    if locus.get_legend_handles_labels()[0]:
        locus.legend(loc="best")
    real.axhline(0.0, color="0.3", lw=0.8)
    real.set_xlabel("speed (m/s)")
    real.set_ylabel("real part (1/s)")
    fig.suptitle(title)
    return fig


def save_study_figures(
    crosspoints: pd.DataFrame,
    modes: pd.DataFrame,
    out_dir: str | Path,
    name: str,
    formats: Sequence[str] = ("png",),
) -> list[str]:
    """Every figure of a study (each with its data CSV) into ``out_dir``; returns the paths.

    ``crosspoints`` is ``crosspoints_quantiles.csv``, ``modes`` ``modes_quantiles.csv``.
    """
    out = Path(out_dir)
    paths: list[str] = []
    for mode in sorted(set(crosspoints["mode"]), key=["weave", "wobble"].index):
        stem = out / crosspoint_band_stem(mode)
        data = crosspoints[crosspoints["mode"] == mode]
        paths.append(str(write_table(data, f"{stem}.csv", "figure")))
        title = f"{mode.capitalize()}: cross points over the samples of {name}"
        fig = plot_crosspoint_bands(crosspoints, mode, title)
        paths += save_figure(fig, str(stem), tuple(formats))
    stem = out / "root_locus_band"
    paths.append(str(write_table(modes, f"{stem}.csv", "figure")))
    fig = plot_root_locus_band(modes, f"Capsize, weave and wobble over the samples of {name}")
    paths += save_figure(fig, str(stem), tuple(formats))
    return paths
