"""Fill numba's on-disk cache with rovhydro's compiled kernels (the 6-DOF right-hand side and
RK4 of ``rovhydro.dynamics``), so the processes that come after load them instead of each
compiling its own copy. ``scripts/test.sh`` runs it beside the linters: without it, every
pytest-xdist worker whose first test simulates pays the compile (minutes on a shared 2-core
machine) at the same time as the others.

    python3 scripts/compile_kernels.py
"""

from __future__ import annotations

import time
from pathlib import Path

from rovhydro.dynamics import ManeuveringModel
from rovhydro.dynamics._compiled import HAVE_NUMBA, compile_kernels
from rovhydro.spec import load_vehicle

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "sjtu-4500m-model.toml"

if __name__ == "__main__":
    if not HAVE_NUMBA:
        raise SystemExit("numba is not installed: nothing to compile (pip install numba)")
    start = time.monotonic()
    kernels = compile_kernels(ManeuveringModel.from_vehicle(load_vehicle(EXAMPLE)))
    print(f"numba kernels ready ({', '.join(kernels)}) in {time.monotonic() - start:.1f} s")
