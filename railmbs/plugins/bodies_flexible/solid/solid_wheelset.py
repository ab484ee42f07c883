"""The ICE 1 BA 14-like wheelset as a solid FE model: built-in model ``"ice1-ba14-solid"``.

Paper §3.1: 3D solid model from the revolved 2D mesh of the parametric cross-section, the
wheel-rim DOFs tied to a centre point in the middle of each wheel (the contact marker),
marker nodes on the centre line for the axle boxes and unbalances. Parameters
(:data:`ICE1_SOLID_SECTION`): the beam model's sources (``data/README.md``) where they are
geometry (wheel diameter 920 mm, rim centres +-747.5 mm, journal centres +-1000 mm, brake
discs 640 mm at the beam model's positions, bore 30 mm, steel); the rest is chosen within
plausible ranges and calibrated (``docs/solid_fe.md`` lists the values, ranges and results).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.fembs import CentrePoint, FEModel
from railmbs.plugins.bodies_flexible.solid.solid_fe import SolidFE, assemble_solid, complete_modes
from railmbs.plugins.bodies_flexible.solid.solid_geometry import WheelsetSection
from railmbs.plugins.bodies_flexible.solid.solid_mesh import SolidMesh, mesh_level, mesh_regions
from railmbs.plugins.bodies_flexible.solid.solid_modes import SolidModalResult, classify_solid_modes
from railmbs.plugins.bodies_flexible.solid.solid_sid import (
    centre_line_marker,
    modal_sid,
    sparse_fe_model,
    tie_rigid_sparse,
)

#: Calibrated ICE 1 BA 14-like cross-section (calibration: docs/solid_fe.md).
ICE1_SOLID_SECTION = WheelsetSection()

SOLID_MODEL_NAME = "ice1-ba14-solid"


@dataclass
class SolidWheelset:
    """A solid wheelset model ready for modal analysis and SID export."""

    name: str
    section: WheelsetSection
    mesh: SolidMesh
    solid: SolidFE
    fe: FEModel  #: the solved model (rims tied if ``tie``), sparse matrices
    tie: sp.csr_matrix | None  #: u_solid = tie @ u_fe (None: untied)
    markers: list  #: CentrePoint markers and centre-node indices
    marker_names: list[str]
    rim_nodes: dict[str, np.ndarray]  #: solid nodes of each wheel rim (tie groups)
    rim_centres_m: dict[str, np.ndarray]  #: centre points of the rims

    def expand(self, shapes: np.ndarray) -> np.ndarray:
        """Shapes of the solved model as displacements of all solid nodes."""
        return shapes if self.tie is None else self.tie @ shapes


def build_solid_wheelset(
    section: WheelsetSection | None = None,
    mesh: str | tuple[float, int] = "medium",
    element_type: str = "hex20",
    tie_rims: bool = True,
    name: str = SOLID_MODEL_NAME,
) -> SolidWheelset:
    """Mesh, assemble and (optionally) tie the rims of a solid wheelset.

    Parameters
    ----------
    section : WheelsetSection
        Cross-section parameters (default: the calibrated ICE 1 BA 14-like set).
    mesh : {"coarse", "medium", "fine"} or (float, int)
        Mesh level, or (element size in the section [m], number of sectors).
    element_type : {"hex20", "hex8"}
        Element type.
    tie_rims : bool
        Tie each wheel rim rigidly to a centre node (paper §3.1).
    """
    sec = ICE1_SOLID_SECTION if section is None else section
    h, nsec = mesh_level(mesh) if isinstance(mesh, str) else (float(mesh[0]), int(mesh[1]))
    marks = sec.marker_positions_m()
    curved = element_type == "hex20"  # mid-side nodes on the arcs
    m = mesh_regions(sec.regions(), h, nsec, extra_x_m=list(marks.values()), curved=curved)
    solid = assemble_solid(m, element_type)
    nn = solid.n_nodes
    fe = sparse_fe_model(
        solid.nodes_m,
        solid.mass,
        solid.stiffness,
        np.column_stack([np.arange(3 * nn).reshape(nn, 3), -np.ones((nn, 3), dtype=int)]),
        solid.lumped_mass_kg,
    )
    tie = None
    markers: list = []
    names: list[str] = []
    for key, x in marks.items():
        markers.append(centre_line_marker(solid.nodes_m, x, key))
        names.append(key)
    rim_el = m.elements_of_part("wheel_rim")
    rims, centres = {}, {}
    for side, sg in (("left", -1.0), ("right", 1.0)):
        els = rim_el[np.sign(m.points_m[m.hexes[rim_el, 0], 0]) == sg]
        rims[f"wheel_{side}_rim"] = np.unique(solid.elements[els])
        centres[f"wheel_{side}_rim"] = np.array([sg * sec.wheel_x_m, 0.0, 0.0])
    if tie_rims:
        for key, nodes in rims.items():
            fe, t = tie_rigid_sparse(fe, nodes, centres[key], key)
            tie = t if tie is None else (tie @ t).tocsr()
            markers.append(fe.named_nodes[key])
            names.append(key)
    return SolidWheelset(name, sec, m, solid, fe, tie, markers, names, rims, centres)


def solid_modal_analysis(model: SolidWheelset, n_modes: int = 26) -> SolidModalResult:
    """Free-free modes (rigid ones included) of the solved model, classified.

    A few more than ``n_modes`` are computed and the highest group of (nearly) equal
    frequencies is dropped: it may be one half of a degenerate pair, which cannot be
    rotated into its planes.
    """
    omega, shapes = complete_modes(model.fe.stiffness, model.fe.mass, n_modes)
    s = model.solid
    return classify_solid_modes(
        omega,
        shapes,
        s.nodes_m,
        s.mass,
        s.stiffness,
        s.lumped_mass_kg,
        s.part_stiffness.get("wheel_web"),
        model.tie,
    )


def solid_wheelset_sid(
    model: SolidWheelset,
    modal: SolidModalResult | None = None,
    selection="paper",
    fmax_hz: float = 300.0,
    markers: list[str] | None = None,
    damping_ratio: float = 0.0,
):
    """SID of a solid wheelset (markers: all centre-line markers and rim centre points)."""
    modal = solid_modal_analysis(model) if modal is None else modal
    mk, names = model.markers, model.marker_names
    if markers is not None:
        by_name = dict(zip(names, mk, strict=True))
        bad = [n for n in markers if n not in by_name]
        if bad:
            raise InputError(
                f"SID export: unknown marker {bad[0]!r}; choose from {', '.join(sorted(by_name))}"
            )
        mk, names = [by_name[n] for n in markers], list(markers)
    return modal_sid(
        model.fe,
        modal,
        selection,
        fmax_hz,
        mk,
        names,
        damping_ratio,
        comment=f"railmbs solid model '{model.name}' ({model.solid.element_type}, "
        f"{model.fe.n_dof} DOF)",
    )


def ice1_ba14_solid_sid():
    """Rotor model ``"ice1-ba14-solid"``: the SID of the solid FE ICE 1 wheelset (medium mesh,
    the paper's modes; needs scikit-fem)."""
    from railmbs.plugins.bodies_flexible.solid import require_scikit_fem

    require_scikit_fem("rotor model 'ice1-ba14-solid'")
    return solid_wheelset_sid(build_solid_wheelset())


__all__ = [
    "ice1_ba14_solid_sid",
    "CentrePoint",
    "ICE1_SOLID_SECTION",
    "SolidWheelset",
    "build_solid_wheelset",
    "solid_modal_analysis",
    "solid_wheelset_sid",
]
