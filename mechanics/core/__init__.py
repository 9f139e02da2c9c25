"""What every model shares: parameters, orientation, intervals, the potential V, the Lagrangian and the verdict rules.

Imports no model: the model packages (rigid_body, two_body, three_body, chain, precession) build on it.
"""
