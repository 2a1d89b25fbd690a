"""Global sensitivities of a study: Spearman rank correlations of outputs with inputs.

For every output (a cross point, a screw-axis tilt or road crossing) and every
spread parameter, the Spearman rank correlation ``rho`` over the samples that
ran and gave a finite output: +1 when the output rises with the parameter
in every sample, -1 when it falls, near 0 when that parameter does not order it.
It captures monotonic, not only linear, dependence, and needs no model of the
output beyond the samples.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from scipy.stats import spearmanr

from mozzi.published import KEY_COLUMNS

#: Fewest finite samples for a correlation (fewer: NaN).
MIN_SAMPLES = 4


def rank_correlation(x: np.ndarray, y: np.ndarray) -> tuple[float, int]:
    """Spearman's rho of ``y`` with ``x`` over the pairs where both are finite, and their number.

    NaN when fewer than :data:`MIN_SAMPLES` pairs or either is constant.
    """
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    ok = np.isfinite(x) & np.isfinite(y)
    n = int(ok.sum())
    if n < MIN_SAMPLES or np.ptp(x[ok]) == 0.0 or np.ptp(y[ok]) == 0.0:
        return float("nan"), n
    return float(spearmanr(x[ok], y[ok]).statistic), n


def _output_columns(crosspoints: pd.DataFrame, tilts: pd.DataFrame) -> pd.DataFrame:
    """One row per sample, one column per output ``(output, mode, view, plane, speed)``."""
    cross = crosspoints.assign(output="crosspoint").pivot_table(
        index="sample", columns=["output", *KEY_COLUMNS], values="value_m", dropna=False,
        sort=False,
    )  # fmt: skip
    parts = [cross]
    for quantity in ("tilt_deg", "road_x_m") if not tilts.empty else ():
        wide = tilts.assign(output=quantity, view="", plane="").pivot_table(
            index="sample", columns=["output", *KEY_COLUMNS], values=quantity, dropna=False,
            sort=False,
        )  # fmt: skip
        parts.append(wide)
    return pd.concat(parts, axis=1)


def sensitivities(
    samples: pd.DataFrame, crosspoints: pd.DataFrame, tilts: pd.DataFrame,
    parameters: Sequence[str],
) -> pd.DataFrame:  # fmt: skip
    """Spearman's rho of every output with every parameter.

    Parameters
    ----------
    samples : pandas.DataFrame
        ``sample`` and one column per parameter (``samples.csv``).
    crosspoints, tilts : pandas.DataFrame
        The per-sample tables of the study (``sample`` column).
    parameters : sequence of str
        The parameter columns of ``samples``, in the study's order.

    Returns
    -------
    pandas.DataFrame
        ``output`` (crosspoint, tilt_deg, road_x_m), mode, view, plane (empty
        for a tilt), speed_mps, parameter, spearman_rho, samples.
    """
    columns = ["output", *KEY_COLUMNS, "parameter", "spearman_rho", "samples"]
    if crosspoints.empty:
        return pd.DataFrame(columns=columns)
    wide = _output_columns(crosspoints, tilts)
    inputs = samples.set_index("sample").loc[wide.index]
    rows = []
    for key in wide.columns:
        for name in parameters:
            rho, n = rank_correlation(inputs[name].to_numpy(), wide[key].to_numpy())
            rows.append((*key[:4], float(key[4]), name, rho, n))
    return pd.DataFrame(rows, columns=columns)


def strongest(table: pd.DataFrame, output: str = "crosspoint") -> pd.DataFrame:
    """Per output of one kind: the parameter of largest ``|rho|`` and that ``rho``."""
    rho = pd.to_numeric(table["spearman_rho"], errors="coerce")
    part = table[(table["output"] == output) & np.isfinite(rho)]
    if part.empty:
        return pd.DataFrame(columns=[*KEY_COLUMNS, "strongest_parameter", "strongest_rho"])
    order = part.assign(size=part["spearman_rho"].abs()).sort_values(
        [*KEY_COLUMNS, "size"], ascending=[True] * 4 + [False], kind="stable"
    )
    best = order.groupby(KEY_COLUMNS, sort=False).head(1)
    return best[[*KEY_COLUMNS, "parameter", "spearman_rho"]].rename(
        columns={"parameter": "strongest_parameter", "spearman_rho": "strongest_rho"}
    )
