"""Parameter values as an overlay of the base set, and the calibrated overlay file.

A free parameter is mostly a dotted leaf of the parameter file. Three kinds
are derived instead:

- ``front_frame.twist_axis_point`` (:data:`TWIST_AXIS_POINT`) moves the twist
  joint along the steering axis (m, positive down), its direction kept;
- ``rider.mass`` and ``rider_upper_body.height_above_saddle``
  (:data:`MASS_PARAMETERS`) move mass inside the chassis with the chassis mass
  and the paper's centre of mass kept (:func:`mass_overlay`);
- a wheel's spin inertia (:data:`SPIN_INERTIAS`), or its ratio ``I / (m r^2)``
  (:data:`SPIN_RATIOS`), moves its diametral inertia in proportion;
- the whole vehicle's radii of gyration about its centre of mass
  (:data:`RADII_OF_GYRATION`: roll, pitch, yaw of vehicle and rider) are reached by
  the main frame's inertia, the one body whose inertia the paper's description
  leaves open (:func:`radii_overlay`); a total no valid main frame reaches is an
  error.

:func:`overlay_for` turns values into an overlay mapping (changed leaves
``{value, source}``); :func:`overlay_text` is the calibrated overlay in the
``params/variants`` format (``base`` plus the changed leaves).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from mozzi.calibration.settings import ParameterSpec
from mozzi.derived import radii_of_gyration, vehicle_bodies
from mozzi.inertia import Inertia, RigidBody, combine_bodies, inertia_problems
from mozzi.outputs import write_text
from mozzi.parameters import (
    ParameterError,
    Parameters,
    deep_merge,
    load_parameters,
    set_leaf,
)

#: Special parameter: twist joint moved along the steering axis (distance, m).
TWIST_AXIS_POINT = "front_frame.twist_axis_point"
#: Special parameter: rider mass (kg); both rider parts scale (mass and inertia),
#: the main frame takes the difference so the total mass stays (see :func:`overlay_for`).
RIDER_MASS = "rider.mass"
#: Special parameter: height (m) of the rider upper-body centre of mass above the saddle point.
RIDER_HEIGHT = "rider_upper_body.height_above_saddle"
#: Parameters that move mass inside the chassis; the main-frame mass and centre
#: of mass are re-solved so that the chassis mass and centre of mass stay.
MASS_PARAMETERS: frozenset[str] = frozenset({RIDER_MASS, RIDER_HEIGHT})
#: Chassis parts of the rider (Zatsiorsky-de Leva segments).
RIDER_PARTS: tuple[str, ...] = ("rider_upper_body", "rider_lower_body")
#: Wheel spin inertias the calibration may fit, and their wheel; the diametral inertia
#: moves in proportion (:func:`overlay_for`).
SPIN_INERTIAS: dict[str, str] = {
    "front_wheel.spin_inertia": "front_wheel",
    "rear_wheel.spin_inertia": "rear_wheel",
}
#: Wheel spin inertias as the ratio ``I / (m r^2)`` (``r`` the rolling radius, the
#: wheel centre's height at rest), and their wheel; the diametral inertia moves in
#: proportion.
SPIN_RATIOS: dict[str, str] = {
    "front_wheel.spin_inertia_ratio": "front_wheel",
    "rear_wheel.spin_inertia_ratio": "rear_wheel",
}
#: Radii of gyration (m) of vehicle and rider about their centre of mass, and the
#: tensor element each sets (SAE: roll about x, pitch about y, yaw about z).
RADII_OF_GYRATION: dict[str, str] = {
    "vehicle.roll_radius_of_gyration": "xx",
    "vehicle.pitch_radius_of_gyration": "yy",
    "vehicle.yaw_radius_of_gyration": "zz",
}
#: The body whose inertia reaches the requested radii of gyration.
INERTIA_BODY = "main_frame"


def _get(content: Mapping[str, Any], dotted: str) -> Any:
    node: Any = content
    for part in dotted.split("."):
        node = node[part]
    return node["value"]


def steering_axis_down(params: Parameters) -> tuple[float, float]:
    """Unit vector along the steering axis pointing down to the road, SAE ``(x, z)``."""
    return (math.sin(params.caster), math.cos(params.caster))


def _special_value(base: Parameters, name: str) -> float:
    parts = base.chassis_parts
    if name == TWIST_AXIS_POINT:
        return 0.0
    if name == RIDER_MASS:
        return float(sum(parts[p].mass for p in RIDER_PARTS))
    if name == RIDER_HEIGHT:
        return float(base.saddle_point[1] - parts["rider_upper_body"].centre_of_mass[1])
    if name in SPIN_RATIOS:
        wheel = getattr(base, SPIN_RATIOS[name])
        return float(wheel.spin_inertia / (wheel.mass * wheel.centre[1] ** 2))
    if name in RADII_OF_GYRATION:
        axis = name.split(".")[1].split("_")[0]
        return radii_of_gyration(combine_bodies(vehicle_bodies(base)))[axis]
    raise KeyError(name)


#: Parameters whose start is computed from the loaded base set, not read from a leaf.
COMPUTED_PARAMETERS: frozenset[str] = (
    MASS_PARAMETERS | frozenset(SPIN_RATIOS) | frozenset(RADII_OF_GYRATION)
)


def initial_values(
    base_content: Mapping[str, Any],
    specs: Sequence[ParameterSpec],
    base: Parameters | None = None,
) -> np.ndarray:
    """Start of each free parameter: the settings' ``start``, else the base set's value.

    The twist-joint shift starts at 0; the computed parameters
    (:data:`COMPUTED_PARAMETERS`: rider, spin-inertia ratios, radii of gyration)
    need the loaded ``base``.
    """
    out = []
    for s in specs:
        if s.start is not None:
            out.append(s.start)
        elif s.name == TWIST_AXIS_POINT:
            out.append(0.0)
        elif s.name in COMPUTED_PARAMETERS:
            if base is None:
                raise ValueError(f"{s.name}: initial value needs the loaded base set")
            out.append(_special_value(base, s.name))
        else:
            out.append(float(_get(base_content, s.name)))
    return np.array(out)


def clip_to_bounds(
    values: Sequence[float], specs: Sequence[ParameterSpec]
) -> tuple[np.ndarray, list[str]]:
    """Clip values into their bounds; returns the values and one note per clipped value."""
    out, notes = np.array(values, dtype=float), []
    for i, s in enumerate(specs):
        v = float(np.clip(out[i], s.lower, s.upper))
        if v != out[i]:
            notes.append(f"{s.name}: start {out[i]:g} outside [{s.lower:g}, {s.upper:g}], clipped")
        out[i] = v
    return out, notes


def _body_leaves(body: RigidBody, mass_ratio: float = 1.0) -> dict[str, Any]:
    i = body.inertia
    return {
        "mass": body.mass * mass_ratio,
        "centre_of_mass": list(body.centre_of_mass),
        "inertia": {k: getattr(i, k) * mass_ratio for k in ("xx", "yy", "zz", "xz")},
    }


def mass_overlay(base: Parameters, values: Mapping[str, float], text: str) -> dict[str, Any]:
    """Overlay of the chassis parts for the rider parameters, chassis total kept.

    ``rider.mass`` scales both rider parts' masses and inertias by the same
    ratio (the Zatsiorsky-de Leva fractions stay); ``rider_upper_body.
    height_above_saddle`` moves the upper body vertically. The main frame takes
    the mass difference and its centre of mass is re-solved so that the
    chassis (and so the vehicle+rider) mass and centre of mass are those of
    the base set -- the paper's stated centre of mass (section 4) is kept. The
    main frame's own inertia about its centre of mass is kept.

    Raises
    ------
    ParameterError
        If the rider mass leaves no mass for the main frame.
    """
    parts = base.chassis_parts
    bodies = {name: _body_leaves(parts[name]) for name in ("main_frame", *RIDER_PARTS)}
    if RIDER_MASS in values:
        ratio = values[RIDER_MASS] / _special_value(base, RIDER_MASS)
        for name in RIDER_PARTS:
            bodies[name] = _body_leaves(parts[name], ratio)
    if RIDER_HEIGHT in values:
        x = parts["rider_upper_body"].centre_of_mass[0]
        bodies["rider_upper_body"]["centre_of_mass"] = [
            x, base.saddle_point[1] - values[RIDER_HEIGHT]]  # fmt: skip
    total = sum(parts[n].mass for n in bodies)
    first = sum(parts[n].mass * np.asarray(parts[n].centre_of_mass) for n in bodies)
    riders = [bodies[n] for n in RIDER_PARTS]
    m_frame = total - sum(b["mass"] for b in riders)
    if m_frame <= 0:
        raise ParameterError([f"rider mass leaves no main-frame mass ({m_frame:g} kg)"])
    c_frame = (first - sum(b["mass"] * np.asarray(b["centre_of_mass"]) for b in riders)) / m_frame
    bodies["main_frame"]["mass"] = m_frame
    bodies["main_frame"]["centre_of_mass"] = [float(c) for c in c_frame]
    tree: dict[str, Any] = {}
    for name, leaves in bodies.items():
        for key, value in leaves.items():
            if key == "inertia":
                for k, v in value.items():
                    set_leaf(tree, f"chassis.parts.{name}.inertia.{k}",
                         {"value": float(v), "source": text})  # fmt: skip
            else:
                v = float(value) if key == "mass" else [float(c) for c in value]
                set_leaf(tree, f"chassis.parts.{name}.{key}", {"value": v, "source": text})
    return tree


def overlay_for(
    values: Sequence[float],
    specs: Sequence[ParameterSpec],
    base: Parameters,
    source: str | None = None,
) -> dict[str, Any]:
    """Overlay mapping (changed leaves ``{value, source}``) for parameter values.

    ``front_frame.twist_axis_point`` moves the base twist point along the
    steering axis by the value (m, positive down); the direction is kept.
    ``rider.mass`` and ``rider_upper_body.height_above_saddle`` go through
    :func:`mass_overlay` (chassis mass and centre of mass kept). A wheel's spin
    inertia (:data:`SPIN_INERTIAS`) scales its diametral inertia in proportion. A chassis leaf
    both fitted directly and re-solved there (``main_frame`` inertia) keeps
    the fitted value.
    """
    masses = {s.name: float(v) for s, v in zip(specs, values, strict=True)
              if s.name in MASS_PARAMETERS}  # fmt: skip
    radii = {s.name: float(v) for s, v in zip(specs, values, strict=True)
             if s.name in RADII_OF_GYRATION}  # fmt: skip
    tree: dict[str, Any] = {}
    if masses:
        text = source or f"calibrated: trial values of {sorted(masses)}"
        tree = mass_overlay(base, masses, text)
    for s, v in zip(specs, values, strict=True):
        text = source or f"calibrated: trial value of {s.name}"
        if s.name in MASS_PARAMETERS or s.name in RADII_OF_GYRATION:
            continue
        if s.name == TWIST_AXIS_POINT:
            dx, dz = steering_axis_down(base)
            x0, z0 = base.twist_axis_point
            leaf = {"value": [float(x0 + v * dx), float(z0 + v * dz)], "source": text}
        elif s.name in SPIN_INERTIAS:
            # The diametral inertia follows in proportion, so that the wheel keeps its
            # shape (spin <= 2 x diametral, the triangle inequality) at any spin value.
            wheel = getattr(base, SPIN_INERTIAS[s.name])
            diametral = wheel.diametral_inertia * float(v) / wheel.spin_inertia
            note = f"{text} (diametral inertia in proportion)"
            set_leaf(tree, f"{SPIN_INERTIAS[s.name]}.diametral_inertia",
                 {"value": diametral, "source": note})  # fmt: skip
            leaf = {"value": float(v), "source": text}
        elif s.name in SPIN_RATIOS:
            name = SPIN_RATIOS[s.name]
            _spin_leaves(tree, name, getattr(base, name), float(v), text)
            continue
        else:
            leaf = {"value": float(v), "source": text}
        set_leaf(tree, s.name, leaf)
    if radii:
        text = source or f"calibrated: trial values of {sorted(radii)}"
        tree = deep_merge(tree, radii_overlay(base, tree, radii, text))
    return tree


def _spin_leaves(tree: dict[str, Any], name: str, wheel: Any, ratio: float, text: str) -> None:
    """Spin inertia ``ratio m r^2`` of a wheel, its diametral inertia in proportion."""
    spin = ratio * wheel.mass * wheel.centre[1] ** 2
    diametral = wheel.diametral_inertia * spin / wheel.spin_inertia
    note = f"{text} (I / (m r^2) = {ratio:.6g}; diametral inertia in proportion)"
    set_leaf(tree, f"{name}.spin_inertia", {"value": float(spin), "source": note})
    set_leaf(tree, f"{name}.diametral_inertia", {"value": float(diametral), "source": note})


def main_frame_inertia_for_radii(params: Parameters, radii: Mapping[str, float]) -> Inertia:
    """Main-frame inertia that gives vehicle and rider the requested radii of gyration.

    The whole tensor about the common centre of mass is the main frame's own
    tensor plus everything else (:func:`mozzi.inertia.combine_bodies`), so each
    requested diagonal element ``m_total k^2`` fixes the main frame's element.
    The product ``xz`` is kept; so are the elements not requested, except the
    pitch element when the roll one is requested and the pitch one not: it then
    follows :func:`_pitch_element` (the frame's vertical share of its roll
    inertia kept), so a lower roll inertia does not break the triangle inequality.

    Raises
    ------
    ParameterError
        If the main frame would need a tensor that is not physical (not positive
        definite or violating the triangle inequality): no valid set of bodies has
        those radii with the other bodies as they are.
    """
    whole = combine_bodies(vehicle_bodies(params))
    own = params.chassis_parts[INERTIA_BODY].inertia
    elements = {k: getattr(own, k) for k in ("xx", "yy", "zz", "xz")}
    for name, k in radii.items():
        comp = RADII_OF_GYRATION[name]
        elements[comp] += whole.mass * k * k - getattr(whole.inertia, comp)
    asked = {RADII_OF_GYRATION[n] for n in radii}
    if "xx" in asked and "yy" not in asked:
        elements["yy"] = _pitch_element(own, elements["xx"], elements["zz"])
    inertia = Inertia(**elements)
    problems = inertia_problems(f"chassis.parts.{INERTIA_BODY}.inertia", inertia)
    if problems:
        asked = ", ".join(f"{n.split('.')[1]} {v:.4g} m" for n, v in sorted(radii.items()))
        need = ", ".join(f"I{k} {v:.4g}" for k, v in elements.items())
        raise ParameterError(
            [f"vehicle radii of gyration ({asked}) cannot be reached with valid bodies: "
             f"the main frame would need {need} kg m^2; {problems[0]}"]
        )  # fmt: skip
    return inertia


def _pitch_element(own: Inertia, ixx: float, izz: float) -> float:
    """Main-frame ``Iyy`` with its roll inertia shared as before between height and width.

    ``Ixx = int(y^2 + z^2) dm``: the frame's vertical share
    ``f = int(z^2) / (int(y^2) + int(z^2)) = (Ixx + Iyy - Izz) / (2 Ixx)`` is kept, so
    ``Iyy = Izz + (2 f - 1) Ixx``. Any positive ``Ixx`` and ``Izz >= (1 - f) Ixx`` then
    gives non-negative second moments along x, y and z (the triangle inequalities).
    """
    share = min(1.0, max(0.0, (own.xx + own.yy - own.zz) / (2.0 * own.xx)))
    return izz + (2.0 * share - 1.0) * ixx


def radii_overlay(
    base: Parameters, tree: Mapping[str, Any], radii: Mapping[str, float], text: str
) -> dict[str, Any]:
    """Main-frame inertia leaves that give the set ``base + tree`` the requested radii.

    See :func:`main_frame_inertia_for_radii`; the set is read with ``tree`` first
    (rider mass and height, wheel inertias), so the radii are those of the final set.
    """
    trial = load_parameters(base.path, dict(tree)) if tree else base
    inertia = main_frame_inertia_for_radii(trial, radii)
    out: dict[str, Any] = {}
    for comp in ("xx", "yy", "zz"):
        set_leaf(out, f"chassis.parts.{INERTIA_BODY}.inertia.{comp}",
             {"value": float(getattr(inertia, comp)), "source": text})  # fmt: skip
    return out


def _leaf_source(
    spec: ParameterSpec, value: float, start: float, settings_path: str | Path
) -> str:
    """Source text of one calibrated leaf: the fit, its start and the bounds' source."""
    text = (
        f"calibrated: scipy least_squares to the paper's section-2 modes and top-view "
        f"cross points ({settings_path}); start {start:.6g}, bounds [{spec.lower:g}, "
        f"{spec.upper:g}] ({spec.bound_source})"
    )
    if spec.name == TWIST_AXIS_POINT:
        text = text.replace("start", f"moved {value:.4g} m along the steering axis; start")
    return text


