"""Pictures of spatial equilibria as SVG: each body's equivalent uniform box projected onto the orbital plane.

Composition over mechanics/drawing/panels.py: the panel frame (orbital axes, X velocity, Z radius vector, title,
caption) is its `panel_svg` called with no planar bodies; this module adds the spatial bodies on top.

Conventions. A direction-cosine matrix R has rows X (velocity), Y (orbit normal), Z (radius vector) and
columns x, y, z (body axes), seed 001 (1.1); column k of R is body axis k in orbital coordinates. The picture
is the orthographic projection onto the orbital plane, X to the right, Z up (as in mechanics/drawing/panels.py), so
the viewer looks along +Y: a direction with a negative Y component points toward the viewer. A body is drawn
as the convex hull of its box's 8 projected corners, its visible edges solid and hidden ones dashed, and its
principal axes as lines through the centre, each half solid when it points toward the viewer or lies in the
orbital plane, dashed when it points away; an axis along the line of sight is a ring around the centre. The
axes are unsigned on purpose (both halves are drawn): turning a box by pi about a principal axis leaves the
picture unchanged, so such equilibria merge into one panel with a count.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from xml.sax.saxutils import escape

import numpy as np

from mechanics.drawing.panels import COLOURS, Panel, box_half_axes, panel_svg

Vector = tuple[float, float, float]
Point = tuple[float, float]
Matrix = tuple[Vector, Vector, Vector]

AXIS_NAMES = ("x", "y", "z")
AXIS_COLOURS = ("#ff7f0e", "#2ca02c", "#9467bd")
"""Body axes x, y, z: orange, green, purple (the bodies themselves are blue, red, ...)."""

FLAT = 1e-9
"""A Y component smaller than this in size counts as lying in the orbital plane."""


@dataclass(frozen=True)
class BoxBody:
    """One body: its centre (orbital X, Y, Z), orientation R (rows X, Y, Z; columns x, y, z), box half sizes."""

    centre: Vector
    R: Matrix
    half: Vector
    label: str
    colour: int = 0
    axis_length: Vector = (0.0, 0.0, 0.0)
    """Half-length of each principal axis as drawn (longer than the box so that it shows)."""
    arms: tuple[Vector, ...] | None = None
    """The hinge points (orbital X, Y, Z) the body's arms reach; None: the panel's hinge (two bodies, one hinge)."""


@dataclass(frozen=True)
class SpatialPanel:
    """One configuration: bodies, hinge points (orbital X, Y, Z), title, caption, and what it stands for."""

    title: str
    bodies: tuple[BoxBody, ...]
    hinges: tuple[Vector, ...] = ()
    caption: tuple[str, ...] = ()
    family: bool = False
    refs: tuple[str, ...] = ()
    """Which items of the JSON answer the panel draws, e.g. ('equilibria/3',)."""
    key: tuple = ()
    """What else must agree before two panels merge (e.g. the verdict)."""


@dataclass(frozen=True)
class AxisMark:
    """A principal axis as drawn: its two projected ends, each solid (toward viewer or in plane) or dashed."""

    name: str
    centre: Point
    ends: tuple[tuple[Point, bool], tuple[Point, bool]]
    end_on: bool = False
    """The axis is (nearly) along the line of sight: drawn as a ring around the centre."""


@dataclass(frozen=True)
class Drawing:
    """A body reduced to what is drawn: hull, edges (with visibility), axes."""

    hull: tuple[Point, ...]
    edges: tuple[tuple[Point, Point, bool], ...]
    axes: tuple[AxisMark, ...]
    centre: Point = field(default=(0.0, 0.0))


def box_half_sizes(mass: float, A: float, B: float, C: float) -> Vector:
    """Half sizes of the uniform box with the body's mass and moments: h_x^2 = 3 (B + C - A) / 2m, cyclically."""
    hx, hz = box_half_axes(mass, A, B, C)
    hy, _ = box_half_axes(mass, B, A, C)
    return (hx, hy, hz)


def project(p: Sequence[float]) -> Point:
    """Orthographic projection onto the orbital plane: (X, Y, Z) -> (X, Z)."""
    return (float(p[0]) + 0.0, float(p[2]) + 0.0)


