"""railmbs plugin 'vehicle_dynamics': running stability of wheelsets and vehicles.

Contributes the force element ``linear_wheelset_contact`` (:mod:`.linear_contact`, Wickens'
linear creep model for stability studies) and the command ``railmbs critical-speed
VEHICLE.toml`` (:mod:`.critical_speed_cli`, the vehicle file format of :mod:`.vehicle_file`).
The analysis itself is the core's :func:`railmbs.linear_critical_speed`.
"""

from __future__ import annotations

from railmbs.core.hookspecs import hookimpl
from railmbs.core.interfaces import Command


@hookimpl
def railmbs_force_elements():
    from railmbs.plugins.vehicle_dynamics.linear_contact import LinearWheelsetContactType

    return {LinearWheelsetContactType.name: LinearWheelsetContactType()}


@hookimpl
def railmbs_cli_commands():
    from railmbs.plugins.vehicle_dynamics import critical_speed_cli

    return {
        "critical-speed": Command(
            help="linear critical speed of a vehicle file (eigenvalues over speed, root locus)",
            configure=critical_speed_cli.configure,
            run=critical_speed_cli.run,
        )
    }
