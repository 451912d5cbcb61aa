"""`characterize --fidelity quick` on the 1:1.6 example from a clean folder (issue 7 target:
≤ 15 min on 2 cores): wall time per stage and in total, and the error against every seed 001
Table 6 experimental point, beside seed 001's own STAR-CCM+ error; the 27-point mean |error|,
the mean |error| per direction, and per direction whether the towing tank's directional
coefficient k = F/(x|x|) (least squares over its speeds) lies inside our `ci95_total`
(issue 12: ≥ 5 of 6 directions, no interval wider than ±25 %). Baseline in the same process:
the `estimate` fidelity (no CFD).

    python bench/characterize.py [--out DIR] [--fidelity quick] [--jobs 1 --np 2]
    python bench/characterize.py --from DIR   # the tables of a finished characterize folder
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
from _shared import EXAMPLE, TABLE6, characterize_parser, timed_characterize

from rovhydro.identify import directional_from_table
from rovhydro.spec import read_force_table


def main() -> None:
    parser = characterize_parser(__doc__.splitlines()[0], "bench-char")
    parser.add_argument(
        "--from", dest="done", type=Path, default=None, help="a finished characterize folder"
    )
    args = parser.parse_args()
    if args.done is not None:
        report = json.loads((args.done / "stages" / "report.json").read_text(encoding="utf-8"))
        print(f"from {args.done} (not re-run):")
        accuracy(report["summary"]["comparison"], args.done)
        return
    baseline, baseline_s = timed_characterize(
        EXAMPLE, "estimate", args.out / "estimate", args.jobs, args.np
    )
    result, total_s = timed_characterize(
        EXAMPLE, args.fidelity, args.out / args.fidelity, args.jobs, args.np
    )
    print(
        f"\n{args.fidelity} on {EXAMPLE.name} ({args.jobs} run(s) at once, {args.np} rank(s) each):"
    )
    for r in result.records:
        extra = ""
        if r.name == "forces" and r.summary.get("cells"):
            extra = (
                f"  ({r.summary['runs']} runs, {r.summary.get('mirrored', 0)} mirrored, "
                f"{min(r.summary['cells']):,}–{max(r.summary['cells']):,} cells)"
            )
        print(f"  {r.name:<15} {r.wall_s:8.1f} s{extra}")
    print(
        f"  {'total':<15} {total_s:8.1f} s = {total_s / 60:.1f} min (target ≤ 15 min); "
        f"estimate baseline {baseline_s:.1f} s, ratio {total_s / baseline_s:.0f}×"
    )
    rows = result.record("report").summary["comparison"]
    base = {
        (r["direction"], r["speed_m_s"]): r for r in baseline.record("report").summary["comparison"]
    }
    print("\nseed 001 Table 6 (experiment) against rovhydro and seed 001's STAR-CCM+:")
    print(
        f"  {'direction':<9} {'U m/s':>5} {'exp N':>8} {'ours N':>8} {'err':>7}  "
        f"{'STAR N':>8} {'err':>7}  {'estimate err':>12}"
    )
    for r in rows:
        ref = (
            ""
            if r["reference"] is None
            else f"{r['reference']:8.1f} {r['reference_error_pct']:+6.1f}%"
        )
        est = base[(r["direction"], r["speed_m_s"])]["ours_error_pct"]
        print(
            f"  {r['direction']:<9} {r['speed_m_s']:5.1f} {r['measured']:8.1f} "
            f"{r['ours']:8.1f} {r['ours_error_pct']:+6.1f}%  {ref}  {est:+11.1f}%"
        )
    mean = np.mean([abs(r["ours_error_pct"]) for r in rows])
    star = np.mean([abs(r["reference_error_pct"]) for r in rows if r["reference"] is not None])
    est = np.mean([abs(r["ours_error_pct"]) for r in base.values()])
    print(
        f"  mean |error|: {args.fidelity} {mean:.1f} %, STAR-CCM+ (seed 001) {star:.1f} %, "
        f"estimate {est:.1f} % over {len(rows)} points"
    )
    accuracy(rows, args.out / args.fidelity)


DIRECTIONS = {
    "forward": "+x",
    "backward": "-x",
    "right": "+y",
    "left": "-y",
    "down": "+z",
    "up": "-z",
}
MEAN_LIMIT_PCT = 15.0  # issue 12: mean |error| over the 27 points
INSIDE_NEEDED = 5  # of 6 directions: the tank's k inside ci95_total
WIDTH_LIMIT = 0.25  # no interval wider than ±25 % of its value


def accuracy(rows: list[dict], out: Path) -> None:
    """Issue 12's acceptance on one characterize folder: the 27-point mean |error|, per
    direction its mean |error| and whether the tank's k lies inside ci95_total."""
    mean = np.mean([abs(r["ours_error_pct"]) for r in rows])
    verdict = "met" if mean <= MEAN_LIMIT_PCT else "NOT met"
    print(f"\nmean |error| over {len(rows)} points: {mean:.1f} % (≤ {MEAN_LIMIT_PCT} %: {verdict})")
    tank = read_force_table(TABLE6)
    experiment = tank.where_source("experiment")
    uncertainty = out / "uncertainty.json"
    ours = (
        json.loads(uncertainty.read_text(encoding="utf-8"))["directions"]
        if uncertainty.is_file()
        else {}
    )
    print(
        f"  {'direction':<9} {'mean|err|':>9} {'k tank':>8} {'k ours':>8} "
        f"{'ci95_total':>20} {'±%':>6} {'model %':>8}  tank inside?"
    )
    inside = narrow = 0
    for name, d in DIRECTIONS.items():
        errs = [abs(r["ours_error_pct"]) for r in rows if r["direction"] == name]
        k_tank = directional_from_table(experiment, d)
        entry = ours.get(d)
        if entry is None:
            print(f"  {name:<9} {np.mean(errs) if errs else float('nan'):8.1f}%  (not run)")
            continue
        lo, hi = entry["ci95_total"]
        half = 0.5 * (hi - lo) / abs(entry["value"])
        model = entry["uncertainty"].get("model")
        model_pct = "—" if model is None else f"{100 * model / abs(entry['value']):.1f}"
        yes = k_tank is not None and lo <= k_tank <= hi
        inside += yes
        narrow += half <= WIDTH_LIMIT
        print(
            f"  {name:<9} {np.mean(errs) if errs else float('nan'):8.1f}% {k_tank or float('nan'):8.1f} "
            f"{entry['value']:8.1f} [{lo:8.1f}, {hi:8.1f}] {100 * half:5.1f}% {model_pct:>8}  "
            f"{'yes' if yes else 'no'}"
        )
    print(
        f"  tank inside ci95_total in {inside} of {len(ours)} directions run (need "
        f"{INSIDE_NEEDED} of 6): {'met' if inside >= INSIDE_NEEDED else 'NOT met'}; "
        f"{narrow} of {len(ours)} intervals within ±{WIDTH_LIMIT:.0%}"
    )


if __name__ == "__main__":
    main()
