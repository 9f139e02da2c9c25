"""What a stability verdict judges: the motion, the hinge model and the coordinates of its Hessian and pencil.

SPEC.md, "Planar equilibria are judged in space": seed 000's sufficient conditions (24) are the positive
definiteness of a 9 x 9 matrix over alpha_i, beta_i, gamma_i of all three bodies (spherical hinges, perturbations
out of the orbital plane included); a verdict over the pitch angles alone is an in-plane statement and says so.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

Motion = Literal["spatial", "in-plane"]
Hinges = Literal["spherical", "cylindrical", "none"]

HINGE_TEXT = {
    "none": "one rigid body, free to turn in space",
    "spherical": "bodies joined by ideal spherical hinges, each free to turn in space",
    "cylindrical": "bodies joined by cylindrical hinges normal to the orbital plane, each turning about the orbit "
    "normal only (every body's y axis held on Y)",
}


@dataclass(frozen=True)
class Scope:
    """The motion a verdict judges (spatial or in-plane), under which hinge model, for how many bodies."""

    motion: Motion
    hinges: Hinges
    bodies: int

    def statement(self, coordinates: Sequence[str], removed: Sequence[str] = ()) -> str:
        """One sentence a designer can read: what was perturbed, and what the verdict says nothing about."""
        what = f"{HINGE_TEXT[self.hinges]}; the test is over {len(coordinates)} small rotations"
        if removed:
            what += f" ({len(removed)} more removed: {', '.join(removed)})"
        if self.motion == "spatial":
            return what + ", perturbations out of the orbital plane included"
        return what + " in the orbital plane: it says nothing of perturbations out of the plane"

    def to_dict(self, coordinates: Sequence[str], removed: Sequence[str] = ()) -> dict:
        """JSON-ready form, with the coordinates the verdict's Hessian and pencil are over."""
        return {
            "motion": self.motion,
            "hinges": self.hinges,
            "coordinates": list(coordinates),
            "removed": list(removed),
            "statement": self.statement(coordinates, removed),
        }


RIGID_BODY = Scope("spatial", "none", 1)
"""One rigid body (the 3 x 3 Hessian over its small rotations)."""


def spherical(bodies: int) -> Scope:
    """Bodies joined by spherical hinges, judged in space: every body's three angles."""
    return Scope("spatial", "spherical", bodies)


def in_plane(bodies: int) -> Scope:
    """Bodies held in the orbital plane by cylindrical hinges, judged over their pitch angles only."""
    return Scope("in-plane", "cylindrical", bodies)
