"""The least-squares problem: residuals of the training targets on unit coordinates.

:func:`target_residual` is the weighted, scaled residual of one target;
:func:`residual_vector` assembles those of the *training* targets only, so the
held-out front-view cross points never enter the fit. :class:`CalibrationProblem`
is the residual function the optimiser calls, on the unit coordinates of the
free parameters (:class:`mozzi.calibration.settings.ParameterSpec`).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from mozzi.calibration.overlay import overlay_for
from mozzi.calibration.quantities import (
    ModelQuantities,
    evaluate_parameters,
    mode_statement_value,
)
from mozzi.calibration.settings import (
    CalibrationSettings,
    Target,
    crosspoint_axis,
    crosspoint_slope,
)
from mozzi.parameters import ParameterError, Parameters, load_parameters
from mozzi.trim import TrimError

#: Residual entries given when the model cannot be evaluated (trim failure etc.).
FAILURE_RESIDUAL = 50.0
#: Errors of a parameter set the model cannot be evaluated at (no trim, an invalid
#: set, a singular system); the fit and the diagnostics treat it as a failed point.
EVALUATION_ERRORS: tuple[type[Exception], ...] = (
    TrimError,
    ParameterError,
    np.linalg.LinAlgError,
    ValueError,
)


def target_residual(target: Target, model: float, missing: float) -> float:
    """Weighted, scaled residual of one target.

    Cross point: ``w L atan((model - value) / L) / scale`` (``L`` =
    ``saturation_length``, m), which is the linear residual for errors much
    smaller than ``L`` and stays bounded when the screw axis turns parallel to
    the plane (cross point through infinity). Mode statement with a paper
    value: ``w (model - value) / scale``; interval-only: ``w``
    times the distance outside ``[lower, upper]`` over ``scale`` (0 inside).
    A missing model value (NaN) gives ``w * missing``.
    """
    if not math.isfinite(model):
        return target.weight * missing
    if target.kind in ("crosspoint", "slope", "axis"):
        # Bounded: linear for small errors, saturating at pi/2 L/scale; a cross point
        # passing through infinity (axis parallel to the plane) stays finite.
        length = target.saturation_length
        return target.weight * length * math.atan((model - target.value) / length) / target.scale
    if math.isfinite(target.value):
        return target.weight * (model - target.value) / target.scale
    below = max(0.0, target.lower - model) if math.isfinite(target.lower) else 0.0
    above = max(0.0, model - target.upper) if math.isfinite(target.upper) else 0.0
    return target.weight * (below + above) / target.scale


def model_values(
    q: ModelQuantities, targets: Sequence[Target], modes_table: pd.DataFrame
) -> np.ndarray:
    """Model value of each target, in order."""
    rows = {r.id: r for r in modes_table.itertuples(index=False)}
    out = []
    for t in targets:
        if t.kind == "mode":
            out.append(mode_statement_value(q, rows[t.key]))
        elif t.kind == "slope":
            mode, _, _, speed = t.key.split("/")
            out.append(crosspoint_slope(q.crosspoints, mode, float(speed)))
        elif t.kind == "axis":
            mode, _, quantity, speed = t.key.split("/")
            out.append(crosspoint_axis(q.crosspoints, mode, float(speed))[quantity])
        else:
            out.append(q.crosspoints.get(t.key, math.nan))
    return np.array(out, dtype=float)


def residual_vector(
    q: ModelQuantities,
    targets: Sequence[Target],
    modes_table: pd.DataFrame,
    missing: float = 20.0,
) -> np.ndarray:
    """Residuals of the *training* targets only (holdout targets are dropped here)."""
    train = [t for t in targets if t.role == "train"]
    values = model_values(q, train, modes_table)
    return np.array([target_residual(t, m, missing) for t, m in zip(train, values, strict=True)])


class CalibrationProblem:
    """The residual function on unit coordinates, counting its evaluations.

    Parameters
    ----------
    base_path : path
        Base parameter file; every trial set is it with :func:`overlay_for` merged in.
    settings : CalibrationSettings
        Free parameters, targets (``settings.statements`` gives the mode statements).
    """

    def __init__(self, base_path: str | Path, settings: CalibrationSettings) -> None:
        self.base_path = Path(base_path)
        self.settings = settings
        self.modes_table = settings.statements
        self.base = load_parameters(self.base_path)
        self.n_train = len(settings.train())
        self.evaluations = 0

    def values(self, u: np.ndarray) -> np.ndarray:
        """Physical parameter values of unit coordinates ``u``."""
        return np.array([s.from_unit(x) for s, x in zip(self.settings.parameters, u, strict=True)])

    def params(self, values: Sequence[float]) -> Parameters:
        """The parameter set at ``values`` (base file plus :func:`overlay_for`)."""
        return load_parameters(
            self.base_path, overlay_for(values, self.settings.parameters, self.base)
        )

    def quantities(self, values: Sequence[float]) -> ModelQuantities:
        """:func:`evaluate_parameters` of the set at ``values`` on the settings' speeds."""
        return evaluate_parameters(
            self.params(values), self.settings.speeds, self.settings.crosspoint_speeds
        )

    def __call__(self, u: np.ndarray) -> np.ndarray:
        """Training residuals at unit coordinates ``u`` (all FAILURE_RESIDUAL on failure)."""
        self.evaluations += 1
        try:
            q = self.quantities(self.values(u))
        except EVALUATION_ERRORS:
            return np.full(self.n_train, FAILURE_RESIDUAL)
        return self.residuals(q)

    def residuals(self, q: ModelQuantities) -> np.ndarray:
        """Training residuals of evaluated quantities (non-finite ones as FAILURE_RESIDUAL)."""
        r = residual_vector(
            q, self.settings.targets, self.modes_table, self.settings.missing_residual
        )
        return np.where(np.isfinite(r), r, FAILURE_RESIDUAL)

    def statements_and_cost(self, values: np.ndarray) -> tuple[list[Target], np.ndarray, float]:
        """Mode-statement targets, their model values and the training cost at ``values``.

        A set the model cannot be evaluated at gives NaN values and an infinite cost.
        """
        modes = list(self.settings.mode_statements())
        try:
            q = self.quantities(values)
        except EVALUATION_ERRORS:
            return modes, np.full(len(modes), math.nan), math.inf
        cost = 0.5 * float(np.sum(self.residuals(q) ** 2))
        return modes, model_values(q, modes, self.modes_table), cost
