"""Pictures of equilibria in the orbital plane as SVG: panels of bodies (principal-axis ellipses or rods), hinges, axes.

Generic over the number of bodies: a panel is a list of body outlines in orbital coordinates (X along the
velocity, Z along the radius vector, both in the orbital plane; Y, the orbit normal, points at the viewer's
back), so any model can draw its planar configurations. The picture uses X to the right and Z up (away from
the Earth), like Fig. 4 of seed 000. Body i turned by the pitch alpha has its x-axis along (cos a, -sin a) and
its z-axis along (sin a, cos a) in (X, Z) (the columns of the pitch matrix, seed 001 (1.1), beta = gamma = 0).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from xml.sax.saxutils import escape

Point = tuple[float, float]

COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e")


@dataclass(frozen=True)
class BodyShape:
    """One body in the plane: centre (X, Z), pitch angle, semi-axes along its own x and z, a label."""

    centre: Point
    angle: float
    half_x: float
    half_z: float
    label: str
    kind: str = ""
    """Bodies of the same kind are interchangeable when deciding whether two pictures are the same."""

    @property
    def x_axis(self) -> Point:
        return (math.cos(self.angle), -math.sin(self.angle))

    @property
    def z_axis(self) -> Point:
        return (math.sin(self.angle), math.cos(self.angle))


@dataclass(frozen=True)
class Panel:
    """One configuration: bodies, hinge points, a title and a caption (several lines allowed)."""

    title: str
    bodies: tuple[BodyShape, ...]
    hinges: tuple[Point, ...] = ()
    caption: tuple[str, ...] = ()
    family: bool = False


def box_half_axes(mass: float, A: float, B: float, C: float) -> tuple[float, float]:
    """Semi-axes along x and z of the uniform box with the body's mass and moments: h_x^2 = 3 (B + C - A) / 2m."""
    hx = math.sqrt(max(0.0, 3 * (B + C - A) / (2 * mass))) if mass > 0 else 0.0
    hz = math.sqrt(max(0.0, 3 * (A + B - C) / (2 * mass))) if mass > 0 else 0.0
    return hx, hz


def signature(panel: Panel, digits: int = 6) -> tuple:
    """What the picture shows, rounded: the same for configurations that draw identically (same-kind bodies swapped)."""

    def r(x: float) -> float:
        return round(x, digits) + 0.0

    bodies = []
    for b in panel.bodies:
        ux, uz = b.x_axis
        ends = sorted(
            (r(b.centre[0] + s * b.half_x * ux), r(b.centre[1] + s * b.half_x * uz)) for s in (1, -1)
        )
        side = sorted(
            (r(b.centre[0] + s * b.half_z * uz), r(b.centre[1] - s * b.half_z * ux)) for s in (1, -1)
        )
        bodies.append((b.kind, tuple(ends), tuple(side)))
    hinges = sorted((r(x), r(z)) for x, z in panel.hinges)
    return (tuple(sorted(bodies)), tuple(hinges), panel.family)


def distinct(panels: Sequence[Panel]) -> list[tuple[Panel, int]]:
    """Panels with the same picture merged, in order of first appearance, with how many each stands for."""
    seen: dict[tuple, int] = {}
    out: list[list] = []
    for p in panels:
        key = signature(p)
        if key in seen:
            out[seen[key]][1] += 1
        else:
            seen[key] = len(out)
            out.append([p, 1])
    return [(p, n) for p, n in out]


def _extent(panels: Sequence[Panel]) -> float:
    """Largest distance from the origin reached by any body outline or hinge (the common scale)."""
    reach = 1e-9
    for p in panels:
        for b in p.bodies:
            reach = max(reach, math.hypot(*b.centre) + max(b.half_x, b.half_z))
        for h in p.hinges:
            reach = max(reach, math.hypot(*h))
    return reach


def _arrow(x0, y0, x1, y1, label, colour="#444", anchor="start", dx=4, dy=4) -> str:
    return (
        f'<line x1="{x0:.2f}" y1="{y0:.2f}" x2="{x1:.2f}" y2="{y1:.2f}" stroke="{colour}" '
        f'stroke-width="1.4" marker-end="url(#arrow)"/>'
        f'<text x="{x1 + dx:.2f}" y="{y1 + dy:.2f}" font-size="10" fill="{colour}" '
        f'text-anchor="{anchor}">{escape(label)}</text>'
    )


def _body_svg(b: BodyShape, to_px, scale: float, colour: str) -> str:
    cx, cy = to_px(b.centre)
    deg = -math.degrees(math.atan2(b.x_axis[1], b.x_axis[0]))  # SVG y grows downwards
    rx, rz = max(b.half_x * scale, 1.5), max(b.half_z * scale, 1.5)
    parts = [f'<g transform="translate({cx:.2f},{cy:.2f}) rotate({deg:.3f})">']
    if b.half_z * scale < 3:  # a rod
        parts.append(
            f'<line x1="{-rx:.2f}" y1="0" x2="{rx:.2f}" y2="0" stroke="{colour}" stroke-width="5" '
            f'stroke-linecap="round" opacity="0.85"/>'
        )
    else:
        parts.append(
            f'<ellipse cx="0" cy="0" rx="{rx:.2f}" ry="{rz:.2f}" fill="{colour}" fill-opacity="0.35" '
            f'stroke="{colour}" stroke-width="1.5"/>'
        )
    # the body's own x-axis (the hinge axis), as a thin line with a tick at its + end
    parts.append(
        f'<line x1="0" y1="0" x2="{max(rx, 10):.2f}" y2="0" stroke="#222" stroke-width="0.8" '
        f'stroke-dasharray="2,2"/>'
    )
    parts.append("</g>")
    parts.append(f'<circle cx="{cx:.2f}" cy="{cy:.2f}" r="2.2" fill="#222"/>')
    parts.append(
        f'<text x="{cx + 4:.2f}" y="{cy - 5:.2f}" font-size="11" font-weight="bold" fill="{colour}">'
        f"{escape(b.label)}</text>"
    )
    return "".join(parts)


