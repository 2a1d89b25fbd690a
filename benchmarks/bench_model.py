"""Benchmark of the model: derivation and code generation, trim + linearisation.

Prints its figures (run: ``make bench`` or ``python benchmarks/bench_model.py``):

1. symbolic derivation, code generation and the first (compiling) call, in a
   fresh process with an empty cache directory;
2. trim + linearisation + eigenvalues at one speed (median over a sweep, each
   speed trimmed from the reference state, no warm start);
3. a sweep of 451 speeds (5 to 50 m/s in 0.1 m/s steps), warm-started.
"""

from __future__ import annotations

import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

COLD = """
import time
t0 = time.perf_counter()
from mozzi import model
m = model.derive()
t1 = time.perf_counter()
source = model.generate_source(m)
t2 = time.perf_counter()
path = model.ensure_generated()
module = model.generated_module()
import numpy as np
q = np.zeros(len(model.COORDINATES), complex); p = np.ones(len(model.PARAMETER_NAMES))
module.eom_batch(q[None, :], q[None, :], p)
t3 = time.perf_counter()
print(f"{t1 - t0:.2f} {t2 - t1:.2f} {t3 - t2:.2f}")
"""


def cold_generation() -> tuple[float, float, float]:
    """Derivation, code generation and compile times in a fresh process."""
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, MOZZI_CACHE_DIR=cache)
        out = subprocess.run(
            [sys.executable, "-c", COLD], env=env, capture_output=True, text=True, check=True
        ).stdout.split()
    return tuple(float(v) for v in out)


def main() -> None:
    """Print the benchmark figures."""
    import mozzi
    from mozzi.dynamics import build_model
    from mozzi.trim import trim_sweep

    derive, codegen, compile_ = cold_generation()
    print(f"derivation (Kane, sympy)            {derive:6.2f} s")
    print(f"code generation (cse + printing)    {codegen:6.2f} s")
    print(f"derive + generate                   {derive + codegen:6.2f} s  (target <= 30 s)")
    print(f"numba compile of the generated code {compile_:6.2f} s  (cached on disk afterwards)")

    speeds = np.round(np.arange(5.0, 50.0 + 1e-9, 0.1), 10)
    for name in ("paper250", "sel2004"):
        nm = build_model(mozzi.load_parameters(ROOT / "params" / f"{name}.yaml"))
        mozzi.linearise(nm, mozzi.trim(nm, 10.0))  # warm up the JIT
        times = []
        for v in speeds:
            t0 = time.perf_counter()
            ss = mozzi.linearise(nm, mozzi.trim(nm, float(v)))
            np.linalg.eigvals(ss.A)
            times.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        for op in trim_sweep(nm, speeds):
            np.linalg.eigvals(mozzi.linearise(nm, op).A)
        sweep = time.perf_counter() - t0
        print(
            f"{name:9s} trim+linearise+eig, one speed: median {np.median(times) * 1e3:5.2f} ms"
            f" (target <= 2 ms); sweep of {len(speeds)} speeds {sweep:5.2f} s (target <= 3 s)"
        )


if __name__ == "__main__":
    main()
