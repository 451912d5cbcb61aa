"""Force reader (v1912 force.dat/moment.dat with restarts, OpenFOAM.org forces.dat), the
stopping rule, divergence detection and final-window statistics, on synthetic histories."""

from __future__ import annotations

import numpy as np
import pytest

from rovhydro.cfd import (
    ForceHistory,
    StoppingRule,
    read_forces,
    window_statistics,
)
from rovhydro.cfd._forces import is_converged, is_diverging  # the stopping rule's internals

HEADER = (
    "# Forces\n# CofR : (0 0 0)\n# Time (total_x total_y total_z) (pressure_x pressure_y "
    "pressure_z) (viscous_x viscous_y viscous_z)\n"
)


def _write_v1912(folder, iterations, scale):
    folder.mkdir(parents=True)
    for name, factor in (("force.dat", 1.0), ("moment.dat", 10.0)):
        lines = [HEADER]
        for i in iterations:
            p = np.array([-scale * i, 1.0, 2.0]) * factor
            v = np.array([-0.5, 0.0, 0.1]) * factor
            t = p + v
            lines.append(
                f"{i}\t({t[0]} {t[1]} {t[2]})\t({p[0]} {p[1]} {p[2]})\t({v[0]} {v[1]} {v[2]})\n"
            )
        (folder / name).write_text("".join(lines))


def test_restarts_are_concatenated_and_later_start_wins(tmp_path):
    root = tmp_path / "postProcessing" / "forces"
    _write_v1912(root / "0", range(1, 11), 1.0)
    _write_v1912(root / "8", range(9, 16), 2.0)  # restart from iteration 8 overrides 9, 10
    history = read_forces(tmp_path)
    np.testing.assert_array_equal(history.iteration, np.arange(1, 16))
    assert history.pressure[9, 0] == pytest.approx(-20.0)  # iteration 10 from the restart
    assert history.pressure[7, 0] == pytest.approx(-8.0)
    np.testing.assert_allclose(history.total, history.pressure + history.viscous)
    assert history.total[0, 3] == pytest.approx(10 * (-1.0 - 0.5))  # K from moment.dat


def test_openfoam_org_forces_dat_is_read(tmp_path):
    folder = tmp_path / "postProcessing" / "forces" / "0"
    folder.mkdir(parents=True)
    folder.joinpath("forces.dat").write_text(
        "# Time forces(pressure viscous porous) moment(pressure viscous porous)\n"
        "1 ((-10 1 2) (-0.5 0 0.1) (0 0 0)) ((1 2 3) (0.1 0.2 0.3) (0 0 0))\n"
        "2 ((-11 1 2) (-0.5 0 0.1) (0 0 0)) ((1 2 3) (0.1 0.2 0.3) (0 0 0))\n"
    )
    history = read_forces(tmp_path)
    assert len(history) == 2
    np.testing.assert_allclose(history.total[1], [-11.5, 1.0, 2.1, 1.1, 2.2, 3.3])
    np.testing.assert_allclose(history.viscous[0, :3], [-0.5, 0.0, 0.1])


def test_missing_output_raises(tmp_path):
    with pytest.raises(FileNotFoundError, match="force.dat"):
        read_forces(tmp_path)


def _history(total: np.ndarray) -> ForceHistory:
    n = total.shape[0]
    return ForceHistory(np.arange(1.0, n + 1), total, np.zeros_like(total), total)


def test_stopping_rule_on_every_force():
    n = 200
    base = np.tile([-500.0, 0.0, 0.0, 0.0, -10.0, 0.0], (n, 1))
    settled = base + np.random.default_rng(1).normal(0, 1.0, (n, 6))  # ±0.2 % noise
    rule = StoppingRule(tolerance=0.01, window=50, max_iterations=400)
    assert is_converged(_history(settled), rule, reference_length_m=1.88)
    drifting = settled.copy()
    drifting[:, 1] += np.linspace(0.0, 60.0, n)  # Y creeps by 15 N per window: 3 % of |X|
    assert not is_converged(_history(drifting), rule, reference_length_m=1.88)
    assert not is_converged(_history(settled[:80]), rule, reference_length_m=1.88)  # too short


def test_a_pure_rotation_is_judged_on_its_moment():
    """Yaw rotation: N ≈ −50 N·m, forces ≈ 0 (the example's r runs). Noise of ±0.5 % of N/L
    on every component is settled; a yaw moment creeping by 3 % a window is not."""
    n, length = 120, 1.54
    base = np.tile([0.0, 0.0, 0.0, 0.0, 0.0, -50.0], (n, 1))
    rng = np.random.default_rng(2)
    noise = rng.normal(0.0, 0.005 * 50.0 / length, (n, 6)) * ([1.0] * 3 + [length] * 3)
    rule = StoppingRule(tolerance=0.01, window=50, max_iterations=400)
    assert is_converged(_history(base + noise), rule, reference_length_m=length)
    creeping = base + noise
    creeping[:, 5] += np.linspace(0.0, 1.5 * 120 / 50, n)  # 1.5 N·m (3 %) a window
    assert not is_converged(_history(creeping), rule, reference_length_m=length)


def test_divergence_is_nan_or_explosion_and_statistics_use_final_window():
    n = 100
    calm = np.tile([-500.0, 0.0, 0.0, 0.0, 0.0, 0.0], (n, 1))
    assert not is_diverging(_history(calm))
    exploding = calm.copy()
    exploding[-1, 0] = -1e7
    assert is_diverging(_history(exploding))
    nan = calm.copy()
    nan[-1, 2] = np.nan
    assert is_diverging(_history(nan))
    oscillating = calm + 20.0 * np.sin(np.arange(n) * 2 * np.pi / 10)[:, None] * [1, 0, 0, 0, 0, 0]
    stats = window_statistics(_history(oscillating), 50)
    assert stats.mean[0] == pytest.approx(-500.0, abs=1e-9)
    assert stats.std[0] == pytest.approx(20.0 / np.sqrt(2), rel=1e-6)
    assert stats.window == 50
