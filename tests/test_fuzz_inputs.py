"""Fuzzed inputs: every reader either works or raises one InputError naming the file.

Each format starts from a valid file and is mutated by hypothesis (drop, duplicate and swap
lines, numbers replaced by ``nan``, ``inf``, ``1e999`` or words, truncation, non-UTF-8 bytes).
The outcome must be a successful read or :class:`~railmbs.core.errors.InputError` whose
message names the file; any other exception (a traceback from deep inside) fails. A reader
that hangs fails by the per-example deadline.

CI runs ``RAILMBS_FUZZ_EXAMPLES`` examples per format (default 300, derandomised by the CI
profile); ``RAILMBS_FUZZ_EXAMPLES=5000 python -m pytest -m fuzz`` runs thousands locally.
"""

from __future__ import annotations

import os
import re
import tempfile
from datetime import timedelta
from pathlib import Path

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from railmbs.core.errors import InputError

pytestmark = pytest.mark.fuzz
N_EXAMPLES = int(os.environ.get("RAILMBS_FUZZ_EXAMPLES", "300"))
FUZZ = settings(
    max_examples=N_EXAMPLES,
    deadline=timedelta(seconds=20),
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
NUMBER = re.compile(rb"[-+]?\d+\.?\d*(?:[eE][-+]?\d+)?")
BAD_NUMBERS = [b"nan", b"inf", b"-inf", b"1e999", b"-1e999", b"word", b"", b"0", b"-1", b"1e-320"]


@st.composite
def mutated(draw, original: bytes) -> bytes:
    """A mutation of ``original`` (one to four edits)."""
    lines = original.split(b"\n")
    for _ in range(draw(st.integers(1, 4))):
        op = draw(st.sampled_from(["drop", "dup", "swap", "number", "truncate", "bytes", "blank"]))
        n = len(lines)
        if n == 0:
            break
        i = draw(st.integers(0, n - 1))
        if op == "drop":
            del lines[i]
        elif op == "dup":
            lines.insert(i, lines[i])
        elif op == "swap":
            j = draw(st.integers(0, n - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif op == "number":
            nums = list(NUMBER.finditer(lines[i]))
            if nums:
                m = nums[draw(st.integers(0, len(nums) - 1))]
                bad = draw(st.sampled_from(BAD_NUMBERS))
                lines[i] = lines[i][: m.start()] + bad + lines[i][m.end() :]
        elif op == "truncate":
            text = b"\n".join(lines)
            cut = draw(st.integers(0, len(text)))
            lines = text[:cut].split(b"\n")
        elif op == "bytes":
            junk = draw(st.sampled_from([b"\xff", b"\xc3\x28", b"\x00", b"\xfe\xfe", b"\x80abc"]))
            pos = draw(st.integers(0, len(lines[i])))
            lines[i] = lines[i][:pos] + junk + lines[i][pos:]
        elif op == "blank":
            lines[i] = b""
    return b"\n".join(lines)


#: The two allowed outcomes of reading a fuzzed file.
OUTCOMES = ("read", "rejected")


def _check(reader, data: bytes, suffix: str, name: str = "fuzzed") -> str:
    """``"read"`` or ``"rejected"`` (one-line InputError naming the file); anything else
    (another exception, a multi-line or anonymous message) fails."""
    with tempfile.TemporaryDirectory() as d:
        path = Path(d) / f"{name}{suffix}"
        path.write_bytes(data)
        try:
            reader(path)
        except InputError as exc:
            msg = str(exc)
            assert "\n" not in msg.strip(), msg
            assert path.name in msg or str(path) in msg, msg
            return "rejected"
        return "read"


# ----------------------------------------------------------------------------- originals
def _rotor_toml() -> bytes:
    from railmbs.plugins.bodies_flexible.beam.rotor_geometry import geometry_to_toml
    from railmbs.plugins.studies_ice1.wheelset import BUILTIN_MODELS

    return geometry_to_toml(BUILTIN_MODELS["ice1-ba14"]()).encode()


def _small_sid_text() -> bytes:
    from railmbs.plugins.bodies_flexible.beam.beam import build_fe_model
    from railmbs.plugins.bodies_flexible.beam.rotor_geometry import (
        Disc,
        Material,
        RotorGeometry,
        Segment,
    )
    from railmbs.plugins.bodies_flexible.fembs import rotor_to_sid
    from railmbs.plugins.bodies_flexible.sid_ascii import sid_to_text

    geo = RotorGeometry(
        Material(2.1e11, 0.3, 7850.0),
        [Segment(0.0, 1.0, 0.1, 0.0)],
        [Disc("d", 0.5, 50.0, 1.0, 0.6)],
        [],
    )
    fe = build_fe_model(geo, max_element_length_m=0.25)
    return sid_to_text(rotor_to_sid(fe, selection="all", fmax_hz=400.0)).encode()


PROFILE_DIR = Path(__file__).resolve().parents[1] / "railmbs" / "plugins" / "profiles" / "data"


def _read_rotor(path):
    from railmbs.plugins.bodies_flexible.beam.rotor_geometry import load_geometry

    load_geometry(path)


def _read_sid(path):
    from railmbs.plugins.bodies_flexible.sid_ascii import read_sid

    read_sid(path)


def _read_profile(path):
    from railmbs.plugins.profiles.formats import read_profile

    read_profile(str(path))


def _read_matrix(path):
    from railmbs.plugins.bodies_flexible.solid.fe_import import read_matrix

    read_matrix(path)


def _read_nodes(path):
    from railmbs.plugins.bodies_flexible.solid.fe_import import read_node_table

    read_node_table(path)


def _read_scenario(path):
    from railmbs.core.scenario import load

    load(str(path))


# ----------------------------------------------------------------------------- tests
ROTOR = _rotor_toml()


@FUZZ
@given(data=mutated(ROTOR))
def test_fuzz_rotor_toml(data):
    assert _check(_read_rotor, data, ".toml") in OUTCOMES


SID_TEXT = _small_sid_text()


@FUZZ
@given(data=mutated(SID_TEXT))
def test_fuzz_sid_ascii(data):
    assert _check(_read_sid, data, ".sid") in OUTCOMES


@pytest.mark.parametrize(
    "name",
    ["MBench_S1002_v3.prw", "MBench_UIC60_v3.prr", "MBench_UIC60_v3.ban", "Car7216_0001r.whl"],
)
def test_fuzz_profile_files(name):
    original = (PROFILE_DIR / name).read_bytes()
    suffix = Path(name).suffix

    @settings(FUZZ, max_examples=max(10, N_EXAMPLES // 3))
    @given(data=mutated(original))
    def run(data):
        assert _check(_read_profile, data, suffix) in OUTCOMES

    run()


def _plain_profile() -> bytes:
    y = np.linspace(-0.03, 0.03, 25)
    z = 0.02 * y**2 / 0.03**2
    return "\n".join(f"{a * 1e3:.4f} {b * 1e3:.4f}" for a, b in zip(y, z, strict=True)).encode()


@FUZZ
@given(data=mutated(_plain_profile()), suffix=st.sampled_from([".txt", ".csv"]))
def test_fuzz_plain_profile(data, suffix):
    if suffix == ".csv":
        data = data.replace(b" ", b",")
    assert _check(_read_profile, data, suffix) in OUTCOMES


def _matrix_files() -> dict[str, bytes]:
    from railmbs.plugins.bodies_flexible.solid.fe_import import write_matrix

    a = sp.random(8, 8, density=0.4, random_state=1) + sp.eye(8)
    a = (a + a.T).tocsc()
    out = {}
    with tempfile.TemporaryDirectory() as d:
        for suffix in (".mtx", ".rua"):
            p = Path(d) / f"m{suffix}"
            write_matrix(p, a)
            out[suffix] = p.read_bytes()
    # Abaqus MATRIX INPUT triplets: node, dof, node, dof, value
    rows = []
    coo = sp.triu(a).tocoo()
    for i, j, v in zip(coo.row, coo.col, coo.data, strict=True):
        rows.append(f"{i // 6 + 1}, {i % 6 + 1}, {j // 6 + 1}, {j % 6 + 1}, {v:.6e}")
    out[".mtx_abaqus"] = "\n".join(rows).encode()
    return out


MATRICES = _matrix_files()


@pytest.mark.parametrize("kind", sorted(MATRICES))
def test_fuzz_matrix_files(kind):
    suffix = ".mtx" if kind == ".mtx" else ".rua" if kind == ".rua" else ".mtx_abaqus"

    @settings(FUZZ, max_examples=max(10, N_EXAMPLES // 3))
    @given(data=mutated(MATRICES[kind]))
    def run(data):
        assert _check(_read_matrix, data, suffix) in OUTCOMES

    run()


NODES = b"node,x_m,y_m,z_m,marker\n1,0,0,0,a\n2,1,0,0,\n3,1,1,0,b\n4,0,1,0.5,\n"


@FUZZ
@given(data=mutated(NODES))
def test_fuzz_node_table(data):
    assert _check(_read_nodes, data, ".csv") in OUTCOMES


SCENARIO = b"""scenario = "demo-wheel-wear"
[parameters]
n_segments = 90
revolutions_per_window = 5
c_w = 20000.0
[run]
windows = 4
settle_s = 0.05
"""


@settings(FUZZ, max_examples=max(10, N_EXAMPLES // 3))
@given(data=mutated(SCENARIO))
def test_fuzz_scenario_toml(data):
    assert _check(_read_scenario, data, ".toml") in OUTCOMES


def test_fuzz_result_hdf5(tmp_path):
    """Byte-level damage of a result file: report/resume readers give one InputError."""
    from railmbs.core.results import Result
    from railmbs.core.runner import execute
    from railmbs.core.scenario import load

    scen_path = tmp_path / "s.toml"
    scen_path.write_bytes(SCENARIO)
    ref = tmp_path / "ref.h5"
    execute(load(str(scen_path)), ref, windows=2)
    original = ref.read_bytes()

    def read(path):
        res = Result(path)
        for name in res.slow_names():
            res.slow(name)
        res.window("state")
        res.timeseries()

    @settings(FUZZ, max_examples=max(10, N_EXAMPLES // 3))
    @given(
        cut=st.integers(0, len(original)),
        flips=st.lists(
            st.tuples(st.integers(0, len(original) - 1), st.integers(1, 255)), max_size=8
        ),
    )
    def run(cut, flips):
        data = bytearray(original)
        for pos, val in flips:
            data[pos] ^= val
        try:
            assert (
                _check(read, bytes(data[: max(cut, 0)] if cut < len(original) else data), ".h5")
                in OUTCOMES
            )
        except (OSError, KeyError, ValueError, RuntimeError, TypeError) as exc:
            # h5py may raise on a damaged dataset after the file opened: must be wrapped
            raise AssertionError(f"unwrapped {type(exc).__name__}: {exc}") from None

    run()


@pytest.mark.parametrize(
    "args",
    [
        ["modes", "--geometry", "{path}"],
        ["run", "{path}", "--windows", "1"],
        ["profile", "show", "{path}"],
    ],
)
def test_non_utf8_input_exits_2_with_one_line(tmp_path, args):
    import subprocess
    import sys

    path = tmp_path / "bad.toml"
    path.write_bytes(b'name = "ice1\xff"\nscenario = "ice1"\n')
    cmd = [a.replace("{path}", str(path)) for a in args]
    out = subprocess.run(
        [sys.executable, "-m", "railmbs.cli", *cmd], capture_output=True, text=True, timeout=300
    )
    lines = out.stderr.strip().splitlines()
    assert out.returncode == 2, out.stderr
    assert len(lines) == 1 and "bad.toml" in lines[0], out.stderr