def overlay_text(
    values: np.ndarray,
    initial: np.ndarray,
    specs: Sequence[ParameterSpec],
    base: Parameters,
    settings_path: str | Path,
) -> str:
    """The calibrated overlay as YAML (``params/variants`` format: ``base`` + changed leaves).

    Every changed leaf is ``{value, source}`` with a source ``"calibrated: ..."``
    naming the settings, the start value and the bounds with their source. The
    chassis leaves re-solved for the rider parameters name those parameters; a
    leaf also fitted directly (``main_frame`` inertia) keeps its fitted value.
    """
    tree: dict[str, Any] = {"base": base.name}
    tree["description"] = (
        f"{base.name} calibrated by mozzi.calibration (bounded least squares, {settings_path}) "
        "to the section-2 mode statements and the top-view cross points (sections 4.1, 5.1); "
        "front-view cross points held out."
    )
    texts = [
        _leaf_source(s, v, v0, settings_path)
        for s, v, v0 in zip(specs, values, initial, strict=True)
    ]
    # Every leaf below is a complete {value, source} mapping, so deep_merge replaces
    # both keys of a leaf written earlier and generates no source of its own.
    masses = [i for i, s in enumerate(specs) if s.name in MASS_PARAMETERS]
    if masses:
        text = "calibrated: re-solved so that the chassis mass and centre of mass stay those " \
            "of the base set, from " + "; ".join(
                f"{specs[i].name} = {values[i]:.6g} ({texts[i]})" for i in masses)  # fmt: skip
        tree = deep_merge(tree, overlay_for([values[i] for i in masses],
                                            [specs[i] for i in masses], base, text))  # fmt: skip
    radii = [i for i, s in enumerate(specs) if s.name in RADII_OF_GYRATION]
    for i, s in enumerate(specs):
        if i not in masses and i not in radii:
            tree = deep_merge(tree, overlay_for([values[i]], [s], base, texts[i]))
    if radii:
        text = "calibrated: main-frame inertia that gives vehicle and rider " + "; ".join(
            f"{specs[i].name} = {values[i]:.6g} ({texts[i]})" for i in radii)  # fmt: skip
        rest = {k: v for k, v in tree.items() if k not in ("base", "description")}
        tree = deep_merge(tree, radii_overlay(
            base, rest, {specs[i].name: float(values[i]) for i in radii}, text))  # fmt: skip
    return "# Calibrated overlay of params/paper250.yaml written by mozzi.calibration.\n" + (
        yaml.safe_dump(tree, sort_keys=False, width=100, allow_unicode=False)
    )


def write_overlay(
    path: Path,
    values: np.ndarray,
    initial: np.ndarray,
    specs: Sequence[ParameterSpec],
    base: Parameters,
    settings_path: str | Path,
) -> Path:
    """Write :func:`overlay_text` to ``path`` (atomically); returns ``path``."""
    return write_text(path, overlay_text(values, initial, specs, base, settings_path))