def corners(body: BoxBody) -> tuple[Vector, ...]:
    """The 8 corners of the box in orbital coordinates: centre + R (+-h_x, +-h_y, +-h_z)."""
    R, c = np.asarray(body.R, float), np.asarray(body.centre, float)
    out = []
    for sx in (1, -1):
        for sy in (1, -1):
            for sz in (1, -1):
                p = c + R @ np.array([sx * body.half[0], sy * body.half[1], sz * body.half[2]])
                out.append(tuple(float(v) for v in p))
    return tuple(out)


def _cross(o: Point, a: Point, b: Point) -> float:
    return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])


def convex_hull(points: Sequence[Point], eps: float = 1e-12) -> tuple[Point, ...]:
    """The convex hull, counter-clockwise, without (nearly) collinear or repeated points (Andrew's monotone chain).

    The chain pops on the exact sign of the cross product; only then are vertices closer than eps (relative to
    the size) to the line through their neighbours dropped, so rounding noise cannot break the chain.
    """
    pts = sorted(set((float(x) + 0.0, float(y) + 0.0) for x, y in points))
    scale = max([1e-300] + [abs(v) for p in pts for v in p])
    if len(pts) <= 2:
        return tuple(pts[:1]) if len(pts) == 2 and math.dist(*pts) <= eps * scale else tuple(pts)

    def chain(seq):
        out: list[Point] = []
        for p in seq:
            while len(out) >= 2 and _cross(out[-2], out[-1], p) <= 0:
                out.pop()
            out.append(p)
        return out

    hull = chain(pts)[:-1] + chain(reversed(pts))[:-1]
    changed = True
    while changed and len(hull) > 2:
        changed = False
        for k in range(len(hull)):
            a, b, c = hull[k - 1], hull[k], hull[(k + 1) % len(hull)]
            if abs(_cross(a, b, c)) <= eps * scale * max(
                math.dist(a, c), eps * scale
            ):  # b within eps of line ac
                del hull[k]
                changed = True
                break
    if len(hull) == 2 and math.dist(*hull) <= eps * scale:
        hull = hull[:1]
    return tuple(hull)


def polygon_area(poly: Sequence[Point]) -> float:
    """Signed area of a polygon (shoelace), positive counter-clockwise."""
    n = len(poly)
    return 0.5 * sum(poly[i][0] * poly[(i + 1) % n][1] - poly[(i + 1) % n][0] * poly[i][1] for i in range(n))


def box_edges(body: BoxBody) -> tuple[tuple[Point, Point, bool], ...]:
    """The 12 projected edges, each visible when one of its two faces faces the viewer (outward normal Y <= 0)."""
    R, c = np.asarray(body.R, float), np.asarray(body.centre, float)
    h = np.asarray(body.half, float)
    out = []
    for j in range(3):
        k, l = [i for i in range(3) if i != j]
        for sk in (1, -1):
            for sl in (1, -1):
                visible = sk * R[1, k] < FLAT or sl * R[1, l] < FLAT
                ends = []
                for sj in (1, -1):
                    local = np.zeros(3)
                    local[j], local[k], local[l] = sj * h[j], sk * h[k], sl * h[l]
                    ends.append(project(c + R @ local))
                out.append((ends[0], ends[1], bool(visible)))
    return tuple(out)


def axis_marks(body: BoxBody, end_on_ratio: float = 0.2) -> tuple[AxisMark, ...]:
    """Each principal axis k: the segment centre +- L_k R e_k projected; a half is solid unless its Y component > 0."""
    R, c = np.asarray(body.R, float), np.asarray(body.centre, float)
    marks = []
    for k, name in enumerate(AXIS_NAMES):
        L = body.axis_length[k]
        if L <= 0:
            continue
        u, depth = R[:, k], float(R[1, k])
        ends = []
        for s in (1, -1):
            solid = abs(depth) <= FLAT or s * depth < 0
            ends.append((project(c + s * L * u), solid))
        planar = math.hypot(R[0, k], R[2, k])
        marks.append(AxisMark(name, project(c), (ends[0], ends[1]), end_on=planar < end_on_ratio))
    return tuple(marks)


