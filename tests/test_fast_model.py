"""The compiled evaluation, the trim with reused Jacobians and the extrapolated sweep
give the numbers of the model before them (``tests/data/model_reference.npz``).

The reference was written by ``tests/model_reference.py`` with the
evaluation, trim and linearisation that preceded the compiled batch loops
(LAPACK solve, BLAS products, Newton with a fresh Jacobian every iteration, the
sweep warm-started from the previous trim only). Every function on the path is
the same arithmetic in another order, so the differences are rounding:

- states, outputs, generalised forces and matrices to 1e-12 of their largest entry;
- trims to 1e-12 relative to ``1 + |x|`` (the Newton step tolerance is 1e-11);
- eigenvalues to ``1e-10 |lambda| + 1e-16 ||A||``: the second term is the
  backward error of the eigen-solver itself (the rigid-tyre benchmark limit
  has ``||A|| = 7e8``, where a rounding change of A moves its eigenvalues by
  1e-9 whatever the code).
"""

from __future__ import annotations

import importlib
import sys

import numpy as np
import pytest
from model_reference import REFERENCE
from model_reference import models as reference_models
from scipy.optimize import linear_sum_assignment

import mozzi
from mozzi.dynamics import _attitude, evaluate, state_derivative
from mozzi.linearise import jacobians_complex_step
from mozzi.small_linalg import solve_symmetric
from mozzi.trim import trim, trim_sweep

SETS = ("paper250", "sel2004", "benchmark_limit", "rigid_frame")


@pytest.fixture(scope="module")
def reference() -> dict[str, np.ndarray]:
    with np.load(REFERENCE) as data:
        return dict(data)


@pytest.fixture(scope="module")
def models() -> dict[str, object]:
    return reference_models()


def assert_close_to_scale(new: np.ndarray, ref: np.ndarray, rel: float = 1e-12) -> None:
    """Real and imaginary parts each within ``rel`` of their largest reference entry."""
    for part in (np.real, np.imag):
        scale = np.max(np.abs(part(ref)))
        assert np.max(np.abs(part(new) - part(ref)), initial=0.0) <= rel * scale


def assert_same_eigenvalues(A: np.ndarray, ref: np.ndarray) -> None:
    """Eigenvalues of A matched one to one with the reference ones (assignment on distance)."""
    lam = np.linalg.eigvals(A)
    rows, cols = linear_sum_assignment(np.abs(ref[:, None] - lam[None, :]))
    tol = 1e-10 * np.abs(ref[rows]) + 1e-16 * np.linalg.norm(A, np.inf)
    assert len(rows) == len(lam) == len(ref)
    assert np.all(np.abs(lam[cols] - ref[rows]) <= tol), np.max(
        np.abs(lam[cols] - ref[rows]) / tol
    )


@pytest.mark.parametrize("name", SETS)
def test_evaluation_matches_reference(name: str, models, reference) -> None:  # noqa: ANN001
    ev = evaluate(models[name], reference[f"{name}/evaluate_x"], reference[f"{name}/evaluate_u"])
    assert_close_to_scale(ev.xdot, reference[f"{name}/evaluate_xdot"])
    assert_close_to_scale(ev.y, reference[f"{name}/evaluate_y"])
    ref_force = reference[f"{name}/evaluate_gen_force"]
    assert_close_to_scale(ev.gen_force[:, : ref_force.shape[1]], ref_force)
    if models[name].params.rider_upper_body is None:
        # the degree of freedom added since (the rider's lean) has no body: no force
        assert np.all(ev.gen_force[:, ref_force.shape[1] :] == 0.0)
    xdot, loads = state_derivative(
        models[name], reference[f"{name}/evaluate_x"], reference[f"{name}/evaluate_u"]
    )
    np.testing.assert_array_equal(xdot, ev.xdot)
    names = mozzi.dynamics.OUTPUTS
    np.testing.assert_array_equal(loads[:, 0], ev.y[:, names.index("rear_normal_load")])


@pytest.mark.parametrize("name", SETS)
def test_cold_trims_and_linearisations_match_reference(name: str, models, reference) -> None:  # noqa: ANN001
    nm = models[name]
    for k, speed in enumerate(reference["cold_speeds"]):
        op = trim(nm, float(speed))
        state = reference[f"{name}/cold_state"][k]
        assert np.max(np.abs(op.state - state) / (1.0 + np.abs(state))) <= 1e-12
        np.testing.assert_allclose(
            op.inputs, reference[f"{name}/cold_inputs"][k], rtol=1e-9, atol=1e-12
        )
        np.testing.assert_allclose(op.normal_loads, reference[f"{name}/cold_loads"][k], rtol=1e-9)
        jac = jacobians_complex_step(nm, op.state, op.inputs)
        assert_same_eigenvalues(jac.A, reference[f"{name}/cold_eigenvalues"][k])
        if f"{name}/cold_A" in reference:
            for m in "ABCD":
                assert_close_to_scale(getattr(jac, m), reference[f"{name}/cold_{m}"][k])


