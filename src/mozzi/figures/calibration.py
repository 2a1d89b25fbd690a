"""Heat map of the sensitivity of the cross points to the calibration's fitted parameters."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from matplotlib.colors import SymLogNorm

from mozzi.calibration.settings import AXIS_QUANTITIES
from mozzi.figures.style import new_figure, save_figure
from mozzi.outputs import write_table


def sensitivity_grid(
    sensitivity: pd.DataFrame, names: Sequence[str]
) -> tuple[pd.DataFrame, pd.Series | None]:
    """Target x parameter grid of the normalised sensitivities, and each target's role.

    Only cross-point and slope targets (roles ``train`` and ``holdout``) are kept, in
    metres (slopes m/m): the screw-axis tilts (degrees) and road crossings are left out;
    parameters in the order of ``names``.
    """
    sens = sensitivity
    if len(sens):
        axis = sens["target"].str.split("/").str[2].isin(AXIS_QUANTITIES)
        sens = sens[sens["role"].isin(["train", "holdout"]) & ~axis]
    if not len(sens):
        return pd.DataFrame(), None
    order = list(dict.fromkeys(sens["target"]))
    grid = sens.pivot_table(index="target", columns="parameter", values="normalised_m")
    grid = grid.reindex(index=order, columns=[n for n in names if n in grid.columns])
    roles = sens.drop_duplicates("target").set_index("target")["role"].reindex(order)
    return grid, roles


def plot_sensitivity_heatmap(
    sensitivity: pd.DataFrame, names: Sequence[str], stem: str | Path
) -> list[Path]:
    """``stem.csv`` (one row per target, one column per parameter) and ``stem.png``.

    Each value is the change of the target (m; slopes m/m) when the parameter
    moves across its whole bound range, linearised at the fitted set. Without
    sensitivities both files say so.
    """
    grid, roles = sensitivity_grid(sensitivity, names)
    if roles is not None:
        table = grid.reset_index()
        table.insert(1, "role", roles.to_numpy())
    else:
        table = pd.DataFrame(columns=["target", "role"])
    paths = [write_table(table, f"{stem}.csv", "stage")]
    fig, ax = new_figure(figsize=(8.5, 9.0))
    if len(grid):
        values = grid.to_numpy(float)
        finite = np.abs(values[np.isfinite(values)])
        top = float(np.nanpercentile(finite, 95)) if finite.size else 1.0
        top = max(top, 1e-3)
        image = ax.imshow(
            np.clip(values, -top, top),
            cmap="RdBu_r",
            norm=SymLogNorm(linthresh=min(0.01, top), vmin=-top, vmax=top),
            aspect="auto",
            interpolation="nearest",
        )
        ax.set_xticks(range(grid.shape[1]), grid.columns, rotation=75, ha="right", fontsize=6)
        labels = [f"{t} ({'held out' if roles[t] == 'holdout' else 'train'})" for t in grid.index]
        ax.set_yticks(range(grid.shape[0]), labels, fontsize=6)
        cbar = fig.colorbar(image, ax=ax, shrink=0.8)
        cbar.set_label(f"change over the bound range (m; slopes m/m), clipped at {top:.3g}")
        ax.grid(False)
        ax.set_title("Sensitivity of the cross points to the fitted parameters")
    else:
        ax.text(0.5, 0.5, "calibration run without sensitivities", ha="center", va="center")
        ax.set_axis_off()
    return paths + [Path(p) for p in save_figure(fig, str(stem), ("png",))]
