"""How the core is compiled: numba, cached on disk, without reference counting.

The loop and its step functions allocate nothing, so they are compiled without
numba's runtime (``_nrt=False``): arrays passed from one compiled function to the
next then carry no reference counts, whose atomic updates would otherwise cost
more than the physics of a step. A function that tried to allocate would fail to
compile, which keeps the promise honest.
"""

from __future__ import annotations

from numba import njit

compiled = njit(cache=True, _nrt=False, error_model="numpy")
"""Decorator of the step functions and table lookups."""

inlined = njit(cache=True, _nrt=False, inline="always", error_model="numpy")
"""Decorator of the step helpers called at more than one place of a step: inlined into
numba's IR, so that LLVM sees one body (a real call, with its tuple returned through
memory, costs more than these functions do)."""

compiled_loop = njit(cache=True, nogil=True, _nrt=False)
"""Decorator of the loop: it also releases the GIL, so runs go in parallel on threads."""
