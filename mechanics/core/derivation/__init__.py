"""V, the Lagrangian, its linearisation (Pencil), derived once with sympy; may import numbers, geometry."""
