"""Chains in general position (hinge points off the axes, products of inertia) by the homotopy engine: against
msolve's real roots, a potential derived separately, the uncoupled limit (24 x 24), and the routing by structure."""

from __future__ import annotations

import random
from fractions import Fraction as F
from functools import cache

import numpy as np
import pytest
import sympy as sp
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from msolve_oracle import msolve_binary, real_solutions

from mechanics.chain.engines import engine_for
from mechanics.chain.model import ChainBody, ChainModel, chain_system, principal, spec_potential
from mechanics.chain.solve import solve_chain
from mechanics.chain.starts import start_of
from mechanics.chain.symmetry import orbital_rotations

FEW = settings(max_examples=5, deadline=None, suppress_health_check=[HealthCheck.too_slow])

fractions = st.fractions(min_value=-3, max_value=3, max_denominator=7)


@st.composite
def tensors(draw):
    """A physical tensor in general position: distinct moments 20..60 and nonzero products of inertia."""
    d = [draw(st.fractions(min_value=20, max_value=60, max_denominator=3)) for _ in range(3)]
    off = [draw(st.fractions(min_value=-3, max_value=3, max_denominator=5).filter(bool)) for _ in range(3)]
    return ((d[0], off[0], off[1]), (off[0], d[1], off[2]), (off[1], off[2], d[2]))


vectors = st.tuples(fractions, fractions, fractions).filter(lambda v: sum(1 for c in v if c) >= 2)


@st.composite
def chains(draw, n: int, planar: bool):
    bodies = []
    for i in range(n):
        prev = draw(vectors) if i else None
        nxt = draw(vectors) if i < n - 1 else None
        if planar:  # hinge points in the orbital plane's x, z
            prev = None if prev is None else (prev[0], F(0), prev[2] or F(1))
            nxt = None if nxt is None else (nxt[0] or F(1), F(0), nxt[2])
        bodies.append(
            ChainBody(
                draw(st.fractions(min_value=1, max_value=20, max_denominator=3)), draw(tensors()), prev, nxt
            )
        )
    return ChainModel(tuple(bodies), planar=planar)


@cache
def _potential_gradient(n: int):
    """dV/dtheta_ik along R_i -> R_i exp(theta e_k^) of SPEC.md's V, as a function of the full matrices: derived
    here with sympy from spec_potential, independently of the torque template."""
    from mechanics.chain.model import description_symbols, parameter_list

    syms = description_symbols(n)
    Rs = [sp.Matrix(3, 3, sp.symbols(f"R{i}_0:9")) for i in range(n)]
    V = spec_potential(n, syms, Rs) / 2
    grads = []
    for R in Rs:
        for k in range(3):
            E = sp.zeros(3, 3)
            a, b = [j for j in range(3) if j != k]
            E[a, b], E[b, a] = (
                -1,
                1,
            )  # [e_k]_x up to sign convention: any basis of so(3) spans the same torques
            dR = R * E
            grads.append(sum(sp.diff(V, R[m, c]) * dR[m, c] for m in range(3) for c in range(3)))
    args = parameter_list(syms) + [x for R in Rs for x in R]
    return sp.lambdify(args, grads, "numpy")


def assert_critical(model: ChainModel, matrices, tol: float = 1e-7) -> None:
    from mechanics.chain.model import description_values

    f = _potential_gradient(model.n)
    values = [float(v) for v in description_values(model)]
    for R in matrices:
        assert np.allclose(R[0] @ R[0].T, np.eye(3), atol=1e-9) and abs(np.linalg.det(R[0]) - 1) < 1e-9
        g = np.array(f(*values, *[x for M in R for x in np.asarray(M).ravel()]), float)
        if model.planar:  # cylindrical hinges normal to the orbital plane: only the torques about y vanish
            g = g[1::3]
        scale = 1 + max(abs(v) for v in values)
        assert np.max(np.abs(g)) < tol * scale**3, g


