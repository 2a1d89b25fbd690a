"""Nonlinear simulation against the linear model.

A small steering-torque pulse excites weave and wobble; their frequencies and
damping ratios, fitted from the nonlinear free response by the matrix-pencil
method, must agree with the eigenvalues of the linearisation at the same trim
(frequency within 2e-5 relative, damping ratio within 5e-5).

A constant steering torque leads into a steady turn at about 15 degrees of
roll, which must equal the roll of the moment balance about the contact line
with the tyres' crown radii and the wheels' gyroscopic moment.
"""

from __future__ import annotations

import numpy as np
import pytest

import mozzi
from mozzi.derived import derived_quantities
from mozzi.identification.pencil import frequency_damping, matrix_pencil, nearest_pole
from mozzi.simulate import simulate, steer_torque_pulse

LATERAL_ANGLES = ("roll", "yaw", "steer")
#: Agreement of the matrix-pencil fit with the eigenvalues. Achieved (0.5 N m, 20 ms
#: pulse, both sets at 10 and 30 m/s): 1.6e-6 relative in frequency and 4.4e-6 in
#: damping ratio (sel2004's wobble at 10 m/s, which decays fastest); the others
#: are below 3e-7. A tenth of the pulse gives errors of the same order (the fit,
#: not the nonlinearity, limits them), ten times the pulse up to 1.2e-3 (paper250
#: at 10 m/s, where weave and wobble grow): the response is linear.
FREQUENCY_RTOL = 2e-5
DAMPING_ATOL = 5e-5


def weave_and_wobble(ss) -> tuple[complex, complex]:  # noqa: ANN001
    """Weave (slowest oscillatory lateral root) and wobble (steer-dominated, 4-12 Hz)."""
    values, vectors = np.linalg.eig(ss.A)
    idx = [ss.state_labels.index(n) for n in LATERAL_ANGLES]
    candidates = []
    for value, vector in zip(values, vectors.T, strict=True):
        if value.imag <= 1.0 or value.imag > 2 * np.pi * 15:
            continue
        angles = np.abs(vector[idx])
        if angles.sum() == 0:
            continue
        candidates.append((value, angles / angles.sum()))
    weave = min(candidates, key=lambda c: c[0].imag if c[1][0] > 0.2 else np.inf)[0]
    in_band = [c for c in candidates if 2 * np.pi * 4 < c[0].imag < 2 * np.pi * 12]
    wobble = max(in_band, key=lambda c: c[1][2])[0]
    return weave, wobble


@pytest.mark.parametrize("speed", [10.0, 30.0])
@pytest.mark.parametrize("name", ["sel2004", "paper250"])
def test_pulse_response_matches_eigenvalues(name, speed, request) -> None:  # noqa: ANN001
    nm = request.getfixturevalue(name)
    op = mozzi.trim(nm, speed)
    ss = mozzi.linearise(nm, op)
    dt = 0.002
    t = np.arange(0.0, 2.0, dt)
    sim = simulate(nm, op, t, steer_torque=steer_torque_pulse(0.5, 0.02))
    free = t >= 0.05
    outputs = ("steer_rate", "roll_rate", "yaw_rate", "twist_rate")
    signals = np.column_stack([sim.output(o)[free] for o in outputs])
    signals /= np.abs(signals).max(axis=0)
    poles = matrix_pencil(signals[::2], 2 * dt, order=40)
    steer = sim.output("steer") - op.value("steer")
    assert 1e-5 < np.abs(steer).max() < 0.02  # small: the linear regime
    for eigenvalue in weave_and_wobble(ss):
        fitted = nearest_pole(poles, eigenvalue)
        f_lin, z_lin = frequency_damping(eigenvalue)
        f_fit, z_fit = frequency_damping(fitted)
        assert f_fit == pytest.approx(f_lin, rel=FREQUENCY_RTOL, abs=0)
        assert z_fit == pytest.approx(z_lin, rel=0, abs=DAMPING_ATOL)


