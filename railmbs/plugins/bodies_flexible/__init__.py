"""railmbs plugin 'bodies_flexible': flexible wheelsets as rotors (paper §2-3, §6.1).

Beam-level FE rotor models (:mod:`.beam`, :mod:`.rotor_geometry`, :mod:`.web`), the
ICE 1 BA 14-like wheelset (:mod:`.wheelset`), modal analysis with automatic classification
(:mod:`.modes`), Campbell diagrams (:mod:`.campbell`), the SID data model and its ASCII/HDF5
forms (:mod:`.sid`, :mod:`.sid_ascii`, :mod:`.sid_hdf5`), the FEMBS-like preprocessor
(:mod:`.fembs`), the floating-frame flexible body of the MBS (:mod:`.flexible_body`, body
type ``"flexible"``), unbalances (:mod:`.unbalance`) and a prescribed-spin drive
(:mod:`.spin_drive`, force element ``"spin_drive"``). Command-line commands: ``modes``,
``campbell``, ``sid``.
"""

from __future__ import annotations

from railmbs.core.hookspecs import hookimpl


@hookimpl
def railmbs_cli_commands():
    from railmbs.plugins.bodies_flexible.cli import COMMANDS

    return dict(COMMANDS)


@hookimpl
def railmbs_body_types():
    from railmbs.plugins.bodies_flexible.flexible_body import FlexibleBodyType

    return {"flexible": FlexibleBodyType()}


@hookimpl
def railmbs_force_elements():
    from railmbs.plugins.bodies_flexible.spin_drive import SpinDriveType

    return {"spin_drive": SpinDriveType()}


@hookimpl
def railmbs_builders():
    from railmbs.plugins.bodies_flexible.builders import BUILDERS

    return dict(BUILDERS)


@hookimpl
def railmbs_rotor_models():
    from railmbs.plugins.bodies_flexible.wheelset import BUILTIN_MODELS

    def solid():  # scikit-fem imported only when the solid model is used
        from railmbs.plugins.bodies_flexible.solid_wheelset import ice1_ba14_solid_sid

        return ice1_ba14_solid_sid()

    return {**BUILTIN_MODELS, "ice1-ba14-solid": solid}