@FEW
@given(chains(3, planar=True))
def test_planar_three_complete_and_msolves_real_roots(model):
    """A planar chain of three in general position: 64 certified solutions (Bezout: proven complete), and the real
    ones are msolve's real roots, one to one."""
    assert engine_for(model) == "homotopy"
    r = solve_chain(model)
    assert r.complete and r.completeness is not None and r.completeness.method == "bezout"
    assert r.complex_count == 64 == r.degree
    assert_critical(model, [e.matrices for e in r.equilibria])
    if msolve_binary() is None:
        pytest.skip("msolve not installed")
    boxes, _ = real_solutions(chain_system(model))
    assert len(boxes) == len(r.equilibria)
    ours = np.array([e.point.values for e in r.equilibria])
    for box in boxes:
        mid = np.array([(lo + hi) / 2 for lo, hi in box])
        assert np.sum(np.max(np.abs(ours - mid), axis=1) < 1e-6) == 1


@pytest.mark.slow
@pytest.mark.skipif(msolve_binary() is None, reason="msolve not installed")
def test_planar_four_is_msolves():
    """A planar chain of four in general position (msolve about 12 s): 256 certified, proven, msolve's real roots."""
    bodies = (
        ChainBody(
            F(3),
            ((F(40), F(1, 2), F(-1)), (F(1, 2), F(55), F(2, 3)), (F(-1), F(2, 3), F(31))),
            None,
            (F(2), F(0), F(1, 3)),
        ),
        ChainBody(
            F(7),
            ((F(25), F(-2), F(1)), (F(-2), F(44), F(1, 5)), (F(1), F(1, 5), F(38))),
            (F(-1), F(0), F(1, 2)),
            (F(3, 2), F(0), F(-1)),
        ),
        ChainBody(
            F(2),
            ((F(33), F(1), F(0)), (F(1), F(21), F(-1, 2)), (F(0), F(-1, 2), F(50))),
            (F(-2), F(0), F(1)),
            (F(1), F(0), F(2, 5)),
        ),
        ChainBody(
            F(5),
            ((F(28), F(-1, 3), F(1, 4)), (F(-1, 3), F(36), F(1)), (F(1, 4), F(1), F(45))),
            (F(-5, 2), F(0), F(-1, 3)),
            None,
        ),
    )
    model = ChainModel(bodies, planar=True)
    r = solve_chain(model)
    assert r.complete and r.complex_count == 256
    boxes, _ = real_solutions(chain_system(model))
    assert len(boxes) == len(r.equilibria)


@FEW
@given(chains(2, planar=False))
def test_off_axis_two_bodies_are_critical_points(model):
    """Two bodies with hinge points off the axes and products of inertia: every certified equilibrium is a critical
    point of SPEC.md's V (derived separately), the ends certified and distinct, no more than the family's N, and the
    answer says completeness is evidence, not a proof (and how many paths gave nothing, and what the loops at the
    target added, when some did)."""
    assert engine_for(model) == "homotopy"
    r = solve_chain(model)
    c = r.completeness
    assert c is not None and c.method == "generic-count" and not c.proven and not r.complete
    assert c.bound == 960 and r.complex_count == c.certified <= 960
    assert_critical(model, [e.matrices for e in r.equilibria])
    if r.complex_count < 960:
        assert any("did not end at a certified solution" in n and "monodromy loop" in n for n in r.notes)


def random_tensor(r: random.Random) -> tuple:
    """An inertia tensor: moments 20-60 in halves, products of inertia up to 3/5."""
    J = [[F(0)] * 3 for _ in range(3)]
    for a in range(3):
        J[a][a] = F(r.randint(40, 120), 2)
        for b in range(a):
            J[a][b] = J[b][a] = F(r.randint(-3, 3), r.randint(1, 5))
    return tuple(tuple(row) for row in J)


def general_design(seed: int) -> ChainModel:
    """Two bodies in general position drawn from a seed: moments 20-60 in halves, products of inertia up to 3/5,
    hinge points anywhere within 9/5 of the centres (bench/chain.py's kind of design)."""
    r = random.Random(seed)

    tensor = lambda: random_tensor(r)  # noqa: E731

    vector = lambda: tuple(F(r.randint(-9, 9), r.randint(1, 5)) for _ in range(3))  # noqa: E731
    return ChainModel(
        (
            ChainBody(F(r.randint(1, 20)), tensor(), None, vector()),
            ChainBody(F(r.randint(1, 20)), tensor(), vector(), None),
        )
    )


