"""Beam-level FE of rotors (one module group of ``bodies_flexible``).

:mod:`.rotor_geometry` (segments, discs, webs, supports; the rotor geometry file format),
:mod:`.web` (annular-plate web stiffnesses, Timoshenko & Woinowsky-Krieger), :mod:`.beam`
(Timoshenko beam elements and the assembled rotor FE model), :mod:`.campbell` (Campbell
diagrams). The FEMBS-like preprocessor (:mod:`railmbs.plugins.bodies_flexible.fembs`) turns a
model into an SID.
"""
