"""Certified homotopy continuation: square quadratic systems in, certified solutions out. Knows no mechanics.

The second engine beside `groebner/`, under the same contract: every listed solution is a Krawczyk box in acb
proven to hold exactly one solution (`groebner.certify.CertifiedPoint`), the boxes are pairwise disjoint, and
`complete` is a proof (a count of certified distinct solutions that reaches a proven bound), never an assumption.
The answer is `groebner.Solutions` with its `completeness` record (`groebner.certify.Completeness`).

Modules in the order of the algorithm (as HomotopyContinuation.jl's `src/`): `quadratic` (systems), `homotopies`
(start systems and paths), `tracker` (predictor-corrector over a batch of paths), `certification` (Krawczyk in
ball arithmetic, batched), `paths` (a batch tracked, certified and merged), `monodromy` (loops in a family's
parameters: a generic member's solutions, and those a homotopy missed at its target), `solve` (the outline).
"""

from homotopy.paths import track_and_certify
from homotopy.quadratic import Quadratic
from homotopy.solve import solve_total_degree

__all__ = ["Quadratic", "solve_total_degree", "track_and_certify"]
