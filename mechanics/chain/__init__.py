"""Any chain of hinged bodies (SPEC.md, "Model: any chain of hinged bodies"): description -> 2V -> torque system."""
