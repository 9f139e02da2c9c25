"""The outline: track the paths, refine their ends, certify them, merge what two paths found twice, and decide
completeness by counting certified distinct solutions against a proven bound.

    solve_total_degree(system)         square system of quadrics; bound: Bezout's 2^n (proven)
    track_and_certify(system, h, x0)   any homotopy to `system` from known start solutions

A path that fails, diverges or ends at an uncertified or duplicated point is tracked again more carefully, then the
whole homotopy is run again with another gamma; every run only adds certified solutions to the set. Completeness is
never assumed from the number of paths: it holds when the certified distinct solutions reach the bound.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from groebner.certify import CertifiedPoint, Completeness, meeting_pairs
from groebner.solutions import Solutions
from groebner.system import System
from homotopy.certification import ExactQuadratic, certify_points, krawczyk_batch
from homotopy.homotopies import Chart, Homotopy, projective, random_gamma, total_degree
from homotopy.quadratic import Quadratic, total_degree_solutions
from homotopy.tracker import CAREFUL, DEFAULT, DONE, track

Progress = Callable[[float], None] | None


@dataclass
class Found:
    """Certified distinct solutions found so far, and which start rows have been accounted for."""

    points: list[CertifiedPoint] = field(default_factory=list)
    owners: list[int] = field(default_factory=list)
    """The start row whose path gave each point (its orbit's images share it)."""
    clashes: int = 0
    orbits: int = 0

    def next_orbit(self) -> int:
        self.orbits += 1
        return self.orbits - 1

    def add(self, q: ExactQuadratic, new: list[CertifiedPoint], owners: list[int]) -> set[int]:
        """Add the new points that are not already found. Returns the start rows to track again: those whose point
        was a duplicate, and those whose point it duplicated, since either path may be the one that jumped."""
        suspects: set[int] = set()
        merged, owner = self.points + new, self.owners + owners
        drop: set[int] = set()
        for i, j in meeting_pairs(merged):
            if i in drop or j in drop:
                continue
            keep, other = (i, j) if i < j else (j, i)
            if _same_solution(q, merged[keep], merged[other]):
                drop.add(other)
                if owner[keep] != owner[other]:  # one path's own orbit images meeting is not a jump
                    suspects.update((owner[keep], owner[other]))
            else:
                drop.update((keep, other))
                suspects.update((owner[keep], owner[other]))
                self.clashes += 1
        self.points = [p for k, p in enumerate(merged) if k not in drop]
        self.owners = [o for k, o in enumerate(owner) if k not in drop]
        return suspects


def _same_solution(q: ExactQuadratic, a: CertifiedPoint, b: CertifiedPoint) -> bool:
    """Both boxes lie in one box around a's midpoint that Krawczyk proves holds one solution: they hold the same."""
    ma, mb = np.array(a.midpoint), np.array(b.midpoint)
    reach = float(np.max(np.abs(ma - mb))) + max(a.radius) + max(b.radius)
    real = a.real and b.real
    mid = ma.real.astype(complex) if real else ma
    return bool(krawczyk_batch(q, mid[None, :], np.array([reach * 1.01]))[0])


Signs = tuple[int, ...]


def group_elements(generators: Sequence[Signs], n: int) -> list[np.ndarray]:
    """Every element of the sign group the generators span (the identity first)."""
    out = [np.ones(n)]
    for g in generators:
        out += [e * np.array(g, float) for e in out]
    unique: dict[bytes, np.ndarray] = {}
    for e in out:
        unique.setdefault(e.tobytes(), e)
    return list(unique.values())


def equivariant(h: Homotopy, g: Signs) -> bool:
    """Within each equation every term c(t) x_a x_b changes sign alike under x -> g x: then H(g x, t) = D H(x, t)
    with D a fixed diagonal of signs, so the path from g x0 is g times the path from x0 (its end g times the end)."""
    eq, a, b, _ = h.terms
    sign = np.where(a >= 0, np.take(g, np.maximum(a, 0)), 1) * np.where(
        b >= 0, np.take(g, np.maximum(b, 0)), 1
    )
    first = np.zeros(int(eq.max()) + 1 if len(eq) else 0)
    first[eq[::-1]] = sign[::-1]
    return bool(np.all(sign == first[eq]))


def representatives(x: np.ndarray, group: list[np.ndarray]) -> np.ndarray:
    """Rows of x, one per orbit of the group: images matched to within 1e-8 relative, found by sorting a random
    projection (a match has a projection within the tolerance times the projection's weights)."""
    flat = np.hstack([x.real, x.imag])
    w = np.random.default_rng(11).uniform(0.5, 1.5, flat.shape[1])
    reach = 2.0 * float(np.sum(w))
    proj = flat @ w
    order = np.argsort(proj)
    sorted_proj = proj[order]
    seen = np.zeros(len(x), bool)
    chosen: list[int] = []
    for i in range(len(x)):
        if seen[i]:
            continue
        chosen.append(i)
        tol = 1e-8 * (1 + float(np.max(np.abs(x[i]))))
        for g in group:
            image = g * x[i]
            p = float(np.hstack([image.real, image.imag]) @ w)
            lo, hi = np.searchsorted(sorted_proj, [p - tol * reach, p + tol * reach])
            near = order[lo:hi]
            seen[near[np.max(np.abs(x[near] - image), axis=1) <= tol]] = True
    return np.array(chosen, int)


def orbit_of(p: CertifiedPoint, group: list[np.ndarray], orbit: int) -> list[CertifiedPoint]:
    """The images of a certified box under the group: boxes of the images of its solution (the group is exact)."""
    m = np.array(p.midpoint)
    return [CertifiedPoint(tuple(complex(v) for v in g * m), p.radius, p.real, p.zeros, orbit) for g in group]


def refine(q: Quadratic, x: np.ndarray, steps: int = 3) -> np.ndarray:
    """Newton's method on the target at the ends of the paths (doubles)."""
    for _ in range(steps):
        f, J = q.value_jacobian(x)
        try:
            x = x - np.linalg.solve(J, f[..., None])[..., 0]
        except np.linalg.LinAlgError:
            break
    return x


def track_and_certify(
    system: System,
    homotopy: Homotopy,
    starts: np.ndarray,
    found: Found | None = None,
    careful: bool = False,
    progress: Progress = None,
    chart: Chart | None = None,
    symmetries: Sequence[Signs] = (),
) -> tuple[Found, np.ndarray]:
    """Track `starts` along `homotopy` to `system`, certify the ends, add them to `found`; the rows whose path gave
    nothing new and certified (failed, diverged, uncertified, or a duplicate) are returned for another try.

    With a chart the paths are tracked in projective space (homotopy.homotopies.projective). With symmetries (sign
    vectors under which the homotopy is equivariant, checked term by term) one start per orbit is tracked and the
    certified end's images are the ends of the other paths of its orbit."""
    found = found or Found()
    for g in symmetries:
        if not equivariant(homotopy, g):
            raise ValueError(f"the homotopy is not equivariant under the sign vector {g}")
    group = group_elements(symmetries, system.nvars)
    q, exact = Quadratic.of(system), ExactQuadratic.of(system)
    reps = representatives(starts, group) if len(group) > 1 else np.arange(len(starts))
    h = projective(homotopy, chart) if chart is not None else homotopy
    lifted = chart.lift(starts[reps]) if chart is not None else starts[reps]
    ends = track(h, lifted, CAREFUL if careful else DEFAULT, progress)
    done = np.flatnonzero(ends.status == DONE)
    x = ends.x[done] if chart is None else Chart.drop(ends.x[done])
    x = refine(q, x)
    finite = np.all(np.isfinite(x), axis=1)
    done, x = done[finite], x[finite]
    boxes = certify_points(exact, x)
    new: list[CertifiedPoint] = []
    owners: list[int] = []
    for r, b in zip(done, boxes):
        if b is not None:
            images = orbit_of(b, group, found.next_orbit())
            new += images
            owners += [int(reps[r])] * len(images)
    suspects = found.add(exact, new, owners)
    accounted = set(owners) - suspects
    again = np.array([i for i in reps if int(i) not in accounted], int)
    return found, again


def checked(result: Solutions, system: System, symmetries: Sequence[Signs]) -> Solutions:
    """The answer after the invariants every engine's answer must satisfy (groebner.invariants: boxes finite and
    pairwise disjoint, real midpoints real, every orbit of the sign group whole); a violation is raised, never
    returned. Radii are those of Krawczyk's boxes (about 1e-11 relative), not an exact answer's."""
    from groebner.invariants import check
    from groebner.symmetry import SignGroup

    check(result, SignGroup.generated_by(system, list(symmetries)) if symmetries else None, tight=False)
    return result


def answer(
    system: System,
    found: Found,
    completeness: Completeness,
    notes: Sequence[str],
    symmetries: Sequence[Signs],
) -> Solutions:
    """The certified points found as the engine's Solutions, complete (and of known degree) only when the
    completeness record is a proof, after the invariants (`checked`)."""
    proven = completeness.proven
    result = Solutions(
        variables=system.variables,
        points=tuple(found.points),
        degree=len(found.points) if proven else None,
        complete=proven,
        notes=tuple(notes),
        method="homotopy",
        isolated_complete=proven,
        completeness=completeness,
    )
    return checked(result, system, symmetries)


def _stage(progress: Progress, lo: float, hi: float) -> Progress:
    return None if progress is None else (lambda f: progress(lo + (hi - lo) * f))


def solve_total_degree(
    system: System, seed: int = 0, runs: int = 3, progress: Progress = None, symmetries: Sequence[Signs] = ()
) -> Solutions:
    """Every isolated solution of a square system of quadrics, certified; complete when 2^n are found (Bezout).

    By Bezout's theorem a square system of n quadrics has at most 2^n isolated solutions in C^n counted with
    multiplicity (Fulton, Intersection Theory, 12.3), so 2^n certified distinct solutions are all of them.
    """
    n = system.nvars
    if len(system.equations) != n or any(f.degree() > 2 for f in system.equations):
        raise ValueError("solve_total_degree takes a square system of quadrics")
    bound = 2**n
    rng = np.random.default_rng(seed)
    q = Quadratic.of(system)
    found = Found()
    starts = total_degree_solutions(n)
    tries = []
    for run in range(runs):
        h = total_degree(q, random_gamma(rng))
        stage = _stage(progress, run / runs, (run + 0.8) / runs)
        found, again = track_and_certify(system, h, starts, found, progress=stage, symmetries=symmetries)
        tries.append(len(starts))
        if len(found.points) < bound and len(again):
            tries.append(len(again))
            found, again = track_and_certify(
                system, h, starts[again], found, careful=True, symmetries=symmetries
            )
        if len(found.points) >= bound:
            break
    count = len(found.points)
    proven = count == bound  # the boxes are pairwise disjoint (checked): bound-many distinct solutions
    evidence = (
        f"{count} certified distinct solutions (Krawczyk boxes in acb, pairwise disjoint) of at most {bound} "
        f"(Bezout: {n} quadrics in {n} unknowns); paths tracked: {' + '.join(map(str, tries))}"
    )
    notes = (
        []
        if proven
        else [
            f"completeness is not proven: {count} of Bezout's {bound} solutions certified; the other paths diverge "
            "(solutions at infinity), meet at singular points, or failed: the input is not in general position"
        ]
    )
    return answer(system, found, Completeness("bezout", bound, count, proven, evidence), notes, symmetries)
