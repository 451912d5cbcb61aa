"""One +x vehicle run at 1 m/s on the quick campaign's surface: python veh.py OUT mc level solver model [dt] [steps]"""
import sys, json, time
from pathlib import Path
from rovhydro.cfd import RunSpec, StoppingRule, write_body_case, run_case
from rovhydro.spec import Fluid
out = Path(sys.argv[1]); mc = float(sys.argv[2]); level = int(sys.argv[3]); solver = sys.argv[4]; model = sys.argv[5]
direction = sys.argv[8] if len(sys.argv) > 8 else "+x"
water = Fluid(998.9459373330415, 1.109250633246905e-06)
dt = None
if solver == "pimpleFoam":
    dt = float(sys.argv[6]); n = int(sys.argv[7])
    stop = StoppingRule(1e-9, n // 3, n)
else:
    stop = StoppingRule(0.01, 50, 250)
spec = RunSpec.along(direction, 1.0, water, mesh_level=level, member_cells=mc, solver=solver,
                     turbulence_model=model, stopping=stop)
t = time.time()
write_body_case(out / "case", spec, "/tmp/quick/out/campaign/surface-b7cccc3a5859.stl", time_step_s=dt)
r = run_case(out / "case", n_procs=1)
d = r.as_dict(); d["wall_s"] = time.time() - t
print(json.dumps({k: d[k] for k in ("status", "message", "iterations", "cells", "forces", "forces_std", "wall_s")}, indent=1))
(out / "summary.json").write_text(json.dumps(d, default=str))
