"""Derive once, at install: the code of V and the linearisation, and the two-body family's eliminants.

`python -m mechanics.warm` fills the cache of mechanics.core.generated (ORBEQ_CACHE, else ~/.cache/orbeq) so that
no request derives anything: without it the first request on a machine pays for it (about half a minute).
"""

from __future__ import annotations

import time


def warm() -> list[tuple[str, float]]:
    """Build (or load) every cached derivation; the seconds each took."""
    from mechanics.core.linearization import certified_blocks
    from mechanics.core.potential import compiled_potential
    from mechanics.two_body.family import emptiness

    steps = [(f"potential of {k} bodies", lambda k=k: compiled_potential(k)) for k in (1, 2, 3)]
    steps += [("linearisation blocks", certified_blocks), ("two-body eliminants", emptiness)]
    out = []
    for name, step in steps:
        start = time.perf_counter()
        step()
        out.append((name, time.perf_counter() - start))
    return out


if __name__ == "__main__":
    for name, seconds in warm():
        print(f"{name}: {seconds:.2f} s")
