"""`rovhydro added-mass` as the Interface says."""

import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from rovhydro.cli import app
from rovhydro.spec import load_vehicle, vehicle_from_dict

ROV1000 = Path(__file__).resolve().parents[2] / "examples" / "rov1000.toml"

runner = CliRunner()


@pytest.mark.slow
def test_added_mass_verb_writes_json_and_caches(tmp_path):
    out = tmp_path / "added_mass.json"
    args = [
        "added-mass",
        str(ROV1000),
        "--panels",
        "1500",
        "--json",
        str(out),
        "--cache-dir",
        str(tmp_path / "cache"),
    ]
    res = runner.invoke(app, args)
    assert res.exit_code == 0, res.output
    data = json.loads(out.read_text())
    matrix = np.array(data["matrix"])
    assert matrix.shape == (6, 6) and np.allclose(matrix, matrix.T)
    assert data["reference_point_m"] == [0.0, 0.0, 0.0]
    assert data["rho"] == pytest.approx(load_vehicle(ROV1000).fluid_properties.rho)
    assert 1200 <= data["panels"] <= 1800
    assert len(list((tmp_path / "cache").glob("*.json"))) == 2  # N and the check's N/2
    res = runner.invoke(app, args)  # second run: from the cache
    assert res.exit_code == 0 and "cache" in res.output
    # the file says what solved it, portably: no path of this machine's cache
    source = json.loads(out.read_text())["source"]
    assert "Capytaine" in source and str(tmp_path) not in source and "/" not in source
    shipped = json.loads((ROV1000.parent / "sjtu-4500m-model.added_mass.json").read_text())
    assert "Capytaine" in shipped["source"] and "/" not in shipped["source"]
    # a vehicle TOML can reference the file; the origin matrix is the one written
    raw = load_vehicle(ROV1000).model_dump(exclude={"base_dir"})
    raw.update(added_mass_file=out.name)
    vehicle = vehicle_from_dict(raw, base_dir=tmp_path)
    assert np.allclose(vehicle.added_mass_matrix(), matrix)
