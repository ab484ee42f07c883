"""Import and export of FE mass/stiffness matrices with a node-coordinate/DOF-map table.

Matrix files (the form is detected from the content):

* Matrix Market (``%%MatrixMarket`` header; Code_Aster, MATLAB, Abaqus output converted):
  ``scipy.io.mmread`` / ``scipy.io.mmwrite`` (Boisvert, Pozo & Remington, NISTIR 5935, 1996);
* Harwell-Boeing (what ANSYS ``HBMAT`` writes; Duff, Grimes & Lewis, ACM TOMS 15 (1989) 1):
  ``scipy.io.hb_read`` / ``hb_write`` for unsymmetric ``RUA`` files; symmetric ``RSA``
  files (one triangle stored, the usual ANSYS output) are read through the same parser and
  mirrored;
* Abaqus ``*MATRIX OUTPUT`` text: ``FORMAT=COORDINATE`` (``row, col, value``, 1-based
  equations) or ``FORMAT=MATRIX INPUT`` (``node, dof, node, dof, value``); one triangle
  is mirrored.

Node table (CSV, header row): ``node, x_m, y_m, z_m`` and optionally ``dof_ux, dof_uy,
dof_uz, dof_rx, dof_ry, dof_rz`` (0-based matrix rows, -1 or empty when absent; without
them 3 or 6 DOF per node in row order), ``marker`` (name: the nodes sharing a name form one
marker at their centroid, a rigid least-squares fit) and ``tie`` (name: the nodes are tied
rigidly to a 6-DOF centre node, e.g. a wheel rim, paper §3.1; the centre is a row of the
group without DOFs, else the centroid of the group). For the
Abaqus ``MATRIX INPUT`` form the DOF map comes from the (node, dof) pairs in the file.
"""

from __future__ import annotations

import csv
import io
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.io as sio
import scipy.sparse as sp

from railmbs.core.errors import InputError
from railmbs.plugins.bodies_flexible.fembs import CentrePoint, FEModel
from railmbs.plugins.bodies_flexible.solid.solid_sid import sparse_fe_model, tie_rigid_sparse

DOF_COLUMNS = ("dof_ux", "dof_uy", "dof_uz", "dof_rx", "dof_ry", "dof_rz")


# ----------------------------------------------------------------------------- matrices
def _mirror(a: sp.spmatrix) -> sp.csr_matrix:
    a = sp.csr_matrix(a)
    lower, upper = sp.tril(a, -1), sp.triu(a, 1)
    if lower.nnz and upper.nnz:
        return a
    return (a + a.T - sp.diags(a.diagonal())).tocsr()


def _read_hb(path: Path, text: str) -> sp.csr_matrix:
    lines = text.splitlines(keepends=True)
    if len(lines) < 4:
        raise InputError(f"{path}: not a Harwell-Boeing file (fewer than 4 header lines)")
    kind = lines[2][:3].upper()
    if kind not in ("RUA", "RSA"):
        raise InputError(f"{path}: Harwell-Boeing type {kind!r} not supported (RUA or RSA)")
    lines[2] = "RUA" + lines[2][3:]
    try:
        a = sio.hb_read(io.StringIO("".join(lines)))
    except Exception as exc:  # scipy's Fortran-format parser raises many kinds (SyntaxError...)
        first = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
        raise InputError(f"{path}: unreadable Harwell-Boeing data ({first})") from None
    a = sp.csr_matrix(a)
    return _mirror(a) if kind == "RSA" else a


