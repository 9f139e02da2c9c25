"""The mechanics: models that turn physical parameters into polynomial systems and judge stability.

`core/` is shared by every model and imports none; `rigid_body/`, `two_body/`, `three_body/`, `chain/` and
`precession/` are the models; `atlas/` counts any model over a grid; `drawing/` draws their answers.
"""

import sys as _sys

from mechanics.core import parameters as _parameters

# tests/groebner/ (the lead engineer's, not edited on this branch) still imports `mechanics.parameters`:
# the old name is kept as an alias of the module, not a copy, until those tests import mechanics.core.parameters.
_sys.modules.setdefault("mechanics.parameters", _parameters)
