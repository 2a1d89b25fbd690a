"""Stage ``study-samples``: a study file and its base set -> ``samples.csv``, ``parameters.csv``.

Validates the study (:func:`mozzi.studies.spec.load_study`), locates every spread
parameter in the base set's merged content (the base file with the set's overlay,
e.g. the calibrated one) and draws the samples (:mod:`mozzi.studies.sampling`):
``samples.csv`` holds every sample's parameter values (a group's scale factor),
``parameters.csv`` the spreads with their base values and sources. A bad study
exits with status 2 and ``<file>: <field>: <problem>`` lines, writing nothing.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from mozzi.outputs import write_table
from mozzi.parameters import ParameterError
from mozzi.stages.sets import add_set_arguments, merged_content
from mozzi.studies.sampling import parameter_table, sample_table
from mozzi.studies.spec import StudySpec, Target, load_study, locate_all


def study_targets(
    study_path: str | Path, param_path: str | Path, overlay_path: str | Path | None,
    name: str | None = None,
) -> tuple[StudySpec, list[Target]]:  # fmt: skip
    """The validated study and where each of its parameters acts in its base set.

    Raises
    ------
    ParameterError
        If the study is invalid, names another base set than ``name``, or a path
        does not resolve in the set's content.
    """
    spec = load_study(study_path)
    if name is not None and name != spec.base:
        raise ParameterError([f"{spec.path}: base: {spec.base!r}, but the set given is {name!r}"])
    label = str(param_path) + (f" with overlay {overlay_path}" if overlay_path else "")
    return spec, locate_all(spec, merged_content(param_path, overlay_path), label)


def study_samples(
    study_path: str | Path, param_path: str | Path, overlay_path: str | Path | None,
    out_dir: str | Path, name: str | None = None,
) -> list[Path]:  # fmt: skip
    """Write ``samples.csv`` and ``parameters.csv`` of a study into ``out_dir``."""
    spec, targets = study_targets(study_path, param_path, overlay_path, name)
    out = Path(out_dir)
    return [
        write_table(sample_table(spec, targets), out / "samples.csv", "figure"),
        write_table(parameter_table(spec, targets), out / "parameters.csv", "figure"),
    ]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--study", required=True, help="config/studies/<name>.yaml")
    add_set_arguments(parser)
    parser.add_argument("--out", required=True, help="results/studies/<name>")


def run(args: argparse.Namespace) -> list[Path]:
    return study_samples(args.study, args.params, args.overlay, args.out, args.name)
