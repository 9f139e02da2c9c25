"""Polynomial systems over Q in, certified real solutions out. Knows no mechanics."""

from groebner.system import Polynomial, System
from groebner.solver import Component, Solutions, solve
from groebner.certify import CertifiedPoint

__all__ = ["CertifiedPoint", "Component", "Polynomial", "Solutions", "System", "solve"]
