"""Small dense linear algebra for compiled kernels (no allocation, no LAPACK call)."""

from __future__ import annotations

from numba import njit


@njit(cache=True, inline="always")
def cholesky_solve(A, b, n):
    """Solve ``A x = b`` for the leading ``n x n`` block of an SPD ``A`` in place.

    ``A`` is overwritten by its Cholesky factor (reciprocals on the diagonal), ``b`` by the
    solution. Returns ``False`` when
    ``A`` is not positive definite.
    """
    for j in range(n):
        s = A[j, j]
        for k in range(j):
            s -= A[j, k] * A[j, k]
        if not s > 0.0:
            return False
        d = s**0.5
        inv = 1.0 / d
        A[j, j] = inv  # the diagonal keeps reciprocals (fewer divisions)
        for i in range(j + 1, n):
            s = A[i, j]
            for k in range(j):
                s -= A[i, k] * A[j, k]
            A[i, j] = s * inv
    for i in range(n):
        s = b[i]
        for k in range(i):
            s -= A[i, k] * b[k]
        b[i] = s * A[i, i]
    for i in range(n - 1, -1, -1):
        s = b[i]
        for k in range(i + 1, n):
            s -= A[k, i] * b[k]
        b[i] = s * A[i, i]
    return True
