"""The batches of a study gathered: quantiles, shares of samples, failures.

Every table counts the samples that ran (``samples_ok``); a failed sample (its
parameters not physical, its trim or its naming failed) is listed in
``failures.csv`` with its reason and counted in the summary, never silently
dropped. Quantiles (5, 50 and 95 %) are taken over the finite values of the
samples that ran (a cross point at infinity is not finite: ``finite`` counts
them). ``share_with_published_sign`` is the share of the samples that ran whose
value has the published value's sign (a non-finite value has none).

The verdict on a published value (a study *decides* it when it is consistent
or inconsistent):

- ``consistent``: it lies inside the 5-95 % band and at least :data:`SIGN_DECIDED`
  of the samples have its sign;
- ``inconsistent``: it lies outside the band (the spread of the measured inputs
  does not reach it);
- ``undecided``: inside the band, but fewer than :data:`SIGN_DECIDED` of the
  samples have its sign (the inputs' uncertainty leaves the sign open).

``sign`` says which sign the samples settle: ``published`` (at least
:data:`SIGN_DECIDED` with the published sign), ``opposite`` (at most 1 -
:data:`SIGN_DECIDED`) or ``either``.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from mozzi.published import KEY_COLUMNS
from mozzi.report.paper_values import axis_lines
from mozzi.studies.tables import COLUMNS, TABLES

#: Quantiles of every band.
QUANTILES: tuple[float, ...] = (0.05, 0.5, 0.95)
#: Share of samples of one sign at which the sign counts as settled (the band's 95 %).
SIGN_DECIDED = 0.95


def read_batches(batch_dirs: Sequence[str | Path]) -> dict[str, pd.DataFrame]:
    """Every table of every batch, concatenated in sample order."""
    out = {}
    for name in TABLES:
        parts = [pd.read_csv(Path(d) / f"{name}.csv") for d in batch_dirs]
        parts = [p for p in parts if len(p)]
        frame = pd.concat(parts, ignore_index=True) if parts else pd.DataFrame(
            columns=list(COLUMNS[name])
        )  # fmt: skip
        out[name] = frame.sort_values("sample", kind="stable").reset_index(drop=True)
    return out


def band(values: pd.Series | np.ndarray) -> dict[str, float]:
    """``q05, q50, q95`` of the finite values (NaN if none) and their number ``finite``."""
    x = np.asarray(values, dtype=float)
    x = x[np.isfinite(x)]
    q = np.quantile(x, QUANTILES) if x.size else np.full(len(QUANTILES), np.nan)
    names = [f"q{round(100 * p):02d}" for p in QUANTILES]
    return {**dict(zip(names, (float(v) for v in q), strict=True)), "finite": int(x.size)}


def sign_share(values: pd.Series, published: float, samples_ok: int) -> float:
    """Share of the samples that ran whose value has the sign of ``published`` (NaN: none)."""
    if not np.isfinite(published) or samples_ok == 0:
        return float("nan")
    x = np.asarray(values, dtype=float)
    return float(np.sum(np.isfinite(x) & (np.sign(x) == np.sign(published))) / samples_ok)


def verdict(published: float, q05: float, q95: float, share: float) -> tuple[bool, str, str]:
    """Inside the band, the sign (``published``, ``opposite`` or ``either``) and the verdict."""
    inside = bool(np.isfinite(published) and q05 <= published <= q95)
    if not np.isfinite(share):
        return inside, "", ""
    sign = "published" if share >= SIGN_DECIDED else ("either" if share > 1 - SIGN_DECIDED
                                                       else "opposite")  # fmt: skip
    if not inside:
        return inside, sign, "inconsistent"
    return inside, sign, "consistent" if sign == "published" else "undecided"


def crosspoint_quantiles(
    crosspoints: pd.DataFrame, published: pd.DataFrame, samples_ok: int
) -> pd.DataFrame:
    """Per mode, view, plane and speed: the band, the published value and the verdict.

    Columns: mode, view, plane, speed_mps, q05, q50, q95, published_m,
    share_of_samples_with_published_sign, finite, samples_ok, published_inside_band,
    sign (of the samples against the published), verdict (module docstring).
    """
    pub = {tuple(r[:4]): float(r[4]) for r in published[[*KEY_COLUMNS, "value_m"]].itertuples(
        index=False)}  # fmt: skip
    rows = []
    for key, g in crosspoints.groupby(KEY_COLUMNS, sort=False):
        key = (key[0], key[1], key[2], float(key[3]))
        q = band(g["value_m"])
        p = pub.get(key, float("nan"))
        share = sign_share(g["value_m"], p, samples_ok)
        inside, sign, word = verdict(p, q["q05"], q["q95"], share)
        rows.append(
            dict(zip(KEY_COLUMNS, key, strict=True), q05=q["q05"], q50=q["q50"], q95=q["q95"],
                 published_m=p, share_of_samples_with_published_sign=share, finite=q["finite"],
                 samples_ok=samples_ok, published_inside_band=inside, sign=sign, verdict=word)
        )  # fmt: skip
    return pd.DataFrame(rows, columns=_CROSS_COLUMNS)


_CROSS_COLUMNS = [
    *KEY_COLUMNS, "q05", "q50", "q95", "published_m", "share_of_samples_with_published_sign",
    "finite", "samples_ok", "published_inside_band", "sign", "verdict",
]  # fmt: skip


def tilt_quantiles(
    tilts: pd.DataFrame,
    published_crosspoints: pd.DataFrame,
    published_planes: pd.DataFrame,
    samples_ok: int,
) -> pd.DataFrame:
    """Per mode and speed: bands of the screw-axis tilt (deg) and road crossing (m).

    The published values are those of the line through the paper's top-view cross
    points on the paper's plane heights (:func:`mozzi.report.paper_values.axis_lines`).
    """
    lines = axis_lines(published_crosspoints, published_planes)
    rows = []
    for (mode, speed), g in tilts.groupby(["mode", "speed_mps"], sort=False):
        line = lines.get((str(mode), float(speed)))
        paper = {
            "tilt_deg": float(np.degrees(np.arctan(line.slope))) if line else float("nan"),
            "road_x_m": line.road_x if line else float("nan"),
        }
        for quantity in ("tilt_deg", "road_x_m"):
            q = band(g[quantity])
            share = sign_share(g[quantity], paper[quantity], samples_ok)
            inside, sign, word = verdict(paper[quantity], q["q05"], q["q95"], share)
            rows.append(
                {"mode": mode, "speed_mps": float(speed), "quantity": quantity, **q,
                 "published": paper[quantity], "share_of_samples_with_published_sign": share,
                 "samples_ok": samples_ok, "published_inside_band": inside, "sign": sign,
                 "verdict": word}
            )  # fmt: skip
    return pd.DataFrame(rows, columns=_TILT_COLUMNS)


_TILT_COLUMNS = [
    "mode", "speed_mps", "quantity", "q05", "q50", "q95", "finite", "published",
    "share_of_samples_with_published_sign", "samples_ok", "published_inside_band", "sign",
    "verdict",
]  # fmt: skip


def mode_quantiles(modes: pd.DataFrame) -> pd.DataFrame:
    """Per mode and speed of the sweep: bands of the root (real, imag), frequency, damping."""
    quantities = ("real", "imag", "frequency_hz", "damping_ratio")
    columns = ["mode", "speed_mps", "samples"]
    columns += [f"{q}_q{round(100 * p):02d}" for q in quantities for p in QUANTILES]
    rows = []
    for (mode, speed), g in modes.groupby(["mode", "speed_mps"], sort=True):
        row: dict[str, object] = {"mode": mode, "speed_mps": float(speed), "samples": len(g)}
        for quantity in quantities:
            q = band(g[quantity])
            row.update({f"{quantity}_{k}": v for k, v in q.items() if k != "finite"})
        rows.append(row)
    return pd.DataFrame(rows, columns=columns)


def statement_shares(statements: pd.DataFrame, published: pd.DataFrame) -> pd.DataFrame:
    """Per section-2 statement: share of the samples that ran meeting it, and its value band.

    ``published`` is the statements table (``paper/published_modes.csv``); the rule of
    a met statement is :func:`mozzi.modes.paper_comparison.statement_met`.
    """
    rows = []
    for item in published.itertuples(index=False):
        g = statements[statements["id"] == item.id]
        met = g["met"].astype(bool)
        q = band(g["model_value"])
        rows.append(
            {"id": item.id, "mode": item.mode, "statistic": item.statistic,
             "speed_mps": item.speed_mps, "lower": item.lower, "upper": item.upper,
             "unit": item.unit, "q05": q["q05"], "q50": q["q50"], "q95": q["q95"],
             "samples_met": int(met.sum()), "samples_ok": len(g),
             "share_met": float(met.mean()) if len(g) else float("nan"), "section": item.section}
        )  # fmt: skip
    return pd.DataFrame(rows)


def summary(
    spec_fields: dict[str, object], samples: int, failures: pd.DataFrame
) -> dict[str, object]:
    """The study's facts for the report: its settings, samples run and failed by stage."""
    by_stage = failures.groupby("stage").size().to_dict() if len(failures) else {}
    return {
        **spec_fields,
        "samples": samples,
        "samples_ok": samples - len(failures),
        "samples_failed": len(failures),
        "failures_by_stage": {str(k): int(v) for k, v in sorted(by_stage.items())},
    }