def drawing(body: BoxBody) -> Drawing:
    """What is drawn of a body: the hull of its projected corners, its edges and its axes."""
    return Drawing(
        convex_hull([project(p) for p in corners(body)]),
        box_edges(body),
        axis_marks(body),
        project(body.centre),
    )


def axis_lengths(half: Vector, hinge: float = 0.0) -> Vector:
    """Drawn half-lengths of the principal axes: the box half size plus a margin, so a rod's thin axes show."""
    margin = 0.35 * max(max(half), 0.3 * abs(hinge))
    if margin <= 0:
        margin = 0.35
    return tuple(h + margin for h in half)  # type: ignore[return-value]


def rigid_body_panel(
    R: Matrix, half: Vector, title: str, caption: Sequence[str] = (), refs=(), key=(), family=False
) -> SpatialPanel:
    """One body with its centre of mass at the origin of the orbital frame."""
    body = BoxBody((0.0, 0.0, 0.0), _matrix(R), tuple(half), "", 0, axis_lengths(half))
    return SpatialPanel(title, (body,), (), tuple(caption), family, tuple(refs), tuple(key))


def hinged_centres(
    R1: Matrix, R2: Matrix, a1: float, a2: float, M1: float, M2: float
) -> tuple[Vector, Vector, Vector]:
    """Centres of bodies 1, 2 and the hinge: c2 = c1 + a1 R1 e_x - a2 R2 e_x, the centre of mass at the origin."""
    d = a1 * np.asarray(R1, float)[:, 0] - a2 * np.asarray(R2, float)[:, 0]
    c1 = -M2 / (M1 + M2) * d
    c2 = c1 + d
    hinge = c1 + a1 * np.asarray(R1, float)[:, 0]
    vec = lambda v: tuple(float(x) + 0.0 for x in v)
    return vec(c1), vec(c2), vec(hinge)


def two_body_panel(
    R1: Matrix,
    R2: Matrix,
    halves: tuple[Vector, Vector],
    hinges: tuple[float, float],
    masses: tuple[float, float],
    title: str,
    caption: Sequence[str] = (),
    refs=(),
    key=(),
    family=False,
) -> SpatialPanel:
    """Two boxes joined at the hinge (body i's at a_i on its x-axis), the system's centre of mass at the origin."""
    c1, c2, h = hinged_centres(R1, R2, hinges[0], hinges[1], masses[0], masses[1])
    bodies = tuple(
        BoxBody(c, _matrix(R), tuple(half), str(i + 1), i, axis_lengths(half, a))
        for i, (c, R, half, a) in enumerate(zip((c1, c2), (R1, R2), halves, hinges))
    )
    return SpatialPanel(title, bodies, (h,), tuple(caption), family, tuple(refs), tuple(key))


def _matrix(R) -> Matrix:
    return tuple(tuple(float(v) + 0.0 for v in row) for row in np.asarray(R, float))  # type: ignore[return-value]


def _r(v: float, digits: int) -> float:
    return round(v, digits) + 0.0


def _rp(p: Point, digits: int) -> Point:
    return (_r(p[0], digits), _r(p[1], digits))


def signature(panel: SpatialPanel, digits: int = 6) -> tuple:
    """What the picture shows, rounded: hulls, edges, unsigned axes with their styles, hinges, and the panel key."""
    bodies = []
    for b in panel.bodies:
        d = drawing(b)
        hull = tuple(sorted(_rp(p, digits) for p in d.hull))
        edges = tuple(sorted(tuple(sorted((_rp(p, digits), _rp(q, digits)))) + (v,) for p, q, v in d.edges))
        axes = tuple(
            (m.name, m.end_on, tuple(sorted((_rp(p, digits), s) for p, s in m.ends))) for m in d.axes
        )
        bodies.append((b.colour, _rp(d.centre, digits), hull, edges, axes))
    hinges = tuple(sorted(_rp(project(h), digits) for h in panel.hinges))
    return (tuple(bodies), hinges, panel.family, panel.key)


