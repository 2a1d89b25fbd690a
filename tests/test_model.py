"""Validation of the motorcycle model: kinematics, statics, symmetry, Jacobians."""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sm
import sympy.physics.mechanics as me

import mozzi
from mozzi import derived, model, tyre
from mozzi.dynamics import OUTPUTS, evaluate
from mozzi.linearise import jacobians_central, jacobians_complex_step
from mozzi.trim import TrimError

IN_PLANE = {"x", "z", "pitch", "swingarm", "fork", "rear_spin", "front_spin"}
IN_PLANE |= {"u_x", "u_z", "omega_y", "swingarm_rate", "fork_rate"}
IN_PLANE |= {"rear_spin_rate", "front_spin_rate", "rear_longitudinal_slip"}
IN_PLANE |= {"front_longitudinal_slip"}
#: Outputs of the out-of-plane motion (the others are in-plane).
LATERAL_OUTPUTS = {"saddle_y", "saddle_vy", "roll", "yaw", "roll_rate", "yaw_rate"}
LATERAL_OUTPUTS |= {"angular_velocity_x", "angular_velocity_z", "steer", "steer_rate"}
LATERAL_OUTPUTS |= {"twist", "twist_rate"}


def test_euler_rate_inverse_matches_sympy() -> None:
    """The closed-form yaw-roll-pitch rates reproduce the chassis angular velocity."""
    yaw, roll, pitch = me.dynamicsymbols("yaw roll pitch")
    wx, wy, wz = sm.symbols("wx wy wz")
    N = me.ReferenceFrame("N")
    C = N.orientnew("C", "Body", [yaw, roll, pitch], "ZXY")
    t = me.dynamicsymbols._t
    w = C.ang_vel_in(N).to_matrix(C)
    roll_rate = sm.cos(pitch) * wx + sm.sin(pitch) * wz
    yaw_rate = (-sm.sin(pitch) * wx + sm.cos(pitch) * wz) / sm.cos(roll)
    pitch_rate = wy - yaw_rate * sm.sin(roll)
    rates = {yaw.diff(t): yaw_rate, roll.diff(t): roll_rate, pitch.diff(t): pitch_rate}
    values = {yaw: 0.3, roll: -0.4, pitch: 0.2, wx: 1.1, wy: -0.7, wz: 0.5}
    got = [float(sm.N(wi.subs(rates).subs(values))) for wi in w]
    np.testing.assert_allclose(got, [1.1, -0.7, 0.5], rtol=1e-12)


