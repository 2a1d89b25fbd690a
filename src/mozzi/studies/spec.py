"""The study file ``config/studies/<name>.yaml``: read, validated, and its parameters located.

A study names its ``base`` (an analysed set), the ``parameters`` it spreads, the
number of ``samples``, the ``sampler`` (``latin_hypercube`` or ``sobol``), the
``seed``, the cross-point ``speeds`` (absent: the workflow's centrode speeds),
the modal ``sweep`` that names the modes of each sample and the ``batch_size``
(samples per job). Each parameter is

- ``path``: a dotted leaf of the parameter file, as the overlays of
  ``params/variants/`` address it (``tyres.front.lateral.pKy1``); ``[0]`` or
  ``[1]`` after a point picks its x or its z
  (``chassis.parts.rider_upper_body.centre_of_mass[1]``); a path to a group of
  leaves (``chassis.parts.main_frame.inertia``) scales every leaf in it by one
  factor, which keeps an inertia tensor physical;
- ``distribution``: ``uniform`` with ``low`` and ``high`` (absolute) or
  ``relative_half_width`` (``base (1 +- w)``), or ``normal`` about the base
  value with ``std`` (absolute) or ``relative_std``;
- ``source``: where the spread comes from.

Every problem is reported as ``<file>: <field>: <problem>``
(:class:`mozzi.parameters.ParameterError`), all at once, before any sample runs.
"""

from __future__ import annotations

import json
import math
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

import jsonschema

from mozzi.parameters import ParameterError, read_yaml

#: Package data this module reads.
PACKAGE_DATA: tuple[str, ...] = ("schemas/study.schema.json",)
#: Default modal sweep of a sample (start, stop, step; m/s): 2.5 m/s names weave,
#: wobble and capsize as the 0.1 m/s grid of the workflow does (tests/test_studies.py).
DEFAULT_SWEEP: tuple[float, float, float] = (5.0, 50.0, 2.5)
#: Distribution fields of each distribution (one of the alternatives must be given).
DISTRIBUTION_FIELDS: dict[str, tuple[tuple[str, ...], ...]] = {
    "uniform": (("low", "high"), ("relative_half_width",)),
    "normal": (("std",), ("relative_std",)),
}
_ALL_FIELDS = {f for alts in DISTRIBUTION_FIELDS.values() for alt in alts for f in alt}
_PATH = re.compile(r"^(?P<dotted>[A-Za-z0-9_.]+?)(\[(?P<index>[01])\])?$")
#: Speeds within this distance (m/s) of a grid speed are on the grid.
SPEED_TOL = 1e-6


@dataclass(frozen=True)
class Spread:
    """One spread parameter of a study.

    Attributes
    ----------
    path : str
        As written: a dotted leaf, a point component (``...[1]``) or a group.
    distribution : str
        ``uniform`` or ``normal``.
    low, high, relative_half_width, std, relative_std : float or None
        The distribution's numbers (see the module docstring).
    source : str
        Where the spread comes from.
    field : str
        Where it is in the study file (``parameters[2]``), for messages.
    """

    path: str
    distribution: str
    low: float | None
    high: float | None
    relative_half_width: float | None
    std: float | None
    relative_std: float | None
    source: str
    field: str

    @property
    def dotted(self) -> str:
        """The dotted path without a point index."""
        return _PATH.match(self.path).group("dotted")

    @property
    def index(self) -> int | None:
        """0 (x) or 1 (z) for a point component, else None."""
        index = _PATH.match(self.path).group("index")
        return None if index is None else int(index)

    @property
    def relative(self) -> bool:
        """True if the spread is relative to the base value."""
        return self.relative_half_width is not None or self.relative_std is not None


