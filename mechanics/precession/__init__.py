"""The cylindrical precession of seed 002: monodromy, stability in the first approximation, regions, normal form."""
