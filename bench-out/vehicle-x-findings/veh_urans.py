"""URANS (pimpleFoam) of the quick +x 1 m/s run restarted from its steady solution.
python veh_urans.py SRC_CASE OUT dt steps"""
import sys, shutil, subprocess, os, json, time
from pathlib import Path
sys.path.insert(0, "/work/wt/accuracy/src")
from dataclasses import replace
from rovhydro.cfd import RunSpec, StoppingRule, read_forces
from rovhydro.cfd._dicts import write_numerics, control_dict
from rovhydro.cfd._foamdict import write_foam
from rovhydro.spec import Fluid
src, out, dt, n = Path(sys.argv[1]), Path(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
rec = json.loads((src / "rovhydro-case.json").read_text())
case = out / "case"
shutil.rmtree(out, ignore_errors=True); out.mkdir(parents=True)
for item in ("constant", "system"):
    shutil.copytree(src / item, case / item)
last = max((p for p in src.iterdir() if p.name.replace(".", "").isdigit() and p.name != "0"), key=lambda p: float(p.name))
shutil.copytree(last, case / "0")
shutil.rmtree(case / "0" / "uniform", ignore_errors=True)
s = rec["spec"]
water = Fluid(s["fluid"]["rho"], s["fluid"]["nu"])
spec = RunSpec(tuple(s["velocity"]), water, mesh_level=s["mesh_level"], member_cells=s["member_cells"],
               solver="pimpleFoam", stopping=StoppingRule(1e-9, n // 2, n))
write_numerics(case, spec)
write_foam(case / "system" / "controlDict", control_dict(spec, "(body)", rec["reference_length_m"], rec["reference_area_m2"], dt))
env = dict(os.environ, WM_PROJECT_DIR="/usr/share/openfoam")
t = time.time()
with open(case / "log.pimpleFoam", "w") as log:
    code = subprocess.call(["nice", "-n", "10", "pimpleFoam"], cwd=case, stdout=log, stderr=subprocess.STDOUT, env=env)
h = read_forces(case)
import numpy as np
k = len(h) // 2
print(json.dumps({"code": code, "steps": len(h), "wall_s": time.time() - t, "X_mean_last_half": float(h.total[k:, 0].mean()), "X_std_last_half": float(h.total[k:, 0].std()), "X_first": float(h.total[0, 0])}, indent=1))