@dataclass(frozen=True)
class StudySpec:
    """A study file, validated (attributes as in the module docstring).

    ``speeds`` is None when the file gives none (the workflow's centrode speeds
    apply); ``sweep`` is ``(start, stop, step)`` in m/s.
    """

    name: str
    path: Path
    base: str
    parameters: tuple[Spread, ...]
    samples: int
    sampler: str
    seed: int
    speeds: tuple[float, ...] | None
    sweep: tuple[float, float, float]
    batch_size: int
    description: str = ""

    @property
    def n_batches(self) -> int:
        """Number of batches (jobs) of ``batch_size`` samples."""
        return -(-self.samples // self.batch_size)

    def batch_samples(self, batch: int) -> range:
        """The sample numbers of one batch (0-based)."""
        if not 0 <= batch < self.n_batches:
            raise ValueError(f"{self.path}: batch {batch} outside 0..{self.n_batches - 1}")
        return range(batch * self.batch_size, min(self.samples, (batch + 1) * self.batch_size))


@dataclass(frozen=True)
class Target:
    """Where a spread parameter acts in the parameter content, with its base values.

    Attributes
    ----------
    kind : str
        ``leaf`` (a number), ``component`` (x or z of a point) or ``group``
        (every leaf under a mapping, scaled by one factor).
    leaves : tuple of str
        The dotted value leaves changed.
    base : tuple
        Their base values (a point for a component).
    index : int or None
        The component of a point.
    """

    kind: str
    leaves: tuple[str, ...]
    base: tuple[Any, ...]
    index: int | None = None

    @property
    def base_value(self) -> float:
        """The sampled quantity at the base: the number, the component, or 1 (a factor)."""
        if self.kind == "leaf":
            return float(self.base[0])
        if self.kind == "component":
            return float(self.base[0][self.index])
        return 1.0


def _schema() -> dict[str, Any]:
    text = resources.files("mozzi").joinpath("schemas/study.schema.json").read_text("utf-8")
    return json.loads(text)


def _where(parts: Sequence[Any]) -> str:
    out = ""
    for p in parts:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(top level)"


def schema_problems(content: Any) -> list[str]:
    """``field: problem`` for every violation of ``schemas/study.schema.json``."""
    validator = jsonschema.Draft202012Validator(_schema())
    out = []
    for err in validator.iter_errors(content):
        where = list(err.absolute_path)
        if err.validator == "additionalProperties":
            extra = sorted(set(err.instance) - set(err.schema.get("properties", {})))
            out += [f"{_where([*where, k])}: unknown field" for k in extra]
        elif err.validator == "required":
            name = re.match(r"'([^']+)'", err.message)
            missing = name.group(1) if name else "?"
            out.append(f"{_where([*where, missing])}: missing required field")
        else:
            out.append(f"{_where(where)}: {err.message}")
    return sorted(set(out))


def distribution_problems(item: Mapping[str, Any], field: str) -> list[str]:
    """The numbers of one parameter's distribution: one complete alternative, sensible."""
    kind = item["distribution"]
    alternatives = DISTRIBUTION_FIELDS[kind]
    given = [alt for alt in alternatives if any(f in item for f in alt)]
    others = sorted(f for f in _ALL_FIELDS - {f for alt in alternatives for f in alt} if f in item)
    out = [f"{field}.{f}: not a field of a {kind} distribution" for f in others]
    names = " or ".join("/".join(alt) for alt in alternatives)
    if len(given) != 1:
        out.append(f"{field}.distribution: a {kind} distribution needs exactly one of {names}")
        return out
    missing = [f for f in given[0] if f not in item]
    out += [f"{field}.{f}: missing required field (with {'/'.join(given[0])})" for f in missing]
    if not missing and given[0] == ("low", "high") and not item["low"] < item["high"]:
        out.append(f"{field}.high: must be > low ({item['low']!r}) (got {item['high']!r})")
    return out


def _spread(item: Mapping[str, Any], field: str) -> Spread:
    get = item.get
    return Spread(
        str(item["path"]), str(item["distribution"]),
        *(None if get(k) is None else float(get(k))
          for k in ("low", "high", "relative_half_width", "std", "relative_std")),
        str(item["source"]), field,
    )  # fmt: skip


def speed_grid(sweep: Sequence[float]) -> list[float]:
    """The speeds ``start..stop`` (inclusive) of a sweep ``(start, stop, step)``, m/s."""
    start, stop, step = (float(v) for v in sweep)
    n = int(round((stop - start) / step))
    return [round(start + k * step, 9) for k in range(n + 1)]


def sweep_problems(sweep: Sequence[float]) -> list[str]:
    """Problems of a sweep ``(start, stop, step)``: stop = start + whole steps, >= 3 speeds."""
    start, stop, step = (float(v) for v in sweep)
    n = round((stop - start) / step)
    if n < 2 or abs(start + n * step - stop) > 1e-9 * max(1.0, abs(stop)):
        return [f"sweep: stop {stop} must be start {start} plus at least two whole steps {step}"]
    return []


def speed_problems(speeds: Sequence[float], sweep: Sequence[float], field: str) -> list[str]:
    """Every speed of the cross points must lie on the sweep grid (where modes are named)."""
    grid = speed_grid(sweep)
    return [
        f"{field}: {v:g} m/s is not on the sweep grid {grid[0]:g}..{grid[-1]:g} m/s step "
        f"{float(sweep[2]):g}"
        for v in speeds
        if not any(abs(v - g) <= SPEED_TOL for g in grid)
    ]


def _semantic_problems(content: Mapping[str, Any]) -> list[str]:
    out = []
    for i, item in enumerate(content["parameters"]):
        out += distribution_problems(item, f"parameters[{i}]")
    paths = [str(item["path"]).split("[")[0] for item in content["parameters"]]
    for i, a in enumerate(paths):
        for j, b in enumerate(paths[:i]):
            whole = content["parameters"][i]["path"] == content["parameters"][j]["path"]
            if whole or (a != b and (a.startswith(b + ".") or b.startswith(a + "."))):
                out.append(f"parameters[{i}].path: {a} overlaps parameters[{j}].path ({b})")
    n = int(content["samples"])
    if content["sampler"] == "sobol" and n & (n - 1):
        out.append(f"samples: a sobol sample needs a power of two (got {n})")
    if content["batch_size"] > n:
        out.append(f"batch_size: more than the samples ({content['batch_size']} > {n})")
    given = content.get("sweep")
    sweep = DEFAULT_SWEEP if not given else (given["start"], given["stop"], given["step"])
    problems = sweep_problems(sweep)
    out += problems
    if not problems and content.get("speeds"):
        out += speed_problems(content["speeds"], sweep, "speeds")
    return out


def load_study(path: str | Path) -> StudySpec:
    """Read and validate a study file (its name is the file's stem).

    Raises
    ------
    ParameterError
        Every problem, as ``<file>: <field>: <problem>``.
    """
    path = Path(path)
    if not path.is_file():
        raise ParameterError([f"{path}: (file): no study file"])
    content = read_yaml(path)
    problems = schema_problems(content)
    if not problems:
        problems = _semantic_problems(content)
    if problems:
        raise ParameterError([f"{path}: {p}" for p in problems])
    sweep = content.get("sweep")
    speeds = content.get("speeds")
    return StudySpec(
        name=path.stem,
        path=path,
        base=content["base"],
        parameters=tuple(
            _spread(item, f"parameters[{i}]") for i, item in enumerate(content["parameters"])
        ),
        samples=int(content["samples"]),
        sampler=content["sampler"],
        seed=int(content["seed"]),
        speeds=None if not speeds else tuple(float(v) for v in speeds),
        sweep=DEFAULT_SWEEP if sweep is None else (sweep["start"], sweep["stop"], sweep["step"]),
        batch_size=int(content["batch_size"]),
        description=str(content.get("description", "")).strip(),
    )


def _leaves(node: Mapping[str, Any], prefix: str) -> list[tuple[str, Any]]:
    """Every value leaf ``(dotted path, value)`` under a mapping, in file order."""
    if "value" in node:
        return [(prefix, node["value"])]
    out = []
    for key, sub in node.items():
        if isinstance(sub, Mapping):
            out += _leaves(sub, f"{prefix}.{key}")
    return out


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)