def distinct(panels: Sequence[SpatialPanel]) -> list[tuple[SpatialPanel, int]]:
    """Panels with the same picture merged (refs collected), in order of first appearance, with their counts."""
    seen: dict[tuple, int] = {}
    out: list[list] = []
    for p in panels:
        k = signature(p)
        if k in seen:
            first, n = out[seen[k]]
            out[seen[k]] = [
                SpatialPanel(
                    first.title,
                    first.bodies,
                    first.hinges,
                    first.caption,
                    first.family,
                    first.refs + p.refs,
                    first.key,
                ),
                n + 1,
            ]
        else:
            seen[k] = len(out)
            out.append([p, 1])
    return [(p, n) for p, n in out]


def extent(panels: Sequence[SpatialPanel]) -> float:
    """Largest distance from the origin of any drawn point (hull corners, axis ends, hinges): the common scale."""
    reach = 1e-9
    for p in panels:
        for b in p.bodies:
            d = drawing(b)
            for q in d.hull:
                reach = max(reach, math.hypot(*q))
            for m in d.axes:
                for q, _ in m.ends:
                    reach = max(reach, math.hypot(*q))
        for h in p.hinges:
            reach = max(reach, math.hypot(*project(h)))
    return reach


def _line(p: Point, q: Point, colour: str, width: float, dashed: bool, opacity: float = 1.0) -> str:
    dash = ' stroke-dasharray="4,3"' if dashed else ""
    return (
        f'<line x1="{p[0]:.2f}" y1="{p[1]:.2f}" x2="{q[0]:.2f}" y2="{q[1]:.2f}" stroke="{colour}" '
        f'stroke-width="{width}"{dash} stroke-opacity="{opacity}" stroke-linecap="round"/>'
    )


def _label_end(m: AxisMark) -> Point:
    """Where an axis's letter goes: the solid end; with both solid, the one further right (then up)."""
    (p, sp), (q, sq) = m.ends
    if sp != sq:
        return p if sp else q
    return max(p, q)


def body_svg(b: BoxBody, to_px, hinge: Vector | None = None) -> str:
    """A body: filled hull, hidden edges dashed, visible edges solid, axes in colour, its arm to the hinge, label."""
    colour = COLOURS[b.colour % len(COLOURS)]
    d = drawing(b)
    out = [f'<g class="body" data-body="{escape(b.label or "1")}">']
    hull = [to_px(p) for p in d.hull]
    if len(hull) >= 3:
        pts = " ".join(f"{x:.2f},{y:.2f}" for x, y in hull)
        out.append(
            f'<polygon points="{pts}" fill="{colour}" fill-opacity="0.3" stroke="{colour}" stroke-width="1.6"/>'
        )
    elif len(hull) == 2:  # a rod seen side-on, or any flat body seen edge-on
        out.append(_line(hull[0], hull[1], colour, 6, False, 0.85))
    else:  # a point mass
        out.append(
            f'<circle cx="{hull[0][0]:.2f}" cy="{hull[0][1]:.2f}" r="5" fill="{colour}" fill-opacity="0.6"/>'
        )
    for p, q, visible in sorted(d.edges, key=lambda e: e[2]):  # hidden first, visible on top
        if math.dist(p, q) > 1e-9:
            out.append(
                _line(
                    to_px(p), to_px(q), colour, 1.0 if visible else 0.7, not visible, 1.0 if visible else 0.55
                )
            )
    arms = b.arms if b.arms is not None else (() if hinge is None else (hinge,))
    for h in arms:  # the arms from the centre to the hinges
        out.append(
            _line(to_px(d.centre), to_px(project(h)), colour, 1.4, False).replace(
                "<line", '<line class="arm"', 1
            )
        )
    for m in d.axes:
        ac = AXIS_COLOURS[AXIS_NAMES.index(m.name)]
        c = to_px(m.centre)
        if m.end_on:
            out.append(
                f'<circle cx="{c[0]:.2f}" cy="{c[1]:.2f}" r="6" fill="#fff" stroke="{ac}" stroke-width="1.5"/>'
            )
            out.append(f'<circle cx="{c[0]:.2f}" cy="{c[1]:.2f}" r="1.8" fill="{ac}"/>')
            out.append(
                f'<text x="{c[0] + 7:.2f}" y="{c[1] + 12:.2f}" font-size="10" font-weight="bold" fill="{ac}">{m.name}</text>'
            )
            continue
        for p, solid in m.ends:
            out.append(_line(c, to_px(p), ac, 1.7, not solid))
        lx, ly = to_px(_label_end(m))
        out.append(
            f'<text x="{lx + 3:.2f}" y="{ly - 3:.2f}" font-size="10" font-weight="bold" fill="{ac}">{m.name}</text>'
        )
    cx, cy = to_px(d.centre)
    out.append(f'<circle cx="{cx:.2f}" cy="{cy:.2f}" r="2.2" fill="#222"/>')
    if b.label:  # body 1 up-left of its centre, body 2 down-left: readable when the centres coincide
        dy = -5 if b.colour % 2 == 0 else 14
        out.append(
            f'<text x="{cx - 12:.2f}" y="{cy + dy:.2f}" font-size="11" font-weight="bold" fill="{colour}">{escape(b.label)}</text>'
        )
    out.append("</g>")
    return "".join(out)


