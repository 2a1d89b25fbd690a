"""Mutation tests: the kinematic checks catch the sign errors the baselines let through.

Each mutation is a precise text substitution in a copy of ``src/`` (it fails
loudly if the line is not found exactly once); ``tests/test_kinematics.py`` then
runs in a subprocess against the copy (``PYTHONPATH=<copy>/src``) and must fail,
with exactly the tests that guard against that error failing and the others
passing (which shows the session itself ran).

- ``dynamics.evaluate`` with the sign of ``angular_velocity_x`` flipped: passes
  every test of test_model, test_modes_real, test_screw and test_centrodes
  (audit), caught by the kinematic checks (a)-(c).
- ``screw.chassis_amplitudes`` with the roll rate (the x angular velocity)
  flipped, on every path or only where it is taken as lambda times the roll
  amplitude: passes the screw and centrode tests (closed form and animation
  share the amplitudes), caught by the velocity-centre check (d).

None of them touches ``model.py``, so the generated-code cache (keyed by a hash
of ``model.py``) is the user's: ``MOZZI_CACHE_DIR`` is redirected only for a
mutation of ``model.py``. The mutation of ``dynamics.py`` costs a numba
compile of its jitted functions (numba keys its cache by the source file's
contents), about 8 s; the others reuse the copied caches.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
KINEMATICS = "tests/test_kinematics.py"
#: Exit code of test_kinematics.py when mozzi came from elsewhere (WRONG_SOURCE_EXIT).
WRONG_SOURCE_EXIT = 17

A_POINT = "test_second_point_moves_with_v0_plus_omega_cross_r"
A_GENERAL = "test_point_velocity_at_a_general_attitude"
B_EULER = "test_angular_velocity_is_the_euler_rate_relation"
C_AXIS = "test_screw_axis_is_the_same_from_two_points"
D_CENTRE = "test_velocity_centre_has_no_in_plane_velocity"


@dataclass(frozen=True)
class Mutation:
    """A one-line text substitution in a package file and the tests that must catch it.

    Attributes
    ----------
    path : str
        File relative to ``src/``.
    old, new : str
        The exact line (with indentation and newline) and its replacement.
    killers : frozenset of str
        Test functions of test_kinematics.py that must fail (a test counts as
        failed if any of its parametrisations does); every other must pass.
    """

    path: str
    old: str
    new: str
    killers: frozenset[str]


MUTATIONS = {
    "angular_velocity_x_sign": Mutation(
        "mozzi/dynamics.py",
        '    signs[OUTPUTS.index("front_suspension_travel")] = -1.0\n',
        '    signs[OUTPUTS.index("front_suspension_travel")] = -1.0\n'
        '    signs[OUTPUTS.index("angular_velocity_x")] = -1.0\n',
        # (d) with the outputs is consistent with the flipped output and passes;
        # its "angles" variant (omega = lambda x angles) fails
        frozenset({A_POINT, A_GENERAL, B_EULER, C_AXIS, D_CENTRE}),
    ),
    "roll_rate_sign": Mutation(
        "mozzi/screw.py",
        "    omega = get(ANGULAR_VELOCITY_OUTPUTS, lam * angles)\n",
        "    omega = get(ANGULAR_VELOCITY_OUTPUTS, lam * angles) * np.array([-1.0, 1.0, 1.0])\n",
        frozenset({D_CENTRE}),
    ),
    "roll_rate_sign_from_angles": Mutation(
        "mozzi/screw.py",
        "    omega = get(ANGULAR_VELOCITY_OUTPUTS, lam * angles)\n",
        "    omega = get(ANGULAR_VELOCITY_OUTPUTS, lam * angles * np.array([-1.0, 1.0, 1.0]))\n",
        frozenset({D_CENTRE}),
    ),
}


def mutated_copy(mutation: Mutation, folder: Path) -> Path:
    """Copy ``src/`` into ``folder`` and apply ``mutation`` there.

    Parameters
    ----------
    mutation : Mutation
    folder : Path
        Empty scratch folder.

    Returns
    -------
    Path
        The copied ``src`` folder (for ``PYTHONPATH``).

    Raises
    ------
    AssertionError
        If the line to replace does not occur exactly once.
    """
    src = folder / "src"
    shutil.copytree(ROOT / "src", src, ignore=shutil.ignore_patterns("*.egg-info"))
    target = src / mutation.path
    text = target.read_text()
    count = text.count(mutation.old)
    assert count == 1, f"{mutation.path}: {mutation.old.strip()!r} found {count} times"
    target.write_text(text.replace(mutation.old, mutation.new))
    # no stale bytecode of the original can be picked up
    for pyc in (target.parent / "__pycache__").glob(f"{target.stem}.*.pyc"):
        pyc.unlink()
    return src


def failed_tests(output: str) -> set[str]:
    """Names of the test functions reported ``FAILED`` in a pytest summary."""
    return set(re.findall(rf"^FAILED {re.escape(KINEMATICS)}::(\w+)", output, re.MULTILINE))


@pytest.mark.slow
@pytest.mark.parametrize("name", list(MUTATIONS))
def test_kinematic_checks_catch_the_mutation(name, tmp_path):  # noqa: ANN001
    mutation = MUTATIONS[name]
    src = mutated_copy(mutation, tmp_path)
    env = dict(os.environ, PYTHONPATH=str(src), MOZZI_EXPECTED_SOURCE=str(src))
    if mutation.path == "mozzi/model.py":  # a new model version: keep the user's cache clean
        env["MOZZI_CACHE_DIR"] = str(tmp_path / "cache")
    where = subprocess.run(
        [sys.executable, "-c", "import mozzi; print(mozzi.__file__)"],
        env=env,
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    assert Path(where.stdout.strip()).is_relative_to(src), where.stdout
    run = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "--tb=line", KINEMATICS],
        env=env,
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=600,
    )
    report = run.stdout[-4000:] + run.stderr[-2000:]
    assert run.returncode != WRONG_SOURCE_EXIT, report
    assert run.returncode == 1, report  # 1: tests ran and some failed
    assert failed_tests(run.stdout) == mutation.killers, report
    assert not re.search(r"^ERROR ", run.stdout, re.MULTILINE), report
    assert re.search(r"\d+ passed", run.stdout), report