def locate(content: Mapping[str, Any], spread: Spread) -> Target:
    """Where ``spread`` acts in a parameter file's (merged) content.

    Raises
    ------
    ValueError
        ``<field>.path: <problem>`` if the path names no number, point or group of numbers.
    """
    field, node = f"{spread.field}.path", content
    for depth, key in enumerate(spread.dotted.split(".")):
        if not isinstance(node, Mapping) or key not in node:
            where = ".".join(spread.dotted.split(".")[:depth]) or "the top level"
            raise ValueError(f"{field}: no field {key!r} under {where} of the parameter file")
        node = node[key]
    if not isinstance(node, Mapping):
        raise ValueError(f"{field}: {spread.dotted} is not a value leaf or a group of them")
    if "value" not in node:
        leaves = _leaves(node, spread.dotted)
        if not leaves or not all(_is_number(v) for _, v in leaves) or spread.index is not None:
            raise ValueError(f"{field}: the group {spread.dotted} must hold numbers only")
        if not spread.relative:
            raise ValueError(f"{field}: a group ({spread.dotted}) takes a relative spread only")
        return Target("group", tuple(p for p, _ in leaves), tuple(float(v) for _, v in leaves))
    value = node["value"]
    if isinstance(value, list):
        if spread.index is None:
            raise ValueError(f"{field}: {spread.dotted} is a point [x, z]: add [0] (x) or [1] (z)")
        return Target("component", (spread.dotted,), (tuple(float(v) for v in value),),
                      spread.index)  # fmt: skip
    if spread.index is not None or not _is_number(value):
        raise ValueError(f"{field}: {spread.dotted} is not a point" if _is_number(value)
                         else f"{field}: {spread.dotted} is not a number")  # fmt: skip
    if spread.relative and value == 0:
        raise ValueError(f"{field}: a relative spread of {spread.dotted} (0) spreads nothing")
    return Target("leaf", (spread.dotted,), (float(value),))


def locate_all(spec: StudySpec, content: Mapping[str, Any], label: str) -> list[Target]:
    """:func:`locate` for every parameter of a study.

    Raises
    ------
    ParameterError
        ``<study file>: <field>.path: <problem> (<label>)`` for every parameter
        that does not resolve; ``label`` names the parameter file(s).
    """
    targets, problems = [], []
    for spread in spec.parameters:
        try:
            targets.append(locate(content, spread))
        except ValueError as exc:
            problems.append(f"{spec.path}: {exc} ({label})")
    if problems:
        raise ParameterError(problems)
    return targets
