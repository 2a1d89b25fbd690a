"""Tables of the calibration's evidence: targets, held-out cross points, levers, scans.

- :func:`target_table`: every target (train and held out) with the model value,
  error, residual and whether a mode statement is met;
- :func:`holdout_table`: the held-out front-view cross points of each compared
  set against the paper (sign, 25 % criterion, trend with speed);
- :func:`sensitivity_table`: d cross point / d parameter at a point;
- :func:`statement_levers`: what a finite step of each parameter does to every
  mode statement;
- :func:`parameter_scans`: the statements and slopes along whole bound ranges.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd

from mozzi.calibration.criteria import HOLDOUT_LARGE_M, HOLDOUT_WITHIN_FRACTION
from mozzi.calibration.problem import (
    EVALUATION_ERRORS,
    CalibrationProblem,
    model_values,
    target_residual,
)
from mozzi.calibration.quantities import ModelQuantities
from mozzi.calibration.settings import Target


def target_table(targets: Sequence[Target], values: np.ndarray, missing: float) -> pd.DataFrame:
    """One row per target: value, bounds, model, residual (scaled), role."""
    rows = []
    for t, m in zip(targets, values, strict=True):
        rows.append(
            {
                "target": t.key,
                "kind": t.kind,
                "role": t.role,
                "value": t.value,
                "lower": t.lower if math.isfinite(t.lower) else math.nan,
                "upper": t.upper if math.isfinite(t.upper) else math.nan,
                "model": m,
                "error": m - t.value if math.isfinite(t.value) else math.nan,
                "relative_error": (m - t.value) / abs(t.value)
                if math.isfinite(t.value) and t.value != 0
                else math.nan,
                "scale": t.scale,
                "weight": t.weight,
                "residual": target_residual(t, m, missing),
                "met": _met(t, m),
                "description": t.description,
            }
        )
    return pd.DataFrame(rows)


def _met(t: Target, m: float) -> str:
    """``yes``/``no`` for a mode statement (:meth:`Target.inside`), ``no value`` for NaN."""
    if not math.isfinite(m):
        return "no value"
    if t.kind == "mode":
        return "yes" if t.inside(m) else "no"
    return ""


def _holdout_values(q: ModelQuantities | None, targets: Sequence[Target]) -> list[float]:
    return [math.nan if q is None else q.crosspoints.get(t.key, math.nan) for t in targets]


def holdout_table(
    targets: Sequence[Target], columns: Mapping[str, ModelQuantities | None]
) -> pd.DataFrame:
    """Held-out cross points: published and each set's prediction, with errors.

    For each set: value, error (model - published), relative error, whether
    the sign matches, and the 25 % criterion where ``|published| > 0.3 m``.
    """
    rows = []
    for t in targets:
        mode, view, plane, speed = t.key.split("/")
        rows.append({"mode": mode, "view": view, "plane": plane, "speed_mps": float(speed),
                     "published_m": t.value})  # fmt: skip
    table = pd.DataFrame(rows)
    for name, q in columns.items():
        vals = np.array(_holdout_values(q, targets))
        table[f"{name}_m"] = vals
        table[f"{name}_error_m"] = vals - table["published_m"]
        table[f"{name}_relative_error"] = (vals - table["published_m"]) / table[
            "published_m"
        ].abs()
        table[f"{name}_sign_ok"] = np.sign(vals) == np.sign(table["published_m"])
        within = np.abs(table[f"{name}_relative_error"]) <= HOLDOUT_WITHIN_FRACTION
        large = table["published_m"].abs() > HOLDOUT_LARGE_M
        table[f"{name}_within_25pct"] = np.where(large, within, pd.NA)
    trend = {}
    for name in columns:
        for (mode, plane), g in table.groupby(["mode", "plane"]):
            g = g.sort_values("speed_mps")
            pub = np.sign(np.diff(g["published_m"].to_numpy()))
            mod = np.sign(np.diff(g[f"{name}_m"].to_numpy()))
            trend[(name, mode, plane)] = (
                "".join("+" if s > 0 else "-" for s in mod),
                bool(np.all(pub == mod)),
            )
    for name in columns:
        table[f"{name}_trend_ok"] = [trend[(name, m, p)][1] for m, p in
                                     zip(table["mode"], table["plane"], strict=True)]  # fmt: skip
    table["published_trend"] = [
        "".join(
            "+" if s > 0 else "-"
            for s in np.sign(np.diff(table[(table["mode"] == m) & (table["plane"] == p)]
                                     .sort_values("speed_mps")["published_m"].to_numpy()))
        )
        for m, p in zip(table["mode"], table["plane"], strict=True)
    ]  # fmt: skip
    return table


def sensitivity_table(
    problem: CalibrationProblem,
    fitted: np.ndarray,
    targets: Sequence[Target],
    rel_step: float = 1e-3,
) -> pd.DataFrame:
    """d cross point / d parameter at the fitted set (central differences).

    Columns: target, role, parameter, derivative (m per parameter unit),
    ``normalised_m`` = derivative x (upper - lower) (m over the whole bound
    range) and ``elasticity`` = derivative x p / crosspoint.
    """
    specs = problem.settings.parameters
    cp_targets = [t for t in targets if t.kind in ("crosspoint", "slope", "axis")]
    base_q = problem.quantities(fitted)

    def read(q: ModelQuantities) -> dict[str, float]:
        model = model_values(q, cp_targets, problem.modes_table)
        vals = dict(zip([t.key for t in cp_targets], model, strict=True))
        vals.update(q.phases)
        return vals

    roles = {t.key: t.role for t in cp_targets}
    v0 = read(base_q)
    rows = []
    for j, s in enumerate(specs):
        h = rel_step * (s.upper - s.lower)
        lo, hi = fitted.copy(), fitted.copy()
        lo[j] = max(s.lower, fitted[j] - h)
        hi[j] = min(s.upper, fitted[j] + h)
        try:
            v_lo, v_hi = read(problem.quantities(lo)), read(problem.quantities(hi))
        except EVALUATION_ERRORS:  # a step out of the valid sets (no trim, invalid bodies)
            v_lo = v_hi = {}
        for key, c0 in v0.items():
            der = (v_hi.get(key, math.nan) - v_lo.get(key, math.nan)) / (hi[j] - lo[j])
            rows.append(
                {
                    "target": key,
                    "role": roles.get(key, "diagnostic"),
                    "parameter": s.name,
                    "derivative": der,
                    "normalised_m": der * (s.upper - s.lower),
                    "elasticity": der * fitted[j] / c0 if c0 and fitted[j] else math.nan,
                }
            )
    return pd.DataFrame(rows)


def statement_levers(
    problem: CalibrationProblem, fitted: np.ndarray, step: float = 0.1
) -> pd.DataFrame:
    """What each fitted parameter does to every mode statement: finite steps from a point.

    Each parameter is moved by ``-step`` and ``+step`` of its bound range (in the
    optimiser's unit coordinates, so log-scaled parameters move by a factor),
    clipped to the bounds; a step that cannot move (a parameter at its bound) is
    skipped. The steps are finite, not derivatives: mode naming and the
    real/complex transitions make the statements piecewise smooth. This is the
    evidence the report gives for a statement the fit does not meet: whether a
    parameter moves it towards its interval, and what the same step does to the
    statements that are met.

    Returns
    -------
    pandas.DataFrame
        Columns ``statement, parameter, direction (-1/+1), parameter_value,
        model_value, fitted_value, change, met, met_at_fit, cost`` (the training
        cost after the step); a failed evaluation gives NaN values.
    """
    specs = problem.settings.parameters
    u_fit = np.array([sp.to_unit(v) for sp, v in zip(specs, fitted, strict=True)])
    modes, base, _ = problem.statements_and_cost(fitted)
    rows = []
    for j, sp in enumerate(specs):
        for direction in (-1, 1):
            u_j = float(np.clip(u_fit[j] + direction * step, 0.0, 1.0))
            if abs(u_j - u_fit[j]) < 1e-9:
                continue
            values = fitted.copy()
            values[j] = sp.from_unit(u_j)
            _, new, cost = problem.statements_and_cost(values)
            for t, m0, m in zip(modes, base, new, strict=True):
                rows.append(
                    {
                        "statement": t.key,
                        "parameter": sp.name,
                        "direction": direction,
                        "parameter_value": values[j],
                        "model_value": m,
                        "fitted_value": m0,
                        "change": m - m0,
                        "met": t.inside(m),
                        "met_at_fit": t.inside(m0),
                        "cost": cost,
                    }
                )
    return pd.DataFrame(rows)


def parameter_scans(problem: CalibrationProblem, fitted: np.ndarray) -> pd.DataFrame:
    """Mode statements and weave/wobble top-view slopes along each configured scan.

    Each scan (``scans:`` in the settings) moves one fitted parameter over its
    whole bound range (evenly in the optimiser's unit coordinates) with the
    others at their calibrated values.

    Returns
    -------
    pandas.DataFrame
        Long form: ``parameter, value, quantity, model_value, met`` (``met`` empty
        for the slopes), the quantities being the statement ids and
        ``<mode>/top/slope/<speed>``.
    """
    specs = problem.settings.parameters
    names = [sp.name for sp in specs]
    modes = [t for t in problem.settings.train() if t.kind in ("mode", "slope", "axis")]
    rows = []
    for name, points in problem.settings.scans:
        j = names.index(name)
        for u in np.linspace(0.0, 1.0, points):
            values = np.array(fitted, dtype=float)
            values[j] = specs[j].from_unit(float(u))
            try:
                q = problem.quantities(values)
                model = model_values(q, modes, problem.modes_table)
            except EVALUATION_ERRORS:
                model = np.full(len(modes), math.nan)
            for t, m in zip(modes, model, strict=True):
                rows.append(
                    {
                        "parameter": name,
                        "value": values[j],
                        "quantity": t.key,
                        "model_value": m,
                        "met": _met(t, m) if t.kind == "mode" else "",
                    }
                )
    return pd.DataFrame(rows, columns=["parameter", "value", "quantity", "model_value", "met"])
