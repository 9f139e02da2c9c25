"""A batch of paths to one system: tracked, their ends refined and certified, and merged with what is known.

    track_and_certify(system, h, x0)   any homotopy to `system` from known start solutions
    Found                              the certified distinct solutions so far, and the paths that gave them

With sign symmetries under which the homotopy is equivariant one path per orbit is tracked and the certified end's
images are the ends of the others. Two paths that end at one solution are both returned for another try (either
may be the one that jumped); a path's end is kept only when Krawczyk's test certifies it (homotopy.certification).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from groebner.certify import CertifiedPoint, meeting_pairs
from groebner.system import System
from homotopy.certification import ExactQuadratic, certify_points, krawczyk_batch
from homotopy.homotopies import Chart, Homotopy, projective
from homotopy.quadratic import Quadratic
from homotopy.tracker import DEFAULT, DONE, Settings, track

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
        """Add the new points that are not already found, a whole orbit at a time. Returns the start rows to track
        again: those whose point was a duplicate, and those whose point it duplicated, since either path may be the
        one that jumped.

        An orbit's boxes are exact images of one another (`orbit_of`): when a box of orbit B meets a box of an orbit
        A found before, B is dropped whole, whether or not the meeting is proven to hold one solution. A's boxes are
        certified and disjoint from every other kept box, so A stays: dropping it too (as this did before) let a
        monodromy loop take back 16 certified solutions of a bus with a near-symmetric boom, whose ill-conditioned
        new boxes met the old ones unproven. So no orbit is ever left in part (three paths that reached one large,
        ill-conditioned orbit of a chain of three, some of its meetings not proven in doubles, left one orbit under
        three numbers: groebner.invariants caught it), and no certified orbit is lost to a later one."""
        suspects: set[int] = set()
        merged, owner = self.points + new, self.owners + owners
        key = [
            p.orbit if p.orbit >= 0 else -1 - k for k, p in enumerate(merged)
        ]  # no orbit: a point on its own
        first: dict[int, int] = {}
        for k, o in enumerate(key):
            first.setdefault(o, k)
        gone: set[int] = set()
        drop: set[int] = set()
        for i, j in meeting_pairs(merged):
            oi, oj = key[i], key[j]
            if oi in gone or oj in gone or i in drop or j in drop:
                continue
            if (
                oi == oj
            ):  # two images of one box meeting: the same solution, or the orbit is not to be trusted
                if _same_solution(q, merged[i], merged[j]):
                    drop.add(max(i, j))
                else:
                    gone.add(oi)
                    suspects.add(owner[i])
                    self.clashes += 1
                continue
            keep, other = (i, j) if first[oi] < first[oj] else (j, i)
            gone.add(key[other])
            if _same_solution(q, merged[keep], merged[other]):
                if owner[keep] != owner[other]:
                    suspects.update((owner[keep], owner[other]))
            else:
                suspects.update((owner[keep], owner[other]))
                self.clashes += 1
        kept = [k for k in range(len(merged)) if key[k] not in gone and k not in drop]
        self.points = [merged[k] for k in kept]
        self.owners = [owner[k] for k in kept]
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


def certified_orbits(
    exact: ExactQuadratic, x: np.ndarray, rows: np.ndarray, group: list[np.ndarray], found: Found
) -> tuple[list[CertifiedPoint], list[int]]:
    """Krawczyk boxes for the ends x (the paths of start `rows`), each with its orbit's images, and their owners."""
    new: list[CertifiedPoint] = []
    owners: list[int] = []
    for r, b in zip(rows, certify_points(exact, x)):
        if b is not None:
            images = orbit_of(b, group, found.next_orbit())
            new += images
            owners += [int(r)] * len(images)
    return new, owners


def track_and_certify(
    system: System,
    homotopy: Homotopy,
    starts: np.ndarray,
    found: Found | None = None,
    settings: Settings = DEFAULT,
    progress: Progress = None,
    chart: Chart | None = None,
    symmetries: Sequence[Signs] = (),
) -> tuple[Found, np.ndarray]:
    """Track `starts` along `homotopy` to `system`, certify the ends, add them to `found`; the rows whose path gave
    nothing new and certified (failed, diverged, uncertified, or a duplicate) are returned for another try.

    `settings` are the tracker's (homotopy.tracker: DEFAULT, CAREFUL for a second try, STRICT for total degree).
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
    ends = track(h, lifted, settings, progress)
    done = np.flatnonzero(ends.status == DONE)
    x = ends.x[done] if chart is None else Chart.drop(ends.x[done])
    x = refine(q, x)
    finite = np.all(np.isfinite(x), axis=1)
    done, x = done[finite], x[finite]
    new, owners = certified_orbits(exact, x, reps[done], group, found)
    suspects = found.add(exact, new, owners)
    accounted = set(owners) - suspects
    again = np.array([i for i in reps if int(i) not in accounted], int)
    return found, again


def stage(progress: Progress, lo: float, hi: float) -> Progress:
    """A stage's progress (0 to 1) told as the whole's, from lo to hi."""
    return None if progress is None else (lambda f: progress(lo + (hi - lo) * f))
