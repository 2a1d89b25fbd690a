"""Compiled products and solve for the small matrices of one row of a batch.

The state derivative (:func:`mozzi.dynamics.derivative_batch`) works on 3 x 3
rotations, 3 x n wheel Jacobians and the n x n mass matrix of one state at a
time; written as loops these need no BLAS or LAPACK call and no copies, which
at this size cost more than the arithmetic. Complex throughout (the complex
step of :mod:`mozzi.linearise`).
"""

from __future__ import annotations

import numpy as np

from mozzi.jit import njit


@njit(cache=True)
def matvec(A, x):  # noqa: ANN001, ANN201
    """``A @ x`` for the small matrices of one row (a loop: no BLAS call, no copies)."""
    out = np.zeros(A.shape[0], dtype=np.complex128)
    for a in range(A.shape[0]):
        for b in range(A.shape[1]):
            out[a] += A[a, b] * x[b]
    return out


@njit(cache=True)
def matvec_t(A, x):  # noqa: ANN001, ANN201
    """``A.T @ x`` for the small matrices of one row."""
    out = np.zeros(A.shape[1], dtype=np.complex128)
    for a in range(A.shape[0]):
        for b in range(A.shape[1]):
            out[b] += A[a, b] * x[a]
    return out


@njit(cache=True)
def solve_symmetric(A, b):  # noqa: ANN001, ANN201
    """``A^-1 b`` for a symmetric positive definite ``A`` (``L D L^T``); overwrites ``A``.

    The mass matrix of one row is small (one row and column per free degree of
    freedom) and symmetric positive definite, its complex step included (the
    imaginary part is a perturbation): the factorisation needs no pivoting, and
    a loop is faster than a LAPACK call with its copies. No conjugation: the
    complex step needs the analytic continuation, ``A = L D L^T``.
    """
    n = b.shape[0]
    d = np.empty(n, dtype=np.complex128)
    for j in range(n):
        pivot = A[j, j]
        for k in range(j):
            pivot -= A[j, k] * A[j, k] * d[k]
        d[j] = pivot
        for i in range(j + 1, n):
            total = A[i, j]
            for k in range(j):
                total -= A[i, k] * A[j, k] * d[k]
            A[i, j] = total / pivot
    x = b.copy()
    for i in range(n):  # L z = b
        for k in range(i):
            x[i] -= A[i, k] * x[k]
    for i in range(n):  # D w = z
        x[i] = x[i] / d[i]
    for i in range(n - 1, -1, -1):  # L^T x = w
        for k in range(i + 1, n):
            x[i] -= A[k, i] * x[k]
    return x