@pytest.mark.slow
def test_off_axis_two_bodies_in_general_position_reach_960():
    """Ten designs in general position (general_design, seeds 1-10): all reach the family's 960 (before the
    monodromy fill-up at the target, issue 27: 7 of 10, the others 948, 956, 956; with the strict corrector,
    homotopy.tracker.STRICT, the paths alone reach it at 39 of seeds 1-40), every real equilibrium a critical point of
    V, and the answer says whether loops were needed. A regression of the tracker or the loops shows here."""
    counts = []
    for seed in range(1, 11):
        model = general_design(seed)
        r = solve_chain(model)
        assert r.completeness is not None and r.complex_count == r.completeness.certified <= 960
        assert_critical(model, [e.matrices for e in r.equilibria])
        counts.append(r.complex_count)
        evidence = r.completeness.evidence
        assert ("at the target added" in evidence) != (
            "no monodromy loop at the target was needed" in evidence
        )
    assert counts == [960] * 10, counts


def test_fill_up_finds_again_exactly_the_solutions_taken_away():
    """A design whose paths all arrive (general_design(8): 960 in one pass), with five orbits of its certified
    solutions taken away (two of them real where it has real ones): the monodromy loops at the chain's own parameters
    certify exactly those again (each new box meets one taken away, none meets a kept one), and no more."""
    from homotopy.paths import Found
    from mechanics.chain.general import fill_up_chain, solve_spatial

    model = general_design(8)
    system = chain_system(model)
    full = solve_spatial(model, system)
    assert len(full.points) == 960
    orbits = sorted({p.orbit for p in full.points})
    real = sorted({p.orbit for p in full.points if p.real})
    assert len(real) >= 2
    dropped = set(real[:2]) | set(o for o in orbits[7::50] if o not in real[:2])
    dropped = set(sorted(dropped, key=lambda o: (o not in real, o))[:5])
    kept = [p for p in full.points if p.orbit not in dropped]
    gone = [p for p in full.points if p.orbit in dropped]
    found = Found(points=list(kept), owners=[p.orbit for p in kept], orbits=max(orbits) + 1)
    found, record = fill_up_chain(model, system, found)
    new = found.points[len(kept) :]
    assert found.points[: len(kept)] == kept and len(new) == len(gone) == sum(record.added) >= 5
    assert record.stopped == "all 960 certified"
    assert all(sum(_meet(p, q) for q in gone) == 1 and not any(_meet(p, q) for q in kept) for p in new)


def near_symmetric_boom_on_a_bus(c: F = F(801, 2)) -> ChainModel:
    """A bus with products of inertia and an off-axis hinge, and a boom nearly symmetric about its x axis (moments
    1/2, 400, c), hinged on that axis: nearly free to turn about it, so its solutions come near the circles of the
    symmetric boom, and some complex ones are large (|x| 6e4-9e4 at c = 400.5, cond J 1e13)."""
    bus = ((F(1200), F(-20), F(15)), (F(-20), F(1500), F(8)), (F(15), F(8), F(1800)))
    return ChainModel(
        (
            ChainBody(F(500), bus, None, (F(1, 2), F(3, 10), F(-1, 5))),
            ChainBody(F(10), principal(F(1, 2), F(400), c), (F(-2), F(0), F(0)), None),
        ),
        planar=False,
    )


@pytest.mark.slow
def test_a_near_symmetric_boom_on_a_bus_reaches_960():
    """The boom a user brings in general position (near_symmetric_boom_on_a_bus): all 960 certified, no loop takes
    back what was certified, every real equilibrium a critical point of V. Before: 848 of 960, two loops "added -16"
    (homotopy.paths.Found dropped a certified orbit whose box a new one met unproven), and 60 large ends never
    certified: J(m) in doubles lost its digits to cancellation, so I - Y J(m) had entries of 0.36
    (homotopy.certification.certified_precisely now inverts J(m) at 128 bits)."""
    model = near_symmetric_boom_on_a_bus()
    r = solve_chain(model)
    c = r.completeness
    assert c is not None and r.complex_count == c.certified == 960, c
    assert "added -" not in c.evidence
    assert_critical(model, [e.matrices for e in r.equilibria])