@pytest.mark.parametrize("name", ["paper250", "sel2004"])
def test_warm_started_sweep_matches_reference(name: str, models, reference) -> None:  # noqa: ANN001
    nm = models[name]
    speeds = np.round(np.arange(5.0, 50.0 + 1e-9, 0.1), 10)
    kept = trim_sweep(nm, speeds)[::10]
    np.testing.assert_allclose([op.speed for op in kept], reference["sweep_speeds"])
    for k, op in enumerate(kept):
        state = reference[f"{name}/sweep_state"][k]
        assert np.max(np.abs(op.state - state) / (1.0 + np.abs(state))) <= 1e-12
        np.testing.assert_allclose(
            op.inputs, reference[f"{name}/sweep_inputs"][k], rtol=1e-9, atol=1e-12
        )
        A = jacobians_complex_step(nm, op.state, op.inputs).A
        assert_same_eigenvalues(A, reference[f"{name}/sweep_eigenvalues"][k])


def test_sweep_reuses_jacobians(models, monkeypatch: pytest.MonkeyPatch) -> None:  # noqa: ANN001
    """The extrapolated sweep needs a fresh Jacobian only at its start."""
    trim_module = sys.modules[importlib.import_module("mozzi.trim").__name__]
    fresh = []
    original = trim_module._Equations.residual_and_jacobian

    def counted(self, y):  # noqa: ANN001, ANN202
        fresh.append(self.speed)
        return original(self, y)

    monkeypatch.setattr(trim_module._Equations, "residual_and_jacobian", counted)
    speeds = np.round(np.arange(5.0, 50.0 + 1e-9, 0.1), 10)
    points = trim_sweep(models["paper250"], speeds)
    assert len(fresh) <= 5
    assert max(op.iterations for op in points[2:]) <= 6


def test_a_wrong_jacobian_is_replaced(models) -> None:  # noqa: ANN001
    """A warm start with a useless Jacobian still converges to the same trim."""
    nm = models["sel2004"]
    good = trim(nm, 20.0)
    for wrong in (
        -3.0 * good.jacobian,
        1e-6 * good.jacobian,  # a step far out, where the equations are not finite
        np.eye(len(good.jacobian)),
        np.full_like(good.jacobian, np.nan),
    ):
        guess = mozzi.OperatingPoint(**{**good.__dict__, "jacobian": wrong})
        op = trim(nm, 20.5, guess=guess)
        cold = trim(nm, 20.5)
        assert np.max(np.abs(op.state - cold.state) / (1.0 + np.abs(cold.state))) <= 1e-12


def test_solve_and_attitude_match_numpy() -> None:
    rng = np.random.default_rng(3)
    for n in (1, 5, 12):
        G = rng.standard_normal((n, n))
        A = G @ G.T + n * np.eye(n) + 1e-3j * rng.standard_normal((n, n))
        A = (A + A.T) / 2  # complex symmetric, positive definite real part: a mass matrix
        b = rng.standard_normal(n) + 1j * rng.standard_normal(n)
        x = solve_symmetric(A.copy(), b.copy())
        np.testing.assert_allclose(x, np.linalg.solve(A, b), rtol=1e-12)
    yaw, roll, pitch = 0.3 + 1e-30j, -0.2 + 0j, 0.1 + 2e-30j

    def rotation(axis: int, angle: complex) -> np.ndarray:
        c, s = np.cos(angle), np.sin(angle)
        i, j = [(1, 2), (2, 0), (0, 1)][axis]
        R = np.eye(3, dtype=complex)
        R[i, i], R[i, j], R[j, i], R[j, j] = c, -s, s, c
        return R

    expected = rotation(2, yaw) @ rotation(0, roll) @ rotation(1, pitch)
    np.testing.assert_allclose(_attitude(yaw, roll, pitch), expected, rtol=0, atol=1e-15)
    np.testing.assert_allclose(
        _attitude(yaw, roll, pitch).imag, expected.imag, rtol=1e-12, atol=1e-45
    )
