"""Any chain of hinged bodies (SPEC.md, "Model: any chain of hinged bodies"): description -> 2V -> torque system.

The model's vocabulary: `Parameters` (the chain: its bodies, planar or not), `system`, `solve`, `verdicts` (one per
equilibrium, judged once per orbit of the chain's sign symmetries) and `Answer`.

>>> from fractions import Fraction as F
>>> rod = principal(F(1), F(2), F(2))
>>> x = (F(1), F(0), F(0))
>>> model = Parameters((ChainBody(F(1), rod, None, x), ChainBody(F(1), rod, tuple(-v for v in x), None)), True)
>>> system(model).nvars, len(solve(model).equilibria)
(4, 16)
"""

from mechanics.chain.model import ChainBody, ChainEquilibria, ChainModel, chain_system, principal
from mechanics.chain.model import ChainModel as Parameters
from mechanics.chain.solve import solve_chain
from mechanics.chain.stability import chain_verdict, chain_verdicts

system = chain_system
solve = solve_chain
verdicts = chain_verdicts
Answer = ChainEquilibria

__all__ = [
    "Answer",
    "ChainBody",
    "ChainEquilibria",
    "ChainModel",
    "Parameters",
    "chain_system",
    "chain_verdict",
    "chain_verdicts",
    "principal",
    "solve",
    "solve_chain",
    "system",
    "verdicts",
]
