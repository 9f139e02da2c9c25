"""Which principal axes lie along which orbital axes: the paper's cases 1-9 and the mixed ones (seed 001, section 3)."""

from __future__ import annotations

from dataclasses import dataclass

ORBITAL = ("X", "Y", "Z")
BODY = ("x", "y", "z")

# seed 001, section 3: case k has x_mn^2 = 1 for both bodies
PAPER_CASES = {
    (1, 1): 1,
    (1, 2): 2,
    (2, 1): 3,
    (2, 2): 4,
    (0, 1): 5,
    (0, 2): 6,
    (0, 0): 7,
    (1, 0): 8,
    (2, 0): 9,
}
"""(orbital row m, body column n), 0-based, of the aligned entry -> case number: 1: a22, 2: a23, 3: a32, 4: a33, 5: a12, 6: a13, 7: a11, 8: a21, 9: a31."""


@dataclass(frozen=True)
class Alignment:
    """Per body, the (orbital axis, body axis) pairs that coincide (up to sign), and the paper's case."""

    axes: tuple[tuple[tuple[str, str], ...], ...]
    case: str

    def describe(self) -> str:
        parts = []
        for i, pairs in enumerate(self.axes, 1):
            if pairs:
                parts.append(f"body {i}: " + ", ".join(f"{b} || {o}" for o, b in pairs))
            else:
                parts.append(f"body {i}: no axis aligned")
        return "; ".join(parts)


def aligned_pairs(zero: set[tuple[int, int]]) -> tuple[tuple[int, int], ...]:
    """Entries (m, n) with |x_mn| = 1, from the proven zeros of rows Y, Z (m = 1, 2).

    Rows and columns of a rotation are unit vectors: |x_mn| = 1 for m = Y, Z iff the other two
    entries of row m vanish; |x_Xn| = 1 iff x_Yn = x_Zn = 0.
    """
    out = []
    for n in range(3):
        if (1, n) in zero and (2, n) in zero:
            out.append((0, n))
    for m in (1, 2):
        for n in range(3):
            if all((m, k) in zero for k in range(3) if k != n):
                out.append((m, n))
    return tuple(sorted(out))


def classify(zeros_per_body: list[set[tuple[int, int]]]) -> Alignment:
    """The alignment of every body from its proven zero entries; case '1'..'9' when all bodies share one, else 'mixed'/'general'."""
    pairs = [aligned_pairs(z) for z in zeros_per_body]
    axes = tuple(tuple((ORBITAL[m], BODY[n]) for m, n in p) for p in pairs)
    common = set(pairs[0]).intersection(*map(set, pairs[1:])) if pairs else set()
    cases = sorted(PAPER_CASES[mn] for mn in common)
    if cases:
        case = ",".join(str(c) for c in cases)
    elif all(not p for p in pairs):
        case = "general"
    else:
        case = "mixed"
    return Alignment(axes, case)
