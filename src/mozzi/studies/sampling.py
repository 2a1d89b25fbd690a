"""The samples of a study and the overlay each sample applies to the base set.

Unit samples ``u`` in ``(0, 1)^d`` come from :mod:`scipy.stats.qmc` (a scrambled
Latin hypercube or a scrambled Sobol sequence) seeded by the study's ``seed``, so
the same study gives the same samples; each column is mapped onto its parameter
by the inverse distribution function: ``low + u (high - low)`` for a uniform
spread, ``base + std Phi^-1(u)`` for a normal one (relative spreads scale the
base value). A sample is applied as an overlay of changed leaves
(``{value, source}``, the format of ``params/variants/``), merged over the set's
own overlay (a variant's or the calibrated one) by
:func:`mozzi.parameters.deep_merge`, as :func:`mozzi.parameters.load_parameters`
merges every overlay.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from scipy.stats import norm, qmc

from mozzi.parameters import deep_merge, set_leaf
from mozzi.studies.spec import Spread, StudySpec, Target

#: Unit samples are kept this far inside (0, 1) (a normal's inverse is infinite at 0 and 1).
UNIT_MARGIN = 1e-12
#: Column of the sample number in the tables.
SAMPLE = "sample"


def unit_samples(sampler: str, samples: int, dimensions: int, seed: int) -> np.ndarray:
    """Scrambled quasi-random points in ``(0, 1)^d``, shape ``(samples, dimensions)``.

    ``sampler`` is ``latin_hypercube`` (one point in each of ``samples`` strata of
    every dimension) or ``sobol`` (``samples`` a power of two).
    """
    if sampler == "latin_hypercube":
        engine = qmc.LatinHypercube(d=dimensions, rng=seed)
    elif sampler == "sobol":
        engine = qmc.Sobol(d=dimensions, rng=seed)
    else:
        raise ValueError(f"unknown sampler {sampler!r}")
    u = engine.random(samples)
    return np.clip(u, UNIT_MARGIN, 1.0 - UNIT_MARGIN)


def spread_values(spread: Spread, base: float, u: np.ndarray) -> np.ndarray:
    """Map unit samples onto a parameter's distribution about ``base``."""
    if spread.distribution == "uniform":
        if spread.relative_half_width is not None:
            return base * (1.0 + spread.relative_half_width * (2.0 * u - 1.0))
        return spread.low + u * (spread.high - spread.low)
    if spread.relative_std is not None:
        return base * (1.0 + spread.relative_std * norm.ppf(u))
    return base + spread.std * norm.ppf(u)


def sample_table(spec: StudySpec, targets: Sequence[Target]) -> pd.DataFrame:
    """Every sample's parameter values: ``sample`` and one column per parameter path.

    A group's column holds its scale factor; a leaf's or component's its value.
    """
    u = unit_samples(spec.sampler, spec.samples, len(spec.parameters), spec.seed)
    columns = {SAMPLE: np.arange(spec.samples)}
    for j, (spread, target) in enumerate(zip(spec.parameters, targets, strict=True)):
        columns[spread.path] = spread_values(spread, target.base_value, u[:, j])
    return pd.DataFrame(columns)


def parameter_table(spec: StudySpec, targets: Sequence[Target]) -> pd.DataFrame:
    """The spread parameters: path, kind, base value, distribution, its numbers, source."""
    rows = []
    for spread, target in zip(spec.parameters, targets, strict=True):
        rows.append(
            {
                "path": spread.path,
                "kind": target.kind,
                "base_value": target.base_value,
                "distribution": spread.distribution,
                "low": spread.low,
                "high": spread.high,
                "relative_half_width": spread.relative_half_width,
                "std": spread.std,
                "relative_std": spread.relative_std,
                "source": spread.source,
            }
        )
    return pd.DataFrame(rows)


def _get(tree: Mapping[str, Any], dotted: str) -> Any:
    node: Any = tree
    for part in dotted.split("."):
        if not isinstance(node, Mapping) or part not in node:
            return None
        node = node[part]
    return node


def sample_overlay(
    spreads: Sequence[Spread], targets: Sequence[Target], values: Sequence[float], label: str
) -> dict[str, Any]:
    """The changed leaves of one sample, as an overlay (``{value, source}`` leaves).

    Each source reads ``<label>: <the spread's source>``.
    """
    tree: dict[str, Any] = {}
    for spread, target, value in zip(spreads, targets, values, strict=True):
        source = f"{label}: {spread.source}"
        if target.kind == "leaf":
            set_leaf(tree, target.leaves[0], {"value": float(value), "source": source})
        elif target.kind == "component":
            done = _get(tree, target.leaves[0])  # the other component may be spread too
            point = list(done["value"] if done else target.base[0])
            point[target.index] = float(value)
            set_leaf(tree, target.leaves[0], {"value": point, "source": source})
        else:
            for leaf, base in zip(target.leaves, target.base, strict=True):
                set_leaf(tree, leaf, {"value": base * float(value), "source": source})
    return tree


def merged_overlay(set_overlay: Mapping[str, Any] | None, sample: Mapping[str, Any]) -> Any:
    """A sample's overlay merged over the set's own overlay (None: a base set)."""
    return deep_merge(dict(set_overlay or {}), sample, "study sample")