def _arm_svg(b: BodyShape, hinge: Point, to_px, colour: str) -> str:
    """A thin line from a body's centre to its hinge, when the hinge lies outside the drawn outline."""
    (x0, y0), (x1, y1) = to_px(b.centre), to_px(hinge)
    return f'<line x1="{x0:.2f}" y1="{y0:.2f}" x2="{x1:.2f}" y2="{y1:.2f}" stroke="{colour}" stroke-width="1.2"/>'


def panel_svg(
    panel: Panel,
    x: float,
    y: float,
    size: float,
    scale: float,
    arms: Sequence[tuple[int, Point]] = (),
    count: int = 1,
) -> str:
    """One panel at (x, y) of the page, size x size pixels, orbital origin at its centre."""
    ox, oy = x + size / 2, y + size / 2 + 6

    def to_px(p: Point) -> Point:
        return (ox + p[0] * scale, oy - p[1] * scale)

    out = [
        f'<g class="panel"><rect x="{x + 2:.2f}" y="{y + 2:.2f}" width="{size - 4:.2f}" height="{size + 30:.2f}" '
        f'rx="6" fill="{"#fffbea" if panel.family else "#ffffff"}" stroke="#bbb"/>',
        f'<text x="{x + 10:.2f}" y="{y + 18:.2f}" font-size="12" font-weight="bold" fill="#111">'
        f"{escape(panel.title)}{escape(f'  (x{count})' if count > 1 else '')}</text>",
    ]
    # orbital axes through the centre of mass: X (velocity) right, Z (radius vector) up
    ax = size * 0.42
    out.append(
        f'<line x1="{ox - ax:.2f}" y1="{oy:.2f}" x2="{ox + ax:.2f}" y2="{oy:.2f}" stroke="#ddd" stroke-width="1"/>'
        f'<line x1="{ox:.2f}" y1="{oy + ax:.2f}" x2="{ox:.2f}" y2="{oy - ax:.2f}" stroke="#ddd" stroke-width="1"/>'
    )
    bx, by = x + 14, y + size - 8
    out.append(_arrow(bx, by, bx + 34, by, "X  velocity", dy=3))
    out.append(_arrow(bx, by, bx, by - 34, "Z  radius vector", dx=-4, dy=-4))
    out.append(
        f'<text x="{x + size - 10:.2f}" y="{y + size - 6:.2f}" font-size="9" fill="#888" text-anchor="end">'
        "Earth below (-Z)</text>"
    )
    for i, h in arms:
        out.append(_arm_svg(panel.bodies[i], h, to_px, COLOURS[i % len(COLOURS)]))
    for i, b in enumerate(panel.bodies):
        out.append(_body_svg(b, to_px, scale, COLOURS[i % len(COLOURS)]))
    for h in panel.hinges:
        hx, hy = to_px(h)
        out.append(
            f'<circle cx="{hx:.2f}" cy="{hy:.2f}" r="3.6" fill="#fff" stroke="#000" stroke-width="1.5"/>'
        )
    for k, line in enumerate(panel.caption):
        out.append(
            f'<text x="{x + 10:.2f}" y="{y + size + 10 + 12 * k:.2f}" font-size="10" fill="#333">{escape(line)}</text>'
        )
    out.append("</g>")
    return "".join(out)


def render_svg(
    panels: Sequence[Panel],
    columns: int = 4,
    size: float = 260,
    title: str = "",
    merge: bool = True,
    arms: Sequence[Sequence[tuple[int, Point]]] | None = None,
) -> str:
    """A page of panels (merged when they draw the same picture) as a standalone SVG document."""
    items = distinct(panels) if merge else [(p, 1) for p in panels]
    index = {id(p): k for k, p in enumerate(panels)}
    columns = max(1, min(columns, max(1, len(items))))
    rows = max(1, math.ceil(len(items) / columns))
    head = 34 if title else 6
    width, height = columns * size + 12, head + rows * (size + 40) + 8
    scale = 0.40 * size / _extent(panels) if panels else 1.0
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
        f'viewBox="0 0 {width:.0f} {height:.0f}" font-family="Helvetica, Arial, sans-serif">',
        '<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" '
        'orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="#444"/></marker></defs>',
        f'<rect x="0" y="0" width="{width:.0f}" height="{height:.0f}" fill="#f4f4f4"/>',
    ]
    if title:
        out.append(
            f'<text x="10" y="22" font-size="15" font-weight="bold" fill="#111">{escape(title)}</text>'
        )
    if not items:
        out.append(f'<text x="10" y="{head + 20}" font-size="12" fill="#333">no equilibria to draw</text>')
    for k, (p, n) in enumerate(items):
        r, col = divmod(k, columns)
        a = arms[index[id(p)]] if arms is not None else ()
        out.append(panel_svg(p, 6 + col * size, head + r * (size + 40), size, scale, a, n))
    out.append("</svg>")
    return "\n".join(out)
