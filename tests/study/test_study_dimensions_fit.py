"""The dimension study's power-law fit, stretch and comparison with seed 001 (no CFD)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from rovhydro.empirical import TABLE7_CD, TABLE7_RATIOS, fit_table7, seed001_eq16
from rovhydro.study import (
    CSV_COLUMNS,
    DimensionStudy,
    ScaleRow,
    fit_power_law,
    parse_dimensions,
    parse_scales,
    stretch_surface,
    study_csv,
)
from rovhydro.study._dimensions import eq16_at, table7_at, trend_of

REPO = Path(__file__).resolve().parents[2]


def _row(dimension: str, scale: float, cd: float | None, force: float | None = None) -> ScaleRow:
    return ScaleRow(
        dimension, scale, 1.0, 1.0, 1.0, 1.0, force, None, cd, "converged", f"{dimension}{scale}"
    )


def test_exact_power_law_is_recovered_with_its_known_exponents():
    # C_D = 0.8·(L/L0)^−0.6·(B/B0)^0.4·(H/H0)^0.25, one dimension at a time as Table 7
    truth = {"length": -0.6, "breadth": 0.4, "height": 0.25}
    rows = [_row(d, s, 0.8 * s**e) for d, e in truth.items() for s in (0.7, 0.85, 1.0, 1.15, 1.3)]
    fit = fit_power_law(rows)
    assert fit.c0 == pytest.approx(0.8, rel=1e-10)
    for d, e in truth.items():
        assert fit.exponents[d] == pytest.approx(e, abs=1e-10)
    assert fit.n == 15 and fit.fit.dof == 11
    assert fit.drag_coefficient(length=1.3) == pytest.approx(0.8 * 1.3**-0.6, rel=1e-10)


def test_noisy_data_intervals_hold_the_known_exponent_and_exclude_zero():
    rng = np.random.default_rng(7)
    scales = np.linspace(0.7, 1.3, 9)
    rows = [_row("length", s, 0.5 * s**-0.9 * math.exp(rng.normal(0, 0.01))) for s in scales]
    fit = fit_power_law(rows)
    lo, hi = fit.exponent_ci95["length"]
    assert lo < -0.9 < hi and hi < 0  # the true exponent inside, clearly negative
    assert trend_of(fit.exponents["length"], (lo, hi)) == "decreases"
    # the half-width is the t-quantile (7 dof) times the standard error (an independent
    # computation of the OLS slope's standard error)
    x, y = np.log(scales), np.log([r.cd for r in rows])
    slope, intercept = np.polyfit(x, y, 1)
    resid = y - (slope * x + intercept)
    se = math.sqrt(resid @ resid / 7 / np.sum((x - x.mean()) ** 2))
    assert fit.exponents["length"] == pytest.approx(slope, abs=1e-12)
    assert (hi - lo) / 2 == pytest.approx(2.364624 * se, rel=1e-5)  # t(0.975, 7)
    band = fit.band("length", np.array([0.7, 1.0, 1.3]))
    assert band is not None and np.all(band[:, 0] < band[:, 1])


def test_the_same_fit_on_table7_gives_the_empirical_fit_of_table7():
    # rovhydro.empirical.fit_table7 solves the same log-linear problem with numpy's lstsq
    rows = [
        _row(d, s, cd)
        for d, key in (("length", "L"), ("breadth", "B"), ("height", "H"))
        for s, cd in zip(TABLE7_RATIOS, TABLE7_CD[key], strict=True)
    ]
    ours, theirs = fit_power_law(rows), fit_table7()
    assert ours.c0 == pytest.approx(theirs.c0, rel=1e-9)
    for k, d in enumerate(("length", "breadth", "height")):
        assert ours.exponents[d] == pytest.approx(theirs.exponents[k], abs=1e-9)
    # Table 7's directions: C_D falls with length, rises with breadth and height
    study = DimensionStudy(rows, {}, ours)
    trends = {t["dimension"]: t for t in study.trends()}
    assert [trends[d]["cd"] for d in ("length", "breadth", "height")] == [
        "decreases",
        "increases",
        "increases",
    ]
    assert all(t["cd_agrees_with_table7"] for t in trends.values())


def test_a_single_scale_is_not_fitted_and_a_flat_trend_disagrees():
    fit = fit_power_law([_row("length", 1.0, 0.5), _row("height", 0.8, 0.4)])
    assert fit.exponents == {"height": pytest.approx(math.log(0.4 / fit.c0) / math.log(0.8))}
    assert fit.exponent_ci95["height"] is None  # exact: as many points as coefficients
    with pytest.raises(ValueError, match="nothing to fit"):
        fit_power_law([_row("length", 1.0, None)])
    assert trend_of(0.01, (-0.1, 0.12)) == "flat"
    rows = [_row("length", s, 0.5, force=10.0) for s in (0.7, 1.0, 1.3)]
    study = DimensionStudy(rows, {}, fit_power_law(rows))
    (t,) = study.trends()
    assert t["cd"] == "flat" and t["cd_agrees_with_table7"] is False
    assert t["force"] == "flat"
    assert "DISAGREES with" in study.trend_lines()[0]


def test_table7_and_eq16_beside_the_rows():
    assert table7_at("length", 1.0) == 0.142 and table7_at("breadth", 1.3) == 0.171
    assert table7_at("height", 0.85) == pytest.approx((0.133 + 0.134) / 2)
    assert table7_at("length", 1.5) is None
    assert eq16_at("length", 1.0) == pytest.approx(seed001_eq16(1, 1))
    assert eq16_at("height", 1.2) == seed001_eq16(1.0, 1.2)
    assert eq16_at("breadth", 1.2) == seed001_eq16(1.0, 1.0)  # B is not in Eq. 16's reading


def test_stretch_scales_one_axis_about_the_point():
    import trimesh

    from rovhydro.geometry import Surface, silhouette_area

    box = trimesh.creation.box(extents=(0.4, 0.2, 0.1))
    surface = Surface(box, np.zeros(len(box.faces), dtype=np.int64), [])
    out = stretch_surface(surface, 0, 1.5, (0.1, 0.0, 0.0))
    bounds = np.asarray(out.mesh.bounds)
    # x about 0.1: −0.2 → 0.1 − 1.5·0.3 = −0.35, 0.2 → 0.1 + 1.5·0.1 = 0.25
    np.testing.assert_allclose(bounds[:, 0], [-0.35, 0.25], atol=1e-12)
    np.testing.assert_allclose(bounds[:, 1:], [[-0.1, -0.05], [0.1, 0.05]], atol=1e-12)
    assert out.mesh.volume == pytest.approx(1.5 * 0.4 * 0.2 * 0.1)
    assert silhouette_area(out.mesh, "x") == pytest.approx(0.2 * 0.1)
    assert silhouette_area(out.mesh, "z") == pytest.approx(0.6 * 0.2)
    with pytest.raises(ValueError, match="positive"):
        stretch_surface(surface, 0, 0.0, (0, 0, 0))


def test_csv_columns_are_the_interface():
    text = study_csv([_row("length", 0.7, 0.3, force=12.5), _row("length", 1.0, None)])
    lines = text.splitlines()
    assert lines[0] == (
        "dimension,scale,length_m,breadth_m,height_m,reference_area_m2,force_n,cd,status"
    )
    assert ",".join(CSV_COLUMNS) == lines[0]
    assert lines[1].split(",")[6:8] == ["12.5", "0.3"]
    assert lines[2].split(",")[6:8] == ["", ""]  # no forces: empty, never 0


@pytest.mark.parametrize(
    ("text", "message"),
    [("width", "--vary 'width'"), ("", "--vary ''")],
)
def test_bad_vary(text, message):
    with pytest.raises(ValueError, match=message):
        parse_dimensions(text)


def test_parsing():
    assert parse_dimensions("length, height,length") == ("length", "height")
    assert parse_scales("1.3,0.7,1") == (0.7, 1.0, 1.3)
    for bad in ("a,b", "", "0,1", "-1", "50"):
        with pytest.raises(ValueError, match="--scales"):
            parse_scales(bad)


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--vary", "width"], "--vary 'width': use length, breadth or height"),
        (["--vary", "length", "--scales", "0,1"], "--scales '0,1'"),
        (["--vary", "length", "--case", "7"], "--case 7: give 0 (full)"),
        (["--vary", "length", "--direction", "+w"], "--direction '+w'"),
        (["--vary", "length", "--mesh", "ultra"], "mesh level 'ultra'"),
        (["--vary", "length", "--speed", "-1"], "--speed -1.0: give a speed > 0"),
    ],
)
def test_bad_arguments_exit_2_with_one_line_and_run_nothing(tmp_path, args, message):
    from typer.testing import CliRunner

    from rovhydro.cli import app

    vehicle = REPO / "examples" / "sjtu-4500m-model.toml"
    out = tmp_path / "study"
    result = CliRunner().invoke(
        app, ["study", "dimensions", str(vehicle), *args, "--out", str(out), "--no-progress"]
    )
    assert result.exit_code == 2, result.output
    assert message in " ".join(result.output.split())
    assert "Traceback" not in result.output
    assert not out.exists()  # nothing planned, nothing run
