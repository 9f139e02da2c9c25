"""Every equilibrium of a chain, by the engine its structure calls for (mechanics.chain.engines): the one entry point
above the engines, so that no engine module imports the module that chooses it."""

from __future__ import annotations

from collections.abc import Callable

from mechanics.chain.engines import engine_for, unsplit_engine
from mechanics.chain.model import ChainEquilibria, ChainModel, check_model, solve_by_basis


def solve_chain(model: ChainModel, progress: Callable[[float], None] | None = None) -> ChainEquilibria:
    """Every real equilibrium of the chain, certified, completeness proven when it holds, by the engine its structure
    calls for (mechanics.chain.engines.engine_for)."""
    check_model(model)
    engine = engine_for(model)
    if engine == "strata":  # each engine imported where it is used: numba alone is 0.3 s of a cold start
        from mechanics.chain.seed import solve_seed_chain

        seeded = solve_seed_chain(model, progress)
        if seeded is not None:
            return seeded
    if engine == "rigid":
        from mechanics.chain.rigid import solve_one_body

        rigid = solve_one_body(model, progress)
        if rigid is not None:
            return rigid
    if engine == "split":
        from mechanics.chain.centred import solve_split

        split = solve_split(model, solve_chain, progress)
        if split is not None:
            return split
        engine = unsplit_engine(model)
    if engine == "directions":
        from mechanics.chain.directions import solve_directions

        return solve_directions(model, progress)
    if engine == "homotopy":
        from mechanics.chain.general import solve_general

        return solve_general(model, progress)
    if engine == "sphere":
        from mechanics.chain.sphere import solve_with_sphere

        return solve_with_sphere(model, solve_chain, progress)
    if engine == "none":
        raise ValueError(
            f"no engine here reaches a spatial chain of {model.n} bodies: the homotopy engine keeps generic starts "
            "for two and three (mechanics/chain/starts), and the whole ideal over Q is out of reach (no Groebner "
            "basis of a spatial chain of three finished)"
        )
    return solve_by_basis(model, progress)
