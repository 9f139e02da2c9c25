"""The three-body chain of seed 000 drawn in the orbital plane: body centres, hinges and one panel per equilibrium."""

from __future__ import annotations

import math
from collections.abc import Sequence

from mechanics.drawing.panels import BodyShape, Panel, box_half_axes
from mechanics.three_body.planar import ThreeBodyChain, n_matrix


def positions(chain: ThreeBodyChain, alpha: Sequence[float]) -> dict[str, list[tuple[float, float]]]:
    """(X, Z) of the bodies' centres and of the hinges P1, P2 in the orbital plane, origin at the centre of mass."""
    n = n_matrix(chain)
    e1 = [(math.cos(a), -math.sin(a)) for a in alpha]  # body x-axis = column 1 of A_i: (cos a, 0, -sin a)
    centres = [
        (sum(float(n[i][v]) * e1[v][0] for v in range(3)), sum(float(n[i][v]) * e1[v][1] for v in range(3)))
        for i in range(3)
    ]
    hinges = []
    for i, body in enumerate((chain.body1, chain.body2)):
        a = float(body.hinge)
        hinges.append((centres[i][0] + a * e1[i][0], centres[i][1] + a * e1[i][1]))
    return {"centres": centres, "hinges": hinges}


def chain_panel(
    chain: ThreeBodyChain,
    alpha: Sequence[float],
    title: str,
    caption: Sequence[str] = (),
    family: bool = False,
):
    """A figure panel (mechanics.drawing.panels) of the chain at pitch angles alpha, with its arms to the hinges."""
    where = positions(chain, alpha)
    shapes = []
    for i, (body, centre, a) in enumerate(zip(chain.bodies, where["centres"], alpha)):
        I = body.inertia
        hx, hz = box_half_axes(float(body.mass), float(I.A), float(I.B), float(I.C))
        kind = f"{body.mass}|{I.A}|{I.B}|{I.C}"
        shapes.append(BodyShape(tuple(centre), float(a), hx, hz, str(i + 1), kind))
    P1, P2 = where["hinges"]
    panel = Panel(title, tuple(shapes), (tuple(P1), tuple(P2)), tuple(caption), family)
    arms = ((0, tuple(P1)), (1, tuple(P2)), (2, tuple(P1)), (2, tuple(P2)))
    return panel, arms
