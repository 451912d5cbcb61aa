"""Issue 24 item 3, "no fidelity's default fails on a vehicle of the corpus": every vehicle of
``examples/`` meshed at ``quick``'s settings (its CFD surface, mesh level 2 and the direction
grid levels 1 and 0, members ≥ 1.5 cells, the audit at its default threshold, the automatic
refinement on; ``--fidelity standard``: its settings, members ≥ 2 cells, levels 3, 2, 1),
mesh only (``run_case(solve=False)``: blockMesh, snappyHexMesh, checkMesh and the mesh
audit; no solver), along +x and +z. Prints per vehicle, direction and level the
status, the cells, the kinds the audit raised, whether the wall layers were dropped, and the
audit's message when refused; writes the rows to OUT/corpus_meshes.json.

    nice -n 10 python bench/corpus_meshes.py [--out bench-out/corpus-meshes] [--levels 2,1,0]
        [--fidelity quick|standard] [--directions +x,+z] [--vehicles rov1000,bluerov2-class]

Wall times include waiting for a core on a shared machine.
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace
from pathlib import Path

from rovhydro.cfd import RunStatus, run_case, write_body_case
from rovhydro.characterize import fidelity
from rovhydro.characterize._forces import cfd_template
from rovhydro.characterize._surfaces import VEHICLE_STL, cfd_stl_name, write_geometry
from rovhydro.spec import direction_vector, load_vehicle

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"


def mesh_one(
    vehicle_toml: Path, out: Path, levels, directions, fidelity_name: str = "quick"
) -> list[dict]:
    fid = fidelity(fidelity_name)
    vehicle = load_vehicle(vehicle_toml)
    folder = out / vehicle_toml.stem
    folder.mkdir(parents=True, exist_ok=True)
    write_geometry(vehicle, folder, fid.cfd_case)
    stl = folder / (cfd_stl_name(fid.cfd_case) if fid.cfd_case else VEHICLE_STL)
    template = cfd_template(vehicle, fid, 1)
    rows = []
    for direction in directions:
        velocity = tuple(float(c) for c in direction_vector(direction))
        for level in levels:
            case = folder / f"{direction.replace('+', 'p').replace('-', 'm')}-level{level}"
            spec = replace(template, velocity=velocity, mesh_level=level)
            write_body_case(case, spec, stl)
            start = time.monotonic()
            result = run_case(case, solve=False)
            ok = result.status is RunStatus.MESHING
            rows.append(
                {
                    "vehicle": vehicle_toml.stem,
                    "fidelity": fidelity_name,
                    "direction": direction,
                    "level": level,
                    "status": "ok" if ok else result.status.value,
                    "cells": result.mesh.get("cells"),
                    "raised": [
                        f"{s['kind']} {s['from_level']}→{s['to_level']}"
                        for s in result.audit_refinement
                    ],
                    "layers_dropped": result.layers_dropped is not None,
                    "message": "" if ok else result.message,
                    "wall_s": round(time.monotonic() - start, 1),
                }
            )
            r = rows[-1]
            print(
                f"{r['vehicle']:<20} {direction} level {level}: {r['status']:<20} "
                f"{r['cells'] or 0:>8,} cells  raised {', '.join(r['raised']) or '—'}"
                f"{'  layers dropped' if r['layers_dropped'] else ''}  {r['wall_s']:.0f} s"
                + (f"\n    {r['message'][:400]}" if r["message"] else ""),
                flush=True,
            )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--out", type=Path, default=Path("bench-out/corpus-meshes"))
    parser.add_argument("--levels", default="", help="default: the fidelity's levels")
    parser.add_argument("--fidelity", default="quick", help="quick or standard (its CFD)")
    parser.add_argument("--directions", default="+x,+z")
    parser.add_argument("--vehicles", default="", help="names of examples/*.toml; all if empty")
    args = parser.parse_args()
    names = [n for n in args.vehicles.split(",") if n]
    tomls = sorted(EXAMPLES.glob("*.toml"))
    tomls = [t for t in tomls if not names or t.stem in names]
    fid = fidelity(args.fidelity)
    every = {fid.mesh_level, *fid.grid_levels, *fid.direction_grid_levels}
    levels = (
        [int(v) for v in args.levels.split(",")] if args.levels else sorted(every, reverse=True)
    )
    rows = []
    for toml in tomls:
        rows += mesh_one(toml, args.out, levels, args.directions.split(","), args.fidelity)
    args.out.mkdir(parents=True, exist_ok=True)
    (args.out / "corpus_meshes.json").write_text(json.dumps(rows, indent=1), encoding="utf-8")
    bad = [r for r in rows if r["status"] != "ok"]
    print(f"{len(rows) - len(bad)} of {len(rows)} meshes passed checkMesh and the audit")


if __name__ == "__main__":
    main()