def spatial_panel_svg(
    panel: SpatialPanel, x: float, y: float, size: float, scale: float, count: int = 1
) -> str:
    """One panel: the frame of mechanics/figures.panel_svg (no planar bodies), then the boxes, far ones first."""
    ox, oy = x + size / 2, y + size / 2 + 6  # the origin of figures.panel_svg

    def to_px(p: Point) -> Point:
        return (ox + p[0] * scale, oy - p[1] * scale)

    frame = panel_svg(Panel(panel.title, (), (), panel.caption, panel.family), x, y, size, scale, (), count)
    refs = " ".join(panel.refs)
    out = [
        f'<g class="spatial-panel" data-refs="{escape(refs)}"><title>{escape(panel.title)}: {escape(refs)}</title>',
        frame,
    ]
    order = sorted(
        range(len(panel.bodies)), key=lambda i: -panel.bodies[i].centre[1]
    )  # larger Y = further away
    for i in order:
        out.append(body_svg(panel.bodies[i], to_px, panel.hinges[0] if panel.hinges else None))
    for h in panel.hinges:
        hx, hy = to_px(project(h))
        out.append(
            f'<circle class="hinge" cx="{hx:.2f}" cy="{hy:.2f}" r="3.6" fill="#fff" stroke="#000" stroke-width="1.5"/>'
        )
    out.append("</g>")
    return "".join(out)


LEGEND = (
    "solid half: toward the viewer (who looks from -Y) or in the orbital plane; dashed: away; "
    "ring: along the line of sight",
    "bodies: uniform boxes of the same mass and moments, projected on the orbital plane; "
    "(xN): N equilibria draw the same (turns of a body by 180\u00b0 about its axes)",
)


def _legend_svg(x: float, y: float) -> str:
    parts = []
    for k, name in enumerate(AXIS_NAMES):
        cx = x + 26 * k
        parts.append(_line((cx, y - 4), (cx + 14, y - 4), AXIS_COLOURS[k], 2, False))
        parts.append(
            f'<text x="{cx + 16:.1f}" y="{y:.1f}" font-size="10" font-weight="bold" fill="{AXIS_COLOURS[k]}">{name}</text>'
        )
    for k, line in enumerate(LEGEND):
        parts.append(
            f'<text x="{x + 82:.1f}" y="{y + 13 * k:.1f}" font-size="10" fill="#333">{escape(line)}</text>'
        )
    return "".join(parts)


