"""Trim: the steady straight-running state of the motorcycle at a given speed.

The paper reaches it with a time simulation under a PID speed controller
(Section 2); here it is solved directly. At speed ``V`` the saddle point moves
straight ahead at ``V``, the vehicle is upright and every acceleration vanishes.
The unknowns are the saddle height ``z``, the chassis ``pitch``, the suspension
deflections (``swingarm``, ``fork``), the wheel spin rates, the steady
longitudinal slips (relaxation states) and the drive torque that balances
aerodynamic drag and rolling resistance; the equations are the in-plane
equations of motion (longitudinal, vertical, pitch, suspension, spins) and the
longitudinal relaxation equations. The out-of-plane equations hold by symmetry.

Newton's method with a complex-step Jacobian (one batched evaluation), kept
for the next iterations while each step shrinks at least tenfold (an
iteration then costs one evaluation of the equations); warm-started across a
speed sweep by :func:`trim_sweep` from an extrapolation of the previous trims
and their Jacobian.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from mozzi.dynamics import INPUTS, NumericModel, build_model, reference_state, state_derivative
from mozzi.jit import njit

_STEP = 1e-30  # complex step
#: A Jacobian is kept for the next iteration while the steps shrink at least this much.
_CONTRACTION = 0.1
#: Defaults of :func:`trim`: largest residual, step tolerance, iterations.
_TOL, _STEP_TOL, _MAX_ITER = 1e-4, 1e-11, 30


class TrimError(RuntimeError):
    """No steady straight-running state was found."""


@dataclass(frozen=True)
class OperatingPoint:
    """A trimmed steady straight-running state.

    Attributes
    ----------
    speed : float
        Forward speed of the saddle point (m/s).
    state : ndarray
        State vector (names in ``state_names``).
    inputs : ndarray
        Steering torque (0) and drive torque (N m).
    state_names : tuple of str
    normal_loads : tuple of float
        Rear and front tyre loads (N).
    residual : float
        Largest equation residual at the solution.
    iterations : int
        Newton iterations taken (those that reused an earlier Jacobian included).
    jacobian : ndarray or None
        Jacobian of the trim equations with respect to the unknowns, from the
        last iteration that evaluated it (a warm start at a nearby speed reuses it).
    """

    speed: float
    state: np.ndarray
    inputs: np.ndarray
    state_names: tuple[str, ...]
    normal_loads: tuple[float, float]
    residual: float
    iterations: int
    model: NumericModel | None = field(default=None, repr=False, compare=False)
    jacobian: np.ndarray | None = field(default=None, repr=False, compare=False)

    def value(self, name: str) -> float:
        """State value by name."""
        return float(self.state[self.state_names.index(name)])

    @property
    def drive_torque(self) -> float:
        """Drive torque at the rear wheel (N m)."""
        return float(self.inputs[1])

    def to_dict(self) -> dict[str, object]:
        """JSON-serialisable form."""
        return {
            "speed": self.speed,
            "state": dict(zip(self.state_names, map(float, self.state), strict=True)),
            "inputs": dict(zip(INPUTS, map(float, self.inputs), strict=True)),
            "normal_loads": {"rear": self.normal_loads[0], "front": self.normal_loads[1]},
            "residual": self.residual,
            "iterations": self.iterations,
        }


def _numeric(params: object) -> NumericModel:
    return params if isinstance(params, NumericModel) else build_model(params)


def _layout(nm: NumericModel) -> tuple[list[int], list[int]]:
    """Indices of the trim unknowns and of the equations in the state vector."""
    names = nm.state_names
    unknown = ["z", "pitch", "swingarm", "fork", "rear_spin_rate", "front_spin_rate"]
    unknown += ["rear_longitudinal_slip", "front_longitudinal_slip"]
    equations = ["u_x", "u_z", "omega_y", "swingarm_rate", "fork_rate"]
    equations += ["rear_spin_rate", "front_spin_rate"]
    equations += ["rear_longitudinal_slip", "front_longitudinal_slip"]
    return (
        [names.index(n) for n in unknown if n in names],
        [names.index(n) for n in equations if n in names],
    )


@njit(cache=True)
def _trial_states(base, y, perturbed, unknown, velocity, speed, n_inputs, torque):  # noqa: ANN001, ANN202
    """States and inputs of the unknowns ``y``: one row, or one complex step per unknown.

    Row ``a`` of the perturbed batch adds ``i h`` to unknown ``a``; the
    saddle-point velocity is ``speed`` along the (pitched) chassis x axis.
    """
    n = y.shape[0] if perturbed else 1
    pitch, u_x, u_z = velocity
    x = np.empty((n, base.shape[0]), dtype=np.complex128)
    inputs = np.zeros((n, n_inputs), dtype=np.complex128)
    for i in range(n):
        x[i] = base
        for a in range(unknown.shape[0]):
            x[i, unknown[a]] = y[a]
        inputs[i, torque] = y[-1]
        if perturbed and i < unknown.shape[0]:
            x[i, unknown[i]] += 1j * _STEP
        elif perturbed:
            inputs[i, torque] += 1j * _STEP
        x[i, u_x] = speed * np.cos(x[i, pitch])
        x[i, u_z] = speed * np.sin(x[i, pitch])
    return x, inputs


@njit(cache=True)
def _newton_step(inverse, r, y):  # noqa: ANN001, ANN202
    """The step ``-J^-1 r``, its size relative to ``1 + |y + step|`` and ``max |r|``."""
    n = r.shape[0]
    step = np.zeros(n)
    size = 0.0
    for a in range(n):
        for b in range(n):
            step[a] -= inverse[a, b] * r[b]
        size = max(size, abs(step[a]) / (1.0 + abs(y[a] + step[a])))
    return step, size, np.max(np.abs(r))


@dataclass(frozen=True)
class _Equations:
    """The trim equations of a model at one speed, as a function of the unknowns.

    The unknowns ``y`` are the states :func:`_layout` names and, last, the drive
    torque; the saddle-point velocity is ``speed`` along the pitched chassis.
    """

    nm: NumericModel
    speed: float
    unknown: np.ndarray
    equations: np.ndarray
    base: np.ndarray
    velocity: tuple[int, int, int]  # indices of pitch, u_x, u_z

    @classmethod
    def at(cls, nm: NumericModel, speed: float) -> _Equations:
        idx, eq = _layout(nm)
        base = reference_state(nm, speed).astype(np.complex128)
        velocity = tuple(nm.state_names.index(n) for n in ("pitch", "u_x", "u_z"))
        return cls(nm, speed, np.array(idx), np.array(eq), base, velocity)

    def states(self, y: np.ndarray, perturbed: bool = False) -> tuple[np.ndarray, np.ndarray]:
        """States and inputs at the unknowns ``y`` (one row; a complex step per unknown)."""
        return _trial_states(
            self.base, np.asarray(y, dtype=np.complex128), perturbed, self.unknown,
            self.velocity, self.speed, len(INPUTS), INPUTS.index("drive_torque"),
        )  # fmt: skip

    def residual(self, y: np.ndarray) -> np.ndarray:
        """The equations' residuals at ``y`` (one evaluation)."""
        xdot, _ = state_derivative(self.nm, *self.states(y))
        return xdot[0, self.equations].real

    def residual_and_jacobian(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Residuals and their Jacobian by the complex step (one batched evaluation)."""
        xdot, _ = state_derivative(self.nm, *self.states(y, perturbed=True))
        rates = xdot[:, self.equations]
        return rates[0].real, rates.imag.T / _STEP


def _inverse(jacobian: np.ndarray) -> np.ndarray | None:
    """Inverse of a Jacobian; None if it is not finite or singular."""
    if not np.all(np.isfinite(jacobian)):
        return None
    try:
        return np.linalg.inv(jacobian)
    except np.linalg.LinAlgError:
        return None


@dataclass(frozen=True)
class _Solution:
    """Where Newton's method stopped."""

    y: np.ndarray
    residual: float
    iterations: int
    jacobian: np.ndarray | None
    converged: bool


def _newton(
    eqs: _Equations,
    y: np.ndarray,
    jacobian: np.ndarray | None,
    tol: float,
    step_tol: float,
    max_iter: int,
) -> _Solution:
    """Newton's method from ``y``, reusing a Jacobian while it contracts the steps.

    ``jacobian`` (from a nearby solution, or None) serves the first iteration.
    A step from a reused Jacobian is taken when it is smaller than the previous
    step; the Jacobian is evaluated afresh (at the same unknowns) when the step
    is not smaller, and for the next iteration when it shrank less than
    :data:`_CONTRACTION`. A step of a reused Jacobian after which the largest
    residual grew (or is not finite) is taken back.
    """
    inverse = None if jacobian is None else _inverse(jacobian)
    residual, last = np.inf, np.inf
    undo = None  # the unknowns before a step taken with a reused Jacobian
    for iteration in range(1, max_iter + 1):  # noqa: B007 (reported after the loop)
        fresh = inverse is None
        if fresh:
            r, jacobian = eqs.residual_and_jacobian(y)
            inverse = _inverse(jacobian)
            if inverse is None:
                break
        else:
            r = eqs.residual(y)
        previous, (step, size, residual) = residual, _newton_step(inverse, r, y)
        if undo is not None and not residual <= previous:
            y, undo, inverse = undo, None, None  # back, and a fresh Jacobian there
            continue
        if not np.isfinite(residual):
            break
        if not fresh and not size < last:
            inverse = None  # not contracting: a fresh Jacobian at the same point
            continue
        trusted = fresh or size < _CONTRACTION * last
        undo = None if fresh else y
        y = y + step
        # Converged when the step is at rounding level (the residual then sits
        # at the noise floor of the stiffest force element) and small, with a
        # Jacobian that is fresh or has just shrunk the step tenfold.
        if trusted and size < step_tol and residual < tol:
            return _Solution(y, residual, iteration, jacobian, True)
        if not trusted:
            inverse = None
        last = size
    return _Solution(y, residual, iteration, jacobian, False)


def trim(
    params: object,
    speed: float,
    guess: OperatingPoint | None = None,
    tol: float = _TOL,
    step_tol: float = _STEP_TOL,
    max_iter: int = _MAX_ITER,
) -> OperatingPoint:
    """Steady straight-running state at ``speed``.

    Parameters
    ----------
    params : mozzi.parameters.Parameters or NumericModel
        The vehicle.
    speed : float
        Forward speed (m/s), > 0.
    guess : OperatingPoint, optional
        Warm start (e.g. the trim at a neighbouring speed): its unknowns, the
        spin rates scaled to ``speed``, and its Jacobian.
    tol : float
        Largest residual accepted (m/s^2, rad/s^2, 1/s): a sanity bound; with very
        stiff tyres the residual's rounding floor grows with the stiffness.
    step_tol : float
        Convergence: the last Newton step relative to ``1 + |unknown|``.
    max_iter : int
        Newton iterations allowed.

    Returns
    -------
    OperatingPoint

    Raises
    ------
    ValueError
        If ``speed`` is not a positive finite number.
    TrimError
        If no steady state is found (the message says how far it got).
    """
    speed = _checked(speed)
    nm = _numeric(params)
    return _trim_from(nm, speed, _start(nm, speed, guess), tol, step_tol, max_iter)


def _checked(speed: float) -> float:
    """The speed as a float (ValueError unless it is a positive finite number)."""
    if not np.isfinite(speed) or speed <= 0.0:
        raise ValueError(f"trim: speed must be > 0 m/s (got {speed})")
    return float(speed)


def _start(
    nm: NumericModel, speed: float, guess: OperatingPoint | None
) -> tuple[np.ndarray, np.ndarray | None]:
    """Unknowns and Jacobian to start from: the guess's (spin rates scaled), or the reference."""
    idx, _ = _layout(nm)
    if guess is None or guess.state_names != nm.state_names:
        return np.append(reference_state(nm, speed)[idx], 0.0), None
    y = np.append(guess.state[idx], guess.inputs[1])
    for name in ("rear_spin_rate", "front_spin_rate"):  # the wheels roll at the new speed
        if name in nm.state_names:
            y[idx.index(nm.state_names.index(name))] *= speed / guess.speed
    return y, guess.jacobian


def _trim_from(
    nm: NumericModel,
    speed: float,
    start: tuple[np.ndarray, np.ndarray | None],
    tol: float,
    step_tol: float,
    max_iter: int,
) -> OperatingPoint:
    """Solve the trim equations from ``start`` (unknowns, Jacobian or None)."""
    eqs = _Equations.at(nm, speed)
    sol = _newton(eqs, *start, tol, step_tol, max_iter)
    name = getattr(nm.params, "name", "?")
    if not sol.converged:
        raise TrimError(
            f"trim: no steady straight-running state at {speed} m/s for '{name}' (largest "
            f"residual {sol.residual:.3g} after {sol.iterations} Newton iterations)"
        )
    x, inputs = eqs.states(sol.y)
    x, inputs = x[0].real, inputs[0].real
    _, loads = state_derivative(nm, x, inputs)
    loads = (float(loads[0, 0].real), float(loads[0, 1].real))
    if min(loads) <= 0.0:
        raise TrimError(
            f"trim: no steady straight-running state at {speed} m/s for '{name}': the "
            f"equations balance only with a wheel off the road (tyre loads {loads[0]:.4g} N "
            f"rear, {loads[1]:.4g} N front)"
        )
    return OperatingPoint(
        speed=speed,
        state=x,
        inputs=inputs,
        state_names=nm.state_names,
        normal_loads=loads,
        residual=sol.residual,
        iterations=sol.iterations,
        model=nm,
        jacobian=sol.jacobian,
    )


def _predicted(nm: NumericModel, points: Sequence[OperatingPoint], speed: float) -> np.ndarray:
    """The unknowns at ``speed`` extrapolated from the last (up to three) trims of a sweep.

    A polynomial in speed through the points (Lagrange form): quadratic from
    three, linear from two.
    """
    idx, _ = _layout(nm)
    known = points[-3:]
    if len({speed, *(p.speed for p in known)}) <= len(known):  # a speed repeated
        return _start(nm, speed, points[-1])[0]
    y = np.zeros(len(idx) + 1)
    for i, a in enumerate(known):
        weight = 1.0
        for j, b in enumerate(known):
            if j != i:
                weight *= (speed - b.speed) / (a.speed - b.speed)
        y += weight * np.append(a.state[idx], a.inputs[1])
    return y


def trim_sweep(params: object, speeds: Sequence[float]) -> list[OperatingPoint]:
    """Trim at each speed, each warm-started from the previous ones.

    The first speed starts from the reference state, the second from the first
    trim (:func:`trim` with ``guess``), the others from an extrapolation of the
    previous trims; each reuses the Jacobian of the previous trim.
    """
    nm = _numeric(params)
    points: list[OperatingPoint] = []
    for speed in map(float, speeds):
        if len(points) < 2:
            points.append(trim(nm, speed, guess=points[-1] if points else None))
            continue
        speed = _checked(speed)
        start = (_predicted(nm, points, speed), points[-1].jacobian)
        points.append(_trim_from(nm, speed, start, _TOL, _STEP_TOL, _MAX_ITER))
    return points
