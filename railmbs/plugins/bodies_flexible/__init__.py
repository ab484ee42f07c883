"""railmbs plugin 'bodies_flexible': flexible wheelsets as rotors (paper §2-3, §6.1).

Organised by concern: the floating-frame flexible body and the SID (this package), the beam FE
of rotors (:mod:`.beam`: :mod:`.beam.beam`, :mod:`.beam.rotor_geometry`, :mod:`.beam.web`,
:mod:`.beam.campbell`) and the solid FE (:mod:`.solid`, scikit-fem, the optional extra
``railmbs[solid]``). Rotor models are named through ``railmbs_rotor_models`` (the ICE 1 BA 14
wheelset is the study plugin's, :mod:`railmbs.plugins.studies_ice1.wheelset`). Modal analysis with automatic classification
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
