"""The Snakemake workflow on a small configuration: outputs, reruns, errors, determinism,
and the figure regression against ``tests/baselines/`` (refresh: ``make baselines``)."""

from __future__ import annotations

import filecmp
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from workflow_runner import (
    BASELINES,
    IMAGE_FIGURES,
    NOT_IN_BASELINES,
    SMALL_CONFIG,
    baseline_rows,
    figure_csvs,
    prepare_workdir,
    run_snakemake,
    small_run,
    snakemake_command,
)

from mozzi.linear_models import LinearModels
from mozzi.parameters import ParameterError
from mozzi.stages.sets import load_set, set_files, validate_sets

ROOT = Path(__file__).resolve().parents[1]

pytestmark = pytest.mark.slow


@pytest.fixture(scope="session")
def small_workflow(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """Folder where the small workflow has run (once per session, shared by both modules)."""
    return small_run(lambda: tmp_path_factory.mktemp("workflow"))


#: Numeric tolerances of the figure-data regression (same machine: identical;
#: another BLAS/CPU: eigen-solver rounding, amplified in the cross points).
#: Tolerances of the baselines. The tables are written at full precision (the
#: shortest text that reads back as the same double). Two builds on the same
#: machine give byte-identical tables (tested), so the tolerance only has to
#: absorb rounding: 1e-10 is about 100 times the 1e-12 a reordered sum can
#: change. Measured on this machine with OpenBLAS forced to another kernel
#: (OPENBLAS_CORETYPE=Prescott or Nehalem): the trims change by 4e-13, the
#: state matrices by 2.5e-14 of their largest entry, and the amplification by
#: the eigenvectors of this stiff model moves cross points by up to 1e-7
#: (5e-6 for the ill-conditioned weave at 10 m/s): another BLAS needs fresh
#: baselines (`make baselines`).
CSV_RTOL = 1e-10
CSV_ATOL = 1e-12
BASELINE_ADVICE = (
    "\nIf the change is intended, or the machine's BLAS differs from the one the baselines "
    "were made with, refresh them with `make baselines` and review `git diff tests/baselines`."
)
#: RMS pixel difference (0-255 scale) allowed by the image comparison.
IMAGE_TOL = 2.0


def job_counts(output: str) -> dict[str, int]:
    """Rule -> job count from the 'Job stats' table of a dry run."""
    counts = {}
    block = output.split("Job stats:")[-1]
    for line in block.splitlines():
        match = re.match(r"^(\w+)\s+(\d+)$", line.strip())
        if match and match.group(1) != "total":
            counts[match.group(1)] = int(match.group(2))
    return counts


def test_outputs_present(small_workflow: Path) -> None:
    results = small_workflow / "results"
    for name in ("paper250", "benchmark_limit", "paper250_rigid_frame"):
        for rel in (
            "derived.json",
            "parameters.csv",
            "side_view.png",
            "trims.csv",
            "linear_models.npz",
            "modes/modes.csv",
            "modes/root_locus.png",
            "screw/crosspoints.csv",
        ):
            assert (results / name / rel).exists(), f"{name}/{rel}"
    for rel in ("report/report.html", "report/report.pdf", "comparison/root_loci.png"):
        assert (results / rel).exists(), rel
    for name in ("paper250", "paper250_rigid_frame", "paper250_calibrated"):
        assert len(list((results / name / "screw").glob("fig*_*.png"))) == 12
    models = LinearModels.load(results / "paper250" / "linear_models.npz")
    assert models.speeds.tolist() == [5.0 + 2.5 * k for k in range(19)]
    assert models.A.shape[0] == 19 and "twist" in models.states
    rigid = LinearModels.load(results / "paper250_rigid_frame" / "linear_models.npz")
    assert "twist" not in rigid.states
    assert (small_workflow / "logs" / "paper250" / "linearise.log").exists()


def test_calibration_outputs_and_calibrated_set(small_workflow: Path) -> None:
    results = small_workflow / "results"
    cal = results / "calibration"
    for name in (
        "paper250_calibrated.yaml",
        "calibration_parameters.csv",
        "calibration_residuals.csv",
        "calibration_sensitivity.csv",
        "holdout_comparison.csv",
        "calibration_summary.json",
        "sensitivity_heatmap.png",
        "sensitivity_heatmap.csv",
    ):
        assert (cal / name).exists(), name
    assert yaml.safe_load((cal / "paper250_calibrated.yaml").read_text())["base"] == "paper250"
    for rel in ("derived.json", "linear_models.npz", "modes/modes.csv", "screw/crosspoints.csv"):
        assert (results / "paper250_calibrated" / rel).exists(), rel
    # the calibrated set is the overlay, analysed like a variant and compared
    fitted = pd.read_csv(cal / "calibration_parameters.csv").set_index("name")["fitted"]
    overlay = cal / "paper250_calibrated.yaml"
    params = load_set(small_workflow / "params/paper250.yaml", overlay)
    assert params.steering_damper == pytest.approx(fitted["steering_damper"])
    table = pd.read_csv(small_workflow / "results/paper250_calibrated/parameters.csv")
    source = table.set_index("field").loc["steering_damper", "source"]
    assert source.startswith("calibrated:")
    side = pd.read_csv(results / "comparison" / "crosspoints_side_by_side.csv")
    assert {"paper250", "paper250_rigid_frame", "paper250_calibrated"} <= set(side.columns)
    assert (small_workflow / "logs" / "calibration" / "calibrate.log").exists()


def test_calibration_settings_edit_reruns_only_the_calibration_chain(
    small_workflow: Path, tmp_path: Path
) -> None:
    work = tmp_path / "w"
    shutil.copytree(small_workflow, work, symlinks=True)
    settings = work / "config" / "calibration.yaml"
    settings.write_text(settings.read_text().replace("max_nfev: 100", "max_nfev: 90"))
    counts = job_counts(run_snakemake(work, "-n").stdout)
    assert counts == {
        "calibrate": 1,
        "calibration_figures": 1,
        "parameterise": 1,
        "linearise": 1,
        "modes": 1,
        "screw": 1,
        "synthetic_logs": 1,
        "identify": 1,
        "compare": 1,
        "report": 1,
        "all": 1,
    }


def test_calibration_can_be_switched_off(small_workflow: Path, tmp_path: Path) -> None:
    work = tmp_path / "w"
    prepare_workdir(
        work,
        dict(SMALL_CONFIG, calibration={"enabled": False, "settings": "config/calibration.yaml"}),
    )
    counts = job_counts(run_snakemake(work, "-n").stdout)
    assert "calibrate" not in counts and counts["linearise"] == 3
    bad = dict(SMALL_CONFIG, calibration={"enabled": "yes", "settings": "config/calibration.yaml"})
    prepare_workdir(work, bad)
    done = run_snakemake(work, "-n", check=False)
    assert done.returncode != 0 and "enabled" in done.stdout + done.stderr


def test_benchmark_within_tolerance(small_workflow: Path) -> None:
    table = pd.read_csv(
        small_workflow / "results/benchmark_limit/benchmark/benchmark_validation.csv"
    )
    assert sorted(set(table.speed_mps)) == [2.0, 5.0, 8.0]
    assert len(table) == 12 and table.within.all()


def test_noop_rerun_plans_nothing(small_workflow: Path) -> None:
    done = run_snakemake(small_workflow, "-n")
    assert "Nothing to be done" in done.stdout + done.stderr


def test_variant_edit_reruns_only_that_variant(small_workflow: Path, tmp_path: Path) -> None:
    work = tmp_path / "w"
    shutil.copytree(small_workflow, work, symlinks=True)  # copy2 keeps every mtime
    assert "Nothing to be done" in run_snakemake(work, "-n").stdout
    overlay = work / "params" / "variants" / "paper250_rigid_frame.yaml"
    overlay.write_text(overlay.read_text() + 'steering_damper: {value: 3.0, source: "test"}\n')
    counts = job_counts(run_snakemake(work, "-n").stdout)
    assert counts == {
        "parameterise": 1,
        "linearise": 1,
        "modes": 1,
        "screw": 1,
        "compare": 1,
        "report": 1,
        "all": 1,
    }
    plan = run_snakemake(work, "-n").stdout
    outputs = [
        word.strip(",")
        for line in plan.splitlines()
        if line.strip().startswith("output:")
        for word in line.split()[1:]
    ]
    assert outputs
    allowed = ("results/paper250_rigid_frame/", "results/comparison/", "results/report/")
    assert [o for o in outputs if not o.startswith(allowed)] == []


def test_bad_config_fails_before_any_job(tmp_path: Path) -> None:
    bad = dict(SMALL_CONFIG, speeds={"start": 5.0, "stop": 50.0, "step": -1.0})
    prepare_workdir(tmp_path, bad)
    done = run_snakemake(tmp_path, check=False)
    assert done.returncode != 0
    text = done.stdout + done.stderr
    assert "step" in text
    assert not (tmp_path / "results").exists()


def test_bad_config_grid_fails_before_any_job(tmp_path: Path) -> None:
    bad = dict(SMALL_CONFIG, centrode_speeds=[12.0])
    prepare_workdir(tmp_path, bad)
    done = run_snakemake(tmp_path, check=False)
    assert done.returncode != 0
    assert "centrode_speeds: 12.0 m/s is not on the speed grid" in done.stdout + done.stderr
    assert not (tmp_path / "results").exists()


def test_bad_parameter_file_fails_before_any_job(tmp_path: Path) -> None:
    prepare_workdir(tmp_path)
    overlay = tmp_path / "params" / "variants" / "paper250_rigid_frame.yaml"
    overlay.write_text(
        overlay.read_text()
        + "chassis:\n  parts:\n    rider_lower_body:\n      mass: {value: -3.0}\n"
    )
    done = run_snakemake(tmp_path, check=False)
    text = done.stdout + done.stderr
    assert done.returncode != 0
    assert "params/variants/paper250_rigid_frame.yaml" in text
    assert "chassis.parts.rider_lower_body.mass" in text
    assert not (tmp_path / "results").exists()


def _without_commit(html: str) -> str:
    """The report without the provenance rows of the git commit and its state."""
    return re.sub(r"git (commit|modified)[^\n]*", "", html)


def compare_table(actual: pd.DataFrame, expected: pd.DataFrame) -> list[str]:
    """Problems of a result table against its baseline: numbers within CSV_RTOL, text equal."""
    a, e = actual, expected
    if list(a.columns) != list(e.columns) or a.shape != e.shape:
        return [f"shape/columns differ: {a.shape} {e.shape}"]
    problems = []
    for col in e.columns:
        if pd.api.types.is_numeric_dtype(e[col]) and pd.api.types.is_numeric_dtype(a[col]):
            x, y = a[col].to_numpy(float), e[col].to_numpy(float)
            ok = np.isclose(x, y, rtol=CSV_RTOL, atol=CSV_ATOL, equal_nan=True)
            if not ok.all():
                k = int(np.argmin(ok))
                problems.append(f"{col}: row {k}: {x[k]!r} vs baseline {y[k]!r}")
        elif not a[col].astype(str).equals(e[col].astype(str)):
            problems.append(f"{col}: text differs")
    return problems


def _compare_csv(actual: Path, expected: Path, rel: Path) -> list[str]:
    return compare_table(baseline_rows(pd.read_csv(actual), rel), pd.read_csv(expected))


def test_figure_data_match_baselines(small_workflow: Path) -> None:
    if not BASELINES.exists():
        pytest.fail("no baselines: run `make baselines` once and commit tests/baselines/")
    results = small_workflow / "results"
    stored = sorted(
        p.relative_to(BASELINES) for p in BASELINES.rglob("*.csv") if "images" not in p.parts
    )
    assert stored == figure_csvs(results), "set of figure CSVs changed: `make baselines`"
    failures = {}
    for rel in stored:
        problems = _compare_csv(results / rel, BASELINES / rel, rel)
        if problems:
            failures[str(rel)] = problems[:3]
    assert not failures, yaml.safe_dump(failures) + BASELINE_ADVICE


def test_baselines_catch_a_small_change_of_one_cross_point(small_workflow: Path) -> None:
    rel = Path("paper250/screw/crosspoints.csv")
    table = pd.read_csv(small_workflow / "results" / rel)
    baseline = pd.read_csv(BASELINES / rel)
    assert compare_table(table, baseline) == []
    for k in range(len(table)):  # every row: a change of one part in a million is caught
        changed = table.copy()
        changed.loc[k, "value_m"] *= 1 + 1e-6
        assert compare_table(changed, baseline), f"row {k}: a 1e-6 change passes"


def test_baselines_are_small_and_hold_no_calibration() -> None:
    files = [p for p in BASELINES.rglob("*") if p.is_file()]
    assert sum(p.stat().st_size for p in files) <= 3_000_000
    assert not any(p.parts[len(BASELINES.parts)] in NOT_IN_BASELINES for p in files)


def test_small_run_resolves_the_physics_the_baselines_lock_in(small_workflow: Path) -> None:
    # A regression against baselines proves something only if the baseline is right:
    # on the test grid the weave is the oscillating pair at every speed, and every
    # cross point of weave and wobble is finite.
    results = small_workflow / "results"
    for name in ("paper250", "paper250_rigid_frame", "benchmark_limit"):
        modes = pd.read_csv(results / name / "modes" / "modes.csv")
        weave = modes[modes["group"] == "weave"]
        assert len(weave) == 19, name  # every speed of the 2.5 m/s grid
        assert (weave["frequency_hz"] > 0.1).all(), name
        cross = pd.read_csv(results / name / "screw" / "crosspoints.csv")
        assert len(cross) == (18 if name == "benchmark_limit" else 36)
        assert np.isfinite(cross["value_m"]).all(), name
        assert (cross["status"] == "finite").all(), name


@pytest.mark.parametrize("rel", IMAGE_FIGURES)
def test_key_figures_match_baseline_images(small_workflow: Path, rel: str) -> None:
    from matplotlib.testing.compare import compare_images

    expected = BASELINES / "images" / rel
    if not expected.exists():
        pytest.fail(f"no baseline image {expected}: run `make baselines`")
    result = compare_images(str(expected), str(small_workflow / "results" / rel), tol=IMAGE_TOL)
    assert result is None, result


def test_validate_sets_names_file_and_field(tmp_path: Path) -> None:
    variants = tmp_path / "variants"
    variants.mkdir()
    (tmp_path / "paper250.yaml").write_text((ROOT / "params" / "paper250.yaml").read_text())
    (variants / "v.yaml").write_text("base: paper250\nsteering_damper: {value: -1.0}\n")
    problems = validate_sets(["paper250", "v"], tmp_path)
    assert len(problems) == 1
    assert str(variants / "v.yaml") in problems[0] and "steering_damper" in problems[0]
    (variants / "w.yaml").write_text("steering_damper: {value: 1.0}\n")
    with pytest.raises(ParameterError, match="base: required"):
        set_files("w", tmp_path)


def _install_outside_the_checkout(target: Path, scratch: Path) -> dict[str, str]:
    """A normal (not editable) install of the package into ``target``; its environment."""
    source = scratch / "source"
    shutil.copytree(
        ROOT / "src", source / "src", ignore=shutil.ignore_patterns("__pycache__", "*.egg-info")
    )
    for name in ("pyproject.toml", "README.md"):
        shutil.copy2(ROOT / name, source / name)
    subprocess.run(
        [
            sys.executable,
            "-m",
            "pip",
            "install",
            "--quiet",
            "--no-deps",
            "--no-build-isolation",
            "--target",
            str(target),
            str(source),
        ],
        check=True,
        cwd=scratch,
    )
    return {"PYTHONPATH": str(target)}


def _interrupt_after_linearisation(workdir: Path, env: dict[str, str]) -> None:
    """Run to a defined point and kill the run there (SIGKILL, no clean-up by snakemake).

    paper250's linearisation is run to completion first; then the full run is
    killed as soon as paper250's modal analysis has started.
    """
    run_snakemake(workdir, "results/paper250/linear_models.npz", env=env)
    proc = subprocess.Popen(
        snakemake_command(workdir),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        env=dict(os.environ, SOURCE_DATE_EPOCH="1700000000", **env),
        start_new_session=True,
    )
    started = workdir / "logs" / "paper250" / "modes.log"
    safety = time.monotonic() + 600  # a hung run fails the test instead of passing it
    while not started.exists():
        assert proc.poll() is None, "the run ended before the modal analysis started"
        assert time.monotonic() < safety, "the modal analysis never started"
        time.sleep(0.01)
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait(timeout=60)
    assert not (workdir / "results" / "paper250" / "modes" / "figures.json").exists()
    assert not (workdir / "results" / "report" / "report.html").exists()


def test_installed_package_interrupted_and_resumed_outside_the_checkout_rebuilds_identically(
    small_workflow: Path, tmp_path: Path
) -> None:
    # Every stage runs from a non-editable install, in a folder outside the checkout,
    # with every file it reads passed in; the run is killed at a defined point and
    # resumed (README): a second cold build gives the same files, report included.
    env = _install_outside_the_checkout(tmp_path / "site", tmp_path)
    where = subprocess.run(
        [sys.executable, "-c", "import mozzi; print(mozzi.__file__)"],
        capture_output=True,
        text=True,
        check=True,
        env=dict(os.environ, **env),
        cwd=tmp_path,
    ).stdout
    assert Path(where.strip()).is_relative_to(tmp_path / "site")
    workdir = tmp_path / "work"
    prepare_workdir(workdir)
    _interrupt_after_linearisation(workdir, env)
    run_snakemake(workdir, "--unlock", env=env)  # a killed run leaves its lock (README)
    run_snakemake(workdir, env=env)
    first, second = small_workflow / "results", workdir / "results"
    files = sorted(p.relative_to(first) for p in first.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(second) for p in second.rglob("*") if p.is_file())
    # the PDF embeds the checkout path (WeasyPrint); the HTML's provenance names the commit
    # of the package's source folder, which an installed package does not have
    exact = [f for f in files if f.suffix not in (".pdf", ".html")]
    different = [str(f) for f in exact if not filecmp.cmp(first / f, second / f, shallow=False)]
    assert different == []

    report = Path("report/report.html")
    assert _without_commit((second / report).read_text()) == _without_commit(
        (first / report).read_text()
    )

    # Rule inputs are the files each stage imports: restyling the centrode figures
    # reruns the screw jobs, the identification (which draws its centrodes with them)
    # and what reads their cross points (comparison, report); no trim, no modal
    # analysis, no fit.
    assert "Nothing to be done" in run_snakemake(workdir, "-n", env=env).stdout
    figure_module = tmp_path / "site" / "mozzi" / "figures" / "centrodes.py"
    figure_module.write_text(figure_module.read_text() + "\n# restyled\n")
    counts = job_counts(run_snakemake(workdir, "-n", env=env).stdout)
    assert counts == {"screw": 4, "identify": 1, "compare": 1, "report": 1, "all": 1}
