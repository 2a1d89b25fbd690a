"""Write tests/data/model_reference.npz: the model's numbers that tests/test_fast_model.py keeps.

Run from the project root (``python tests/model_reference.py``). The
stored file was written by the model code before its evaluation was moved into
compiled batch helpers (the code whose A matrices the workflow baselines hold);
rerunning this script with later code writes that code's numbers instead, so
only rerun it when a change of the physics is intended.

Contents, for each set ``s`` (``paper250``, ``sel2004``, ``benchmark_limit``,
``rigid_frame`` = paper250 with the twist joint locked):

- ``s/evaluate_*``: state derivative, outputs and generalised forces of three
  complex states around the 10 m/s trim (seeded random perturbations, complex
  parts as in a complex step but larger, so that they carry information);
- ``s/cold_*``: trims from the reference state (no warm start) at
  ``cold_speeds``: state, inputs, normal loads, eigenvalues of A, and for
  paper250 and sel2004 the matrices A, B, C, D;
- ``s/sweep_*`` (paper250, sel2004): the warm-started sweep 5-50 m/s in
  0.1 m/s steps, every 10th speed: state, inputs, eigenvalues.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import mozzi
from mozzi.dynamics import build_model, evaluate
from mozzi.linearise import jacobians_complex_step
from mozzi.trim import trim, trim_sweep

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "tests" / "data" / "model_reference.npz"
COLD_SPEEDS = np.array([5.0, 12.3, 30.0, 50.0])
SWEEP = np.round(np.arange(5.0, 50.0 + 1e-9, 0.1), 10)
SWEEP_EVERY = 10


def models() -> dict[str, object]:
    """The numeric models of the stored sets."""
    load = mozzi.load_parameters
    return {
        "paper250": build_model(load(ROOT / "params/paper250.yaml")),
        # written before the rider-lean joint existed: SEL2004 with its rider locked
        "sel2004": build_model(
            load(ROOT / "params/sel2004.yaml", ROOT / "params/variants/sel2004_locked_rider.yaml")
        ),
        "benchmark_limit": build_model(load(ROOT / "params/benchmark_limit.yaml")),
        "rigid_frame": build_model(
            load(ROOT / "params/paper250.yaml", ROOT / "params/variants/paper250_rigid_frame.yaml")
        ),
    }


def evaluation_states(nm: object, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Three complex states and inputs around the 10 m/s trim."""
    rng = np.random.default_rng(seed)
    op = trim(nm, 10.0)
    n = nm.n_states
    x = (
        op.state[None, :]
        + 1e-2 * rng.standard_normal((3, n))
        + 1e-3j * rng.standard_normal((3, n))
    )
    u = op.inputs[None, :] + rng.standard_normal((3, 2)) + 1e-2j * rng.standard_normal((3, 2))
    return x, u


def main() -> None:
    """Write the reference file."""
    out: dict[str, np.ndarray] = {"cold_speeds": COLD_SPEEDS, "sweep_speeds": SWEEP[::SWEEP_EVERY]}
    for k, (name, nm) in enumerate(models().items()):
        x, u = evaluation_states(nm, seed=k)
        ev = evaluate(nm, x, u)
        out |= {f"{name}/evaluate_x": x, f"{name}/evaluate_u": u}
        out |= {f"{name}/evaluate_xdot": ev.xdot, f"{name}/evaluate_y": ev.y}
        out[f"{name}/evaluate_gen_force"] = ev.gen_force
        cold = [trim(nm, float(v)) for v in COLD_SPEEDS]
        jac = [jacobians_complex_step(nm, op.state, op.inputs) for op in cold]
        out[f"{name}/cold_state"] = np.array([op.state for op in cold])
        out[f"{name}/cold_inputs"] = np.array([op.inputs for op in cold])
        out[f"{name}/cold_loads"] = np.array([op.normal_loads for op in cold])
        out[f"{name}/cold_eigenvalues"] = np.array([np.linalg.eigvals(j.A) for j in jac])
        if name in ("paper250", "sel2004"):
            for m in "ABCD":
                out[f"{name}/cold_{m}"] = np.array([getattr(j, m) for j in jac])
            points = trim_sweep(nm, SWEEP)[::SWEEP_EVERY]
            out[f"{name}/sweep_state"] = np.array([op.state for op in points])
            out[f"{name}/sweep_inputs"] = np.array([op.inputs for op in points])
            out[f"{name}/sweep_eigenvalues"] = np.array(
                [
                    np.linalg.eigvals(jacobians_complex_step(nm, op.state, op.inputs).A)
                    for op in points
                ]
            )
    np.savez_compressed(REFERENCE, **out)


if __name__ == "__main__":
    main()
