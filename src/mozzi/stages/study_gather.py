"""Stage ``study-gather``: the batches of a study -> its tables, quantiles, sensitivities, figures.

Concatenates the per-sample tables of every batch (``modes.csv``,
``crosspoints.csv``, ``tilts.csv``, ``statements.csv``, ``failures.csv``) and
writes, from them and the paper's published tables: ``crosspoints_quantiles.csv``
(5-95 % band of every cross point against the published value, sign share,
verdict and the most influential parameter), ``tilts_quantiles.csv``,
``modes_quantiles.csv``, ``statement_shares.csv``, ``sensitivities.csv``
(:mod:`mozzi.studies.sensitivity`), ``summary.json`` and the figures
(:mod:`mozzi.figures.studies`) listed in ``figures.json``.
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence
from pathlib import Path

import pandas as pd

from mozzi.figures.studies import save_study_figures
from mozzi.modes.paper_comparison import load_published_modes
from mozzi.outputs import write_json, write_manifest, write_table
from mozzi.parameters import ParameterError
from mozzi.published import KEY_COLUMNS, load_published_crosspoints, load_published_planes
from mozzi.studies.gather import (
    crosspoint_quantiles,
    mode_quantiles,
    read_batches,
    statement_shares,
    summary,
    tilt_quantiles,
)
from mozzi.studies.sensitivity import sensitivities, strongest
from mozzi.studies.spec import StudySpec, load_study
from mozzi.studies.tables import TABLES


def _checked(spec: StudySpec, tables: dict[str, pd.DataFrame], batches: int) -> int:
    """The number of samples that ran; every sample must have run or failed, once."""
    if batches != spec.n_batches:
        raise ParameterError([f"{spec.path}: batch_size: {spec.n_batches} batches expected, "
                              f"{batches} given"])  # fmt: skip
    ran = set(tables["statements"]["sample"])
    failed = list(tables["failures"]["sample"])
    if sorted(ran | set(failed)) != list(range(spec.samples)) or ran & set(failed):
        raise ParameterError([f"{spec.path}: samples: the batches do not hold each of the "
                              f"{spec.samples} samples once"])  # fmt: skip
    return len(ran)


def study_gather(
    study_path: str | Path, samples_path: str | Path, batch_dirs: Sequence[str | Path],
    published: dict[str, str | Path], speeds: Sequence[float], out_dir: str | Path,
    formats: Sequence[str] = ("png",),
) -> list[Path]:  # fmt: skip
    """Gather a study into ``out_dir``.

    ``published`` maps ``crosspoints``, ``planes`` and ``modes`` to the paper's tables.
    """
    spec = load_study(study_path)
    tables = read_batches(batch_dirs)
    samples_ok = _checked(spec, tables, len(batch_dirs))
    samples = pd.read_csv(samples_path)
    crosspoints = load_published_crosspoints(published["crosspoints"])
    sens = sensitivities(samples, tables["crosspoints"], tables["tilts"],
                         [s.path for s in spec.parameters])  # fmt: skip
    cross = crosspoint_quantiles(tables["crosspoints"], crosspoints, samples_ok)
    cross = cross.merge(strongest(sens), on=KEY_COLUMNS, how="left")
    planes = load_published_planes(published["planes"])
    out = Path(out_dir)
    derived = {
        "crosspoints_quantiles": cross,
        "tilts_quantiles": tilt_quantiles(tables["tilts"], crosspoints, planes, samples_ok),
        "modes_quantiles": mode_quantiles(tables["modes"]),
        "statement_shares": statement_shares(
            tables["statements"], load_published_modes(published["modes"])
        ),
        "sensitivities": sens,
    }
    paths = [write_table(tables[t], out / f"{t}.csv", "figure") for t in TABLES]
    paths += [write_table(f, out / f"{t}.csv", "figure") for t, f in derived.items()]
    fields = {
        "name": spec.name, "base": spec.base, "description": spec.description,
        "sampler": spec.sampler, "seed": spec.seed, "speeds": [float(v) for v in speeds],
        "sweep": list(spec.sweep), "batch_size": spec.batch_size, "batches": spec.n_batches,
        "parameters": len(spec.parameters),
    }  # fmt: skip
    facts = summary(fields, spec.samples, tables["failures"])
    paths.append(write_json(out / "summary.json", facts, indent=1))
    figures = save_study_figures(cross, derived["modes_quantiles"], out, spec.name, formats)
    paths.append(write_manifest(out, figures))
    return paths + [Path(p) for p in figures]


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--study", required=True, help="config/studies/<name>.yaml")
    parser.add_argument("--samples", required=True, help="results/studies/<name>/samples.csv")
    parser.add_argument("--batches", nargs="+", required=True, help="folders of the batches")
    parser.add_argument("--published-crosspoints", required=True,
                        help="paper/published_crosspoints.csv")  # fmt: skip
    parser.add_argument("--published-planes", required=True, help="paper/published_planes.csv")
    parser.add_argument("--published-modes", required=True, help="paper/published_modes.csv")
    parser.add_argument("--speeds", type=float, nargs="+", required=True, help="m/s")
    parser.add_argument("--formats", nargs="+", default=["png"], help="image formats")
    parser.add_argument("--out", required=True, help="results/studies/<name>")


def run(args: argparse.Namespace) -> list[Path]:
    published = {"crosspoints": args.published_crosspoints, "planes": args.published_planes,
                 "modes": args.published_modes}  # fmt: skip
    return study_gather(args.study, args.samples, args.batches, published, args.speeds,
                        args.out, args.formats)  # fmt: skip
