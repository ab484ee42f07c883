"""CalculiX cross-check: input deck of a solid model, run ``ccx``, parse its eigenvalues.

CalculiX (G. Dhondt, www.calculix.de; Debian package ``calculix-ccx``) is an independent FE
code with the Abaqus input language. The deck holds the same nodes and elements as the
railmbs model (C3D8 for ``hex8``, C3D20 for ``hex20``, CalculiX manual §6.2 node order),
one isotropic material per stiffness/density factor, and a ``*FREQUENCY`` step (free-free,
no boundary conditions). The eigenfrequencies are read from the ``E I G E N V A L U E
O U T P U T`` table of the ``.dat`` file.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
from pathlib import Path

import numpy as np

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.solid.solid_fe import SolidFE

CCX_TYPES = {"hex8": "C3D8", "hex20": "C3D20"}


def calculix_available() -> str | None:
    """Path of the ``ccx`` binary, or None."""
    return shutil.which("ccx")


def write_calculix_deck(fe: SolidFE, path: str | Path, n_modes: int = 20) -> Path:
    """Write a CalculiX ``*FREQUENCY`` deck of ``fe`` (SI units) to ``path`` (.inp)."""
    p = Path(path)
    if p.suffix.lower() != ".inp":
        raise InputError(f"{p}: a CalculiX input deck must end in .inp")
    if n_modes < 1:
        raise InputError(f"CalculiX deck: number of modes must be >= 1, got {n_modes!r}")
    etype = CCX_TYPES[fe.element_type]
    factors = (
        fe.element_factors if fe.element_factors is not None else np.ones((len(fe.elements), 2))
    )
    groups: dict[tuple[float, float], list[int]] = {}
    for e, (kf, rf) in enumerate(factors):
        groups.setdefault((float(kf), float(rf)), []).append(e)
    lines = ["*HEADING", f"railmbs solid model, {etype}, {len(fe.elements)} elements, SI units"]
    lines.append("*NODE, NSET=NALL")
    # CalculiX reads numbers of at most 20 characters: 15 significant digits, round-off zeroed
    xyz = np.where(np.abs(fe.nodes_m) < 1e-13, 0.0, fe.nodes_m)
    lines += [f"{k + 1}, {x:.15g}, {y:.15g}, {z:.15g}" for k, (x, y, z) in enumerate(xyz)]
    for g, els in enumerate(groups.values()):
        lines.append(f"*ELEMENT, TYPE={etype}, ELSET=E{g + 1}")
        for e in els:
            ids = [str(int(n) + 1) for n in fe.elements[e]]
            row = [str(e + 1)] + ids
            # Abaqus/CalculiX: at most 16 entries per data line, continuation lines follow
            lines.append(", ".join(row[:16]) + ("," if len(row) > 16 else ""))
            if len(row) > 16:
                lines.append(", ".join(row[16:]))
    for g, (kf, rf) in enumerate(groups):
        lines += [
            f"*MATERIAL, NAME=M{g + 1}",
            "*ELASTIC",
            f"{fe.e_pa * kf:.15g}, {fe.poisson:.15g}",
            "*DENSITY",
            f"{fe.density_kg_m3 * rf:.15g}",
            f"*SOLID SECTION, ELSET=E{g + 1}, MATERIAL=M{g + 1}",
        ]
    lines += ["*STEP", "*FREQUENCY", f"{int(n_modes)}", "*END STEP", ""]
    p.write_text("\n".join(lines))
    return p


def parse_calculix_frequencies(dat_path: str | Path) -> np.ndarray:
    """Eigenfrequencies [Hz] (cycles/time column) from a CalculiX ``.dat`` file."""
    p = Path(dat_path)
    if not p.is_file():
        raise InputError(f"{p}: CalculiX result file not found")
    out, inside = [], False
    for line in p.read_text(errors="replace").splitlines():
        if "E I G E N V A L U E   O U T P U T" in line:
            inside, out = True, []
            continue
        if inside:
            parts = line.split()
            if len(parts) == 5 and parts[0].isdigit():
                out.append(float(parts[3]))
            elif out and "P A R T I C I P A T I O N" in line:
                inside = False
    if not out:
        raise InputError(f"{p}: no eigenvalue table in the CalculiX output")
    return np.array(out)


def run_calculix(
    fe: SolidFE, n_modes: int = 20, workdir: str | Path | None = None, timeout_s: float = 600.0
) -> np.ndarray:
    """Write the deck, run ``ccx`` and return its eigenfrequencies [Hz] (rigid modes ~0)."""
    exe = calculix_available()
    if exe is None:
        raise InputError("CalculiX: 'ccx' not found (Debian: apt-get install calculix-ccx)")
    tmp = None
    if workdir is None:
        tmp = tempfile.TemporaryDirectory(prefix="railmbs_ccx_")
        workdir = tmp.name
    wd = Path(workdir)
    wd.mkdir(parents=True, exist_ok=True)
    try:
        write_calculix_deck(fe, wd / "model.inp", n_modes)
        env = dict(os.environ, OMP_NUM_THREADS=os.environ.get("OMP_NUM_THREADS", "2"))
        res = subprocess.run(
            [exe, "-i", "model"],
            cwd=wd,
            capture_output=True,
            text=True,
            timeout=timeout_s,
            env=env,
            check=False,
        )
        if res.returncode != 0 or not (wd / "model.dat").is_file():
            tail = (res.stdout + res.stderr).strip().splitlines()[-3:]
            raise InputError(f"CalculiX failed (exit {res.returncode}): {' | '.join(tail)}")
        return parse_calculix_frequencies(wd / "model.dat")
    finally:
        if tmp is not None:
            tmp.cleanup()
