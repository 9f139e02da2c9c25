"""Verdicts and their evidence: spectra, margins, normal forms; may import numbers, geometry, derivation."""
