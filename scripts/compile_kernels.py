"""Fill numba's on-disk cache with rovhydro's compiled kernels (the 6-DOF right-hand side and
RK4 of ``rovhydro.dynamics``), so the processes that come after load them instead of each
compiling its own copy. ``scripts/test.sh`` runs it beside the linters: without it, every
pytest-xdist worker whose first test simulates pays the compile (minutes on a shared 2-core
machine) at the same time as the others.

The serial and the blocked kernels share no signature, so each kind is compiled in its own
process, at once (about 65 s each on one core of the 2-core machine: 68 s together against
123 s one after the other, measured 2026-12-25 with nothing else running).

    python3 scripts/compile_kernels.py
"""

from __future__ import annotations

import time
from concurrent.futures import ProcessPoolExecutor
from multiprocessing import get_context
from pathlib import Path

from rovhydro.dynamics._compiled import HAVE_NUMBA, KERNEL_KINDS

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sjtu-4500m-model.toml"


def _compile(kind: str) -> list[str]:
    from rovhydro.dynamics import ManeuveringModel
    from rovhydro.dynamics._compiled import compile_kernels
    from rovhydro.spec import load_vehicle

    return compile_kernels(ManeuveringModel.from_vehicle(load_vehicle(EXAMPLE)), (kind,))


if __name__ == "__main__":
    if not HAVE_NUMBA:
        raise SystemExit("numba is not installed: nothing to compile (pip install numba)")
    start = time.monotonic()
    # spawn: a fresh interpreter each, never a fork of one holding numba's threads
    with ProcessPoolExecutor(len(KERNEL_KINDS), mp_context=get_context("spawn")) as pool:
        kernels = [name for names in pool.map(_compile, KERNEL_KINDS) for name in names]
    print(f"numba kernels ready ({', '.join(kernels)}) in {time.monotonic() - start:.1f} s")
