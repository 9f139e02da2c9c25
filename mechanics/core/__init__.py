"""What every model shares: parameters, orientation, intervals, the potential V, the Lagrangian and the verdict rules.

Imports no model: the model packages (rigid_body, two_body, three_body, chain, precession) build on it.

By subject, each a subpackage whose docstring says what it may import: numbers <- geometry <- derivation <-
verdicts (an arrow: is imported by; tests/test_architecture.py checks that none runs the other way).
"""