def light_appendage_on_a_bus() -> ChainModel:
    """A 0.1 kg appendage on a 5 t bus, both with products of inertia and hinge points off their axes (mass ratio
    2e-5): its paths pass |x| of 1e6-1e7 on the way, and 80 of its complex solutions have |x| of 1e4-1e5."""
    bus = ((F(3000), F(10), F(-5)), (F(10), F(4000), F(3)), (F(-5), F(3), F(5000)))
    boom = ((F(1, 50), F(0), F(1, 1000)), (F(0), F(1, 40), F(0)), (F(1, 1000), F(0), F(1, 30)))
    return ChainModel(
        (
            ChainBody(F(5000), bus, None, (F(1), F(1, 2), F(-1))),
            ChainBody(F(1, 10), boom, (F(-1, 2), F(1, 5), F(1, 10)), None),
        ),
        planar=False,
    )


def test_a_light_appendage_keeps_the_paths_the_strict_corrector_loses():
    """At light_appendage_on_a_bus, 26 of the 240 paths (one per orbit) fail with the strict corrector: Newton's
    corrections stop short of 1e-8 at the large ill-conditioned points the paths pass. Tracked again with looser
    correctors (mechanics.chain.general.RETRIES: homotopy.tracker.LOOSE, then LOOSER) they end at certified
    solutions: all 960, where the strict corrector's second try left 880 (and LOOSE alone 956). Every real
    equilibrium is a critical point of V (160 of them: msolve's real roots one to one, measured once: 2 087 s)."""
    model = light_appendage_on_a_bus()
    r = solve_chain(model)
    c = r.completeness
    assert c is not None and c.certified == r.complex_count == c.bound == 960, c
    assert len(r.equilibria) == 160
    assert_critical(model, [e.matrices for e in r.equilibria])


def lighter_appendage_on_a_bus() -> ChainModel:
    """A 50 g appendage on a 4.95 t bus (mass ratio 1e-5), both with products of inertia and hinge points off their
    axes: about a third of its complex solutions have |x| of 1e6-1e7 with cond J near 1e30."""
    bus = (
        (F(262509, 20), F(0), F(-4953, 100)),
        (F(0), F(94107, 20), F(-4953, 50)),
        (F(-4953, 100), F(-4953, 50), F(133731, 10)),
    )
    tip = (
        (F(133731, 5000000), F(0), F(-4953, 25000000)),
        (F(0), F(34671, 1000000), F(-4953, 25000000)),
        (F(-4953, 25000000), F(-4953, 25000000), F(64389, 2500000)),
    )
    return ChainModel(
        (
            ChainBody(F(4953), bus, None, (F(0), F(2, 5), F(1, 10))),
            ChainBody(F(4953, 100000), tip, (F(1, 20), F(0), F(-3, 20)), None),
        ),
        planar=False,
    )


def test_a_lighter_appendage_has_its_nearly_singular_solutions_certified_at_256_bits(monkeypatch):
    """At lighter_appendage_on_a_bus the ends that neither doubles nor 128 bits certify (iterative refinement with a
    double J^-1 diverges at cond J 1e30) are certified by the third try, Newton and Krawczyk in ball arithmetic at
    homotopy.certification.HIGH_BITS: 764 of 960 (measured), against 648 without it; the 480 real ones, each a
    critical point of V, need no third try."""
    import homotopy.certification as certification

    model = lighter_appendage_on_a_bus()
    r = solve_chain(model)
    c = r.completeness
    assert c is not None and c.certified == r.complex_count >= 760, c
    assert_critical(model, [e.matrices for e in r.equilibria])
    monkeypatch.setattr(certification, "certified_highly", lambda system, x: [None] * len(x))
    without = solve_chain(model)
    assert without.completeness is not None and without.completeness.certified <= 700 < c.certified
    assert len(without.equilibria) == len(r.equilibria)  # the real ones are well conditioned


def _meet(a, b) -> bool:
    """Two certified boxes of one system meet: each holds one solution, so they hold the same one."""
    return all(abs(u - v) <= ra + rb for u, v, ra, rb in zip(a.midpoint, b.midpoint, a.radius, b.radius))


@pytest.mark.slow
def test_a_design_that_lost_paths_is_filled_up():
    """general_design(35) loses 4 of 960 on the paths from the generic start (the strict corrector, measured: one
    orbit tracked again, then the loops at the target: 1 loop, 4 more; before it, general_design(2) lost 12), every
    real equilibrium a critical point of V, and the answer says how many loops ran and what they added."""
    model = general_design(35)
    r = solve_chain(model)
    c = r.completeness
    assert c is not None and c.certified == r.complex_count == 960 and not r.complete
    assert "at the target added" in c.evidence and "all 960 certified" in c.evidence
    assert not any("did not end at a certified solution" in n for n in r.notes)
    assert_critical(model, [e.matrices for e in r.equilibria])


