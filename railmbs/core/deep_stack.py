"""Run a call (numba compilation) on a large Python frame stack, without page-fault thrashing.

CPython 3.11+ keeps the frames of Python calls in "data stack" chunks of 16 KiB, allocated with
``mmap`` when a call does not fit into the current chunk and unmapped again as soon as the call
returns (``_PyThreadState_PushFrame`` / ``PopFrame``). numba's compiler is deeply recursive
Python; where its recursion oscillates around a chunk boundary, every crossing maps, faults in
and unmaps fresh pages -- measured here as 200 000 instead of 32 000 page faults and +40 % wall
time for compiling one kernel at a call depth of 240 frames (docs/performance.md).

:func:`call_with_deep_stack` calls ``fn`` from a frame whose code object declares a large value
stack (``co_stacksize``): the interpreter gives that frame a chunk of the next power-of-two size
above it (2 MiB), and the nested calls of the compilation (up to ~1 MiB of frames) fit into
the same chunk, which is allocated once and freed once. A larger declared stack than a function
needs is harmless (the slots are never used).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any, TypeVar

T = TypeVar("T")

#: value-stack slots declared by the calling frame (8 bytes each): ~1.2 MiB, so that CPython
#: allocates a 2 MiB chunk and ~0.8 MiB remain for the nested frames
STACK_SLOTS = 150_000


def _call(fn, args, kwargs):
    return fn(*args, **kwargs)


try:
    _call.__code__ = _call.__code__.replace(co_stacksize=STACK_SLOTS)
except (AttributeError, ValueError):  # another interpreter: a plain call
    pass


def call_with_deep_stack(fn: Callable[..., T], *args: Any, **kwargs: Any) -> T:
    """``fn(*args, **kwargs)`` from a frame with a large data-stack chunk (module docstring)."""
    return _call(fn, args, kwargs)
