"""The box of the CFD tests (the seed 001 vehicle's L × B × H), one home for its sizes: a
module of its own name, since ``from conftest import …`` finds whichever test folder's
conftest was imported first when tests/cfd and tests/campaign run in one pytest process."""

BOX_EXTENTS_M = (1.88, 1.13, 1.06)  # seed 001 Table 1
BOX_FRONTAL_AREA_M2 = 1.1978  # B × H


def mesh_only_spec(**more):
    """The spec of the audit's mesh-only tests: +x at 1 m/s in fresh water, mesh level 0 (the
    coarsest background), no wall layers, a 10-iteration stopping rule (never solved)."""
    from rovhydro.cfd import RunSpec, StoppingRule
    from rovhydro.spec import Fluid

    return RunSpec.along(
        "+x",
        1.0,
        Fluid(998.2, 1.0e-6),
        mesh_level=0,
        n_layers=0,
        stopping=StoppingRule(0.01, 5, 10),
        **more,
    )
