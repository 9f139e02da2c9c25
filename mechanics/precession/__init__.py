"""The cylindrical precession of seed 002: monodromy, stability in the first approximation, regions, normal form.

The model's vocabulary: `Parameters` (alpha, e, beta), `analyse` (sections 2.3 and 3 at one point) and `Answer`.
It has no polynomial system: the verdict comes from the monodromy of the linear system (2) over one orbit.

>>> analyse(Parameters(alpha=1.2, e=0.1)).lambdas.region
'III'
"""

from mechanics.precession.hamiltonian import PrecessionParameters
from mechanics.precession.hamiltonian import PrecessionParameters as Parameters
from mechanics.precession.stability import StabilityAnalysis, analyse_stability

analyse = analyse_stability
Answer = StabilityAnalysis

__all__ = [
    "Answer",
    "Parameters",
    "PrecessionParameters",
    "StabilityAnalysis",
    "analyse",
    "analyse_stability",
]
