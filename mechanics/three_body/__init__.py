"""Three hinged bodies in the orbital plane (seed 000): the system (10) and its groups (11)-(18)."""
