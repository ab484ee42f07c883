"""Cross-check of the solid FE model against CalculiX (an independent FE code)."""

from __future__ import annotations

import numpy as np
import pytest

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.solid.solid_calculix import (
    calculix_available,
    parse_calculix_frequencies,
    run_calculix,
    write_calculix_deck,
)
from railmbs.plugins.bodies_flexible.solid.solid_fe import assemble_solid, sparse_modes
from railmbs.plugins.bodies_flexible.solid.solid_geometry import WheelsetSection, cylinder_regions
from railmbs.plugins.bodies_flexible.solid.solid_mesh import mesh_regions

needs_ccx = pytest.mark.skipif(
    calculix_available() is None,
    reason="CalculiX 'ccx' not installed (Debian package calculix-ccx; .ci/run installs it)",
)

DAT = """
     E I G E N V A L U E   O U T P U T

 MODE NO    EIGENVALUE                       FREQUENCY
                                     REAL PART            IMAGINARY PART
                           (RAD/TIME)      (CYCLES/TIME     (RAD/TIME)

      1  -0.1000000E-03   0.0000000E+00   0.0000000E+00   0.0000000E+00
      2   0.2854000E+06   0.5342284E+03   0.8502500E+02   0.0000000E+00

     P A R T I C I P A T I O N   F A C T O R S

 MODE NO.   X-COMPONENT     Y-COMPONENT     Z-COMPONENT     X-ROTATION      Y-ROTATION
      1   0.1E+00   0.2E+00   0.3E+00   0.4E+00   0.5E+00   0.6E+00
"""


def test_parse_dat(tmp_path):
    p = tmp_path / "m.dat"
    p.write_text(DAT)
    assert np.allclose(parse_calculix_frequencies(p), [0.0, 85.025])
    p.write_text("nothing here")
    with pytest.raises(InputError, match="no eigenvalue table"):
        parse_calculix_frequencies(p)


def test_deck_layout(tmp_path):
    fe = assemble_solid(mesh_regions(cylinder_regions(1.0, 0.2, 0.05), 0.1, 8), "hex20")
    deck = write_calculix_deck(fe, tmp_path / "c.inp", 12).read_text()
    assert "*ELEMENT, TYPE=C3D20" in deck and "*FREQUENCY\n12" in deck
    lines = deck.splitlines()
    i = lines.index("*ELEMENT, TYPE=C3D20, ELSET=E1")
    first = lines[i + 1].split(",") + lines[i + 2].split(",")
    assert len([v for v in first if v.strip()]) == 21  # id + 20 nodes over two lines
    with pytest.raises(InputError, match=r"must end in \.inp"):
        write_calculix_deck(fe, tmp_path / "c.txt")


def _compare(fe, n_modes=14):
    w, _ = sparse_modes(fe.stiffness, fe.mass, n_modes)
    f_rm = w / (2 * np.pi)
    f_ccx = run_calculix(fe, n_modes)
    el = f_rm > 1.0
    dev = np.abs(f_ccx[el] - f_rm[el]) / f_rm[el]
    return f_rm[el], f_ccx[el], dev


@needs_ccx
def test_calculix_same_mesh_hex20_solid_cylinder():
    """20-node bricks with curved edges, collapsed elements on the axis (solid cylinder)."""
    mesh = mesh_regions(cylinder_regions(1.0, 0.2, 0.0), 0.05, 8, curved=True)
    fe = assemble_solid(mesh, "hex20")
    f_rm, f_ccx, dev = _compare(fe)
    print(
        f"\nhex20 cylinder: railmbs {np.round(f_rm[:4], 3)}, CalculiX {np.round(f_ccx[:4], 3)}, "
        f"max deviation {dev.max():.2e}"
    )
    assert dev.max() < 0.005


@needs_ccx
def test_calculix_same_mesh_hex8_wheelset():
    """8-node bricks (C3D8), the ICE wheelset section on a small mesh, free-free."""
    fe = assemble_solid(mesh_regions(WheelsetSection().regions(), 0.3, 6), "hex8")
    f_rm, f_ccx, dev = _compare(fe)
    print(
        f"\nhex8 wheelset: railmbs {np.round(f_rm[:6], 2)}, CalculiX {np.round(f_ccx[:6], 2)}, "
        f"max deviation {dev.max():.2e}"
    )
    assert dev.max() < 0.005