def _read_matrix_market(path: Path, text: str) -> sp.csr_matrix:
    """Matrix Market ``coordinate`` (real, integer or pattern; general or symmetric) or
    ``array`` (real, general) data (NIST Matrix Market exchange format, Boisvert et al. 1996)."""
    lines = text.splitlines()
    head = lines[0].split() if lines else []
    if len(head) != 5 or head[0] != "%%MatrixMarket" or head[1].lower() != "matrix":
        raise InputError(f"{path}: line 1: not a Matrix Market matrix header: {lines[0][:60]!r}")
    fmt, field_, sym = (h.lower() for h in head[2:])
    if fmt not in ("coordinate", "array") or field_ not in ("real", "integer", "pattern", "double"):
        raise InputError(f"{path}: line 1: Matrix Market {fmt} {field_} is not supported")
    if sym not in ("general", "symmetric"):
        raise InputError(f"{path}: line 1: Matrix Market symmetry {sym!r} is not supported")
    body = [(ln, line.split()) for ln, line in enumerate(lines[1:], 2)]
    body = [(ln, parts) for ln, parts in body if parts and not parts[0].startswith("%")]
    if not body:
        raise InputError(f"{path}: no size line")

    def num(ln, tok, what, integer=False):
        try:
            v = float(tok)
        except ValueError:
            raise InputError(f"{path}: line {ln}: {what} is not a number: {tok!r}") from None
        if not np.isfinite(v):
            raise InputError(f"{path}: line {ln}: {what} must be finite, got {tok!r}")
        if integer and (v != int(v) or not 1 <= v < 2**31):
            raise InputError(f"{path}: line {ln}: {what} must be an integer >= 1, got {tok!r}")
        return v

    ln, size = body[0]
    need = 3 if fmt == "coordinate" else 2
    if len(size) != need:
        raise InputError(f"{path}: line {ln}: size line needs {need} numbers, got {len(size)}")
    nr, nc = (int(num(ln, t, "size", True)) for t in size[:2])
    if fmt == "array":
        vals = [num(ln_, t, "value") for ln_, parts in body[1:] for t in parts]
        if len(vals) != nr * nc:
            raise InputError(f"{path}: {len(vals)} values for a {nr} x {nc} array")
        a = sp.csr_matrix(np.array(vals).reshape(nc, nr).T)
    else:
        nnz = int(num(ln, size[2], "entry count", True)) if size[2] != "0" else 0
        ent = body[1:]
        if len(ent) != nnz:
            raise InputError(f"{path}: {len(ent)} entries, the size line says {nnz}")
        width = 2 if field_ == "pattern" else 3
        i = np.empty(nnz, int)
        j = np.empty(nnz, int)
        v = np.ones(nnz)
        for e, (ln_, parts) in enumerate(ent):
            if len(parts) != width:
                raise InputError(f"{path}: line {ln_}: expected {width} numbers, got {len(parts)}")
            i[e] = int(num(ln_, parts[0], "row", True)) - 1
            j[e] = int(num(ln_, parts[1], "column", True)) - 1
            if i[e] >= nr or j[e] >= nc:
                raise InputError(
                    f"{path}: line {ln_}: entry ({i[e] + 1}, {j[e] + 1}) outside {nr} x {nc}"
                )
            if width == 3:
                v[e] = num(ln_, parts[2], "value")
        a = sp.coo_matrix((v, (i, j)), shape=(nr, nc)).tocsr()
    if sym == "symmetric":
        a = _mirror(a)
    return a


def _read_triplets(path: Path, text: str) -> tuple[sp.csr_matrix, list | None]:
    rows = []
    for ln, line in enumerate(text.splitlines(), 1):
        s = line.strip()
        if not s or s.startswith(("*", "#", "%")):
            continue
        parts = [p for p in s.replace(",", " ").split() if p]
        try:
            vals = [float(p) for p in parts]
        except ValueError:
            raise InputError(f"{path}: line {ln}: not numbers: {s[:60]!r}") from None
        # every column but the value is an index (row/col or node/dof): whole and >= 1
        for c, v in enumerate(vals[:-1]):
            if not (np.isfinite(v) and v >= 1 and v == int(v) and v < 2**31):
                raise InputError(
                    f"{path}: line {ln}: column {c + 1} must be an index >= 1, got {parts[c]!r}"
                )
        rows.append(vals)
    if not rows:
        raise InputError(f"{path}: no matrix entries")
    width = {len(r) for r in rows}
    if width == {3}:
        d = np.array(rows)
        i, j = d[:, 0].astype(int) - 1, d[:, 1].astype(int) - 1
        n = int(max(i.max(), j.max())) + 1
        return _mirror(sp.coo_matrix((d[:, 2], (i, j)), shape=(n, n))), None
    if width == {5}:
        d = np.array(rows)
        keys = sorted(
            {(int(a), int(b)) for a, b in d[:, :2]} | {(int(a), int(b)) for a, b in d[:, 2:4]}
        )
        pos = {k: n for n, k in enumerate(keys)}
        i = np.array([pos[(int(a), int(b))] for a, b in d[:, :2]])
        j = np.array([pos[(int(a), int(b))] for a, b in d[:, 2:4]])
        n = len(keys)
        return _mirror(sp.coo_matrix((d[:, 4], (i, j)), shape=(n, n))), keys
    raise InputError(
        f"{path}: expected 3 (row, col, value) or 5 (node, dof, node, dof, value) "
        f"columns per line, got {sorted(width)}"
    )


