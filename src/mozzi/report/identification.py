"""The report's section on the identification from IMU logs (``results/<set>/identification/``).

Reads what the ``identify`` stage wrote: ``comparison.csv`` (both routes per mode,
speed and quantity), ``logs/synthetic_logs.csv`` (how each log was made) and
``figures.json`` (the figure of each log with its fitted modes). Per speed the
section shows the modes (frequency and damping ratio with their standard
uncertainty) and the top-view cross points and screw-axis tilt of both routes
side by side, each row flagged when the difference is beyond the target or
beyond three standard uncertainties.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from mozzi.report.figures import figure
from mozzi.report.tables import html_table

#: Targets of the time-domain route against the eigenvector route: (quantity, kind, limit);
#: ``relative`` limits are fractions of the eigenvector value.
TARGETS: tuple[tuple[str, str, float], ...] = (
    ("frequency_hz", "relative", 0.01),
    ("damping_ratio", "absolute", 0.02),
    ("crosspoint_top_saddle_m", "absolute", 0.03),
    ("crosspoint_top_com_m", "absolute", 0.03),
    ("crosspoint_top_road_m", "absolute", 0.03),
    ("axis_tilt_deg", "absolute", 2.0),
)
#: Coverage factor: a difference beyond this many standard uncertainties is not covered.
COVERAGE_K = 3.0
#: Row labels of the quantities.
LABELS: dict[str, str] = {
    "frequency_hz": "frequency (Hz)",
    "damping_ratio": "damping ratio",
    "crosspoint_top_saddle_m": "top view, saddle plane (m)",
    "crosspoint_top_com_m": "top view, centre-of-mass plane (m)",
    "crosspoint_top_road_m": "top view, road plane (m)",
    "axis_tilt_deg": "screw-axis tilt (deg)",
}


def target_limit(quantity: str, eigenvector: float) -> float:
    """The target of a quantity (its unit), NaN for one without a target."""
    for name, kind, limit in TARGETS:
        if name == quantity:
            return limit * abs(eigenvector) if kind == "relative" else limit
    return float("nan")


def judged(comparison: pd.DataFrame) -> pd.DataFrame:
    """The rows with a target, with ``target``, ``within_target`` and ``covered`` columns."""
    rows = comparison[comparison["quantity"].isin([q for q, _, _ in TARGETS])].copy()
    rows["target"] = [target_limit(q, e) for q, e in zip(rows["quantity"], rows["eigenvector"],
                                                         strict=True)]  # fmt: skip
    rows["within_target"] = np.abs(rows["difference"]) <= rows["target"]
    rows["covered"] = np.abs(rows["difference"]) <= COVERAGE_K * rows["uncertainty"]
    order = {q: i for i, (q, _, _) in enumerate(TARGETS)}
    rows["order"] = rows["quantity"].map(order)
    return rows.sort_values(["speed_mps", "mode", "order"], kind="stable").drop(columns="order")


def speed_table(rows: pd.DataFrame, speed: float) -> str:
    """HTML table of one speed: both routes side by side, flagged rows beyond a target."""
    here = rows[rows["speed_mps"] == speed]
    shown = pd.DataFrame(
        {
            "mode": here["mode"],
            "quantity": [LABELS[q] for q in here["quantity"]],
            "IMU log": here["identified"],
            "standard uncertainty": here["uncertainty"],
            "eigenvector route": here["eigenvector"],
            "difference": here["difference"],
            "target": here["target"],
            "|difference| / u": here["sigmas"],
        }
    )
    flags = ~(here["within_target"] & here["covered"])
    return html_table(shown, f"identification-{speed:g}mps", flags=flags.reset_index(drop=True))


def _log_figures(folder: Path, out_dir: Path, name: str) -> dict[str, dict[str, Any]]:
    """Log name stem -> the copied figure of the log with its fitted modes."""
    listed = json.loads((folder / "figures.json").read_text())
    files = listed if isinstance(listed, list) else listed.get("files", [])
    found = {}
    for entry in files:
        path = Path(entry)
        if path.name.startswith("log_fit_") and path.suffix == ".png":
            found[path.stem.removeprefix("log_fit_")] = figure(
                folder / path.name, out_dir, f"{name}-identification"
            )
    return found


def identification_section(folder: Path, name: str, out_dir: Path) -> dict[str, Any]:
    """The data of the section, from ``results/<set>/identification``."""
    rows = judged(pd.read_csv(folder / "comparison.csv"))
    logs = pd.read_csv(folder / "logs" / "synthetic_logs.csv")
    figures = _log_figures(folder, out_dir, name)
    speeds = []
    for r in logs.itertuples(index=False):
        speed = float(r.speed_mps)
        stem = Path(str(r.log)).stem
        found = sorted(set(rows.loc[rows["speed_mps"] == speed, "mode"]))
        speeds.append(
            {
                "speed": speed,
                "pulse_nm": float(r.pulse_amplitude_nm),
                "pulse_ms": 1e3 * float(r.pulse_duration_s),
                "modes": found,
                "table": speed_table(rows, speed),
                "figure": figures.get(stem),
                "missed": int((~rows.loc[rows["speed_mps"] == speed, "within_target"]).sum()),
                "uncovered": int((~rows.loc[rows["speed_mps"] == speed, "covered"]).sum()),
            }
        )
    first = logs.iloc[0]
    return {
        "name": name,
        "speeds": speeds,
        "imu": (float(first["imu_x_m"]), float(first["imu_z_m"])),
        "rate_hz": float(first["rate_hz"]),
        "duration_s": float(first["duration_s"]),
        "within": int(rows["within_target"].sum()),
        "covered": int(rows["covered"].sum()),
        "total": len(rows),
        "coverage_k": COVERAGE_K,
    }