def planar_design(n: int, seed: int) -> ChainModel:
    """A planar chain in general position drawn from a seed: general_design's tensors, hinge points in the orbital
    plane's x, z within 9/5 of the centres."""
    r = random.Random(seed)

    tensor = lambda: random_tensor(r)  # noqa: E731

    def point():
        return (F(r.randint(-9, 9) or 1, r.randint(1, 5)), F(0), F(r.randint(-9, 9), r.randint(1, 5)))

    return ChainModel(
        tuple(
            ChainBody(F(r.randint(1, 20)), tensor(), point() if i else None, point() if i < n - 1 else None)
            for i in range(n)
        ),
        planar=True,
    )


def test_planar_loops_certify_what_the_first_run_missed():
    """A planar chain of four (planar_design(4, 6): 256 in its first total-degree run) with four orbits of its
    certified solutions taken away (two real ones among them): the loops through random members of the coefficient
    family certify exactly those again (each new box meets one taken away, none meets a kept one), and Bezout's 256
    prove the list complete. (Before the strict corrector of homotopy.tracker.STRICT this design's first run missed
    four by itself.)"""
    from homotopy.monodromy import Coefficients, fill_up
    from homotopy.paths import Found
    from homotopy.quadratic import Quadratic
    from homotopy.solve import FILL_UP, solve_total_degree

    system = chain_system(planar_design(4, 6))
    symmetries = orbital_rotations(system.variables)
    full = solve_total_degree(system, runs=1, symmetries=symmetries)
    assert full.complete and len(full.points) == 256
    orbits = sorted({p.orbit for p in full.points})
    real = sorted({p.orbit for p in full.points if p.real})
    assert len(real) >= 2
    dropped = set(real[:2]) | {o for o in orbits[5::40] if o not in real}
    dropped = set(sorted(dropped, key=lambda o: (o not in real, o))[:4])
    kept = [p for p in full.points if p.orbit not in dropped]
    gone = [p for p in full.points if p.orbit in dropped]
    found = Found(points=list(kept), owners=[p.orbit for p in kept], orbits=max(orbits) + 1)
    family = Coefficients(Quadratic.of(system))
    found, record = fill_up(
        system, family.segment, family.one, family.member, found, 256, symmetries, 0, FILL_UP
    )
    new = found.points[len(kept) :]
    assert found.points[: len(kept)] == kept and len(new) == len(gone) == sum(record.added) >= 4
    assert record.stopped == "all 256 certified"
    assert all(sum(_meet(p, q) for q in gone) == 1 and not any(_meet(p, q) for q in kept) for p in new)


def test_hinges_at_the_centres_are_two_rigid_bodies():
    """Hinge points at the centres of mass: no coupling, each body alone has 24 equilibria (its principal axes
    along the orbital axes), so 24 x 24 = 576; the family's other paths end at infinity at this member."""
    J1 = ((F(30), F(2), F(-1)), (F(2), F(40), F(1, 2)), (F(-1), F(1, 2), F(50)))
    J2 = ((F(12), F(-1), F(0)), (F(-1), F(2), F(1, 3)), (F(0), F(1, 3), F(13)))
    zero = (F(0), F(0), F(0))
    model = ChainModel((ChainBody(F(100), J1, None, zero), ChainBody(F(10), J2, zero, None)))
    r = solve_chain(model)
    assert len(r.equilibria) == 576
    for J, k in ((J1, 0), (J2, 1)):
        _, axes = np.linalg.eigh(np.array(J, float))
        for e in r.equilibria:
            # the body's principal axes (columns of R^T) are orbital axes up to sign: R axes is a signed permutation
            P = e.matrices[k] @ axes
            assert np.allclose(np.sort(np.abs(P), axis=1), [[0, 0, 1]] * 3, atol=1e-8)


