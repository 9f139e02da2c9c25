"""Polynomial systems over Q in, certified real solutions out. Knows no mechanics."""

from groebner.certify import CertifiedPoint
from groebner.solutions import Component, Solutions
from groebner.solver import solve
from groebner.system import Polynomial, System

__all__ = ["CertifiedPoint", "Component", "Polynomial", "Solutions", "System", "solve"]