def test_mass_matrix_symmetric_positive_definite(sel2004) -> None:  # noqa: ANN001
    gen = model.generated_module()
    q = np.zeros(len(model.COORDINATES), dtype=complex)
    q[6], q[7], q[8], q[11] = 0.2, 0.05, -0.02, 0.01
    M = gen.mass_matrix(q, sel2004.p).real
    np.testing.assert_allclose(M, M.T, rtol=0, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_toroidal_contact_geometry() -> None:
    """A wheel leaning right by g touches the road (R - rho) sin g left of its centre."""
    tp = np.zeros(len(tyre.TYRE_FIELDS))
    tp[tyre.T["radius"]], tp[tyre.T["crown_radius"]] = 0.30, 0.07
    tp[tyre.T["radial_stiffness"]] = 1.0e5
    g = 0.4
    height = 0.25
    centre = np.array([0.0, 0.0, -height], dtype=complex)
    axis = np.array([0.0, np.cos(g), np.sin(g)], dtype=complex)  # leaning right
    rolling = np.array([1.0, 0.0, 0.0], dtype=complex)
    spin = np.zeros(3, dtype=complex)
    contact, *_, fz, _, _, camber, _ = tyre.contact_kinematics(centre, axis, rolling, spin, tp)
    assert contact[1].real == pytest.approx(-(0.30 - 0.07) * np.sin(g), abs=1e-12)
    penetration = -height + (0.30 - 0.07) * np.cos(g) + 0.07
    assert fz.real == pytest.approx(1.0e5 * penetration, rel=1e-12)
    assert camber.real == pytest.approx(g, rel=1e-12)


@pytest.mark.parametrize("name", ["sel2004", "paper250"])
def test_static_loads_match_centre_of_mass(name, request) -> None:  # noqa: ANN001
    """Trimmed tyre loads at low speed equal the static split from the CoM (0.1 %)."""
    nm = request.getfixturevalue(name)
    static = derived.derived_quantities(nm.params)
    op = mozzi.trim(nm, 1.0)
    expected = (static.rear_static_load, static.front_static_load)
    np.testing.assert_allclose(op.normal_loads, expected, rtol=1e-3)


@pytest.mark.parametrize("name", ["sel2004", "paper250", "benchmark_limit"])
def test_straight_running_decouples(name, request) -> None:  # noqa: ANN001
    """In-plane and out-of-plane states, inputs and outputs do not couple in straight running.

    Exactly: the trim is upright and symmetric, so every coupling derivative is
    a product with an exact zero (measured 0 for A, B and C of all three sets at
    5, 20 and 50 m/s).
    """
    nm = request.getfixturevalue(name)
    ss = mozzi.linearise(nm, mozzi.trim(nm, 20.0))
    inp = np.array([s in IN_PLANE for s in ss.state_labels])
    A, B, C = ss.A, ss.B, ss.C
    assert np.all(A[np.ix_(inp, ~inp)] == 0.0)
    assert np.all(A[np.ix_(~inp, inp)] == 0.0)
    assert np.abs(A[np.ix_(~inp, ~inp)]).max() > 0 and np.abs(A[np.ix_(inp, inp)]).max() > 0
    steer, drive = ss.input_labels.index("steer_torque"), ss.input_labels.index("drive_torque")
    assert np.all(B[inp, steer] == 0.0) and np.all(B[~inp, drive] == 0.0)
    lateral = np.array([o in LATERAL_OUTPUTS for o in ss.output_labels])
    assert np.all(C[np.ix_(lateral, inp)] == 0.0)
    assert np.all(C[np.ix_(~lateral, ~inp)] == 0.0)


#: Agreement of the complex step with Richardson central differences, relative to
#: the largest entry. Measured at 25 m/s on paper250: A 2.4e-12, B 1.5e-13,
#: C 2.1e-12 (at 10-50 m/s on sel2004 and paper250 at most 2.4e-12; the central
#: differences' truncation and rounding limit it). A complex step of 1e-6 instead
#: of 1e-30 (no longer exact: error h^2) gives 9e-11.
JACOBIAN_RTOL = 2.5e-11


def test_jacobian_two_methods_agree(paper250) -> None:  # noqa: ANN001
    """Complex step and Richardson central differences agree to 2.5e-11 (achieved 2.4e-12)."""
    op = mozzi.trim(paper250, 25.0)
    a = jacobians_complex_step(paper250, op.state, op.inputs)
    b = jacobians_central(paper250, op.state, op.inputs)
    for name in ("A", "B", "C"):
        x, y = getattr(a, name), getattr(b, name)
        assert np.abs(x - y).max() <= JACOBIAN_RTOL * np.abs(x).max(), name
    # no output depends on the inputs: D is exactly zero both ways
    assert np.all(a.D == 0.0) and np.all(b.D == 0.0)


def test_trim_is_an_equilibrium(sel2004) -> None:  # noqa: ANN001
    op = mozzi.trim(sel2004, 30.0)
    xdot = evaluate(sel2004, op.state, op.inputs).xdot[0].real
    names = op.state_names
    for name, value in zip(names, xdot, strict=True):
        if name == "x":
            assert value == pytest.approx(30.0, rel=1e-9)
        elif name in {"rear_spin", "front_spin"}:
            continue
        else:
            assert abs(value) < 1e-6, name
    assert op.drive_torque > 0  # drag and rolling resistance need driving


def test_trim_warm_start_sweep(paper250) -> None:  # noqa: ANN001
    from mozzi.trim import trim_sweep

    points = trim_sweep(paper250, np.arange(5.0, 50.1, 5.0))
    torques = [p.drive_torque for p in points]
    assert np.all(np.diff(torques) > 0)
    single = mozzi.trim(paper250, 50.0)
    np.testing.assert_allclose(points[-1].state, single.state, rtol=1e-9, atol=1e-12)


def test_trim_rejects_bad_speed(paper250) -> None:  # noqa: ANN001
    for speed in (0.0, -3.0, float("nan")):
        with pytest.raises(ValueError, match="speed must be > 0"):
            mozzi.trim(paper250, speed)


def test_trim_reports_missing_equilibrium(root) -> None:  # noqa: ANN001
    """Aerodynamic lift above the weight leaves no straight-running state."""
    params = mozzi.load_parameters(
        root / "params/paper250.yaml", {"aerodynamics": {"lift_area": {"value": 5.0}}}
    )
    with pytest.raises(TrimError, match="no steady straight-running state at 60"):
        mozzi.trim(params, 60.0)


def test_state_space_names(paper250) -> None:  # noqa: ANN001
    ss = mozzi.linearise(paper250, mozzi.trim(paper250, 10.0))
    assert ss.state_labels[:3] == ["x", "y", "z"]
    assert ss.input_labels == ["steer_torque", "drive_torque"]
    assert ss.output_labels == list(OUTPUTS)
    assert ss.nstates == 28


def test_saddle_outputs_are_consistent(paper250) -> None:  # noqa: ANN001
    """The saddle lateral velocity output is the derivative of its displacement."""
    ss = mozzi.linearise(paper250, mozzi.trim(paper250, 20.0))
    c_y = ss.C[ss.output_labels.index("saddle_y")]
    c_vy = ss.C[ss.output_labels.index("saddle_vy")]
    np.testing.assert_allclose(c_vy, c_y @ ss.A, rtol=0, atol=1e-9 * np.abs(c_vy).max())
