"""The calibration run: bounded least squares, repair, verification, evidence; the files.

:func:`calibrate` fits the free parameters of the base set to the training
targets (:func:`scipy.optimize.least_squares` on unit coordinates, no random
numbers, on the fit's coarse speed grid), repairs the mode statements the
optimum leaves outside their intervals or short of their margins
(:func:`mozzi.calibration.repair.repair_statements`), judges the statements on
the speed grid the calibrated set is analysed on
(:mod:`mozzi.calibration.verification`, repairing again while one is short of
its margin there: :func:`repair_and_verify`), evaluates the calibrated set,
the uncalibrated one and the comparison sets, and computes every output
table. It writes nothing: :func:`write_outputs` writes the files of
:data:`OUTPUT_FILES` from the finished result, so a failed run leaves no
partial set of outputs.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml
from scipy.optimize import least_squares

from mozzi.calibration.criteria import AT_BOUND_FRACTION
from mozzi.calibration.diagnostics import (
    holdout_table,
    parameter_scans,
    sensitivity_table,
    statement_levers,
    target_table,
)
from mozzi.calibration.overlay import clip_to_bounds, initial_values, overlay_text
from mozzi.calibration.problem import CalibrationProblem, model_values
from mozzi.calibration.quantities import ModelQuantities, evaluate_parameters
from mozzi.calibration.repair import RepairMove, repair_statements
from mozzi.calibration.settings import CalibrationSettings, ParameterSpec, load_settings
from mozzi.calibration.verification import (
    grid_margins,
    residuals_with_verdicts,
    statement_sweep,
    verdict_summary,
    verify_statements,
)
from mozzi.outputs import write_json, write_table, write_text
from mozzi.parameters import ParameterError, load_parameters
from mozzi.trim import TrimError

#: Output file names inside the output directory (:func:`write_outputs`).
OUTPUT_FILES: tuple[str, ...] = (
    "paper250_calibrated.yaml",
    "calibration_parameters.csv",
    "calibration_residuals.csv",
    "calibration_sensitivity.csv",
    "calibration_levers.csv",
    "calibration_scans.csv",
    "holdout_comparison.csv",
    "calibration_summary.json",
)


@dataclass
class CalibrationResult:
    """Outcome of :func:`calibrate` (all SI units): the values and every output, unwritten.

    ``initial`` is the start of each parameter (the base set's value clipped into
    its bounds, or the settings' ``start``), ``least_squares`` the optimum,
    ``fitted`` the value after the repair. ``parameters``, ``residuals``,
    ``sensitivity``, ``levers``, ``scans`` and ``holdout`` are the tables of
    :data:`OUTPUT_FILES`,
    ``overlay`` the calibrated overlay (YAML text) and ``summary`` the
    document of ``calibration_summary.json``.
    """

    initial: np.ndarray
    least_squares: np.ndarray
    fitted: np.ndarray
    parameters: pd.DataFrame
    residuals: pd.DataFrame
    sensitivity: pd.DataFrame
    levers: pd.DataFrame
    scans: pd.DataFrame
    holdout: pd.DataFrame
    overlay: str
    summary: dict[str, Any]
    moves: list[RepairMove] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def names(self) -> list[str]:
        """Names of the free parameters, in the settings' order."""
        return [str(n) for n in self.parameters["name"]]

    @property
    def lower(self) -> np.ndarray:
        """Lower bounds of the free parameters."""
        return self.parameters["lower"].to_numpy(dtype=float)

    @property
    def upper(self) -> np.ndarray:
        """Upper bounds of the free parameters."""
        return self.parameters["upper"].to_numpy(dtype=float)

    @property
    def cost_initial(self) -> float:
        """Training cost (half the sum of squared residuals) at the start."""
        return float(self.summary["cost_initial"])

    @property
    def cost_final(self) -> float:
        """Training cost at the result (after the repair)."""
        return float(self.summary["cost_final_linear"])

    @property
    def nfev(self) -> int:
        """Residual evaluations the least squares made."""
        return int(self.summary["nfev"])

    @property
    def status(self) -> int:
        """``scipy.optimize.least_squares`` status."""
        return int(self.summary["status"])

    @property
    def message(self) -> str:
        """``scipy.optimize.least_squares`` message."""
        return str(self.summary["message"])


def bound_position(
    fitted: Sequence[float] | np.ndarray,
    lower: Sequence[float] | np.ndarray,
    upper: Sequence[float] | np.ndarray,
) -> list[str]:
    """``"lower"``/``"upper"`` within :data:`AT_BOUND_FRACTION` of a bound, else ``""``."""
    f, lo, hi = (np.asarray(a, dtype=float) for a in (fitted, lower, upper))
    frac = (f - lo) / (hi - lo)
    return [
        "lower" if x <= AT_BOUND_FRACTION else "upper" if x >= 1 - AT_BOUND_FRACTION else ""
        for x in frac
    ]


def parameter_table(
    specs: Sequence[ParameterSpec],
    initial: np.ndarray,
    least_squares_values: np.ndarray,
    fitted: np.ndarray,
) -> pd.DataFrame:
    """``calibration_parameters.csv``: start, least-squares and final value, bounds, sources.

    ``start_source`` is "base file", or why the settings give the start instead.
    """
    lower = np.array([s.lower for s in specs])
    upper = np.array([s.upper for s in specs])
    return pd.DataFrame(
        {
            "name": [s.name for s in specs],
            "initial": initial,
            "fitted": fitted,
            "least_squares": least_squares_values,
            "lower": [s.lower for s in specs],
            "upper": [s.upper for s in specs],
            "scale": [s.scale for s in specs],
            "at_bound": bound_position(fitted, lower, upper),
            "bound_source": [s.bound_source for s in specs],
            "start_source": [s.start_source or "base file" for s in specs],
        }
    )


def _optimiser_options(
    optimiser: Mapping[str, Any], max_nfev: int | None
) -> tuple[dict[str, Any], int, dict[str, Any]]:
    """``least_squares`` keyword arguments, the recorded seed and the repair settings."""
    opt = dict(optimiser)
    seed = int(opt.pop("seed", 0))  # recorded only: the fit draws no random numbers
    if max_nfev is not None:
        opt["max_nfev"] = max_nfev
    repair_cfg = dict(opt.pop("repair", None) or {})
    return opt, seed, repair_cfg


@dataclass
class RepairOutcome:
    """Outcome of :func:`repair_and_verify`."""

    values: np.ndarray
    levers: pd.DataFrame
    moves: list[RepairMove]
    verified: pd.DataFrame
    margins: list[float]
    checks: int


def repair_and_verify(
    problem: CalibrationProblem,
    fitted: np.ndarray,
    repair_cfg: Mapping[str, Any],
    verify: Callable[[np.ndarray], pd.DataFrame],
    *,
    repair: bool,
    sensitivity: bool,
) -> RepairOutcome:
    """Repair on the fit's grid until the statements keep their margins on the analysis grid.

    Each check runs :func:`repair_statements` on the fit's grid, then
    ``verify`` (the statements on the analysis grid, a
    :func:`~mozzi.calibration.verification.verify_statements` table). While a
    statement is short of its margin there, the next check asks the fit's grid
    for the margin plus what it shows and the analysis grid does not
    (:func:`~mozzi.calibration.verification.grid_margins`). It stops when every
    statement keeps its margin, a check takes no step, after ``grid_checks``
    checks or ``max_moves`` steps in all. Without the repair: one verification,
    the levers of the optimum (empty without the sensitivity either).
    """
    step = float(repair_cfg.get("step", 0.1))
    max_moves = int(repair_cfg.get("max_moves", 4))
    modes = list(problem.settings.mode_statements())
    margins = [t.required_margin for t in modes]
    if not repair:
        levers = statement_levers(problem, fitted, step) if sensitivity else pd.DataFrame(
            columns=["statement", "parameter", "direction", "change"])  # fmt: skip
        return RepairOutcome(fitted, levers, [], verify(fitted), margins, 1)
    values, levers, moves = fitted, None, []
    for check in range(1, max(1, int(repair_cfg.get("grid_checks", 3))) + 1):
        values, levers, new = repair_statements(
            problem, values, step=step, max_moves=max_moves - len(moves), margins=margins,
            levers=levers,
        )  # fmt: skip
        moves += new
        verified = verify(values)
        done = bool(verified["met_with_margin"].all()) or len(moves) >= max_moves
        if done or (check > 1 and not new):
            break
        at_point = dict(zip(levers["statement"], levers["fitted_value"], strict=False))
        margins = grid_margins(modes, [at_point[t.key] for t in modes], verified)
    return RepairOutcome(values, levers, moves, verified, margins, check)


def _compared_sets(
    settings: CalibrationSettings,
    calibrated: ModelQuantities,
    uncalibrated: ModelQuantities,
    notes: list[str],
) -> dict[str, ModelQuantities | None]:
    """Quantities of the sets compared on the holdout; a set that fails is noted, None."""
    columns: dict[str, ModelQuantities | None] = {
        "calibrated": calibrated,
        "uncalibrated": uncalibrated,
    }
    for name, path in settings.comparison_sets.items():
        try:
            columns[name] = evaluate_parameters(
                load_parameters(path), settings.speeds, settings.crosspoint_speeds
            )
        except (TrimError, ParameterError) as exc:
            notes.append(f"{name}: not evaluated ({exc})")
            columns[name] = None
    return columns


def _evidence(
    problem: CalibrationProblem, fitted: np.ndarray, sensitivity: bool
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Cross-point sensitivities and parameter scans at the result (empty if not wanted)."""
    if not sensitivity:
        return (
            pd.DataFrame(columns=["target", "role", "parameter", "derivative", "normalised_m"]),
            pd.DataFrame(columns=["parameter", "value", "quantity", "model_value", "met"]),
        )
    settings = problem.settings
    targets = list(settings.train()) + list(settings.holdout())
    return sensitivity_table(problem, fitted, targets), parameter_scans(problem, fitted)


def _cost(residuals: np.ndarray) -> float:
    return 0.5 * float(np.sum(residuals**2))


def _statement_verifier(
    problem: CalibrationProblem,
    speeds: Sequence[float],
    overlay_of: Callable[[np.ndarray], str],
) -> Callable[[np.ndarray], pd.DataFrame]:
    """The statements of the set at given values, judged on ``speeds``.

    The set is the base file with the overlay text the calibration writes at
    those values, read back as the workflow reads it.
    """
    settings = problem.settings

    def verify(values: np.ndarray) -> pd.DataFrame:
        overlay = yaml.safe_load(overlay_of(values))
        params = load_parameters(problem.base_path, overlay)
        sweep = statement_sweep(params, speeds)
        return verify_statements(sweep, settings.statements, settings.mode_statements())

    return verify


@dataclass
class _LeastSquares:
    """The start of the fit and the outcome of :func:`scipy.optimize.least_squares`."""

    initial: np.ndarray
    notes: list[str]
    start_residuals: np.ndarray
    fit: Any
    options: dict[str, Any]
    seed: int
    repair: dict[str, Any]


def _least_squares(problem: CalibrationProblem, max_nfev: int | None) -> _LeastSquares:
    """Bounded least squares from the base file's values (clipped into the bounds)."""
    specs = problem.settings.parameters
    base_content = yaml.safe_load(problem.base_path.read_text())
    initial, notes = clip_to_bounds(initial_values(base_content, specs, problem.base), specs)
    u0 = np.array([s.to_unit(v) for s, v in zip(specs, initial, strict=True)])
    opt, seed, repair_cfg = _optimiser_options(problem.settings.optimiser, max_nfev)
    r0 = problem(u0)
    fit = least_squares(problem, u0, bounds=(0.0, 1.0), **opt)
    return _LeastSquares(initial, notes, r0, fit, opt, seed, repair_cfg)


def _residuals(
    settings: CalibrationSettings,
    calibrated: ModelQuantities,
    uncalibrated: ModelQuantities,
    verified: pd.DataFrame,
    verified_uncalibrated: pd.DataFrame,
) -> pd.DataFrame:
    """``calibration_residuals.csv``: every target; mode statements judged on the analysis grid.

    Cross points and slopes, and each target's residual, come from the fit's
    grid (:func:`~mozzi.calibration.diagnostics.target_table`); the mode
    statements' values and verdicts from the :func:`verify_statements` tables
    (:func:`~mozzi.calibration.verification.residuals_with_verdicts`).
    """
    targets = list(settings.train()) + list(settings.holdout())
    residuals = target_table(
        targets, model_values(calibrated, targets, settings.statements), settings.missing_residual
    )
    residuals["uncalibrated_model"] = model_values(uncalibrated, targets, settings.statements)
    return residuals_with_verdicts(residuals, verified, verified_uncalibrated)


def _summary(
    base_path: Path,
    settings_path: str | Path,
    problem: CalibrationProblem,
    ls: _LeastSquares,
    final_residuals: np.ndarray,
    repair: bool,
    done: RepairOutcome,
    uncalibrated: pd.DataFrame,
    speeds: Sequence[float],
) -> dict[str, Any]:
    """The document of ``calibration_summary.json``."""
    settings = problem.settings
    return {
        "base": str(base_path),
        "settings": str(settings_path),
        "optimiser": dict(settings.optimiser),
        "max_nfev_used": ls.options.get("max_nfev"),
        "seed": ls.seed,
        "cost_initial": _cost(ls.start_residuals),
        "cost_least_squares": _cost(ls.fit.fun),
        "cost_final_linear": _cost(final_residuals),
        "repair": dict(ls.repair, enabled=repair),
        **_verdict_document(settings, done, uncalibrated, speeds),
        "nfev": int(ls.fit.nfev),
        "model_evaluations": problem.evaluations,
        "status": int(ls.fit.status),
        "message": str(ls.fit.message),
        "n_train": len(settings.train()),
        "n_holdout": len(settings.holdout()),
        "notes": ls.notes,
    }


def _verdict_document(
    settings: CalibrationSettings,
    done: RepairOutcome,
    uncalibrated: pd.DataFrame,
    speeds: Sequence[float],
) -> dict[str, Any]:
    """The summary's repair steps, the margins asked of the fit's grid and the verdicts."""
    return {
        "repair_moves": [dataclasses.asdict(m) for m in done.moves],
        "repair_margins": {
            t.key: m for t, m in zip(settings.mode_statements(), done.margins, strict=True)
        },
        "grid_checks": done.checks,
        "statements": verdict_summary(done.verified, speeds),
        "uncalibrated_statements": verdict_summary(uncalibrated, speeds),
    }


def calibrate(
    base_path: str | Path,
    settings_path: str | Path,
    *,
    speeds: Sequence[float] | None = None,
    max_nfev: int | None = None,
    sensitivity: bool = True,
    repair: bool = True,
) -> CalibrationResult:
    """Fit the free parameters of a set to the training targets; compute every output.

    Parameters
    ----------
    base_path : path
        Base parameter file (``params/paper250.yaml``).
    settings_path : path
        ``config/calibration.yaml``; the files it names are read relative to
        the current working directory.
    speeds : sequence of float, optional
        Speed grid (m/s) of the calibrated set's analysis, on which the mode
        statements are judged and the repair checked (the workflow's
        ``speeds``); default: the fit's own grid (``sweep`` of the settings).
    max_nfev : int, optional
        Overrides the optimiser's evaluation budget (short test runs).
    sensitivity : bool
        Whether to compute the sensitivities, the levers and the scans (empty
        tables if not; the repair computes levers regardless).
    repair : bool
        Whether to run :func:`mozzi.calibration.repair.repair_statements` after
        the least squares.

    Returns
    -------
    CalibrationResult
        Nothing is written; see :func:`write_outputs`.
    """
    base_path = Path(base_path)
    settings = load_settings(settings_path)
    problem = CalibrationProblem(base_path, settings)
    specs = settings.parameters
    grid = tuple(float(v) for v in (settings.mode_speeds if speeds is None else speeds))
    ls = _least_squares(problem, max_nfev)
    initial, notes = ls.initial, ls.notes
    least_squares_values = problem.values(ls.fit.x)

    def overlay_of(values: np.ndarray) -> str:
        return overlay_text(values, initial, specs, problem.base, settings_path)

    verify = _statement_verifier(problem, grid, overlay_of)
    done = repair_and_verify(problem, least_squares_values.copy(), ls.repair, verify,
                             repair=repair, sensitivity=sensitivity)  # fmt: skip
    fitted = done.values
    uncalibrated = verify_statements(
        statement_sweep(problem.base, grid), settings.statements, settings.mode_statements()
    )
    q_cal = problem.quantities(fitted)
    q_unc = evaluate_parameters(problem.base, settings.speeds, settings.crosspoint_speeds)
    residuals = _residuals(settings, q_cal, q_unc, done.verified, uncalibrated)
    holdout = holdout_table(settings.holdout(), _compared_sets(settings, q_cal, q_unc, notes))
    sens, scans = _evidence(problem, fitted, sensitivity)
    summary = _summary(
        base_path, settings_path, problem, ls, problem.residuals(q_cal), repair, done,
        uncalibrated, grid,
    )  # fmt: skip
    return CalibrationResult(
        initial=initial,
        least_squares=least_squares_values,
        fitted=fitted,
        parameters=parameter_table(specs, initial, least_squares_values, fitted),
        residuals=residuals,
        sensitivity=sens,
        levers=done.levers,
        scans=scans,
        holdout=holdout,
        overlay=overlay_of(fitted),
        summary=summary,
        moves=done.moves,
        notes=notes,
    )


def write_outputs(result: CalibrationResult, out_dir: str | Path) -> dict[str, Path]:
    """Write the files of :data:`OUTPUT_FILES` into ``out_dir``, each atomically.

    Returns
    -------
    dict
        Output file name -> path written.
    """
    out = Path(out_dir)
    paths = {name: out / name for name in OUTPUT_FILES}
    write_text(paths["paper250_calibrated.yaml"], result.overlay)
    tables = {
        "calibration_parameters.csv": result.parameters,
        "calibration_residuals.csv": result.residuals,
        "calibration_sensitivity.csv": result.sensitivity,
        "calibration_levers.csv": result.levers,
        "calibration_scans.csv": result.scans,
        "holdout_comparison.csv": result.holdout,
    }
    for name, table in tables.items():
        write_table(table, paths[name], "calibration")
    write_json(paths["calibration_summary.json"], result.summary, indent=2)
    return paths
