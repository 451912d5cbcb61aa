"""Figure of the payload study (matplotlib is imported here only)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ._payload import (
    TABLE10_DRAG_WITH_N,
    TABLE10_DRAG_WITHOUT_N,
    TABLE10_SPEEDS_KN,
    PayloadStudy,
)


def plot_payload_drag(study: PayloadStudy, path: str | Path) -> Path:
    """Left: drag against speed of both vehicles, rovhydro and seed 002 Table 10; right: the
    relative change with the payload per speed, rovhydro beside Table 10."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    speeds = [r.speed_kn for r in study.rows]
    nan = float("nan")

    def values(key: str) -> list[float]:
        out = []
        for r in study.rows:
            v = getattr(r, key)
            out.append(nan if v is None else v)
        return out

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11.0, 4.2))
    ax.plot(speeds, values("drag_without_n"), "o-", label="rovhydro, without payload")
    ax.plot(speeds, values("drag_with_n"), "s-", label="rovhydro, with payload")
    ax.plot(
        TABLE10_SPEEDS_KN,
        TABLE10_DRAG_WITHOUT_N,
        "o--",
        color="0.5",
        mfc="none",
        label="seed 002 Table 10, without",
    )
    ax.plot(
        TABLE10_SPEEDS_KN,
        TABLE10_DRAG_WITH_N,
        "s--",
        color="0.5",
        mfc="none",
        label="seed 002 Table 10, with",
    )
    ax.set_xlabel("speed [kn]")
    ax.set_ylabel("drag −X [N]")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    x = np.arange(len(speeds))
    bx.bar(x - 0.2, values("change_pct"), 0.4, label="rovhydro")
    bx.bar(x + 0.2, values("change_pct_seed002"), 0.4, color="0.6", label="seed 002 Table 10")
    bx.axhline(0.0, color="k", lw=0.8)
    bx.set_xticks(x, [f"{s:g} kn" for s in speeds])
    bx.set_ylabel("drag change with payload [%]")
    bx.grid(True, axis="y", alpha=0.3)
    bx.legend(fontsize=8)
    removed = ", ".join(study.removed_components)
    fig.suptitle(
        f"{study.vehicle_name}: with and without {removed} (mesh level {study.mesh_level})"
    )
    fig.tight_layout()
    path = Path(path)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
