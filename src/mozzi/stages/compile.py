"""Derive, generate and compile the numeric model once, before the jobs that use it.

The equations of motion are derived and written as code on first use
(:func:`mozzi.model.ensure_generated`) and numba compiles that code and the
state derivative on their first call, caching both on disk. Run alone, this
stage does that work once per machine and model version; the jobs that trim,
linearise or simulate wait for its stamp ``compiled.json`` (the model version
and the numba version), so that parallel jobs do not compile the same code at
the same time.

The stamp only orders the jobs. A job whose cache is missing (cleared, or on
another machine) still derives and compiles what it needs, lazily: a cleared
cache costs time, never a wrong result.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from mozzi import model
from mozzi.dynamics import build_model, evaluate
from mozzi.linearise import linear_models
from mozzi.outputs import write_json
from mozzi.stages.sets import add_set_arguments, load_set, set_name
from mozzi.trim import trim_sweep

#: Speeds of the exercise, m/s: a cold trim, a warm start and an extrapolated one.
EXERCISE_SPEEDS = (10.0, 10.1, 10.2)


def compiled_stamp() -> dict[str, str]:
    """What the compiled code depends on: the model version and the numba version."""
    try:
        import numba

        numba_version = numba.__version__
    except ImportError:  # pragma: no cover - pure-Python fallback, nothing compiled
        numba_version = "absent"
    return {"model_version": model.model_version(), "numba": numba_version}


def exercise_model(params: object, name: str) -> None:
    """Call every compiled function the stages call, with the argument types they use.

    Trims (cold, warm-started and extrapolated), linearises and evaluates the
    outputs of one set: numba compiles each function for those types and
    caches it.
    """
    nm = build_model(params)
    points = trim_sweep(nm, EXERCISE_SPEEDS)
    linear_models(nm, points, name)
    evaluate(nm, points[0].state, points[0].inputs)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    add_set_arguments(parser)
    parser.add_argument("--out", required=True, help="the stamp, e.g. results/model/compiled.json")


def run(args: argparse.Namespace) -> list[Path]:
    params = load_set(args.params, args.overlay)
    model.ensure_generated()
    exercise_model(params, set_name(params, args.overlay, args.name))
    return [write_json(args.out, compiled_stamp(), indent=2, sort_keys=True)]
