"""One sample of a study, evaluated as the workflow evaluates a set.

For a parameter set: the numeric model (:func:`mozzi.dynamics.build_model`),
the trims along the study's sweep, each warm-started from the previous speed
(:func:`mozzi.trim.trim_sweep`), the linear models
(:func:`mozzi.linearise.linear_models`), the tracked and named modes
(:func:`mozzi.modes.sweep.sweep_modes`, the naming of every set's
``modes/``), the section-2 statements
(:func:`mozzi.modes.paper_comparison.compare_with_paper`, whose verdict is
:func:`~mozzi.modes.paper_comparison.statement_met`), the weave and wobble mode
shapes at the study's speeds (:func:`mozzi.modes.shapes.mode_shape`), their
cross points on the paper's six planes in closed form (eqs. 11-15,
:func:`mozzi.centrodes.analyse_modes` and
:func:`~mozzi.centrodes.crosspoints_table`, the code of the ``screw`` stage), and
per mode and speed the screw-axis line through the top-view cross points
(:func:`mozzi.axis_line.axis_line_from_top_views`): its tilt from the vertical,
``atan(dx/dh)``, and its road crossing.

A sample whose parameters are not physical, whose trim fails or whose weave or
wobble is not named at a study speed raises :class:`SampleError` with the
stage and the reason; :func:`evaluate_sample` turns it into a failure record.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from mozzi.axis_line import axis_line_from_top_views
from mozzi.centrodes import analyse_modes, crosspoints_table
from mozzi.derived import derived_quantities
from mozzi.dynamics import build_model
from mozzi.linearise import linear_models
from mozzi.modes.paper_comparison import compare_with_paper
from mozzi.modes.shapes import ModeShape, mode_shape
from mozzi.modes.sweep import ModalSweep, sweep_modes
from mozzi.parameters import ParameterError, Parameters, load_parameters
from mozzi.studies.spec import SPEED_TOL
from mozzi.trim import TrimError, trim_sweep

#: Modes of the screw-axis analysis (paper sections 4 and 5).
SCREW_MODES: tuple[str, ...] = ("weave", "wobble")
#: Modes whose roots every sample records along the sweep (the root-locus band).
LOCUS_MODES: tuple[str, ...] = ("capsize", "weave", "wobble")


class SampleError(Exception):
    """A sample that gives no result: ``stage`` (parameters, trim, eigen, naming) and why."""

    def __init__(self, stage: str, reason: str) -> None:
        super().__init__(f"{stage}: {reason}")
        self.stage = stage
        self.reason = reason


@dataclass(frozen=True)
class SampleResult:
    """The rows one sample adds to each table of the study (all empty on failure).

    ``failure`` is None for a sample that ran, else ``(stage, reason)``.
    """

    sample: int
    modes: list[dict[str, Any]] = field(default_factory=list)
    crosspoints: list[dict[str, Any]] = field(default_factory=list)
    tilts: list[dict[str, Any]] = field(default_factory=list)
    statements: list[dict[str, Any]] = field(default_factory=list)
    failure: tuple[str, str] | None = None


def _speed_index(speeds: np.ndarray, speed: float) -> int:
    k = int(np.argmin(np.abs(speeds - speed)))
    if abs(speeds[k] - speed) > SPEED_TOL:
        raise ValueError(f"{speed:g} m/s is not a speed of the sweep")
    return k


def screw_shapes(sweep: ModalSweep, speeds: Sequence[float]) -> list[ModeShape]:
    """Weave and wobble shapes at ``speeds``, scaled to the saddle's lateral motion.

    Raises
    ------
    SampleError
        ``naming``: a mode not named at a speed, or not moving the saddle laterally.
    """
    shapes = []
    for name in SCREW_MODES:
        for speed in speeds:
            k = _speed_index(sweep.speeds, speed)
            if not sweep.has_mode(name) or not sweep.mode(name).present[k]:
                raise SampleError("naming", f"no {name} named at {speed:g} m/s")
            shape = mode_shape(sweep, name, k)
            if shape.reference != "saddle_y" or abs(shape.shape["saddle_y"]) == 0.0:
                raise SampleError(
                    "naming", f"{name} at {speed:g} m/s does not move the saddle laterally"
                )
            shapes.append(shape)
    return shapes


def tilt_rows(crosspoints: pd.DataFrame) -> list[dict[str, Any]]:
    """Per mode and speed: the screw-axis line through the finite top-view cross points.

    ``tilt_deg`` = ``atan(dx/dh)`` from the vertical (positive: leaning forward),
    ``road_x_m`` its road crossing ahead of the rear contact, as the report's
    scorecard reads them from ``screw/crosspoints.csv``.
    """
    top = crosspoints[(crosspoints["view"] == "top") & np.isfinite(crosspoints["value_m"])]
    rows = []
    for (mode, speed), g in top.groupby(["mode", "speed_mps"], sort=True):
        if g["plane_position_m"].nunique() < 2:
            continue
        line = axis_line_from_top_views(-g["plane_position_m"], g["value_m"])
        rows.append(
            {
                "mode": str(mode),
                "speed_mps": float(speed),
                "tilt_deg": math.degrees(math.atan(line.slope)),
                "road_x_m": line.road_x,
                "line_residual_m": line.residual,
            }
        )
    return rows


def mode_rows(sweep: ModalSweep) -> list[dict[str, Any]]:
    """The roots of :data:`LOCUS_MODES` at every speed of the sweep where named."""
    rows = []
    for name in LOCUS_MODES:
        if not sweep.has_mode(name):
            continue
        mode = sweep.mode(name)
        zeta = mode.damping_ratio
        for k in np.flatnonzero(mode.present):
            lam = complex(mode.eigenvalue[k])
            rows.append(
                {
                    "mode": name,
                    "speed_mps": float(sweep.speeds[k]),
                    "real": lam.real,
                    "imag": lam.imag,
                    "frequency_hz": abs(lam.imag) / (2.0 * math.pi),
                    "damping_ratio": float(zeta[k]),
                }
            )
    return rows


def evaluate_parameters(
    params: Parameters,
    speeds: Sequence[float],
    sweep_speeds: Sequence[float],
    statements: pd.DataFrame,
) -> dict[str, list[dict[str, Any]]]:
    """Modes, cross points, screw-axis lines and statements of one parameter set.

    Returns
    -------
    dict
        ``modes``, ``crosspoints``, ``tilts`` and ``statements`` rows.

    Raises
    ------
    SampleError
        On a failed trim (``trim``), eigen-analysis (``eigen``) or naming (``naming``).
    """
    nm = build_model(params)
    try:
        ops = trim_sweep(nm, sweep_speeds)
    except TrimError as exc:
        raise SampleError("trim", str(exc)) from None
    try:
        sweep = sweep_modes(linear_models(nm, ops, params.name))
    except np.linalg.LinAlgError as exc:
        raise SampleError("eigen", str(exc)) from None
    shapes = screw_shapes(sweep, speeds)
    d = derived_quantities(params)
    rear_x = d.rear_contact[0]
    results = analyse_modes(
        shapes, d.saddle_point, d.centre_of_mass, rear_contact_x=rear_x, speeds=speeds,
        samples_per_cycle=0,  # closed form (eqs. 11-15): the value the screw stage writes
    )  # fmt: skip
    table = crosspoints_table(results, d.centre_of_mass, rear_contact_x=rear_x)
    cross = table[["mode", "view", "plane", "speed_mps", "value_m", "status", "plane_position_m"]]
    verdicts = compare_with_paper(sweep, statements)
    return {
        "modes": mode_rows(sweep),
        "crosspoints": cross.to_dict("records"),
        "tilts": tilt_rows(table),
        "statements": verdicts[["id", "model_value", "met", "status"]].to_dict("records"),
    }


def evaluate_sample(
    sample: int,
    base_path: str | Path,
    overlay: Mapping[str, Any],
    label: str,
    speeds: Sequence[float],
    sweep_speeds: Sequence[float],
    statements: pd.DataFrame,
) -> SampleResult:
    """One sample: its overlay merged into the base file, then :func:`evaluate_parameters`.

    ``overlay`` is the set's own overlay with the sample's leaves merged over it
    (:func:`mozzi.studies.sampling.merged_overlay`); ``label`` names it in the
    reasons of a failure. Every row is tagged with ``sample``.
    """
    try:
        params = load_parameters(base_path, overlay, overlay_label=label)
        tables = evaluate_parameters(params, speeds, sweep_speeds, statements)
    except ParameterError as exc:
        return SampleResult(sample, failure=("parameters", "; ".join(exc.problems)))
    except SampleError as exc:
        return SampleResult(sample, failure=(exc.stage, exc.reason))
    tagged = {k: [{"sample": sample, **r} for r in rows] for k, rows in tables.items()}
    return SampleResult(sample, **tagged)
