"""``compile_kernels`` (run by scripts/test.sh before the tests, so the workers load numba's
cache instead of compiling): it must compile the signatures a simulation really uses, or the
warm-up saves nothing."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rovhydro.dynamics import ManeuveringModel, simulate_rk4
from rovhydro.dynamics import _equations as eq
from rovhydro.dynamics._compiled import HAVE_NUMBA, PARALLEL_MIN, compile_kernels
from rovhydro.spec import load_vehicle

EXAMPLE = Path(__file__).parents[2] / "examples" / "sjtu-4500m-model.toml"
KERNELS = ("rhs_serial", "rhs_parallel", "rk4_serial", "rk4_blocks")


@pytest.mark.skipif(not HAVE_NUMBA, reason="the compiled path needs numba")
def test_a_simulation_after_the_warm_up_compiles_no_new_signature():
    model = ManeuveringModel.from_vehicle(load_vehicle(EXAMPLE))
    assert compile_kernels(model) == [
        "rhs (serial)",
        "rk4 (serial)",
        "rhs (blocked)",
        "rk4 (blocked)",
    ]
    before = {name: len(getattr(eq, name).signatures) for name in KERNELS}
    assert all(n >= 1 for n in before.values()), before  # each kernel was compiled
    tau = np.array([100.0, 0.0, 0.0, 0.0, 0.0, 5.0])
    one = simulate_rk4(model, np.zeros(12), tau, 1.0, 0.05, backend="numba")
    batch = simulate_rk4(
        model, np.zeros((PARALLEL_MIN, 12)), tau, 1.0, 0.05, record_every=2, backend="numba"
    )
    assert np.all(np.isfinite(one.states)) and np.all(np.isfinite(batch.states))
    assert one.states[-1, 6] > 0.0  # surged forward under X = 100 N
    after = {name: len(getattr(eq, name).signatures) for name in KERNELS}
    assert after == before  # nothing the warm-up missed was compiled by the simulations


def test_an_unknown_kernel_kind_names_the_kinds_there_are():
    model = ManeuveringModel.from_vehicle(load_vehicle(EXAMPLE))
    with pytest.raises(ValueError, match="serial, blocked"):
        compile_kernels(model, ("gpu",))
