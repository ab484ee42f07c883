"""Builders of the ``bodies_flexible`` plugin (hook ``railmbs_builders``, ``Vehicle.add``).

``v.add("flexible_body", name, sid=..., ...)`` or ``v.add("flexible_body", name,
rotor="ice1-ba14", selection="paper", sid_markers=[...], damping_ratio=0.01, ...)`` (a
registered rotor model turned into an SID by the beam FE and the FEMBS-like preprocessor, cached
per process); ``v.add("node_marker", body, name, node=...)``; ``v.add("unbalances", body,
layout)``; ``v.add("rolling_spin_drive", marker, reference_radius_m=..., wheel_surfaces=[...])``.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from typing import Any

from railmbs.core.errors import InputError


@functools.lru_cache(maxsize=16)
def _rotor_sid(rotor: str, selection: str, markers: tuple[str, ...] | None, damping: float):
    from railmbs.core.registry import registry
    from railmbs.plugins.bodies_flexible.beam.beam import build_fe_model
    from railmbs.plugins.bodies_flexible.fembs import rotor_to_sid
    from railmbs.plugins.bodies_flexible.sid import SID

    factory = registry().get("rotor_models", rotor)
    model = factory()
    if isinstance(model, SID):  # a model that is an SID already (e.g. a solid FE wheelset)
        return model
    fe = build_fe_model(model)
    return rotor_to_sid(
        fe,
        selection=selection,
        markers=list(markers) if markers is not None else None,
        damping_ratio=damping,
    )


def rotor_sid(
    rotor: str,
    selection: str = "paper",
    sid_markers: Sequence[str] | None = None,
    damping_ratio: float = 0.0,
):
    """SID of the registered rotor model ``rotor`` (hook ``railmbs_rotor_models``) with the
    modes ``selection`` (``"paper"``: the paper's 7), markers at the named FE nodes and modal
    damping ratio ``damping_ratio`` [-]; cached per process."""
    if not isinstance(rotor, str):
        raise InputError(f"flexible body: field 'rotor' must be a rotor-model name, got {rotor!r}")
    if not (isinstance(damping_ratio, (int, float)) and 0.0 <= damping_ratio < 1.0):
        raise InputError(
            f"flexible body: field 'damping_ratio' must be in [0, 1), got {damping_ratio!r}"
        )
    markers = tuple(sid_markers) if sid_markers is not None else None
    return _rotor_sid(rotor, str(selection), markers, float(damping_ratio))


def flexible_body(
    vehicle,
    name: str,
    sid: Any = None,
    *,
    rotor: str | None = None,
    selection: str = "paper",
    sid_markers: Sequence[str] | None = None,
    damping_ratio: float = 0.0,
    **kwargs: Any,
):
    """Builder ``"flexible_body"``: a floating-frame flexible body from an SID (object, file) or
    from a registered rotor model; ``kwargs`` as :meth:`railmbs.Vehicle.add_body` plus the
    flexible-body options (``modes``, ``sid_to_body``, ``formulation``, ``q0``, ``qd0``).
    Mass, centre of mass and inertia come from the SID. Returns the body."""
    from railmbs.plugins.bodies_flexible.flexible_body import add_flexible_body

    if (sid is None) == (rotor is None):
        raise InputError(f"flexible body '{name}': give exactly one of 'sid' and 'rotor'")
    if rotor is not None:
        sid = rotor_sid(rotor, selection, sid_markers, damping_ratio)
    return add_flexible_body(vehicle, name, sid, **kwargs)


def node_marker(vehicle, body, name: str, node: Any, orientation: Any = None):
    """Builder ``"node_marker"``: a marker on flexible ``body`` that moves with SID node
    ``node`` (name or FE node id); its ``position_m`` is the node's undeformed position [m]."""
    from railmbs.plugins.bodies_flexible.flexible_body import add_node_marker

    if body.vehicle is not vehicle:
        raise InputError(f"node marker '{name}': body '{body.name}' is not part of this vehicle")
    return add_node_marker(body, name, node, orientation)


def unbalances(vehicle, body, layout: Any = "db-limit-static", *, scale: float = 1.0):
    """Builder ``"unbalances"``: static or dynamic unbalances on a flexible wheelset
    (:func:`railmbs.plugins.bodies_flexible.unbalance.add_unbalances`)."""
    from railmbs.plugins.bodies_flexible.unbalance import add_unbalances

    return add_unbalances(vehicle, body, layout, scale=scale)


def rolling_spin_drive(
    vehicle,
    marker,
    *,
    reference_radius_m: float,
    wheel_surfaces: Sequence[Any] = (),
    damping_n_m_s_rad: float = 2.0e6,
    axis: str = "y",
    name: str = "spin_governor",
):
    """Builder ``"rolling_spin_drive"``: a viscous spin governor at ``V0 / (r_ref + mean Δr)``
    with the mean over the radius maps of ``wheel_surfaces`` (:class:`railmbs.WheelSurface`;
    empty: ``V0 / r_ref``). Returns the force element."""
    from railmbs.plugins.bodies_flexible.spin_drive import add_rolling_spin_drive

    names = []
    for ws in wheel_surfaces:
        ws.declare(vehicle)
        names.append(ws.state_name)
    return add_rolling_spin_drive(
        vehicle,
        marker,
        reference_radius_m=reference_radius_m,
        radius_maps=names,
        damping_n_m_s_rad=damping_n_m_s_rad,
        axis=axis,
        name=name,
    )


BUILDERS = {
    "flexible_body": flexible_body,
    "node_marker": node_marker,
    "unbalances": unbalances,
    "rolling_spin_drive": rolling_spin_drive,
}
