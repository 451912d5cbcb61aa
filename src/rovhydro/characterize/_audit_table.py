"""The report's mesh audit table: one row per CFD run and surface kind (``numerics.json``)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rovhydro.identify import read_numerics


def audit_table_rows(audits: dict[str, dict]) -> list[dict[str, Any]]:
    """Rows of the mesh audit table from ``numerics.json``'s ``audits`` ({run label: audit}).

    Per run and kind: its snappy level, the meshed / STL area and the smallest silhouette
    ratio of its own patch, the same of the surface present in the meshed body on any patch
    (``kept_ratio``: what was kept, what ``lost`` is judged by), the largest ratio of area
    and silhouettes (``inflation_ratio.max``: what was inflated), the thinnest member in
    cells, and the verdict: ``lost …`` / ``inflated …``
    naming the ratios that failed the run's threshold, ``accepted`` for a kind only the
    run's lowered threshold (``--audit-min-ratio``) let through, else ``ok``. Audits written
    before the inflation check (no ``inflation_ratio``) get it from their ratios. A kind the
    audit's automatic refinement raised (``audit_refinement``) has ``raised_from``, the level
    it was written at, and its verdict says so (``refined from level 4 (lost x): ok``).
    """
    rows = []
    for label, a in audits.items():
        accepted = a.get("accepted") or []  # "KIND RATIO at N%": let through by the override
        raised: dict[str, dict] = {}
        for step in a.get("audit_refinement") or []:  # a kind's first raise: where it began
            raised.setdefault(step["kind"], step)
        for kind, k in a["kinds"].items():
            frontal = k["frontal_ratio"]
            ratios = [k["area_ratio"], *frontal.values()]
            # what "lost" is judged by: the surface present in the meshed body, any patch
            # (audits before the presence check: the kind's own patch)
            kept = k.get("kept_ratio") or {"area": k["area_ratio"], **frontal}
            inflation = (k.get("inflation_ratio") or {}).get("max", max(ratios))
            verdict = [f"lost {', '.join(k['lost'])}"] if k.get("lost") else []
            verdict += [f"inflated {', '.join(k['inflated'])}"] if k.get("inflated") else []
            if not verdict:
                let_through = [x for x in accepted if x.startswith(f"{kind} ")]
                verdict = [f"accepted: {', '.join(let_through)}" if let_through else "ok"]
            first = raised.get(kind)
            if first is not None:
                was = f"refined from level {first['from_level']} ({first['verdict_before']})"
                verdict = [f"{was}: {'; '.join(verdict)}"]
            rows.append(
                {
                    "label": label,
                    "status": a["status"],
                    "threshold": a.get("threshold"),
                    "cells": a.get("cells"),
                    "kind": kind,
                    "surface_level": k.get("surface_level"),
                    "raised_from": None if first is None else first["from_level"],
                    "area_ratio": k["area_ratio"],
                    "frontal_ratio": min(frontal.values()),
                    "kept_area_ratio": kept["area"],
                    "kept_frontal_ratio": min(v for a, v in kept.items() if a != "area"),
                    "inflation_ratio": inflation,
                    "member_cells": k.get("member_cells"),
                    "verdict": "; ".join(verdict),
                }
            )
    return rows


def read_audit_table(numerics_json: Path) -> list[dict[str, Any]]:
    """:func:`audit_table_rows` of a ``numerics.json`` (none when it is absent), read through
    its one reader (``rovhydro.identify.read_numerics``)."""
    if not numerics_json.is_file():
        return []
    return audit_table_rows(read_numerics(numerics_json).audits)
