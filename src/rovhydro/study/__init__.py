"""rovhydro.study — the seed papers' parametric studies, run through the campaign store.

Depends on: spec, geometry, cfd, campaign (each study builds vehicles or surfaces, runs them as
captive CFD runs in a resumable campaign, and tabulates the loads against the paper's table).
"""

from __future__ import annotations

__all__: list[str] = []
