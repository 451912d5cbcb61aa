"""`characterize --fidelity quick` on an imported CAD vehicle (issue 13): the 1:1.6 example's
own surface exported as an STL in millimetres with z up, turned into a vehicle by `import-cad`
(the mass, CG, inertia and thrusters then filled in from the example, as a user would), and
characterized. Baseline in the same process: `quick` on the parametric example itself — the
same surface, so the identified coefficients should agree within the CFD's own scatter, and
the wall-time ratio shows what the import costs (its STL is one `solid body`, not one region
per kind).

    python bench/import_cad_quick.py [--out DIR] [--fidelity quick] [--jobs 1 --np 2]
                                     [--baseline parametric|estimate]

``--baseline estimate`` replaces the parametric `quick` run by `estimate` on the imported
vehicle (no CFD: seconds), when only the imported vehicle's `quick` is wanted.

Wall times on a shared machine are inflated by whatever else runs; compare the ratio.
"""

from __future__ import annotations

import re
from pathlib import Path

import trimesh
from _shared import EXAMPLE, characterize_parser, timed_characterize

from rovhydro.geometry import build_surface, components_from_spec, starter_vehicle_toml
from rovhydro.spec import CoefficientSet, load_vehicle

SHOWN = ("Xu|u|", "Yv|v|", "Zw|w|", "Kp|p|", "Mq|q|", "Nr|r|")


def imported_vehicle(folder: Path) -> Path:
    """Export the example's surface (mm, x-forward,y-left,z-up), import it, fill the mass."""
    folder.mkdir(parents=True, exist_ok=True)
    example = load_vehicle(EXAMPLE)
    surface = build_surface(components_from_spec(example.geometry), segments=48)
    stl = folder / "sjtu-cad.stl"
    trimesh.Trimesh(surface.mesh.vertices * [1000.0, -1000.0, -1000.0], surface.mesh.faces).export(
        stl
    )
    out = folder / "sjtu-cad.toml"
    text, _ = starter_vehicle_toml(stl, out, "mm", "x-forward,y-left,z-up")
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
    out.write_text(text, encoding="utf-8")
    return out


def main() -> None:
    parser = characterize_parser(__doc__.splitlines()[0], "bench-cad")
    parser.add_argument("--baseline", choices=("parametric", "estimate"), default="parametric")
    args = parser.parse_args()
    vehicle = imported_vehicle(args.out / "cad")
    if args.baseline == "parametric":
        _, base_s = timed_characterize(
            EXAMPLE, args.fidelity, args.out / "baseline", args.jobs, args.np
        )
        label = f"parametric {args.fidelity}"
    else:
        _, base_s = timed_characterize(
            vehicle, "estimate", args.out / "baseline", args.jobs, args.np
        )
        label = "imported estimate"
    result, cad_s = timed_characterize(
        vehicle, args.fidelity, args.out / "imported", args.jobs, args.np
    )
    for r in result.records:
        print(f"  {r.name:<15} {r.wall_s:8.1f} s")
    base = CoefficientSet.read_json(args.out / "baseline" / "coefficients.json")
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