def render_spatial_svg(
    panels: Sequence[SpatialPanel],
    columns: int = 4,
    size: float = 260,
    title: str = "",
    notes: Sequence[str] = (),
    merge: bool = True,
    max_panels: int | None = None,
) -> str:
    """A page of panels (merged when they draw the same picture, at most max_panels) as a standalone SVG document.

    When panels are left out, the document title and the heading say how many are shown of how many.
    """
    items = distinct(panels) if merge else [(p, 1) for p in panels]
    total = len(items)
    if max_panels is not None and total > max_panels:
        items = items[:max_panels]
        title = f"{title} [showing {max_panels} of {total} pictures: max_panels = {max_panels}]"
    columns = max(1, min(columns, max(1, len(items))))
    rows = max(1, math.ceil(len(items) / columns))
    head = 54 + 14 * len(notes) + 6
    width = max(columns * size + 12, 840)  # room for the legend
    height = head + rows * (size + 40) + 8
    scale = 0.40 * size / extent([p for p, _ in items]) if items else 1.0
    out = [
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width:.0f}" height="{height:.0f}" '
        f'viewBox="0 0 {width:.0f} {height:.0f}" font-family="Helvetica, Arial, sans-serif">',
        f"<title>{escape(title)}</title>",
        '<defs><marker id="arrow" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="7" markerHeight="7" '
        'orient="auto-start-reverse"><path d="M 0 0 L 10 5 L 0 10 z" fill="#444"/></marker></defs>',
        f'<rect x="0" y="0" width="{width:.0f}" height="{height:.0f}" fill="#f4f4f4"/>',
        f'<text x="10" y="20" font-size="14" font-weight="bold" fill="#111">{escape(title)}</text>',
        _legend_svg(10, 36),
    ]
    for k, note in enumerate(notes):
        out.append(f'<text x="10" y="{65 + 14 * k}" font-size="11" fill="#8a4b00">{escape(note)}</text>')
    if not items:
        out.append(f'<text x="10" y="{head + 20}" font-size="12" fill="#333">no equilibria to draw</text>')
    for k, (p, n) in enumerate(items):
        r, col = divmod(k, columns)
        out.append(spatial_panel_svg(p, 6 + col * size, head + r * (size + 40), size, scale, n))
    out.append("</svg>")
    return "\n".join(out)


VERDICT_ORDER = ("stable", "linearly_stable", "undetermined", "unstable")

WHICH = {
    "all": lambda v: True,
    "stable": lambda v: v == "stable",
    "not-unstable": lambda v: v != "unstable",
}
"""The equilibria a figure draws, by verdict."""


def chosen(verdicts: Sequence[str], which: str) -> list[int]:
    """Indices of the equilibria to draw, the most stable first (stable, linearly stable, undetermined, unstable)."""
    keep = [k for k, v in enumerate(verdicts) if WHICH[which](v)]
    rank = {v: r for r, v in enumerate(VERDICT_ORDER)}
    return sorted(keep, key=lambda k: (rank.get(verdicts[k], len(rank)), k))


def angles_text(a: dict) -> str:
    """Pitch, yaw, roll of (1.1) in degrees, one decimal."""
    return ", ".join(
        f"{name} {round(math.degrees(a[name]), 1) + 0.0:.1f}\u00b0" for name in ("pitch", "yaw", "roll")
    )


VERDICT_TEXT = {
    "stable": "stable",
    "unstable": "unstable",
    "linearly_stable": "linearly stable",
    "undetermined": "undetermined",
}


def member_panels(families: Sequence, bodies: int, draw) -> tuple[list, int]:
    """A panel for each family (with `.member` and `.dimension`) whose member is given, drawn by
    `draw(matrices, title, caption, refs)`; and how many families have no member."""
    panels, missing = [], 0
    for k, f in enumerate(families):
        mats = sample_matrices(f.member, bodies) if f.member is not None else None
        if mats is None:
            missing += 1
            continue
        caption = ("one member; its equations are in the JSON answer",)
        stability = getattr(f, "stability", None)
        title = f"family ({f.dimension}-parameter)" + (
            f", {stability.verdict}" if stability is not None else ""
        )
        panels.append(draw(mats, title, caption, (f"families/{k}",)))
    return panels, missing


def sample_matrices(sample: Sequence[float], bodies: int) -> list[np.ndarray] | None:
    """Direction-cosine matrices of a family member given flattened: full matrices (9 per body) or rows 2, 3 (6)."""
    v = np.asarray(sample, float)
    if v.size == 9 * bodies:
        return [v[9 * i : 9 * i + 9].reshape(3, 3) for i in range(bodies)]
    if v.size == 6 * bodies:
        out = []
        for i in range(bodies):
            row2, row3 = v[6 * i : 6 * i + 3], v[6 * i + 3 : 6 * i + 6]
            out.append(np.vstack([np.cross(row2, row3), row2, row3]))
        return out
    return None