def read_matrix(path: str | Path) -> tuple[sp.csr_matrix, list | None]:
    """Read a square sparse matrix; returns it and, for Abaqus MATRIX INPUT, the (node, dof) keys."""
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: matrix file not found")
    text = p.read_text(errors="replace")
    if text.lstrip().startswith("%%MatrixMarket"):
        # own parser: scipy's compiled reader can crash the process on a damaged file
        a, keys = _read_matrix_market(p, text), None
    else:
        head = text.splitlines()[2][:3].upper() if text.count("\n") >= 3 else ""
        if len(head) == 3 and head[0] in "RCPI" and head[1] in "SUHZR" and head[2] in "AE":
            a, keys = _read_hb(p, text), None
        else:
            a, keys = _read_triplets(p, text)
    if a.shape[0] != a.shape[1]:
        raise InputError(f"{p}: matrix is {a.shape[0]} x {a.shape[1]}, not square")
    if not np.all(np.isfinite(a.data)):
        raise InputError(f"{p}: matrix has NaN or infinite entries")
    return a, keys


def write_matrix(path: str | Path, a: sp.spmatrix, title: str = "railmbs") -> None:
    """Write ``a`` as Matrix Market (``.mtx``) or Harwell-Boeing (other suffixes, RUA)."""
    p = Path(path)
    a = sp.csc_matrix(a)
    if p.suffix.lower() == ".mtx":
        sio.mmwrite(p, a, comment=title, symmetry="general")
    else:
        sio.hb_write(p, a)


# --------------------------------------------------------------------------- node table
@dataclass
class NodeTable:
    """Node labels, coordinates [m], DOF map and marker/tie groups of an imported model."""

    labels: np.ndarray
    coords_m: np.ndarray
    dof_index: np.ndarray | None
    markers: dict[str, list[int]] = field(default_factory=dict)
    ties: dict[str, list[int]] = field(default_factory=dict)
    tie_centres_m: dict[str, np.ndarray] = field(default_factory=dict)


def read_node_table(path: str | Path) -> NodeTable:
    """Read the node table CSV (see module docstring)."""
    p = Path(path)
    if not p.is_file():
        raise InputError(f"{p}: node table not found")
    import io

    from railmbs.core.textfile import read_text

    with io.StringIO(read_text(p, "node table"), newline="") as fh:
        reader = csv.DictReader(fh)
        cols = [c.strip() for c in (reader.fieldnames or [])]
        need = ("node", "x_m", "y_m", "z_m")
        miss = [c for c in need if c not in cols]
        if miss:
            raise InputError(f"{p}: missing column(s) {miss}; need {', '.join(need)}")
        labels, xyz, dofs, markers, ties, centres = [], [], [], {}, {}, {}
        has_dofs = any(c in cols for c in DOF_COLUMNS)
        for ln, row in enumerate(reader, 2):
            row = {k.strip(): (v or "").strip() for k, v in row.items() if k}
            try:
                labels.append(int(row["node"]))
                xyz.append([float(row[c]) for c in need[1:]])
                if has_dofs:
                    dofs.append(
                        [int(row[c]) if row.get(c, "") not in ("",) else -1 for c in DOF_COLUMNS]
                    )
            except ValueError:
                raise InputError(f"{p}: line {ln}: bad number in {row}") from None
            k = len(labels) - 1
            if has_dofs and row.get("tie") and all(d < 0 for d in dofs[-1]):
                # a row without DOFs in a tie group: the group's centre point
                centres[row["tie"]] = np.array(xyz.pop(), float)
                labels.pop()
                dofs.pop()
                continue
            if row.get("marker"):
                markers.setdefault(row["marker"], []).append(k)
            if row.get("tie"):
                ties.setdefault(row["tie"], []).append(k)
    if not labels:
        raise InputError(f"{p}: no nodes")
    lab = np.array(labels)
    if len(np.unique(lab)) != len(lab):
        raise InputError(f"{p}: duplicate node labels")
    coords = np.array(xyz, float)
    if not np.all(np.isfinite(coords)):
        raise InputError(f"{p}: non-finite coordinates")
    return NodeTable(lab, coords, np.array(dofs, int) if has_dofs else None, markers, ties, centres)


