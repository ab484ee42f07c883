"""Kernels compiled before the driver, on two processes (railmbs.core.precompile): the same
model, the same right-hand side, the child's kernels found in the cache."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np

from railmbs.core.deep_stack import STACK_SLOTS, _call, call_with_deep_stack

_SCRIPT = """
import json, sys
import numpy as np
sys.path.insert(0, {tests!r})
from test_sdof import sdof
model = sdof().compile()
x = model.x0.copy()
x[model.n_dof:] += 0.2
print(json.dumps({{"done": model.precompiled, "xd": model.rhs(0.0, x).tolist()}}))
"""


def test_two_process_compile_matches_one_process(tmp_path):
    """In an empty cache the kernels are split between this process and a forked child; the
    driver then loads the child's from the cache and the model evaluates as when compiled in
    one process."""
    from test_sdof import sdof

    env = {
        **os.environ,
        "NUMBA_CACHE_DIR": str(tmp_path / "numba"),
        "RAILMBS_CACHE_DIR": str(tmp_path / "railmbs"),
        "RAILMBS_COMPILE_JOBS": "2",
    }
    script = _SCRIPT.format(tests=os.path.dirname(__file__))
    out = subprocess.run(
        [sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=600
    )
    assert out.returncode == 0, out.stderr[-2000:]
    got = json.loads(out.stdout.strip().splitlines()[-1])
    done = got["done"]
    assert done["cached"] == 0 and done["child"] >= 1 and done["here"] >= 1, done
    assert done["child_ok"], done
    model = sdof().compile()  # this process: one process, the usual cache
    x = model.x0.copy()
    x[model.n_dof :] += 0.2
    np.testing.assert_array_equal(np.array(got["xd"]), model.rhs(0.0, x))
    # a second compile of the same model finds everything cached: no child
    model2 = sdof().compile()
    assert model2.precompiled["child"] == 0


def test_deep_stack_call_passes_arguments_and_errors():
    assert _call.__code__.co_stacksize == STACK_SLOTS
    assert call_with_deep_stack(lambda a, b=1: (a, b), 2, b=3) == (2, 3)
    try:
        call_with_deep_stack(int, "x")
    except ValueError:
        pass
    else:  # pragma: no cover
        raise AssertionError("the error of the call must propagate")
