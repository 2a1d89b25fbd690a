"""Stage ``study-batch``: one batch of a study's samples -> its per-sample tables.

Each sample of the batch (rows of ``samples.csv``) is applied as an overlay of
the base set (:func:`mozzi.studies.sampling.sample_overlay`, merged over the
set's own overlay) and evaluated as the workflow evaluates a set
(:func:`mozzi.studies.evaluation.evaluate_sample`: trim, linearisation, named
modes along the study's sweep, section-2 statements, weave and wobble cross
points and screw-axis lines at ``--speeds``). Writes ``modes.csv``,
``crosspoints.csv``, ``tilts.csv``, ``statements.csv`` and ``failures.csv``
(every sample that gave no result, with the stage and the reason) into ``--out``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from mozzi.modes.paper_comparison import load_published_modes
from mozzi.outputs import write_table
from mozzi.parameters import ParameterError
from mozzi.stages.sets import add_set_arguments, read_overlay
from mozzi.stages.study_samples import study_targets
from mozzi.studies.evaluation import SampleResult, evaluate_sample
from mozzi.studies.sampling import SAMPLE, merged_overlay, sample_overlay
from mozzi.studies.spec import speed_grid, speed_problems
from mozzi.studies.tables import COLUMNS, TABLES


def batch_rows(samples_path: str | Path, paths: Sequence[str], wanted: range) -> pd.DataFrame:
    """The rows of ``samples.csv`` of one batch, checked against the study's parameters.

    Raises
    ------
    ParameterError
        If the file's columns are not the study's or a sample of the batch is missing.
    """
    samples = pd.read_csv(samples_path)
    if list(samples.columns) != [SAMPLE, *paths]:
        raise ParameterError([f"{samples_path}: (columns): {list(samples.columns)} are not the "
                              f"study's [{SAMPLE}, {', '.join(paths)}]"])  # fmt: skip
    rows = samples[samples[SAMPLE].isin(wanted)]
    if rows[SAMPLE].tolist() != list(wanted):
        raise ParameterError([f"{samples_path}: {SAMPLE}: samples {wanted.start}.."
                              f"{wanted.stop - 1} of the batch are not all there"])  # fmt: skip
    return rows


def result_tables(results: Sequence[SampleResult]) -> dict[str, pd.DataFrame]:
    """The rows of every sample, one table each (failures included)."""
    rows: dict[str, list[dict[str, object]]] = {name: [] for name in TABLES}
    for r in results:
        for name in TABLES[:-1]:
            rows[name] += getattr(r, name)
        if r.failure is not None:
            rows["failures"].append({"sample": r.sample, "stage": r.failure[0],
                                     "reason": r.failure[1]})  # fmt: skip
    return {name: pd.DataFrame(rows[name], columns=list(COLUMNS[name])) for name in TABLES}


def study_batch(
    study_path: str | Path, param_path: str | Path, overlay_path: str | Path | None,
    samples_path: str | Path, batch: int, speeds: Sequence[float],
    published_modes: str | Path, out_dir: str | Path, name: str | None = None,
) -> list[Path]:  # fmt: skip
    """Evaluate batch ``batch`` of a study; write its five tables into ``out_dir``."""
    spec, targets = study_targets(study_path, param_path, overlay_path, name)
    problems = speed_problems(speeds, spec.sweep, "speeds")
    if problems:
        raise ParameterError([f"{spec.path}: {p}" for p in problems])
    paths = [s.path for s in spec.parameters]
    rows = batch_rows(samples_path, paths, spec.batch_samples(batch))
    set_overlay = read_overlay(overlay_path)[1] if overlay_path else None
    statements = load_published_modes(published_modes)
    grid = speed_grid(spec.sweep)
    results = []
    for row in rows.itertuples(index=False):
        sample = int(row[0])
        label = f"study {spec.name} sample {sample}"
        leaves = sample_overlay(spec.parameters, targets, list(row[1:]), label)
        overlay = merged_overlay(set_overlay, leaves)
        results.append(
            evaluate_sample(sample, param_path, overlay, label, speeds, grid, statements)
        )
    out = Path(out_dir)
    return [
        write_table(frame, out / f"{table}.csv", "figure")
        for table, frame in result_tables(results).items()
    ]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--study", required=True, help="config/studies/<name>.yaml")
    add_set_arguments(parser)
    parser.add_argument("--samples", required=True, help="results/studies/<name>/samples.csv")
    parser.add_argument("--batch", type=int, required=True, help="batch number (0-based)")
    parser.add_argument("--speeds", type=float, nargs="+", required=True,
                        help="speeds of the cross points, m/s")  # fmt: skip
    parser.add_argument("--published-modes", required=True, help="paper/published_modes.csv")
    parser.add_argument("--out", required=True, help="folder of the batch's tables")


def run(args: argparse.Namespace) -> list[Path]:
    return study_batch(
        args.study, args.params, args.overlay, args.samples, args.batch, args.speeds,
        args.published_modes, args.out, args.name,
    )  # fmt: skip
