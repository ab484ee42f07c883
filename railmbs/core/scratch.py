"""Fixed-size scratch arrays on the stack for compiled kernels.

``np.empty`` inside a kernel is a heap allocation plus reference counting (about 15 ns each,
measured with numba 0.6x); a right-hand side with some forty small work arrays loses a
substantial part of its time there. ``stack_f8(n)`` reserves ``n`` float64 in the calling
function's stack frame (LLVM ``alloca`` in its entry block) and returns a pointer to wrap with
``numba.carray``::

    R = carray(stack_f8(9), (3, 3))

``n`` must be a compile-time integer literal. The memory lives as long as the function whose
frame holds it: never return such an array or store it beyond the call. Its contents start
zeroed once per call (in the entry block), so that a read before a write cannot make a result
depend on the process. There is one reservation per call site: inside a loop every
iteration gets the same memory, so an array kept from an earlier iteration is overwritten by
the next (declare work arrays once, before the loop, as the kernels do).
"""

from __future__ import annotations

from llvmlite import ir
from numba import carray, types
from numba.extending import intrinsic

__all__ = ["carray", "stack_f8", "stack_i8"]


def _codegen(dtype, size):
    def codegen(context, builder, signature, args):
        elem = context.get_value_type(dtype)
        # alloca in the entry block: one reservation per frame, also when called in a loop
        entry = builder.function.entry_basic_block
        with builder.goto_block(entry):
            builder.position_at_start(entry)
            ptr = builder.alloca(ir.ArrayType(elem, size))
            # zero-initialised: a kernel that reads an entry before writing it (a rarely taken
            # branch) then reads 0, the same in every process, instead of stack garbage that
            # depends on what ran before (results must not depend on the process)
            builder.store(ir.Constant(ir.ArrayType(elem, size), None), ptr)
        return builder.bitcast(ptr, elem.as_pointer())

    return codegen


def _literal_size(n) -> int | None:
    if not isinstance(n, types.IntegerLiteral):
        return None
    size = int(n.literal_value)
    if size < 1:
        raise ValueError(f"stack arrays need a positive literal size, got {size}")
    return size


@intrinsic
def stack_f8(typingctx, n):
    """Pointer to ``n`` float64 in the caller's stack frame (``n`` an integer literal)."""
    size = _literal_size(n)
    if size is None:
        return None
    return types.CPointer(types.float64)(n), _codegen(types.float64, size)


@intrinsic
def stack_i8(typingctx, n):
    """Pointer to ``n`` int64 in the caller's stack frame (``n`` an integer literal)."""
    size = _literal_size(n)
    if size is None:
        return None
    return types.CPointer(types.int64)(n), _codegen(types.int64, size)
