"""Monte-Carlo maneuvers over the identified coefficients' covariance (issue 14, item 2).

The model is the one `characterize --forces examples/data/seed001_table6.csv` builds, made
in-process here with the same identification policy (identify.identify_vehicle) on the
Table 6 experiment rows; its settled speed u* = √(F/k), k = −(Xu|u| + Xuu), has the
delta-method band u* ± 1.96·|∂u*/∂k|·σ_k with σ_k² = [1 1] Σ [1 1]ᵀ from the fit's covariance.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import xarray as xr

from rovhydro.dynamics import ManeuveringModel
from rovhydro.identify import covariance_blocks, identify_vehicle, read_force_table
from rovhydro.maneuver import CoefficientDistribution, run_monte_carlo
from rovhydro.model import CovarianceBlock, model_from_vehicle, write_model
from rovhydro.spec import load_vehicle

ROOT = Path(__file__).parents[2]
EXAMPLE = ROOT / "examples" / "sjtu-4500m-model.toml"
TABLE6 = ROOT / "examples" / "data" / "seed001_table6.csv"


@pytest.fixture(scope="module")
def identified():
    vehicle = load_vehicle(EXAMPLE)
    table = read_force_table(TABLE6).where_source("experiment")
    ident = identify_vehicle(table, vehicle, vehicle.added_mass_matrix())
    coefficients = vehicle.coefficients()
    coefficients.update(ident.coefficients)
    blocks = covariance_blocks(ident.fits)
    model = ManeuveringModel.from_vehicle(vehicle, coefficients)
    return vehicle, coefficients, blocks, model


def test_the_surge_fit_keeps_its_joint_covariance(identified):
    _, coefficients, blocks, _ = identified
    surge = next(b for b in blocks if set(b["names"]) == {"Xu|u|", "Xuu"})
    cov = np.array(surge["matrix"])
    # the diagonal is the square of the standard errors the coefficients carry
    for i, name in enumerate(surge["names"]):
        assert math.sqrt(cov[i, i]) == pytest.approx(coefficients[name].std_error, rel=1e-12)


def test_settled_speed_band_agrees_with_the_delta_method(identified):
    _, coefficients, blocks, model = identified
    distribution = CoefficientDistribution.of(coefficients, blocks)
    result = run_monte_carlo("speed-step", model, distribution, 1000, seed=2)
    band = result.summary()["settled_u_m_s"]
    i, j = distribution.names.index("Xu|u|"), distribution.names.index("Xuu")
    cov = distribution.covariance
    var_k = cov[i, i] + cov[j, j] + 2 * cov[i, j]
    k = -(coefficients.value("Xu|u|") + coefficients.value("Xuu"))
    u = math.sqrt(1500.0 / k)
    half = 1.96 * u / (2 * k) * math.sqrt(var_k)
    width = 2 * half
    assert band["nominal"] == pytest.approx(u, rel=1e-3)
    assert abs(band["p2_5"] - (u - half)) < 0.1 * width
    assert abs(band["p97_5"] - (u + half)) < 0.1 * width
    assert band["p97_5"] - band["p2_5"] > 0.9 * width  # not collapsed
    assert result.trajectory.states.shape == (1201, 1000, 12)  # one batch


def test_zero_covariance_collapses_the_band_to_the_nominal(identified):
    _, coefficients, blocks, model = identified
    distribution = CoefficientDistribution.of(coefficients, blocks).scaled(0.0)
    result = run_monte_carlo("speed-step", model, distribution, 50, seed=2)
    for key, band in result.summary().items():
        for q in ("median", "p2_5", "p97_5"):
            assert band[q] == pytest.approx(band["nominal"], rel=1e-9, abs=1e-12), key


def test_the_one_by_one_path_agrees_with_the_batch(identified):
    _, coefficients, blocks, model = identified
    distribution = CoefficientDistribution.of(coefficients, blocks)
    batch = run_monte_carlo("turning", model, distribution, 4, seed=5, duration_s=30.0)
    from rovhydro.maneuver import run_scenario, with_damping_values

    for i in range(4):
        one = with_damping_values(model, distribution.names, batch.samples[i])
        alone = run_scenario("turning", one, None, duration_s=30.0).metrics
        assert batch.metrics[i]["settled_r_rad_s"] == pytest.approx(
            alone["settled_r_rad_s"], rel=1e-9
        )


def test_simulate_monte_carlo_writes_the_interface(identified, tmp_path):
    vehicle, coefficients, blocks, _ = identified
    model_json = tmp_path / "model.json"
    write_model(
        model_from_vehicle(
            vehicle, coefficients, covariance=[CovarianceBlock(**b) for b in blocks]
        ),
        model_json,
    )
    saved = json.loads(model_json.read_text())["covariance"]
    assert [b["names"] for b in saved] == [b["names"] for b in blocks]

    def run(out: Path) -> dict:
        done = subprocess.run(
            [sys.executable, "-m", "rovhydro.cli", "simulate", str(model_json), "--scenario",
             "speed-step", "--duration", "30", "--monte-carlo", "40", "--seed", "7", "--out",
             str(out)],
            capture_output=True, text=True, cwd=ROOT, timeout=300,
        )  # fmt: skip
        assert done.returncode == 0, done.stderr
        return json.loads((out / "metrics.json").read_text())

    first, second = run(tmp_path / "a"), run(tmp_path / "b")
    band = first["monte_carlo"]["settled_u_m_s"]
    assert set(band) == {"nominal", "median", "p2_5", "p97_5"}
    assert band["p2_5"] < band["median"] < band["p97_5"]
    assert first["monte_carlo"] == second["monte_carlo"]  # --seed reproduces the draws
    with xr.open_dataset(tmp_path / "a" / "ensemble.nc") as ds:
        assert ds.sizes["sample"] == 40 and ds.sizes["time"] == 301
        assert ds["u"].dims == ("sample", "time")
        for name, var in ds.data_vars.items():
            assert var.attrs.get("units"), name
        assert float(np.percentile(ds["metric settled_u_m_s"], 97.5)) == pytest.approx(
            band["p97_5"], rel=1e-12
        )
    assert (tmp_path / "a" / "trajectory.nc").exists()


def test_added_mass_uncertainty_is_drawn_and_scales_the_transient(identified):
    # damping held at its values; only the added mass varies (10 % half-widths on every
    # entry). In the horizontal-plane speed step only A11 acts: (m + A11) u̇ = f(u), so each
    # sample's u(t) is the nominal one with time scaled by (m + A11)/(m + A11_nominal) —
    # checked on the time to go half-way to the settled speed — and u* does not move.
    _, coefficients, blocks, model = identified
    u95 = 0.1 * np.abs(model.M_A)
    distribution = (
        CoefficientDistribution.of(coefficients, blocks).scaled(0.0).with_added_mass(model.M_A, u95)
    )
    assert "M_A11" in distribution.names and "M_A21" not in distribution.names  # i ≤ j
    result = run_monte_carlo("speed-step", model, distribution, 200, seed=4)
    a11 = result.samples[:, distribution.names.index("M_A11")]
    assert np.std(a11) == pytest.approx(u95[0, 0] / 1.96, rel=0.15)
    band = result.summary()["settled_u_m_s"]
    assert band["p97_5"] - band["p2_5"] < 1e-9 * band["nominal"]

    def t_half(u, t):  # half-way from the initial to the settled speed, interpolated
        target = 0.5 * (u[0] + u[-1])
        k = int(np.argmax(np.sign(u[-1] - u[0]) * (u - target) >= 0))
        assert k > 0
        return t[k - 1] + (target - u[k - 1]) / (u[k] - u[k - 1]) * (t[k] - t[k - 1])

    t, u = result.trajectory.t, result.trajectory.states[..., 6]
    nominal = t_half(result.nominal.trajectory.states[:, 6], result.nominal.trajectory.t)
    mass = model.M_RB[0, 0]
    for i in range(0, 200, 20):
        expected = nominal * (mass + a11[i]) / (mass + model.M_A[0, 0])
        assert t_half(u[:, i], t) == pytest.approx(expected, rel=2e-3)


def test_an_indefinite_added_mass_draw_is_refused(identified):
    _, coefficients, blocks, model = identified
    huge = 20.0 * np.abs(model.M_A) + 10.0
    distribution = CoefficientDistribution.of(coefficients, blocks).with_added_mass(model.M_A, huge)
    with pytest.raises(ValueError, match="not positive definite"):
        run_monte_carlo("speed-step", model, distribution, 50, seed=1)


def test_model_file_carries_the_added_mass_uncertainty(identified, tmp_path):
    from rovhydro.model import load_model

    vehicle, coefficients, blocks, _ = identified
    u95 = 0.05 * np.abs(vehicle.added_mass_matrix())
    model = model_from_vehicle(
        vehicle,
        coefficients,
        added_mass_uncertainty={"matrix": u95.tolist(), "method": "panel doubling"},
        covariance=[CovarianceBlock(**b) for b in blocks],
    )
    path = write_model(model, tmp_path / "model.json")
    back = load_model(path)
    assert np.allclose(back.added_mass.uncertainty_matrix(), u95, rtol=1e-15)
    assert back.added_mass.uncertainty_method == "panel doubling"
    data = json.loads(path.read_text())
    data["added_mass"]["uncertainty"][0][0] = -1.0
    path.write_text(json.dumps(data))
    with pytest.raises(ValueError, match="added_mass.uncertainty"):
        load_model(path)


def test_added_mass_draws_that_are_not_positive_definite_are_drawn_again(identified):
    # half-widths as large as the diagonal itself (characterize's coarse estimate mesh gives
    # 0.6–1.3 ×): many raw draws would have a negative diagonal; every kept one is physical
    _, coefficients, blocks, model = identified
    u95 = 1.2 * np.abs(model.M_A)
    distribution = CoefficientDistribution.of(coefficients, blocks).with_added_mass(model.M_A, u95)
    result = run_monte_carlo("speed-step", model, distribution, 100, seed=3)
    assert result.redrawn > 0
    names = distribution.names
    for i in range(100):
        m_a = np.array(model.M_A)
        for j, name in enumerate(names):
            if name.startswith("M_A"):
                r, c = int(name[3]) - 1, int(name[4]) - 1
                m_a[r, c] = m_a[c, r] = result.samples[i, j]
        assert np.linalg.eigvalsh(m_a)[0] > 0


def test_a_vehicle_toml_brings_its_added_mass_files_uncertainty(tmp_path):
    # the example's added_mass.json given a panel-doubling record about another point c: the
    # model of the TOML carries U about the body origin, recomputed here by moving both
    # matrices to the origin first (Fossen 2021, Eq. 3.42) and forming the GCI
    from rovhydro.addedmass import move_added_mass, panel_doubling_uncertainty
    from rovhydro.model import load_model

    record = json.loads((EXAMPLE.parent / "sjtu-4500m-model.added_mass.json").read_text())
    fine = np.array(record["matrix"])
    coarse = fine * (1.0 + 0.05 * np.sign(fine))
    c = (0.2, 0.0, -0.1)
    record["matrix"] = move_added_mass(fine, (0, 0, 0), c).tolist()  # the file about c
    record["reference_point_m"] = list(c)
    record["uncertainty"] = panel_doubling_uncertainty(
        move_added_mass(fine, (0, 0, 0), c), move_added_mass(coarse, (0, 0, 0), c), 3000, 1500
    )
    (tmp_path / "sjtu-4500m-model.added_mass.json").write_text(json.dumps(record))
    (tmp_path / "v.toml").write_text(EXAMPLE.read_text())
    u = load_model(tmp_path / "v.toml").added_mass.uncertainty_matrix()
    expected = 3.0 * np.abs(fine - coarse) / (math.sqrt(2.0) - 1.0)
    assert np.allclose(u, expected, rtol=1e-9, atol=1e-9 * np.abs(expected).max())
    assert np.abs(u).max() > 0
