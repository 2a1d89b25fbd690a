"""Stage ``report``: every result and the paper's tables -> ``report.html`` and ``report.pdf``.

Reads the results folder the workflow wrote (``results/<set>/...``, the
variant comparison, the benchmark, the calibration), the paper's published
cross points and plane positions and the calibration notes, all named on the
command line, and writes ``report.html`` (with the figures it shows under
``figures/``) and ``report.pdf`` into ``--out``
(:func:`mozzi.report.build.build_report`).
"""

from __future__ import annotations

import argparse
from pathlib import Path

from mozzi.report.build import ReportSpec, build_report


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The arguments of ``python -m mozzi.stages report``: every file the report reads."""
    parser.add_argument("--results", required=True, help="results folder (results/<set>/...)")
    parser.add_argument("--sets", nargs="+", required=True, help="base parameter sets")
    parser.add_argument("--variants", nargs="*", default=[], help="variants of the base sets")
    parser.add_argument("--paper-set", required=True, help="set compared with the paper")
    parser.add_argument("--benchmark-set", default=None, help="benchmark-limit set")
    parser.add_argument("--param-files", nargs="+", required=True, help="parameter files")
    parser.add_argument("--crosspoint-tolerance", type=float, required=True, help="m")
    parser.add_argument("--benchmark-tolerance", type=float, required=True, help="relative")
    parser.add_argument("--published-crosspoints", required=True,
                        help="paper/published_crosspoints.csv")  # fmt: skip
    parser.add_argument("--published-planes", required=True, help="paper/published_planes.csv")
    parser.add_argument("--calibrated-set", default=None, help="the calibrated set")
    parser.add_argument("--calibration", default=None, help="calibration results folder")
    parser.add_argument("--calibration-notes", default=None, help="docs/calibration.md")
    parser.add_argument("--compared", nargs="*", default=None, help="sets of the comparison")
    parser.add_argument("--identification-set", default=None,
                        help="set identified from IMU logs (<set>/identification/)")  # fmt: skip
    parser.add_argument("--studies", nargs="*", default=[],
                        help="folders of the parameter studies")  # fmt: skip
    parser.add_argument("--command", required=True, help="the command that rebuilds the report")
    parser.add_argument("--out", required=True, help="report folder")


def run(args: argparse.Namespace) -> list[Path]:
    """Build the report the arguments describe; returns ``report.html`` and ``report.pdf``."""
    spec = ReportSpec(
        results=Path(args.results),
        sets=tuple(args.sets),
        variants=tuple(args.variants),
        paper_set=args.paper_set,
        benchmark_set=args.benchmark_set,
        param_files=tuple(Path(p) for p in args.param_files),
        crosspoint_tolerance=args.crosspoint_tolerance,
        benchmark_tolerance=args.benchmark_tolerance,
        command=args.command,
        out_dir=Path(args.out),
        published_crosspoints=Path(args.published_crosspoints),
        published_planes=Path(args.published_planes),
        calibrated_set=args.calibrated_set,
        calibration_dir=Path(args.calibration) if args.calibration else None,
        calibration_notes=Path(args.calibration_notes) if args.calibration_notes else None,
        compared=tuple(args.compared) if args.compared is not None else None,
        identification_set=args.identification_set,
        studies=tuple(Path(p) for p in args.studies),
    )
    return build_report(spec)
