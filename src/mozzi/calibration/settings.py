"""Calibration settings: the free parameters, the targets and the optimiser options.

:func:`load_settings` reads ``config/calibration.yaml``: the free parameters of
the parameter set with their bounds (:class:`ParameterSpec`), and the targets
(:class:`Target`) built from the paper's tables: the section-2 mode statements
(``paper/published_modes.csv`` plus the extra statements of the settings), the
cross points of sections 4-5 (``paper/published_crosspoints.csv``; top views
train, front views are held out) and the top-view slopes between the saddle and
road planes.

Files named in the settings are read relative to the current working directory
(the project root when run by the workflow).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import yaml

from mozzi.axis_line import axis_line_from_top_views
from mozzi.modes.paper_comparison import (
    interval_margin,
    interval_outside,
    statement_floor,
    statement_met,
)
from mozzi.parameters import ParameterError

#: Heights (m above the road) of the transverse planes of the slope targets (section 4.1).
SLOPE_PLANES: dict[str, float] = {"saddle": 0.8, "road": 0.0}
#: Heights (m above the road) of the three transverse planes of section 4.1: the
#: saddle (0.8 m), the centre of mass (0.58 m) and the road.
TOP_PLANES: dict[str, float] = {"saddle": 0.8, "com": 0.58, "road": 0.0}
#: Quantities of the screw-axis line through the top views (:func:`crosspoint_axis`).
AXIS_QUANTITIES: tuple[str, ...] = ("tilt", "road_x")


@dataclass(frozen=True)
class ParameterSpec:
    """One free parameter: dotted leaf, bounds (SI) and where the bounds come from.

    The optimiser works on a unit coordinate per parameter, mapped linearly or
    logarithmically (``scale``) onto ``[lower, upper]``. ``start`` (optional, with
    ``start_source`` saying why) replaces the base set's value as the start of the
    fit, for a parameter whose base value lies where no valid set exists.
    """

    name: str
    lower: float
    upper: float
    scale: str = "linear"
    bound_source: str = ""
    start: float | None = None
    start_source: str = ""

    def to_unit(self, value: float) -> float:
        """Map a physical value onto [0, 1] (linear or logarithmic)."""
        if self.scale == "log":
            return math.log(value / self.lower) / math.log(self.upper / self.lower)
        return (value - self.lower) / (self.upper - self.lower)

    def from_unit(self, u: float) -> float:
        """Map a unit-interval coordinate back to the physical value."""
        if self.scale == "log":
            return self.lower * (self.upper / self.lower) ** u
        return self.lower + u * (self.upper - self.lower)


@dataclass(frozen=True)
class Target:
    """One calibration target (a mode statement, a cross point or a top-view slope).

    ``role`` is ``"train"`` (in the residual) or ``"holdout"`` (reported only).
    ``kind`` is ``"mode"``, ``"crosspoint"``, ``"slope"`` or ``"axis"``; ``key``
    identifies the model quantity (statement id, ``mode/view/plane/speed``,
    ``mode/top/slope/speed``, or ``mode/top/tilt/speed`` and
    ``mode/top/road_x/speed`` of the screw-axis line). ``value`` may be NaN for interval-only
    statements; ``lower``/``upper`` may be infinite. ``required_margin`` is the
    distance a mode statement must keep inside its interval, ``floor`` the
    least value its quantity can take
    (:func:`mozzi.modes.paper_comparison.statement_floor`); the verdicts are
    those of :func:`mozzi.modes.paper_comparison.statement_met`.
    """

    key: str
    kind: str
    role: str
    value: float
    lower: float
    upper: float
    scale: float
    weight: float
    description: str = ""
    saturation_length: float = 1.0
    required_margin: float = 0.0
    floor: float = -math.inf

    def outside(self, model: float, margin: float = 0.0) -> float:
        """Signed distance of ``model`` outside the interval less ``margin``: + above, - below.

        0 inside (:func:`mozzi.modes.paper_comparison.interval_outside`).
        """
        return interval_outside(model, self.lower, self.upper, margin, self.floor)

    def inside(self, model: float, margin: float = 0.0) -> bool:
        """``model`` is a number at least ``margin`` inside the interval (the statement is met)."""
        return statement_met(model, self.lower, self.upper, margin, self.floor)

    def margin(self, model: float) -> float:
        """Distance of ``model`` inside the interval, negative outside.

        :func:`mozzi.modes.paper_comparison.interval_margin`.
        """
        return interval_margin(model, self.lower, self.upper, self.floor)


@dataclass(frozen=True)
class CalibrationSettings:
    """Everything in ``config/calibration.yaml`` (see that file for meanings).

    ``statements`` is the table of mode statements (published plus extra), one
    row per statement id; ``comparison_sets`` maps a set name to its parameter
    file, checked to exist; ``scans`` lists (fitted parameter, number of points).
    """

    parameters: tuple[ParameterSpec, ...]
    mode_speeds: tuple[float, ...]
    crosspoint_speeds: tuple[float, ...]
    targets: tuple[Target, ...]
    optimiser: Mapping[str, Any]
    missing_residual: float = 20.0
    comparison_sets: Mapping[str, str] = field(default_factory=dict)
    statements: pd.DataFrame = field(default_factory=pd.DataFrame)
    scans: tuple[tuple[str, int], ...] = ()

    @property
    def speeds(self) -> tuple[float, ...]:
        """Union of the mode and cross-point speeds, increasing."""
        return tuple(sorted(set(self.mode_speeds) | set(self.crosspoint_speeds)))

    def train(self) -> tuple[Target, ...]:
        """Targets that enter the residual."""
        return tuple(t for t in self.targets if t.role == "train")

    def holdout(self) -> tuple[Target, ...]:
        """Targets reported but never fitted."""
        return tuple(t for t in self.targets if t.role == "holdout")

    def mode_statements(self) -> tuple[Target, ...]:
        """The training mode statements (section 2 plus the extra statements)."""
        return tuple(t for t in self.train() if t.kind == "mode")


def _bound(x: object, default: float) -> float:
    return float(x) if x is not None and pd.notna(x) else default


def crosspoint_key(mode: str, view: str, plane: str, speed: float) -> str:
    """Key of a cross-point target, e.g. ``weave/top/saddle/10``."""
    return f"{mode}/{view}/{plane}/{speed:g}"


def slope_key(mode: str, speed: float) -> str:
    """Key of a top-view slope target, e.g. ``weave/top/slope/30``."""
    return f"{mode}/top/slope/{speed:g}"


def crosspoint_slope(values: Mapping[str, float], mode: str, speed: float) -> float:
    """``d x_cross / d z`` (SAE z, down) between the saddle and road top-view cross points.

    Equals ``omega_x / omega_z`` when the centre crosses ``y = 0`` (eq. 14):
    the roll rate over the yaw rate at the crossing.
    """
    hi = values.get(crosspoint_key(mode, "top", "saddle", speed), math.nan)
    lo = values.get(crosspoint_key(mode, "top", "road", speed), math.nan)
    return (hi - lo) / (-(SLOPE_PLANES["saddle"] - SLOPE_PLANES["road"]))


def axis_key(mode: str, quantity: str, speed: float) -> str:
    """Key of a screw-axis line target, e.g. ``weave/top/tilt/30``."""
    return f"{mode}/top/{quantity}/{speed:g}"


def crosspoint_axis(values: Mapping[str, float], mode: str, speed: float) -> dict[str, float]:
    """Tilt (deg) and road crossing x (m) of the screw axis through the top-view cross points.

    The top-view cross points of one mode and speed lie on the screw axis of the
    instant the saddle crosses ``y = 0`` (sections 4.1, 5.1); the least-squares
    line through the three planes of :data:`TOP_PLANES`
    (:func:`mozzi.axis_line.axis_line_from_top_views`) gives ``tilt`` =
    ``atan(dx/dh)`` from the vertical (positive leaning forward) and ``road_x``,
    its crossing of the road ahead of the rear contact. NaN without two planes.
    """
    heights, xs = [], []
    for plane, h in TOP_PLANES.items():
        x = values.get(crosspoint_key(mode, "top", plane, speed), math.nan)
        if math.isfinite(x):
            heights.append(h)
            xs.append(x)
    if len(heights) < 2:
        return {"tilt": math.nan, "road_x": math.nan}
    line = axis_line_from_top_views(heights, xs)
    return {"tilt": math.degrees(math.atan(line.slope)), "road_x": line.road_x}


def required_margin(
    key: str, lower: float, upper: float, floor: float, cfg: Mapping[str, Any]
) -> float:
    """The margin a statement must keep inside its interval (``targets.modes`` settings).

    ``cfg['margins'][key]`` if given, else ``cfg['margin_fraction']`` of the
    interval width. A one-sided interval has no width: its margin must be
    given. The margin must leave part of the interval (a lower bound at
    ``floor`` takes none).

    Raises
    ------
    ValueError
        If a one-sided statement has no margin, a margin is negative, or the
        margin leaves nothing of the interval.
    """
    margins = cfg.get("margins", {}) or {}
    width = upper - lower
    if key in margins:
        margin = float(margins[key])
    elif math.isfinite(width):
        margin = float(cfg.get("margin_fraction", 0.0)) * width
    else:
        raise ValueError(f"targets.modes.margins: {key}: one-sided interval needs a margin")
    sides = 2.0 if lower > floor else 1.0
    if margin < 0 or (math.isfinite(width) and sides * margin >= width):
        raise ValueError(
            f"targets.modes.margins: {key}: margin {margin:g} does not fit [{lower:g}, {upper:g}]"
        )
    return margin


def mode_targets(table: pd.DataFrame, cfg: Mapping[str, Any]) -> list[Target]:
    """Training targets from the section-2 statements (``published_modes.csv``).

    Scale: ``cfg['scales'][id]``, else half the interval width, else 1. Margin:
    :func:`required_margin`.
    """
    weights = cfg.get("weights", {}) or {}
    scales = cfg.get("scales", {}) or {}
    out = []
    for row in table.itertuples(index=False):
        lo, hi = _bound(row.lower, -math.inf), _bound(row.upper, math.inf)
        if row.id in scales:
            scale = float(scales[row.id])
        elif math.isfinite(lo) and math.isfinite(hi) and hi > lo:
            scale = 0.5 * (hi - lo)
        else:
            scale = 1.0
        floor = statement_floor(str(row.quantity), str(row.statistic))
        out.append(
            Target(
                key=str(row.id),
                kind="mode",
                role="train",
                value=_bound(row.value, math.nan),
                lower=lo,
                upper=hi,
                scale=scale,
                weight=float(weights.get(row.id, cfg.get("default_weight", 1.0))),
                description=f"section {row.section}: {row.statement}",
                required_margin=required_margin(str(row.id), lo, hi, floor, cfg),
                floor=floor,
            )
        )
    return out


def crosspoint_targets(table: pd.DataFrame, cfg: Mapping[str, Any]) -> list[Target]:
    """Cross-point targets: ``train_views`` train, ``holdout_views`` holdout."""
    train = set(cfg.get("train_views", ["top"]))
    holdout = set(cfg.get("holdout_views", ["front"]))
    if train & holdout:
        raise ValueError(f"views both trained and held out: {sorted(train & holdout)}")
    scale = float(cfg.get("scale_m", 0.05))
    out = []
    for row in table.itertuples(index=False):
        if row.view in train:
            role = "train"
        elif row.view in holdout:
            role = "holdout"
        else:
            continue
        out.append(
            Target(
                key=crosspoint_key(row.mode, row.view, row.plane, float(row.speed_mps)),
                kind="crosspoint",
                role=role,
                value=float(row.value_m),
                lower=-math.inf,
                upper=math.inf,
                scale=scale,
                weight=float(cfg.get("default_weight", 1.0)),
                description=f"section {row.section}, figure {row.figure}",
                saturation_length=float(cfg.get("saturation_length_m", 1.0)),
            )
        )
    return out


def _top_view_values(table: pd.DataFrame) -> dict[str, float]:
    """The top-view (training) cross points of a published table by their target key."""
    return {
        crosspoint_key(r.mode, r.view, r.plane, float(r.speed_mps)): float(r.value_m)
        for r in table.itertuples(index=False)
        if r.view == "top"
    }


def slope_targets(table: pd.DataFrame, cfg: Mapping[str, Any]) -> list[Target]:
    """Training targets on the top-view slope (``cfg['slope']``: modes, scale, weight).

    Built from the *top-view* (training) cross points only, so the holdout stays out.
    """
    scfg = cfg.get("slope") or {}
    if not scfg or "top" not in set(cfg.get("train_views", ["top"])):
        return []
    top = _top_view_values(table)
    out = []
    for mode in scfg.get("modes", ["weave"]):
        for speed in sorted({float(s) for s in table["speed_mps"]}):
            value = crosspoint_slope(top, mode, speed)
            if not math.isfinite(value):
                continue
            out.append(
                Target(
                    key=slope_key(mode, speed),
                    kind="slope",
                    role="train",
                    value=value,
                    lower=-math.inf,
                    upper=math.inf,
                    scale=float(scfg.get("scale", 0.1)),
                    weight=float(scfg.get("weight", 1.0)),
                    description="section 4.1/5.1: (saddle - road) top-view cross point / height",
                    saturation_length=float(scfg.get("saturation_length", 1.0)),
                )
            )
    return out


def axis_targets(table: pd.DataFrame, cfg: Mapping[str, Any]) -> list[Target]:
    """Training targets on the screw-axis line through the top views (``cfg['axis']``).

    Per mode and speed the tilt (deg) and the road crossing (m) of
    :func:`crosspoint_axis`, from the *top-view* (training) cross points only.
    ``cfg['axis']``: ``modes``, ``tilt_scale_deg``, ``road_scale_m``, ``weight``
    and the saturation lengths ``tilt_saturation_deg``, ``road_saturation_m``.
    """
    acfg = cfg.get("axis") or {}
    if not acfg or "top" not in set(cfg.get("train_views", ["top"])):
        return []
    top = _top_view_values(table)
    scales = {"tilt": float(acfg.get("tilt_scale_deg", 1.0)),
              "road_x": float(acfg.get("road_scale_m", 0.01))}  # fmt: skip
    lengths = {"tilt": float(acfg.get("tilt_saturation_deg", 20.0)),
               "road_x": float(acfg.get("road_saturation_m", 0.25))}  # fmt: skip
    out = []
    for mode in acfg.get("modes", ["weave", "wobble"]):
        for speed in sorted({float(s) for s in table["speed_mps"]}):
            line = crosspoint_axis(top, mode, speed)
            for quantity in AXIS_QUANTITIES:
                if not math.isfinite(line[quantity]):
                    continue
                out.append(
                    Target(
                        key=axis_key(mode, quantity, speed),
                        kind="axis",
                        role="train",
                        value=line[quantity],
                        lower=-math.inf,
                        upper=math.inf,
                        scale=scales[quantity],
                        weight=float(acfg.get("weight", 1.0)),
                        description="section 4.1/5.1: screw-axis line through the three "
                        f"top-view planes, {'tilt (deg)' if quantity == 'tilt' else 'road x (m)'}",
                        saturation_length=lengths[quantity],
                    )
                )
    return out


def data_file(settings_path: str | Path, field_name: str, name: str | Path) -> Path:
    """A file named in the settings, relative to the current working directory.

    Raises
    ------
    ParameterError
        ``<settings>: <field>: no file <path>`` if there is no such file.
    """
    path = Path(name)
    if not path.is_file():
        raise ParameterError([f"{settings_path}: {field_name}: no file {path}"])
    return path


def load_settings(path: str | Path) -> CalibrationSettings:
    """Read and check ``config/calibration.yaml``.

    Raises
    ------
    ValueError
        If a bound pair is empty or reversed, a scale is unknown, a log
        parameter has a non-positive lower bound, or a statement margin is
        missing, unknown or does not fit its interval (:func:`required_margin`).
    ParameterError
        If a target table or a comparison set named in the settings is not a
        file (relative paths are taken from the current working directory).
    """
    cfg = yaml.safe_load(Path(path).read_text())
    specs = _parameter_specs(cfg["parameters"], path)
    tcfg = cfg.get("targets", {})
    mcfg, ccfg = tcfg.get("modes", {}), tcfg.get("crosspoints", {})
    modes = _statements(mcfg, path)
    unknown = set(mcfg.get("margins") or {}) - set(modes["id"])
    if unknown:
        raise ValueError(f"{path}: targets.modes.margins: unknown statements {sorted(unknown)}")
    cps_file = data_file(
        path, "targets.crosspoints.file", ccfg.get("file", "paper/published_crosspoints.csv")
    )
    cps = pd.read_csv(cps_file, dtype={"section": str})
    targets = (
        mode_targets(modes, mcfg)
        + crosspoint_targets(cps, ccfg)
        + slope_targets(cps, ccfg)
        + axis_targets(cps, ccfg)
    )
    comparison_sets = {
        str(name): str(data_file(path, f"comparison_sets.{name}", file))
        for name, file in (cfg.get("comparison_sets", {}) or {}).items()
    }
    grid = cfg.get("sweep")
    if grid:
        mode_speeds = np.arange(grid["start"], grid["stop"] + 0.5 * grid["step"], grid["step"])
    else:
        mode_speeds = np.asarray(cfg.get("mode_speeds", [5, 10, 20, 30, 40, 50]), dtype=float)
    return CalibrationSettings(
        parameters=tuple(specs),
        mode_speeds=tuple(float(round(v, 9)) for v in mode_speeds),
        crosspoint_speeds=tuple(float(v) for v in cfg.get("crosspoint_speeds", [10, 30, 50])),
        targets=tuple(targets),
        optimiser=dict(cfg.get("optimiser", {})),
        missing_residual=float(ccfg.get("missing_residual", 20.0)),
        comparison_sets=comparison_sets,
        statements=modes,
        scans=_scans(cfg.get("scans") or [], specs, path),
    )


def _parameter_specs(items: Sequence[Mapping[str, Any]], path: str | Path) -> list[ParameterSpec]:
    """``parameters:`` entries as checked :class:`ParameterSpec` (see :func:`load_settings`)."""
    specs = []
    for item in items:
        spec = ParameterSpec(
            name=str(item["name"]),
            lower=float(item["lower"]),
            upper=float(item["upper"]),
            scale=str(item.get("scale", "linear")),
            bound_source=str(item.get("bound_source", "")).strip(),
            start=None if item.get("start") is None else float(item["start"]),
            start_source=str(item.get("start_source", "")).strip(),
        )
        if spec.start is not None and not (spec.lower <= spec.start <= spec.upper
                                           and spec.start_source):  # fmt: skip
            raise ValueError(
                f"{path}: {spec.name}: start {spec.start} must lie in the bounds and have a "
                "start_source"
            )
        if not spec.lower < spec.upper:
            raise ValueError(f"{path}: {spec.name}: lower {spec.lower} >= upper {spec.upper}")
        if spec.scale not in ("linear", "log"):
            raise ValueError(f"{path}: {spec.name}: unknown scale {spec.scale!r}")
        if spec.scale == "log" and spec.lower <= 0:
            raise ValueError(f"{path}: {spec.name}: log scale needs lower > 0")
        specs.append(spec)
    return specs


def _statements(mcfg: Mapping[str, Any], path: str | Path) -> pd.DataFrame:
    """The published mode statements followed by the settings' ``extra_statements``."""
    modes_file = data_file(
        path, "targets.modes.file", mcfg.get("file", "paper/published_modes.csv")
    )
    modes = pd.read_csv(modes_file)
    extra = mcfg.get("extra_statements") or []
    if extra:
        clash = set(modes["id"]) & {e["id"] for e in extra}
        if clash:
            raise ValueError(f"{path}: extra statements reuse published ids {sorted(clash)}")
        modes = pd.concat([modes, pd.DataFrame(extra)], ignore_index=True)
    return modes


def _scans(
    items: Sequence[Mapping[str, Any]], specs: Sequence[ParameterSpec], path: str | Path
) -> tuple[tuple[str, int], ...]:
    """``scans:`` entries as (fitted parameter name, number of points)."""
    names = {sp.name for sp in specs}
    out = []
    for item in items:
        name, points = str(item["parameter"]), int(item.get("points", 9))
        if name not in names:
            raise ValueError(f"{path}: scans: {name!r} is not a fitted parameter")
        if points < 2:
            raise ValueError(f"{path}: scans: {name}: points must be >= 2")
        out.append((name, points))
    return tuple(out)
