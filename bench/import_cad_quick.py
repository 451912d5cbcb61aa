"""`characterize --fidelity quick` on an imported CAD vehicle (issue 13): the 1:1.6 example's
parts exported as STL files in millimetres with z up, one file per kind of part as a CAD
assembly export would give them, turned into a vehicle by `import-cad` (the mass, CG, inertia
and thrusters then filled in from the example, as a user would), and characterized. Baseline
in the same process: `quick` on the parametric example itself — the same surface, so the
identified coefficients should agree within the CFD's own scatter, and the wall-time ratio
shows what the import costs.

    python bench/import_cad_quick.py [--out DIR] [--fidelity quick] [--jobs 2 --np 1]
                                     [--baseline parametric|estimate] [--baseline-from DIR]

``--baseline estimate`` replaces the parametric `quick` run by `estimate` on the imported
vehicle (no CFD: seconds), when only the imported vehicle's `quick` is wanted;
``--baseline-from DIR`` takes the baseline's coefficients from an existing `characterize`
folder of the parametric example (e.g. `bench/quick_cost.py OUT --run`) and its wall time
from the argument ``--baseline-s``.

Wall times on a shared machine are inflated by whatever else runs; compare the ratio.
"""

from __future__ import annotations

import re
import warnings
from pathlib import Path

import numpy as np
import trimesh
from _shared import EXAMPLE, characterize_parser, timed_characterize

from rovhydro.geometry import (
    GeometryWarning,
    build_surface,
    components_from_spec,
    starter_vehicle_toml,
)
from rovhydro.spec import CoefficientSet, load_vehicle

SHOWN = ("Xu|u|", "Yv|v|", "Zw|w|", "Kp|p|", "Mq|q|", "Nr|r|")


def imported_vehicle(folder: Path) -> Path:
    """Export the example's parts (mm, x-forward,y-left,z-up), import them, fill the mass.

    A CAD assembly is exported one file per part (grown by 0.5 mm so that touching parts
    overlap), as here one STL per closed shell of each
    kind (the frame's touching bars are one shell, each cuboid its own): `import-cad` runs on
    the whole vehicle's STL (dimensions, volume, centre of buoyancy of the starter TOML); its
    one mesh component is then replaced by one per part file, each with its kind, so that
    member-aware meshing refines the frame, not the whole body (one solid would be refined to
    its thinnest member everywhere).
    """
    folder.mkdir(parents=True, exist_ok=True)
    example = load_vehicle(EXAMPLE)
    components = components_from_spec(example.geometry)
    to_cad = np.array([1000.0, -1000.0, -1000.0])  # FRD metres → x-forward,y-left,z-up mm

    def cad_mesh(parts) -> trimesh.Trimesh:
        with warnings.catch_warnings():  # the parts of one kind need not touch each other
            warnings.simplefilter("ignore", GeometryWarning)
            surface = build_surface(parts, segments=48)
        return trimesh.Trimesh(surface.mesh.vertices * to_cad, surface.mesh.faces)

    whole = folder / "sjtu-cad.stl"
    cad_mesh(components).export(whole)
    out = folder / "sjtu-cad.toml"
    text, summary = starter_vehicle_toml(whole, out, "mm", "x-forward,y-left,z-up")
    source = EXAMPLE.read_text(encoding="utf-8")
    fills = {
        "mass_kg": f"mass_kg = {example.mass_kg}",
        "cg_m": f"cg_m = {list(example.cg_m)}",
        "principal_kg_m2": "principal_kg_m2 = "
        + re.search(r"^principal_kg_m2 = (\[.*?\])", source, re.M).group(1),
    }
    for key, line in fills.items():
        text = re.sub(rf"^# {key} = REQUIRED.*$", line, text, flags=re.M)
    text = text.replace("# [inertia]", "[inertia]")
    thrusters = source.split("[[thruster]]", 1)[1].split("\n# ---")[0]
    text = text.replace("[geometry]", f"[[thruster]]{thrusters}\n[geometry]", 1)
    blocks: list[str] = []
    for kind in sorted({c.kind for c in components}):
        shells = cad_mesh([c for c in components if c.kind == kind]).split(only_watertight=True)
        for i, shell in enumerate(shells):
            # parts that touch face to face in the parametric union must overlap when they
            # are joined again (the geometry error's own advice): each shell grows by 0.5 mm
            shell.vertices += 0.5 * shell.vertex_normals
            part = folder / f"sjtu-cad-{kind}-{i}.ply"  # float64 vertices (STL: float32)
            shell.export(part)
            blocks += [
                "[[geometry.component]]",
                f'name = "cad-{kind}-{i}"',
                'shape = "mesh"',
                f'file = "{part.name}"',
                'units = "mm"',
                'axes = "x-forward,y-left,z-up"',
                f'kind = "{kind}"',
                f"position_m = {[float(c) for c in summary.position_m]}",
                "",
            ]
    head = text.split("[[geometry.component]]", 1)[0]
    out.write_text(head + "\n".join(blocks), encoding="utf-8")
    return out


def main() -> None:
    parser = characterize_parser(__doc__.splitlines()[0], "bench-cad")
    parser.add_argument("--baseline", choices=("parametric", "estimate"), default="parametric")
    parser.add_argument("--baseline-from", type=Path, help="an existing parametric folder")
    parser.add_argument("--baseline-s", type=float, help="its wall time [s]")
    parser.add_argument("--only-vehicle", action="store_true", help="write the TOML and stop")
    args = parser.parse_args()
    vehicle = imported_vehicle(args.out / "cad")
    print(f"imported vehicle: {vehicle}")
    if args.only_vehicle:
        return
    baseline_dir = args.out / "baseline"
    if args.baseline_from is not None:
        baseline_dir, base_s = args.baseline_from, args.baseline_s or float("nan")
        label = f"parametric {args.fidelity} in {args.baseline_from}"
    elif args.baseline == "parametric":
        _, base_s = timed_characterize(EXAMPLE, args.fidelity, baseline_dir, args.jobs, args.np)
        label = f"parametric {args.fidelity}"
    else:
        _, base_s = timed_characterize(vehicle, "estimate", baseline_dir, args.jobs, args.np)
        label = "imported estimate"
    result, cad_s = timed_characterize(
        vehicle, args.fidelity, args.out / "imported", args.jobs, args.np
    )
    for r in result.records:
        print(f"  {r.name:<15} {r.wall_s:8.1f} s")
    base = CoefficientSet.read_json(baseline_dir / "coefficients.json")
    cad = CoefficientSet.read_json(args.out / "imported" / "coefficients.json")
    print(f"\n{args.fidelity} of the imported CAD vehicle against the {label}")
    print(f"  {'coefficient':<8} {'baseline':>12} {'imported':>12} {'ratio':>7}")
    for name in SHOWN:
        if name in base and name in cad:
            b, c = base[name].value, cad[name].value
            print(f"  {name:<8} {b:12.2f} {c:12.2f} {c / b:7.3f}")
    print(
        f"  wall time: imported {cad_s:.0f} s, baseline ({label}) {base_s:.0f} s, "
        f"ratio {cad_s / base_s:.2f}"
    )


if __name__ == "__main__":
    main()
