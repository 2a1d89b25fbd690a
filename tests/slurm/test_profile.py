"""The Slurm profile, the pinned executor plugin and the run comparison (no cluster needed).

``tests/slurm/run.sh`` runs the workflow on a real single-node cluster; these
checks catch, without one, a plugin version whose options the script uses no
longer exist, a profile that would override the rules' own resources, and a
comparison of the local and the cluster run that would miss a difference.
"""

from __future__ import annotations

import dataclasses
import re
import subprocess
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[2]
PROFILE = ROOT / "profiles" / "slurm" / "profile.yaml"
SCRIPT = ROOT / "tests" / "slurm" / "run.sh"

plugin = pytest.importorskip("snakemake_executor_plugin_slurm")


def _pinned(name: str) -> str:
    for line in (ROOT / "requirements.lock").read_text().splitlines():
        if line.split("==")[0].strip().lower() == name:
            return line.split("==")[1].strip()
    raise AssertionError(f"requirements.lock: no pin of {name}")


def test_installed_plugin_is_the_pinned_one() -> None:
    from importlib.metadata import version

    for name in ("snakemake-executor-plugin-slurm", "snakemake-executor-plugin-slurm-jobstep"):
        assert version(name) == _pinned(name), name


def test_plugin_options_of_the_script_exist() -> None:
    """Every --slurm-<option> of run.sh is a setting of the pinned plugin."""
    fields = {f.name for f in dataclasses.fields(plugin.ExecutorSettings)}
    options = set(re.findall(r"--slurm-([a-z0-9-]+)", SCRIPT.read_text()))
    assert options, "run.sh passes no plugin option"
    missing = sorted(o for o in options if o.replace("-", "_") not in fields)
    assert not missing, f"run.sh: options unknown to the plugin: {missing}"
    # squeue as the status command is what lets the test cluster run without slurmdbd
    assert "--slurm-status-command squeue" in SCRIPT.read_text()


def test_profile_is_the_cluster_one() -> None:
    profile = yaml.safe_load(PROFILE.read_text())
    assert profile["executor"] == "slurm"
    defaults = profile["default-resources"]
    # placeholders for the user's account and partition; the test passes its own
    assert {"slurm_account", "slurm_partition"} <= set(defaults)
    # a default cpus_per_task would override the threads of every rule
    assert "cpus_per_task" not in defaults
    assert profile["latency-wait"] >= 5


def test_grouped_rules_exist() -> None:
    profile = yaml.safe_load(PROFILE.read_text())
    rules = set()
    for smk in (ROOT / "workflow" / "rules").glob("*.smk"):
        rules |= set(re.findall(r"^\s*rule (\w+):", smk.read_text(), flags=re.M))
    unknown = sorted(set(profile["groups"]) - rules)
    assert not unknown, f"{PROFILE}: groups of rules that do not exist: {unknown}"
    assert set(profile["group-components"]) == set(profile["groups"].values())


def _results(folder: Path) -> Path:
    """A results folder with one table and one npz, as the workflow writes them."""
    (folder / "paper250" / "modes").mkdir(parents=True)
    (folder / "paper250" / "modes" / "modes.csv").write_text("speed_mps,weave_hz\n10.0,1.5\n")
    (folder / "paper250" / "linear_models.npz").write_bytes(b"PK\x03\x04 models")
    (folder / "paper250" / "side_view.png").write_bytes(b"not compared")
    return folder


def _compare(a: Path, b: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["bash", str(SCRIPT), "--compare", str(a), str(b)],
        capture_output=True,
        text=True,
        check=False,
    )


def test_comparison_passes_identical_runs(tmp_path: Path) -> None:
    done = _compare(_results(tmp_path / "a"), _results(tmp_path / "b"))
    assert done.returncode == 0, done.stderr
    assert "2 tables and npz identical" in done.stdout


@pytest.mark.parametrize(
    ("rel", "change"),
    [
        ("paper250/modes/modes.csv", "speed_mps,weave_hz\n10.0,1.5000000000000002\n"),
        ("paper250/linear_models.npz", "PK\x03\x04 modelz"),
        ("paper250/extra.csv", "a\n1\n"),
    ],
)
def test_comparison_reports_a_difference(tmp_path: Path, rel: str, change: str) -> None:
    a, b = _results(tmp_path / "a"), _results(tmp_path / "b")
    (b / rel).write_text(change)
    done = _compare(a, b)
    assert done.returncode == 1
    assert rel in done.stdout + done.stderr


def test_comparison_ignores_images(tmp_path: Path) -> None:
    a, b = _results(tmp_path / "a"), _results(tmp_path / "b")
    (b / "paper250" / "side_view.png").write_bytes(b"other pixels")
    assert _compare(a, b).returncode == 0
