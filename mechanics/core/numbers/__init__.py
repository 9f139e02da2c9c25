"""Exact rationals, arb balls, certified intervals, truncated series; may import no other subject."""
