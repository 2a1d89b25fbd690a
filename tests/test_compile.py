"""The ``compile`` stage: one derivation and compilation before the jobs that use the model.

Its stamp names only what the compiled code depends on; it orders the jobs and
nothing else: with the caches cleared after it was written, a job still
derives and compiles what it needs.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from mozzi import model
from mozzi.stages.__main__ import main

ROOT = Path(__file__).resolve().parents[1]

JOB = """
import sys
import numpy as np
import mozzi
from mozzi import model
from mozzi.dynamics import build_model
nm = build_model(mozzi.load_parameters(sys.argv[1]))
ss = mozzi.linearise(nm, mozzi.trim(nm, 10.0))
print(model.generated_path().is_file())
np.save(sys.argv[2], np.asarray(ss.A))
"""


def test_stamp_names_the_model_and_numba_versions(tmp_path: Path) -> None:
    out = tmp_path / "results" / "model" / "compiled.json"
    args = ["compile", "--params", str(ROOT / "params/paper250.yaml"), "--out", str(out)]
    assert main(args) == 0
    stamp = json.loads(out.read_text())
    numba = pytest.importorskip("numba")
    assert stamp == {"model_version": model.model_version(), "numba": numba.__version__}
    assert model.generated_path().is_file()
    first = out.read_bytes()
    assert main(args) == 0
    assert out.read_bytes() == first  # deterministic: no times, no paths


@pytest.mark.slow
def test_a_job_compiles_lazily_when_the_cache_was_cleared(tmp_path: Path) -> None:
    """The stamp exists, the caches do not: the job derives, compiles and gives the same A."""
    import mozzi
    from mozzi.dynamics import build_model

    params = ROOT / "params/paper250.yaml"
    stamp = tmp_path / "results" / "model" / "compiled.json"
    assert main(["compile", "--params", str(params), "--out", str(stamp)]) == 0
    caches = {"MOZZI_CACHE_DIR": tmp_path / "mozzi-cache", "NUMBA_CACHE_DIR": tmp_path / "numba"}
    for folder in caches.values():
        shutil.rmtree(folder, ignore_errors=True)  # cleared after the stamp was written
    env = dict(os.environ, **{k: str(v) for k, v in caches.items()})
    done = subprocess.run(
        [sys.executable, "-c", JOB, str(params), str(tmp_path / "A.npy")],
        env=env, capture_output=True, text=True, timeout=600, check=True,
    )  # fmt: skip
    assert done.stdout.split() == ["True"]  # the generated code was written again
    assert any(caches["NUMBA_CACHE_DIR"].rglob("*.nbi"))  # and compiled into the cache
    nm = build_model(mozzi.load_parameters(params))
    expected = mozzi.linearise(nm, mozzi.trim(nm, 10.0)).A
    np.testing.assert_array_equal(np.load(tmp_path / "A.npy"), expected)
