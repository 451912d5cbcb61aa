"""The box of the CFD tests (the seed 001 vehicle's L × B × H), one home for its sizes: a
module of its own name, since ``from conftest import …`` finds whichever test folder's
conftest was imported first when tests/cfd and tests/campaign run in one pytest process."""

BOX_EXTENTS_M = (1.88, 1.13, 1.06)  # seed 001 Table 1
BOX_FRONTAL_AREA_M2 = 1.1978  # B × H
