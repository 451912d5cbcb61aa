"""`characterize --fidelity quick` on the 1:1.6 example from a clean folder (issue 7 target:
≤ 15 min on 2 cores): wall time per stage and in total, and the error against every seed 001
Table 6 experimental point, beside seed 001's own STAR-CCM+ error. Baseline in the same
process: the `estimate` fidelity (no CFD).

    python bench/characterize.py [--out DIR] [--fidelity quick] [--jobs 1 --np 2]
"""

from __future__ import annotations

import numpy as np
from _shared import EXAMPLE, characterize_parser, timed_characterize


def main() -> None:
    args = characterize_parser(__doc__.splitlines()[0], "bench-char").parse_args()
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


if __name__ == "__main__":
    main()