def _rotation(yaw: float, roll: float, pitch: float) -> np.ndarray:
    """Chassis attitude (SAE yaw-roll-pitch, ``Rz Rx Ry``): columns = chassis axes."""
    cy, sy, cr, sr = np.cos(yaw), np.sin(yaw), np.cos(roll), np.sin(roll)
    cp, sp = np.cos(pitch), np.sin(pitch)
    rz = np.array([[cy, -sy, 0.0], [sy, cy, 0.0], [0.0, 0.0, 1.0]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cr, -sr], [0.0, sr, cr]])
    ry = np.array([[cp, 0.0, sp], [0.0, 1.0, 0.0], [-sp, 0.0, cp]])
    return rz @ rx @ ry


def steady_turn_roll(
    lateral_acceleration: float,
    yaw_rate: float,
    mass: float,
    height: float,
    crown: float,
    spin_momentum: float,
    gravity: float,
) -> float:
    """Roll angle of a steady turn from the moment balance about the contact line.

    Toroidal tyres touch the road below the centres of their crown circles,
    which lie in the vehicle's plane at height ``t`` above the road; the centre
    of mass is ``h - t`` from them along that plane. With the roll ``phi``, the
    lateral acceleration ``a = V r`` of the centre of mass and the wheels' spin
    angular momentum ``H`` (precessing at the yaw rate ``r``), the moment about
    the line through the contact points is zero::

        m g (h - t) sin(phi) = m a (t + (h - t) cos(phi)) + H r cos(phi).

    Without ``H`` this is Cossalter's roll angle with tyre thickness,
    ``phi = phi_i + asin(t sin(phi_i) / (h - t))`` with ``tan(phi_i) = a / g``;
    with it, his gyroscopic correction of the roll angle (``tan(phi) ~= a/g
    (1 + H / (m h V))`` for thin tyres): V. Cossalter, *Motorcycle Dynamics*,
    2nd ed. (2006), steady turning (roll angle with tyre thickness; gyroscopic
    effect).

    Parameters
    ----------
    lateral_acceleration : float
        ``a = V r`` of the centre of mass, m/s^2 (magnitude).
    yaw_rate : float
        ``r``, rad/s (magnitude).
    mass : float
        Total mass, kg.
    height : float
        Height of the centre of mass above the road, upright, m.
    crown : float
        Height ``t`` of the crown centres above the road: crown radius less
        radial deflection, one equivalent for both tyres, m.
    spin_momentum : float
        ``sum I_spin |omega_spin|`` of the wheels, kg m^2/s.
    gravity : float
        m/s^2.

    Returns
    -------
    float
        Roll angle (magnitude), rad, by Newton's method from the thin-tyre value.
    """
    a, r, m, h, t, H, g = (
        lateral_acceleration, yaw_rate, mass, height, crown, spin_momentum, gravity
    )  # fmt: skip
    phi = np.arctan(a / g)
    for _ in range(50):
        f = (
            m * g * (h - t) * np.sin(phi)
            - m * a * (t + (h - t) * np.cos(phi))
            - H * r * np.cos(phi)
        )
        df = m * g * (h - t) * np.cos(phi) + m * a * (h - t) * np.sin(phi) + H * r * np.sin(phi)
        step = f / df
        phi -= step
        if abs(step) < 1e-15:
            break
    return float(phi)


#: Steady turn of sel2004 (rider's lean locked): 30 N m of steering torque from 20 m/s,
#: with the drive torque raised by 20.8 N m (found by a secant search so that the speed
#: settles, at 20.1 m/s: the tyres' cornering drag). After 8 s: roll 15.57 degrees, yaw rate
#: 0.115 rad/s, steer 0.13 degrees, speed change 3.6e-4 m/s^2, roll rate 3e-7 rad/s.
TURN_SPEED = 20.0
TURN_STEER_TORQUE = 30.0
TURN_EXTRA_DRIVE = 20.8
#: Measured roll / predicted roll - 1: -1.2e-3 (what is left out: the aerodynamic
#: lift about the contact line, which lies t sin(phi) inside the vehicle's plane,
#: about 6e-4, and the steered front frame). With the static crown radii instead
#: of the deflected ones the prediction is 2.0 % high, without the gyroscopic
#: moment 2.6 % low, with knife-edge tyres 13 % low, and atan(V r / g) is 15 % low.
TURN_RTOL = 5e-3