def write_node_table(
    path: str | Path,
    nodes_m: np.ndarray,
    dof_index: np.ndarray,
    markers: dict[str, list[int]] | None = None,
    ties: dict[str, list[int]] | None = None,
    tie_centres_m: dict[str, np.ndarray] | None = None,
) -> None:
    """Write the node table CSV (1-based labels, 0-based DOF numbers).

    A tie group's centre point is written as an extra row without DOFs.
    """
    mk = {k: name for name, ks in (markers or {}).items() for k in ks}
    tie = {k: name for name, ks in (ties or {}).items() for k in ks}
    with Path(path).open("w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["node", "x_m", "y_m", "z_m", *DOF_COLUMNS, "marker", "tie"])
        for k, (x, y, z) in enumerate(nodes_m):
            w.writerow(
                [
                    k + 1,
                    repr(float(x)),
                    repr(float(y)),
                    repr(float(z)),
                    *[int(d) for d in dof_index[k]],
                    mk.get(k, ""),
                    tie.get(k, ""),
                ]
            )
        for j, (name, c) in enumerate((tie_centres_m or {}).items()):
            w.writerow([len(nodes_m) + j + 1, *[repr(float(v)) for v in c], *([-1] * 6), "", name])


# ------------------------------------------------------------------------------ model
@dataclass
class ImportedModel:
    """An imported FE model ready for the preprocessor."""

    fe: FEModel  #: rims (tie groups) tied, sparse matrices
    full_fe: FEModel  #: before the ties
    tie: sp.csr_matrix | None
    markers: list
    marker_names: list[str]


def load_fe_model(
    mass_path: str | Path, stiffness_path: str | Path, nodes_path: str | Path
) -> ImportedModel:
    """Mass and stiffness files plus node table -> FE model with markers and rim ties."""
    m, mkeys = read_matrix(mass_path)
    k, kkeys = read_matrix(stiffness_path)
    if m.shape != k.shape:
        raise InputError(
            f"{stiffness_path}: size {k.shape[0]} differs from the mass matrix "
            f"{mass_path} ({m.shape[0]})"
        )
    table = read_node_table(nodes_path)
    nn, n = len(table.labels), m.shape[0]
    if mkeys is not None or kkeys is not None:
        keys = mkeys or kkeys
        if mkeys is not None and kkeys is not None and mkeys != kkeys:
            raise InputError(f"{stiffness_path}: (node, dof) set differs from {mass_path}")
        pos = {int(lab): i for i, lab in enumerate(table.labels)}
        idx = -np.ones((nn, 6), int)
        for e, (node, dof) in enumerate(keys):
            if node not in pos:
                raise InputError(f"{nodes_path}: node {node} of {mass_path} not in the table")
            if not 1 <= dof <= 6:
                raise InputError(f"{mass_path}: DOF {dof} of node {node} not in 1..6")
            idx[pos[node], dof - 1] = e
    elif table.dof_index is not None:
        idx = table.dof_index
        used = idx[idx >= 0]
        if used.size and used.max() >= n:
            raise InputError(
                f"{nodes_path}: DOF number {used.max()} beyond the {n} rows of {mass_path}"
            )
        if len(np.unique(used)) != used.size:
            raise InputError(f"{nodes_path}: a DOF number appears twice")
    elif n == 3 * nn or n == 6 * nn:
        per = n // nn
        idx = -np.ones((nn, 6), int)
        idx[:, :per] = np.arange(n).reshape(nn, per)
    else:
        raise InputError(
            f"{mass_path}: {n} rows do not match the {nn} nodes of {nodes_path} "
            f"(3 x = {3 * nn} or 6 x = {6 * nn} expected, or give dof_* columns)"
        )
    asym = abs(m - m.T).max() if m.nnz else 0.0
    if asym > 1e-8 * max(abs(m).max(), 1e-300):
        raise InputError(f"{mass_path}: mass matrix is not symmetric")
    if abs(k - k.T).max() > 1e-8 * max(abs(k).max(), 1e-300):
        raise InputError(f"{stiffness_path}: stiffness matrix is not symmetric")
    lumped = np.zeros(nn)
    diag = m.diagonal()
    for a in range(3):
        ok = idx[:, a] >= 0
        lumped[ok] += diag[idx[ok, a]] / 3
    ux = _unit_x(idx, n)
    total = float(ux @ (m @ ux))
    if lumped.sum() > 0:
        lumped *= total / lumped.sum()
    full = sparse_fe_model(
        table.coords_m, m, k, idx, lumped, {f"node_{lab}": i for i, lab in enumerate(table.labels)}
    )
    fe, tie = full, None
    markers, names = [], []
    for name, ks in table.markers.items():
        if len(ks) == 1:
            markers.append(ks[0])
        else:
            c = table.coords_m[ks].mean(axis=0)
            markers.append(CentrePoint(name, tuple(float(v) for v in c), tuple(ks)))
        names.append(name)
    for name, ks in table.ties.items():
        c = table.tie_centres_m.get(name, table.coords_m[ks].mean(axis=0))
        fe, t = tie_rigid_sparse(fe, ks, c, name)
        tie = t if tie is None else (tie @ t).tocsr()
        markers.append(fe.named_nodes[name])
        names.append(name)
    return ImportedModel(fe, full, tie, markers, names)


def _unit_x(idx: np.ndarray, n: int) -> np.ndarray:
    v = np.zeros(n)
    ok = idx[:, 0] >= 0
    v[idx[ok, 0]] = 1.0
    return v


# ------------------------------------------------------------------------ SID / export
def imported_modes(model: ImportedModel, n_modes: int = 26):
    """Free-free modes of an imported model, classified when it has 3-DOF nodes."""
    from railmbs.plugins.bodies_flexible.modes import Mode
    from railmbs.plugins.bodies_flexible.solid.solid_fe import complete_modes
    from railmbs.plugins.bodies_flexible.solid.solid_modes import (
        SolidModalResult,
        classify_solid_modes,
    )

    omega, shapes = complete_modes(model.fe.stiffness, model.fe.mass, n_modes)
    full = model.full_fe
    idx = full.dof_index
    nn = len(full.nodes_m)
    if np.all(idx[:, :3] >= 0) and np.all(idx[:, 3:] < 0):
        rows = np.arange(3 * nn)
        p = sp.csr_matrix((np.ones(3 * nn), (rows, idx[:, :3].ravel())), shape=(3 * nn, full.n_dof))
        expand = p if model.tie is None else (p @ model.tie).tocsr()
        return classify_solid_modes(
            omega,
            shapes,
            full.nodes_m,
            (p @ full.mass @ p.T).tocsr(),
            (p @ full.stiffness @ p.T).tocsr(),
            full.lumped_mass_kg,
            None,
            expand,
        )
    f = omega / (2 * np.pi)
    modes = [
        Mode(
            fi,
            "rigid" if fi < 1.0 else "mode",
            "none",
            "none",
            "none",
            "rigid-body mode" if fi < 1.0 else f"mode {i + 1}",
            0,
            shapes[:, i],
            i,
        )
        for i, fi in enumerate(f)
    ]
    return SolidModalResult(omega, shapes, modes, [-1] * len(modes))


def imported_sid(
    model: ImportedModel,
    selection="all",
    fmax_hz: float = 300.0,
    n_modes: int = 26,
    damping_ratio: float = 0.0,
    modal=None,
):
    """SID of an imported model through the FEMBS-like preprocessor."""
    from railmbs.plugins.bodies_flexible.solid.solid_sid import modal_sid

    modal = imported_modes(model, n_modes) if modal is None else modal
    return modal_sid(
        model.fe,
        modal,
        selection,
        fmax_hz,
        model.markers,
        model.marker_names,
        damping_ratio,
        comment="railmbs: imported FE matrices",
    )


def export_solid_model(model, out_dir: str | Path, fmt: str = "mtx") -> list[Path]:
    """Write M, K (untied solid) and the node table with markers and rim ties."""
    from railmbs.plugins.bodies_flexible.fembs import CentrePoint

    d = Path(out_dir)
    d.mkdir(parents=True, exist_ok=True)
    ext = {"mtx": ".mtx", "hb": ".rua"}.get(fmt)
    if ext is None:
        raise InputError(f"--format: unknown matrix format {fmt!r}; choose mtx or hb")
    s = model.solid
    files = [d / f"mass{ext}", d / f"stiffness{ext}", d / "nodes.csv"]
    write_matrix(files[0], s.mass, "railmbs consistent mass [kg]")
    write_matrix(files[1], s.stiffness, "railmbs stiffness [N/m]")
    nn = s.n_nodes
    idx = np.column_stack([np.arange(3 * nn).reshape(nn, 3), -np.ones((nn, 3), dtype=int)])
    markers = {
        name: list(mk.nodes)
        for mk, name in zip(model.markers, model.marker_names, strict=True)
        if isinstance(mk, CentrePoint)
    }
    write_node_table(
        files[2],
        s.nodes_m,
        idx,
        markers,
        {k: list(v) for k, v in model.rim_nodes.items()},
        model.rim_centres_m,
    )
    return files