def test_engines_by_structure():
    """Seed 001's geometry (relabelled or not) to the two-body engine, seed 000's planar one to the whole ideal,
    general position to the homotopy engine."""
    on_x = ChainModel(
        (
            ChainBody(F(1), principal(3, 4, 5), None, (F(1), F(0), F(0))),
            ChainBody(F(2), principal(1, 2, 2), (F(-1), F(0), F(0)), None),
        )
    )
    on_y = ChainModel(
        (
            ChainBody(F(1), principal(3, 4, 5), None, (F(0), F(1), F(0))),
            ChainBody(F(2), principal(1, 2, 3), (F(-1), F(0), F(0)), None),
        )
    )
    off = ChainModel(
        (
            ChainBody(F(1), principal(3, 4, 5), None, (F(1), F(1), F(0))),
            ChainBody(F(2), principal(1, 2, 3), (F(-1), F(0), F(0)), None),
        )
    )
    assert engine_for(on_x) == engine_for(on_y) == "strata"
    assert engine_for(off) == "homotopy"
    assert engine_for(ChainModel(on_x.bodies, planar=True)) == "basis"
    assert engine_for(ChainModel(off.bodies, planar=True)) == "homotopy"
    assert engine_for(ChainModel((ChainBody(F(1), principal(3, 4, 5)),))) == "rigid"


def test_kept_start_is_the_generic_members_solution_set():
    """The kept start of two bodies: 960 distinct solutions of the family's member p0, closed under the turns by pi
    about the orbital axes (each orbit of 4 present whole)."""
    s = start_of(2)
    x = s.x0
    assert len(x) == 960
    d = np.max(np.abs(x[:, None, :] - x[None, :, :]), axis=2) + np.eye(len(x))
    assert d.min() > 1e-6
    assert_closed_under(x, orbital_rotations(chain_system(_any_two()).variables))


def assert_closed_under(x: np.ndarray, signs) -> None:
    """Every row's image under each sign vector is a row of x (to 1e-7): the start is whole orbits."""
    for g in signs:
        images = x * np.array(g)
        assert np.all(np.min(np.max(np.abs(images[:, None, :] - x[None, :, :]), axis=2), axis=1) < 1e-7)


def _any_two() -> ChainModel:
    return ChainModel(
        (
            ChainBody(F(1), principal(3, 4, 5), None, (F(1), F(1), F(0))),
            ChainBody(F(2), principal(1, 2, 3), (F(-1), F(0), F(0)), None),
        )
    )


def test_a_total_degree_run_of_planar_chains_loses_no_end_to_a_jump():
    """homotopy.tracker.STRICT on the first pass of planar chains of four and five (the designs of this file): one
    path per orbit, and no two of their ends the same solution (with DEFAULT's corrector eight planar chains of five
    lost 321 of 4 096 ends to jumps). The corrector's limits reach the compiled loop: the strict rule rejects steps
    the default accepts."""
    from homotopy.homotopies import random_gamma, total_degree
    from homotopy.paths import group_elements, representatives
    from homotopy.quadratic import Quadratic, total_degree_solutions
    from homotopy.tracker import DEFAULT, DONE, STRICT, track

    for n, seed in ((4, 6), (5, 1), (5, 3)):
        system = chain_system(planar_design(n, seed))
        group = group_elements(orbital_rotations(system.variables), system.nvars)
        starts = total_degree_solutions(system.nvars)
        reps = starts[representatives(starts, group)]
        h = total_degree(Quadratic.of(system), random_gamma(np.random.default_rng(0)))
        strict, default = track(h, reps, STRICT), track(h, reps, DEFAULT)
        assert np.all(strict.status == DONE)
        ends = np.round(np.hstack([strict.x.real, strict.x.imag]), 6)
        assert len(np.unique(ends, axis=0)) == len(reps)
        assert strict.steps.sum() > default.steps.sum()


@pytest.mark.skipif(msolve_binary() is None, reason="msolve not installed")
@pytest.mark.parametrize("seed", [11, 12])
def test_the_two_body_count_modulo_primes_is_the_kept_start_s(seed):
    """The evidence the answers give for N = 960 (mechanics.chain.starts.MODULAR), at designs it was not measured at:
    the degree of the ideal modulo two of its primes (msolve, about 1 s each) is the kept start's count, and the
    answer's evidence says how that count is supported."""
    from msolve_oracle import degree_mod_p

    from mechanics.chain.starts import MODULAR

    system = chain_system(general_design(seed))
    degrees = [degree_mod_p(system, 120, p)[0] for p in (1000000007, 998244353)]
    assert degrees == [len(start_of(2).x0)] * 2 == [960, 960]
    assert MODULAR[(2, ())] in start_of(2).evidence