def test_steady_turn_under_steering_torque(sel2004_locked_rider) -> None:  # noqa: ANN001
    """A right steering torque countersteers into a steady left turn at 15 degrees of roll.

    The roll equals that of the moment balance about the contact line
    (:func:`steady_turn_roll`) with the crown radii less the tyre deflections,
    mass-weighted (load-weighted: the contact line is straight, so the crown
    height under the centre of mass is the interpolation by the load split),
    and the gyroscopic moment of the wheels.
    """
    sel2004 = sel2004_locked_rider  # a rigid rider: the balance treats one body
    op = mozzi.trim(sel2004, TURN_SPEED)
    t = np.linspace(0.0, 8.0, 801)
    sim = simulate(
        sel2004,
        op,
        t,
        steer_torque=lambda time: TURN_STEER_TORQUE if time > 0.1 else 0.0,
        drive_torque=lambda time: op.drive_torque + (TURN_EXTRA_DRIVE if time > 0.1 else 0.0),
    )
    roll, yaw_rate = sim.output("roll")[-1], sim.output("yaw_rate")[-1]
    assert yaw_rate < 0 and roll < 0  # countersteering: torque right, turn left
    # steady: measured roll rate 3e-7 rad/s, speed change 3.6e-4 m/s^2
    assert abs(sim.output("roll_rate")[-1]) < 1e-5
    speed = np.hypot(sim.output("saddle_vx"), sim.output("saddle_vy"))
    assert abs(np.gradient(speed, t)[-1]) < 5e-3
    params = sel2004.params
    d = derived_quantities(params)
    names = list(sel2004.state_names)
    x = sim.x[-1]
    # centre-of-mass velocity from the saddle's: v_S + omega x (R r_G)
    attitude = _rotation(*(x[names.index(n)] for n in ("yaw", "roll", "pitch")))
    (x_g, z_g), (x_s, z_s) = d.centre_of_mass, d.saddle_point
    r_g = np.array([x_g - x_s, 0.0, z_g - z_s])
    v_s = np.array([sim.output(n)[-1] for n in ("saddle_vx", "saddle_vy", "saddle_vz")])
    omega = np.array([sim.output(f"angular_velocity_{c}")[-1] for c in "xyz"])
    v_g = v_s + np.cross(omega, attitude @ r_g)
    r = abs(omega[2])
    loads = (sim.output("rear_normal_load")[-1], sim.output("front_normal_load")[-1])
    tyres = (params.rear_tyre, params.front_tyre)
    crowns = [
        ty.crown_radius - load / ty.radial_stiffness for ty, load in zip(tyres, loads, strict=True)
    ]
    crown = float(np.dot(loads, crowns) / np.sum(loads))
    spin = params.rear_wheel.spin_inertia * abs(x[names.index("rear_spin_rate")])
    spin += params.front_wheel.spin_inertia * abs(x[names.index("front_spin_rate")])
    predicted = steady_turn_roll(
        np.hypot(v_g[0], v_g[1]) * r,
        r,
        d.total_mass,
        -d.centre_of_mass[1],
        crown,
        spin,
        params.gravity,
    )
    assert np.degrees(abs(roll)) > 15.0
    assert abs(roll) == pytest.approx(predicted, rel=TURN_RTOL)


@pytest.mark.parametrize("start", [0.2, 1.0])
def test_an_input_is_honoured_wherever_it_starts(sel2004_locked_rider, start):
    sel2004 = sel2004_locked_rider  # the rigid rider: the recorded peak below
    # From a steady state an adaptive integrator takes long steps; a pulse starting
    # after the first step used to be stepped over (zero response). The response to
    # a pulse at `start` is the response to a pulse at 0, delayed (time invariance).
    op = mozzi.trim(sel2004, 30.0)
    t = np.linspace(0.0, 3.0, 601)  # 5 ms
    k = int(round(start / 0.005))

    def roll_rate(begin: float) -> np.ndarray:
        sim = simulate(sel2004, op, t, steer_torque=steer_torque_pulse(20.0, 0.05, begin))
        return sim.output("roll_rate") - sim.output("roll_rate")[0]

    delayed, at_zero = roll_rate(start), roll_rate(0.0)
    assert np.abs(at_zero).max() == pytest.approx(0.1586, rel=1e-3)
    np.testing.assert_allclose(delayed[:k], 0.0, atol=1e-12)  # nothing before the pulse
    # achieved 3e-11 rad/s (start 1.0) against a peak of 0.159 rad/s
    np.testing.assert_allclose(delayed[k:], at_zero[: len(t) - k], atol=1e-9)
