"""Real OpenFOAM: characterize's CFD forces stage refused by the mesh audit, then through
with the override its message names, and the report's audit table of the folder (issue 24,
item 3). The block and 10 mm plate of ``tests/cfd/test_cfd_audit_inflation.py`` as a vehicle:
one +x run at mesh level 0, 1 rank; two meshings and a 60-iteration solve.
"""

from __future__ import annotations

import json
import re
import shutil
import warnings

import pytest

from rovhydro.campaign import LocalExecutor
from rovhydro.cfd import AUDIT_MIN_RATIO, write_vehicle_stl
from rovhydro.characterize import Fidelity, with_mesh_options
from rovhydro.characterize._audit_table import read_audit_table
from rovhydro.characterize._forces import NUMERICS_JSON, write_cfd_forces
from rovhydro.report import ReportData, render_report
from rovhydro.spec import load_vehicle

pytestmark = pytest.mark.slow

PLATE_VEHICLE = """
name = "block and plate (mesh audit)"
length_m = 0.6
breadth_m = 0.772
height_m = 0.6
mass_kg = 8.6
cg_m = [0.0, 0.0, 0.0]
cb_m = [0.0, 0.0, 0.0]
displaced_volume_m3 = 0.0086
fluid = { kind = "fresh", temperature_c = 16 }

[inertia]
principal_kg_m2 = [1.0, 1.0, 1.0]

[geometry]
[[geometry.component]]
name = "block"
shape = "box"
kind = "cuboid"
size_m = [0.1, 0.5, 0.1]
position_m = [0.0, 0.0, 0.0]

[[geometry.component]]
name = "plate"          # 12 mm from the block's end: a gap narrower than a cell
shape = "box"
kind = "frame"
size_m = [0.6, 0.01, 0.6]
position_m = [0.0, 0.267, 0.0]
"""
TINY = Fidelity(
    "quick",
    panels=600,
    cfd=True,
    cfd_case=0,
    speeds_m_s=(1.0,),
    directions=("+x",),
    mesh_level=0,
    max_iterations=60,
    window=20,
    auto_refine=False,  # the mesh as written is what is refused, then accepted, here
)


def test_a_refused_forces_stage_proceeds_with_the_override_and_the_table_shows_it(tmp_path):
    if shutil.which("simpleFoam") is None:
        pytest.skip("OpenFOAM not installed (apt-get install -y openfoam)")
    toml = tmp_path / "plate.toml"
    toml.write_text(PLATE_VEHICLE, encoding="utf-8")
    with warnings.catch_warnings():  # the two parts do not touch: that is the case
        warnings.simplefilter("ignore")
        vehicle = load_vehicle(toml)
        stl = write_vehicle_stl(vehicle, tmp_path / "vehicle.stl")
    out = tmp_path / "out"
    out.mkdir()
    with pytest.raises(ValueError, match="refused by the mesh audit") as refused:
        write_cfd_forces(vehicle, out, TINY, stl, LocalExecutor(1, 1))
    message = str(refused.value)
    assert "frame is inflated to" in message
    advised = re.search(r"--audit-min-ratio (0\.\d\d)", message)
    assert advised and float(advised.group(1)) < AUDIT_MIN_RATIO
    # the same folder again, with the advised override (characterize --audit-min-ratio R)
    fid = with_mesh_options(TINY, audit_min_ratio=float(advised.group(1)))
    stage = write_cfd_forces(vehicle, out, fid, stl, LocalExecutor(1, 1))
    assert stage.summary["done"] == 1 and stage.summary["lost_geometry"] == []
    forces = (out / "forces.csv").read_text(encoding="utf-8")
    assert len([line for line in forces.splitlines() if line and not line.startswith("#")]) == 2
    audits = json.loads((out / NUMERICS_JSON).read_text())["audits"]
    (audit,) = audits.values()
    assert audit["status"] == "ok" and audit["threshold"] == float(advised.group(1))
    assert audit["kinds"]["frame"]["inflation_ratio"]["x"] > 1 / AUDIT_MIN_RATIO
    rows = read_audit_table(out / NUMERICS_JSON)
    assert {r["kind"] for r in rows} == {"cuboid", "frame"}
    frame = next(r for r in rows if r["kind"] == "frame")
    assert frame["verdict"].startswith("accepted: frame x silhouette")
    html = render_report(ReportData(vehicle.name, "quick", "now", mesh_audits=rows))
    assert 'id="mesh-audit"' in html and "accepted: frame x silhouette" in html
