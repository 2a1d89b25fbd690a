"""Derived quantities of a parameter set: geometry, masses, centre of mass, static loads.

Everything here is a pure function of :class:`~mozzi.parameters.Parameters` in
the static upright reference configuration: contacts lie directly below the
wheel centres, on the road (z = 0). The ``parameterise`` stage
(:mod:`mozzi.stages.parameterise`) writes them out.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields

from mozzi.inertia import Inertia, RigidBody, combine_bodies
from mozzi.parameters import Parameters, Wheel

__all__ = [
    "DerivedQuantities",
    "derived_quantities",
    "quantity_rows",
    "QUANTITY_INFO",
    "RADIUS_OF_GYRATION_RANGES",
    "radii_of_gyration",
    "vehicle_bodies",
]

Point = tuple[float, float]

#: Typical radii of gyration (m) of motorcycle and rider about their centre of mass,
#: roll (x), pitch (y) and yaw (z): Cossalter, Motorcycle Dynamics, 2nd ed. (typical
#: ranges of the mass properties).
RADIUS_OF_GYRATION_RANGES: dict[str, tuple[float, float]] = {
    "roll": (0.18, 0.28),
    "pitch": (0.45, 0.55),
    "yaw": (0.41, 0.52),
}


@dataclass(frozen=True)
class DerivedQuantities:
    """Derived quantities of a parameter set (SI units, SAE axes, points ``(x, z)``)."""

    total_mass: float
    centre_of_mass: Point
    rear_static_load: float
    front_static_load: float
    rear_contact: Point
    front_contact: Point
    wheelbase: float
    steering_axis_ground_point: Point
    trail: float
    normal_trail: float
    caster: float
    caster_deg: float
    fork_offset: float
    saddle_point: Point
    front_unsprung_mass: float
    rear_unsprung_mass: float
    sprung_mass: float
    front_sprung_mass: float
    rear_sprung_mass: float
    inertia: Inertia
    front_assembly_mass: float
    front_assembly_centre_of_mass: Point
    roll_radius_of_gyration: float
    pitch_radius_of_gyration: float
    yaw_radius_of_gyration: float


#: Unit and description of every quantity (and of the components of points/inertia).
QUANTITY_INFO: dict[str, tuple[str, str]] = {
    "total_mass": ("kg", "mass of vehicle and rider"),
    "centre_of_mass": ("m", "centre of mass of vehicle and rider"),
    "rear_static_load": ("N", "static normal load on the rear tyre"),
    "front_static_load": ("N", "static normal load on the front tyre"),
    "rear_contact": ("m", "rear contact point (below the rear wheel centre)"),
    "front_contact": ("m", "front contact point (below the front wheel centre)"),
    "wheelbase": ("m", "distance between the contact points"),
    "steering_axis_ground_point": ("m", "intersection of the steering axis with the road"),
    "trail": ("m", "steering-axis ground point minus front contact x (positive: contact behind)"),
    "normal_trail": ("m", "trail times cos(caster): contact distance from the steering axis"),
    "caster": ("rad", "steering-axis tilt from vertical"),
    "caster_deg": ("deg", "steering-axis tilt from vertical"),
    "fork_offset": (
        "m",
        "perpendicular distance of the front wheel centre from the steering axis, positive ahead",
    ),
    "saddle_point": ("m", "saddle (output reference) point"),
    "front_unsprung_mass": ("kg", "lower fork and front wheel"),
    "rear_unsprung_mass": (
        "kg",
        "rear wheel plus the swingarm share carried at the axle (lever rule)",
    ),
    "sprung_mass": ("kg", "total mass minus both unsprung masses"),
    "front_sprung_mass": ("kg", "static front axle load / g minus the front unsprung mass"),
    "rear_sprung_mass": ("kg", "static rear axle load / g minus the rear unsprung mass"),
    "inertia": (
        "kg m^2",
        "inertia of vehicle and rider about their centre of mass (xz: tensor element)",
    ),
    "front_assembly_mass": ("kg", "steered mass: upper fork, lower fork and front wheel"),
    "front_assembly_centre_of_mass": ("m", "centre of mass of the steered assembly"),
    **{
        f"{axis}_radius_of_gyration": (
            "m",
            f"{axis} radius of gyration of vehicle and rider about their centre of mass, "
            f"sqrt(I_{comp} / m) (typical {lo:g}-{hi:g} m: Cossalter, Motorcycle Dynamics)",
        )
        for (axis, (lo, hi)), comp in zip(
            RADIUS_OF_GYRATION_RANGES.items(), ("xx", "yy", "zz"), strict=True
        )
    },
}


def _wheel_body(wheel: Wheel) -> RigidBody:
    inertia = Inertia(wheel.diametral_inertia, wheel.spin_inertia, wheel.diametral_inertia, 0.0)
    return RigidBody(wheel.mass, wheel.centre, inertia)


def _steering_axis(params: Parameters) -> tuple[Point, Point, Point]:
    """Return (ground point, unit direction down the axis, unit normal forward-up)."""
    eps = params.caster
    px, pz = params.steering_axis_point
    ground = (px - pz * math.tan(eps), 0.0)
    return ground, (math.sin(eps), math.cos(eps)), (math.cos(eps), -math.sin(eps))


def vehicle_bodies(params: Parameters) -> list[RigidBody]:
    """Every rigid body of vehicle and rider: chassis (with the rider), swingarm, wheels, fork.

    The rider's leaning upper body, when the set has one, is a body of its own.
    """
    bodies = [
        params.chassis,
        params.swingarm,
        _wheel_body(params.rear_wheel),
        params.upper_fork,
        params.lower_fork,
        _wheel_body(params.front_wheel),
    ]
    if params.rider_upper_body is not None:  # the leaning upper body, apart from the chassis
        bodies.append(params.rider_upper_body.body)
    return bodies


def radii_of_gyration(whole: RigidBody) -> dict[str, float]:
    """Roll, pitch and yaw radii of gyration (m) of a body about its centre of mass.

    ``k = sqrt(I / m)`` with ``I`` the diagonal element ``xx``, ``yy``, ``zz`` of
    the tensor about the centre of mass (SAE axes); keys as
    :data:`RADIUS_OF_GYRATION_RANGES`.
    """
    if whole.mass <= 0.0:
        raise ValueError("radius of gyration of a massless body")
    i = whole.inertia
    return {
        axis: math.sqrt(comp / whole.mass)
        for axis, comp in zip(RADIUS_OF_GYRATION_RANGES, (i.xx, i.yy, i.zz), strict=True)
    }


def derived_quantities(params: Parameters) -> DerivedQuantities:
    """Compute the derived quantities of a parameter set.

    Parameters
    ----------
    params
        A validated parameter set.

    Returns
    -------
    DerivedQuantities
        Masses, centres of mass, static loads and steering geometry.
    """
    front_wheel = _wheel_body(params.front_wheel)
    whole = combine_bodies(vehicle_bodies(params))
    radii = radii_of_gyration(whole)
    g = params.gravity
    rear_contact = (params.rear_wheel.centre[0], 0.0)
    front_contact = (params.front_wheel.centre[0], 0.0)
    wheelbase = front_contact[0] - rear_contact[0]
    x_g = whole.centre_of_mass[0] - rear_contact[0]
    front_load = whole.mass * g * x_g / wheelbase
    rear_load = whole.mass * g - front_load

    ground, _, normal = _steering_axis(params)
    trail = ground[0] - front_contact[0]
    cx, cz = params.front_wheel.centre
    px, pz = params.steering_axis_point
    offset = (cx - px) * normal[0] + (cz - pz) * normal[1]

    # Swingarm share at the axle by the lever rule about the pivot (horizontal arms).
    pivot_x = params.swingarm_pivot[0]
    arm = pivot_x - params.rear_wheel.centre[0]
    share = (pivot_x - params.swingarm.centre_of_mass[0]) / arm
    rear_unsprung = params.rear_wheel.mass + params.swingarm.mass * share
    front_unsprung = params.lower_fork.mass + params.front_wheel.mass
    sprung = whole.mass - rear_unsprung - front_unsprung
    # Statically, what a suspension carries is the axle load minus its unsprung mass.
    front_sprung = front_load / g - front_unsprung
    rear_sprung = rear_load / g - rear_unsprung

    steered = combine_bodies([params.upper_fork, params.lower_fork, front_wheel])
    return DerivedQuantities(
        total_mass=whole.mass,
        centre_of_mass=whole.centre_of_mass,
        rear_static_load=rear_load,
        front_static_load=front_load,
        rear_contact=rear_contact,
        front_contact=front_contact,
        wheelbase=wheelbase,
        steering_axis_ground_point=ground,
        trail=trail,
        normal_trail=trail * math.cos(params.caster),
        caster=params.caster,
        caster_deg=math.degrees(params.caster),
        fork_offset=offset,
        saddle_point=params.saddle_point,
        front_unsprung_mass=front_unsprung,
        rear_unsprung_mass=rear_unsprung,
        sprung_mass=sprung,
        front_sprung_mass=front_sprung,
        rear_sprung_mass=rear_sprung,
        inertia=whole.inertia,
        front_assembly_mass=steered.mass,
        front_assembly_centre_of_mass=steered.centre_of_mass,
        roll_radius_of_gyration=radii["roll"],
        pitch_radius_of_gyration=radii["pitch"],
        yaw_radius_of_gyration=radii["yaw"],
    )


def quantity_rows(derived: DerivedQuantities) -> list[tuple[str, float, str, str]]:
    """Flatten the quantities to ``(name, value, unit, description)`` rows.

    Points become ``<name>_x`` and ``<name>_z``; the inertia ``inertia_xx`` etc.
    """
    rows: list[tuple[str, float, str, str]] = []
    for f in fields(derived):
        value = getattr(derived, f.name)
        unit, text = QUANTITY_INFO[f.name]
        if isinstance(value, Inertia):
            for comp in ("xx", "yy", "zz", "xz"):
                rows.append((f"{f.name}_{comp}", float(getattr(value, comp)), unit, text))
        elif isinstance(value, tuple):
            rows.append((f"{f.name}_x", float(value[0]), unit, f"{text}, x (forward)"))
            rows.append((f"{f.name}_z", float(value[1]), unit, f"{text}, z (down)"))
        else:
            rows.append((f.name, float(value), unit, text))
    return rows
