"""Sign symmetries of a polynomial system, found by linear algebra over GF(2) and verified exactly.

x -> s x (s_i = +-1) maps an equation f to +-f exactly when all monomials of f get the same sign, i.e. when
<t, m - m'> = 0 (mod 2) for any two exponent vectors m, m' of f, with s_i = (-1)^(t_i). The sign symmetries of a
system (each equation to plus or minus itself) are therefore the GF(2) null space of these differences: all of
them, not only the ones mechanics predicts. For a chain, the rotations by pi about the orbital axes always act
(about Z: every y_i -> -y_i; about Y: every z_i -> -z_i; about X: both); turns of a body by pi about one of its
axes, and more, act when the geometry allows (seed 001's group of order 32 for hinges on the x axes).
"""

from __future__ import annotations

from dataclasses import dataclass

from groebner import System
from groebner.quotient import sign_symmetries as groebner_sign_symmetries
from groebner.symmetry import is_symmetry

MAX_GENERATORS = 10
"""At most 2^10 group elements are handed to the solver (each orbit is certified from one point)."""


def verified(system: System, s: tuple[int, ...]) -> bool:
    """Exact check: x -> s x sends every equation to + or - itself (groebner.symmetry.is_symmetry)."""
    return is_symmetry(system, s)


def _reduce(vectors: list[int]) -> list[int]:
    """An independent subset spanning the same space, keeping the earlier vectors."""
    kept: list[int] = []
    echelon: dict[int, int] = {}
    for v in vectors:
        r = v
        for col in sorted(echelon, reverse=True):
            if r >> col & 1:
                r ^= echelon[col]
        if r:
            echelon[r.bit_length() - 1] = r
            kept.append(v)
    return kept


@dataclass(frozen=True)
class SignSymmetries:
    """The verified sign group of a system: its generators (as sign vectors) and what they negate."""

    variables: tuple[str, ...]
    generators: tuple[tuple[int, ...], ...]
    rank: int
    orbital: tuple[tuple[int, ...], ...]

    @property
    def order(self) -> int:
        """Order of the full sign group (2^rank); the solver uses the first MAX_GENERATORS generators."""
        return 2**self.rank

    def negated(self, s: tuple[int, ...]) -> list[str]:
        return [v for v, si in zip(self.variables, s) if si < 0]

    def describe(self) -> str:
        used = len(self.generators)
        gens = "; ".join("{" + ", ".join(self.negated(g)) + "}" for g in self.generators)
        extra = "" if used == self.rank else f" (the solver uses {used} of the {self.rank} generators)"
        return (
            f"sign symmetries found over GF(2) and verified exactly: a group of order {self.order}{extra}, "
            f"the rotations by pi about the orbital axes among them; generators negate {gens}"
        )


def orbital_rotations(variables: tuple[str, ...]) -> list[tuple[int, ...]]:
    """Rotations by pi about orbital Z (rows 2 negated) and Y (rows 3 negated); about X is their product.

    Planar unknowns (s_i, c_i) see only the rotation about Y (alpha_i -> alpha_i + pi for every body).
    """
    if all(v[0] in "sc" and v[1:].isdigit() for v in variables):
        return [tuple(-1 for _ in variables)]
    rows2 = tuple(-1 if v[1] == "2" else 1 for v in variables)
    rows3 = tuple(-1 if v[1] == "3" else 1 for v in variables)
    return [rows2, rows3]


def sign_symmetries(system: System) -> SignSymmetries:
    """All sign symmetries of `system` (GF(2) null space), each generator verified exactly; orbital ones first."""
    n = system.nvars
    basis = [
        sum(1 << i for i, b in enumerate(v) if b) for v in groebner_sign_symmetries(system)
    ]  # GF(2) null space
    to_signs = lambda t: tuple(-1 if t >> i & 1 else 1 for i in range(n))  # noqa: E731
    to_bits = lambda s: sum(1 << i for i, v in enumerate(s) if v < 0)  # noqa: E731
    orbital = [to_bits(s) for s in orbital_rotations(system.variables)]
    inside = [t for t in orbital if len(_reduce(basis + [t])) == len(basis)]
    ordered = _reduce(inside + basis)
    gens = tuple(to_signs(t) for t in ordered)
    for g in gens:
        if not verified(system, g):
            raise ArithmeticError(f"sign vector {g} from the GF(2) null space is not a symmetry")
    present = tuple(to_signs(t) for t in inside)
    return SignSymmetries(system.variables, gens[:MAX_GENERATORS], len(gens), present)
