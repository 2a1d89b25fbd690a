"""The data of the calibration section: fitted parameters, residuals, sensitivities, holdout.

Reads the outputs of :mod:`mozzi.calibration` (``results/calibration``):
``calibration_summary.json`` (read key by key, every key optional),
``calibration_parameters.csv``, ``calibration_residuals.csv``,
``calibration_sensitivity.csv``, ``holdout_comparison.csv`` and the
evidence tables of :mod:`mozzi.report.calibration_evidence`. Run times and
other facts of the machine are never shown.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import pandas as pd

from mozzi.calibration.criteria import (
    AT_BOUND_FRACTION,
    HOLDOUT_LARGE_M,
    HOLDOUT_WITHIN_FRACTION,
)
from mozzi.report.calibration_evidence import (
    SCAN_SLOPE_MODE,
    TOP_EFFECTS,
    axis_line_table,
    scan_columns,
    scan_tables,
    statement_levers_table,
)
from mozzi.report.figures import figure
from mozzi.report.paper_values import top_view_heights
from mozzi.report.provenance import display_path
from mozzi.report.tables import html_table

#: Default lever step (fraction of a bound range) when the summary gives none.
DEFAULT_LEVER_STEP = 0.1


def _number(value: Any) -> float | None:
    """A float, or None for a missing or non-numeric value."""
    try:
        return None if value is None else float(value)
    except (TypeError, ValueError):
        return None


def run_summary(summary: Mapping[str, Any]) -> dict[str, Any]:
    """What the section shows of ``calibration_summary.json``; a missing key gives None.

    Only the fit itself (costs, steps, message, repair moves) is kept: nothing
    that depends on the machine or the run, such as a run time.
    """
    repair = summary.get("repair")
    repair = repair if isinstance(repair, Mapping) else {}
    moves = [
        {"parameter": str(m.get("parameter", "")), "value": _number(m.get("value")),
         "cost_after": _number(m.get("cost_after"))}
        for m in summary.get("repair_moves") or [] if isinstance(m, Mapping)
    ]  # fmt: skip
    settings = summary.get("settings")
    step = _number(repair.get("step"))
    return {
        "settings": display_path(settings) if settings else None,
        "cost_initial": _number(summary.get("cost_initial")),
        "cost_final": _number(summary.get("cost_final_linear")),
        "cost_least_squares": _number(summary.get("cost_least_squares")),
        "nfev": summary.get("nfev"),
        "model_evaluations": summary.get("model_evaluations"),
        "message": summary.get("message"),
        "notes": [str(n) for n in summary.get("notes") or []],
        "repair_moves": moves,
        "lever_step": DEFAULT_LEVER_STEP if step is None else step,
    }


def parameter_table(params: pd.DataFrame) -> tuple[str, list[dict[str, str]]]:
    """The fitted parameters with bounds; rows at a bound flagged.

    Returns
    -------
    html : str
        The table.
    limiting : list of dict
        ``name`` and ``bound`` (``lower``/``upper``) of each parameter at a bound.
    """
    for col in ("initial", "fitted", "lower", "upper"):
        params[col] = params[col].astype(float)
    at_bound = params["at_bound"].fillna("").astype(str)
    least_squares = (
        {"after least squares": params["least_squares"].astype(float)}
        if "least_squares" in params
        else {}
    )
    shown = pd.DataFrame(
        {
            "parameter": params["name"],
            "start": params["initial"],
            "fitted": params["fitted"],
            **least_squares,
            "lower bound": params["lower"],
            "upper bound": params["upper"],
            "position in range (%)": 100.0
            * (params["fitted"] - params["lower"])
            / (params["upper"] - params["lower"]),
            "at bound": at_bound,
            "scale": params["scale"],
            "bound source": params["bound_source"],
            **({"start source": params["start_source"]} if "start_source" in params else {}),
        }
    )
    limiting = [
        {"name": str(n), "bound": b} for n, b in zip(params["name"], at_bound, strict=True) if b
    ]
    flags = (at_bound != "").reset_index(drop=True)
    return html_table(shown, "calibration-parameter-table", flags=flags), limiting


def residual_table(
    residuals: pd.DataFrame, role: str, table_id: str, base: str, tolerance: float
) -> tuple[str, int]:
    """Residuals of the training (``role="train"``) or held-out targets, with the count flagged.

    A training row is flagged when its statement is not met, a held-out row
    when its error exceeds ``tolerance`` (m).
    """
    part = residuals[residuals["role"] == role].reset_index(drop=True)
    if role == "holdout":
        flags = part["error"].abs() > tolerance
    else:
        flags = part["met"] == "no"
    shown = pd.DataFrame(
        {
            "target": part["target"],
            "kind": part["kind"],
            "role": "held out (not fitted)" if role == "holdout" else "training (fitted)",
            "paper value": part["value"],
            "lower": part["lower"],
            "upper": part["upper"],
            f"{base} (uncalibrated)": part["uncalibrated_model"],
            "calibrated": part["model"],
            "error": part["error"],
            "scale": part["scale"],
            "weight": part["weight"],
            "scaled residual": part["residual"],
            "met": part["met"],
            "statement / source": part["description"],
        }
    )
    return html_table(shown, table_id, flags=flags.reset_index(drop=True)), int(flags.sum())


def unmet_statements(residuals: pd.DataFrame) -> list[dict[str, Any]]:
    """The mode statements the calibrated set does not meet, with the numbers of why.

    Each entry: ``id``, ``statement``, ``model`` (calibrated), ``before``
    (uncalibrated) and ``met_before``, the interval ``lower``/``upper`` (None
    if open), ``residual`` and ``weight``.
    """
    out = []
    modes = residuals[(residuals["kind"] == "mode") & (residuals["met"] == "no")]
    for row in modes.itertuples(index=False):
        before = float(row.uncalibrated_model)
        lower = None if pd.isna(row.lower) else float(row.lower)
        upper = None if pd.isna(row.upper) else float(row.upper)
        out.append(
            {
                "id": row.target,
                "statement": row.description,
                "model": float(row.model),
                "before": before,
                "met_before": (lower is None or before >= lower)
                and (upper is None or before <= upper),
                "lower": lower,
                "upper": upper,
                "residual": float(row.residual),
                "weight": float(row.weight),
            }
        )
    return out


def sensitivity_table(path: Path) -> str | None:
    """Per target, the three parameters that move it most over their bound ranges."""
    sens = pd.read_csv(path)
    if not len(sens):
        return None
    sens = sens[sens["role"].isin(["train", "holdout"])]
    rows = []
    for target, g in sens.groupby("target", sort=False):
        top = (
            g.assign(size=g["normalised_m"].abs())
            .sort_values("size", ascending=False)
            .head(TOP_EFFECTS)
        )
        effects = "; ".join(
            f"{p} {v:+.3g}" for p, v in zip(top["parameter"], top["normalised_m"], strict=True)
        )
        rows.append(
            {
                "target": target,
                "role": "held out" if g["role"].iloc[0] == "holdout" else "training",
                "largest effects (change over the bound range)": effects,
            }
        )
    return html_table(pd.DataFrame(rows), "calibration-sensitivity-table")


def holdout_comparison(hold: pd.DataFrame, labels: Mapping[str, str]) -> dict[str, Any]:
    """The held-out front views of every compared set, their signs and the other two aims.

    Parameters
    ----------
    hold : pandas.DataFrame
        ``holdout_comparison.csv``: per set ``<set>_m``, ``<set>_sign_ok``,
        ``<set>_within_25pct`` and ``<set>_trend_ok``.
    labels : mapping
        Display name of a set column prefix (``calibrated``, ``uncalibrated``).
    """
    sets = [c[: -len("_m")] for c in hold.columns
            if c.endswith("_m") and c != "published_m" and not c.endswith("_error_m")]  # fmt: skip
    shown = hold[["mode", "view", "plane", "speed_mps", "published_m"]].rename(
        columns={"speed_mps": "speed (m/s)", "published_m": "published (m)"}
    )
    for name in sets:
        shown[f"{labels.get(name, name)} (m)"] = hold[f"{name}_m"]
    for name in sets:
        shown[f"sign ok: {labels.get(name, name)}"] = hold[f"{name}_sign_ok"].astype(bool)
    wrong_sign = ~hold["calibrated_sign_ok"].astype(bool) if "calibrated" in sets else None
    large = hold["published_m"].abs() > HOLDOUT_LARGE_M
    planes = hold.groupby(["mode", "plane"])
    aims = [
        {
            "set": labels.get(n, n),
            "within": int((hold[f"{n}_within_25pct"].astype(bool) & large).sum()),
            "trend": int(planes[f"{n}_trend_ok"].first().astype(bool).sum()),
        }
        for n in sets
        if f"{n}_within_25pct" in hold and f"{n}_trend_ok" in hold
    ]
    return {
        "table": html_table(
            shown,
            "calibration-holdout-table",
            flags=None if wrong_sign is None else wrong_sign.reset_index(drop=True),
        ),
        "total": len(hold),
        "signs": [
            {"set": labels.get(n, n), "right": int(hold[f"{n}_sign_ok"].astype(bool).sum())}
            for n in sets
        ],
        "aims": aims,
        "n_large": int(large.sum()),
        "large_m": HOLDOUT_LARGE_M,
        "within_percent": 100.0 * HOLDOUT_WITHIN_FRACTION,
        "n_planes": int(planes.ngroups),
    }


def calibration_section(
    folder: Path,
    calibrated_set: str,
    paper_set: str,
    tolerance: float,
    out_dir: Path,
    published: Mapping[str, Any],
) -> dict[str, Any]:
    """Everything the calibration section shows.

    Parameters
    ----------
    folder : Path
        The calibration's outputs (``results/calibration``).
    calibrated_set : str
        Name of the calibrated set (its overlay is ``<folder>/<calibrated_set>.yaml``).
    paper_set : str
        The base set, when the summary does not name it.
    tolerance : float
        m; held-out cross points deviating more are flagged.
    out_dir : Path
        The report folder (the heat map is copied there).
    published : mapping
        :func:`mozzi.report.paper_values.paper_values` (its screw-axis lines and slopes).
    """
    summary = json.loads((folder / "calibration_summary.json").read_text())
    summary = summary if isinstance(summary, Mapping) else {}
    run = run_summary(summary)
    base = Path(str(summary.get("base") or "")).stem or paper_set
    fitted = pd.read_csv(folder / "calibration_parameters.csv", keep_default_na=False)
    params, limiting = parameter_table(fitted)
    residuals = pd.read_csv(folder / "calibration_residuals.csv", keep_default_na=False,
                            na_values=[""])  # fmt: skip
    residuals["met"] = residuals["met"].fillna("")
    train, train_flagged = residual_table(
        residuals, "train", "calibration-train-table", base, tolerance
    )
    holdout, holdout_flagged = residual_table(
        residuals, "holdout", "calibration-holdout-residual-table", base, tolerance
    )
    labels = {"calibrated": calibrated_set, "uncalibrated": f"{base} (uncalibrated)"}
    slope_speeds = [s["speed_mps"] for s in published["slopes"].get(SCAN_SLOPE_MODE, [])]
    heights = top_view_heights(published["planes"])
    return {
        "base": base,
        "name": calibrated_set,
        "n_parameters": len(fitted),
        "dir": display_path(folder),
        "overlay": display_path(folder / f"{calibrated_set}.yaml"),
        "run": run,
        "n_train": int((residuals["role"] == "train").sum()),
        "n_holdout": int((residuals["role"] == "holdout").sum()),
        "parameters": params,
        "limiting": limiting,
        "at_bound_percent": 100.0 * AT_BOUND_FRACTION,
        "train": train,
        "train_flagged": train_flagged,
        "holdout_residuals": holdout,
        "holdout_flagged": holdout_flagged,
        "tolerance": tolerance,
        "unmet": unmet_statements(residuals),
        "n_modes": int((residuals["kind"] == "mode").sum()),
        "sensitivity": sensitivity_table(folder / "calibration_sensitivity.csv"),
        "heatmap": figure(folder / "sensitivity_heatmap.png", out_dir, "calibration"),
        "holdout": holdout_comparison(pd.read_csv(folder / "holdout_comparison.csv"), labels),
        "levers": statement_levers_table(
            folder / "calibration_levers.csv", residuals, run["lever_step"]
        ),
        "lever_step_percent": 100.0 * run["lever_step"],
        "top_effects": TOP_EFFECTS,
        "axis_lines": axis_line_table(residuals, published["lines"], heights),
        "scan_slope_mode": SCAN_SLOPE_MODE,
        "scans": scan_tables(folder / "calibration_scans.csv", scan_columns(slope_speeds)),
    }
