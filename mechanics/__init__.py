"""The mechanics: models that turn physical parameters into polynomial systems and judge stability.

`core/` is shared by every model and imports none; `rigid_body/`, `two_body/`, `three_body/`, `chain/` and
`precession/` are the models; `atlas/` counts any model over a grid; `drawing/` draws their answers.
"""
