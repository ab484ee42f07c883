"""The engine's own contributions: the rigid body type and the gravity element.

:meth:`railmbs.Vehicle.add_body` makes ``"rigid"`` bodies by default and gives every body its
weight through a ``"gravity"`` element, so these two belong to the MBS engine: the core registers
this module as the plugin ``core`` in every plugin manager, and it cannot be disabled
(``RAILMBS_DISABLE_PLUGINS=core`` is an error). The other built-in elements (springs, dampers,
external forces, the integral observer) remain the ordinary, disableable plugin
``builtin_elements``.
"""

from __future__ import annotations

from railmbs.core.bodies import RigidBodyType
from railmbs.core.forces import GravityType
from railmbs.core.hookspecs import hookimpl

#: Plugin name of this module in the registry.
NAME = "core"


@hookimpl
def railmbs_body_types():
    return {"rigid": RigidBodyType()}


@hookimpl
def railmbs_force_elements():
    return {GravityType.name: GravityType()}
