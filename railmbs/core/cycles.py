"""A cycle counter for compiled code: the time-stamp counter read by ``llvm.readcyclecounter``.

Compiled kernels read :func:`cycles` around a phase of their work and accumulate the difference
(e.g. the contact element's search, normal and tangential problems, and the generated
right-hand side's element groups in profiling builds, :mod:`railmbs.core.codegen`); a read
costs ~10 ns. :func:`cycles_per_second` converts counts to seconds by timing a sleep. On x86
the counter runs at a constant rate (the invariant TSC) whatever the core's clock; where LLVM
has no counter it returns 0 and the budgets read zero.
"""

from __future__ import annotations

import time

from llvmlite import ir
from numba import njit, types
from numba.core import cgutils
from numba.extending import intrinsic


@intrinsic
def _readcyclecounter(typingctx):
    sig = types.int64()

    def codegen(context, builder, signature, args):
        fnty = ir.FunctionType(ir.IntType(64), [])
        fn = cgutils.get_or_insert_function(builder.module, fnty, "llvm.readcyclecounter")
        return builder.call(fn, [])

    return sig, codegen


@njit(cache=True, inline="always")
def cycles() -> int:
    """The processor's time-stamp counter [cycles of the counter's constant rate]."""
    return _readcyclecounter()


_RATE: list[float] = []


def cycles_per_second(sample_s: float = 0.2) -> float:
    """Rate of :func:`cycles` [1/s], measured once per process against ``time.perf_counter``."""
    if not _RATE:
        c0 = cycles()
        t0 = time.perf_counter()
        time.sleep(sample_s)
        c1 = cycles()
        t1 = time.perf_counter()
        _RATE.append(max(float(c1 - c0), 1.0) / (t1 - t0))
    return _RATE[0]
