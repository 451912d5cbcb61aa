"""Figures the stages write beside their data (the only characterize module using matplotlib)."""

from __future__ import annotations

from pathlib import Path


def plot_vehicle_views(surface, out_dir: Path, title: str) -> list[Path]:
    """Front, side, top and iso views of the surface as ``view-<name>.png`` in ``out_dir``."""
    from rovhydro.geometry.plots import plot_views

    out_dir.mkdir(parents=True, exist_ok=True)
    return plot_views(surface, out_dir, title)


def plot_sensitivity(indices: dict, path: Path, title: str) -> Path:
    """Heat map of the total Sobol indices ST (metrics × coefficients) of one scenario, each
    cell labelled with its ST and S1, as ``path`` (PNG)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import numpy as np

    metrics = list(indices)
    names = list(next(iter(indices.values())))
    st = np.array([[indices[m][n]["ST"] for n in names] for m in metrics])
    s1 = np.array([[indices[m][n]["S1"] for n in names] for m in metrics])
    fig, ax = plt.subplots(figsize=(1.0 + 0.75 * len(names), 1.2 + 0.5 * len(metrics)))
    image = ax.imshow(np.clip(st, 0.0, 1.0), cmap="viridis", vmin=0.0, vmax=1.0, aspect="auto")
    for i in range(len(metrics)):
        for j in range(len(names)):
            ax.text(
                j,
                i,
                f"{st[i, j]:.2f}\n({s1[i, j]:.2f})",
                ha="center",
                va="center",
                fontsize=6.5,
                color="w" if st[i, j] < 0.6 else "k",
            )
    ax.set_xticks(range(len(names)), names, rotation=45, ha="right", fontsize=8)
    ax.set_yticks(range(len(metrics)), metrics, fontsize=8)
    ax.set_title(title, fontsize=9)
    fig.colorbar(image, ax=ax, label="total index ST (S1 in brackets)", shrink=0.8)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
