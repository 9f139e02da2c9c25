"""POST /v1/atlas: counts of equilibria over a grid of parameters, boundaries refined, bifurcations named.

Also `/v1/atlas/csv` (one row per grid point) and `/v1/atlas/figure` (heat map, SVG or PNG). Every point counted is
kept in the store, so the CSV and the figure of an atlas computed before (say, as a job) come straight from it.
A request whose missing points would take longer than the synchronous budget is answered 413: run it as a job,
where it is spread over the Dask cluster.
"""

from __future__ import annotations

import csv
import io
import time
from fractions import Fraction
from typing import Literal

from fastapi import APIRouter, Depends
from fastapi.responses import Response

from mechanics.atlas.grid import Atlas, compute_atlas
from mechanics.atlas.spec import MARGINS, VERDICTS, AtlasModel, AtlasSpec, PointCount, Sweep
from mechanics.chain.atlas import units as chain_units
from mechanics.models import MODELS
from mechanics.two_body.atlas import PHYSICAL, PHYSICAL_TWO_BODY_ATLAS, units
from schemas.atlas import (
    AtlasFigureRequest,
    AtlasRequest,
    AtlasResponse,
    BifurcationOut,
    BoundaryOut,
    CrossingOut,
    SweepOut,
)
from service.atlas_runner import PointCounter, cluster_client, job_scheduler
from service.atlas_store import PointStore
from service.budget import Budget, UseAJob
from service.cost import atlas_point_seconds, spec_point_seconds
from service.deps import get_point_store, sync_budget
from service.jobs import running_job
from service.progress import current_progress

router = APIRouter(prefix="/v1/atlas", tags=["atlas"])


def spec_of(req: AtlasRequest) -> AtlasSpec:
    source = req.base if req.base is not None else req.chain
    if source is not None:  # every field of the base (or chain) not swept is fixed
        swept = {s.name for s in req.sweep}
        fixed = {k: v for k, v in source.leaves().items() if k not in swept}
        return AtlasSpec(req.model, fixed, tuple(Sweep(s.name, s.start, s.stop, s.steps) for s in req.sweep))
    fixed = dict(req.fixed)
    if req.model == "two-body":
        fixed["coupling_sign"] = Fraction(req.coupling_sign)
    return AtlasSpec(req.model, fixed, tuple(Sweep(s.name, s.start, s.stop, s.steps) for s in req.sweep))


def model_of(spec: AtlasSpec) -> AtlasModel:
    """The model swept: the registered one, or the two-body model in its physical fields (same count, its
    conditions composed with the physical map)."""
    if spec.model == "two-body" and any(k in PHYSICAL for k in (*spec.fixed, *(s.name for s in spec.sweeps))):
        return PHYSICAL_TWO_BODY_ATLAS
    return MODELS[spec.model]


def units_of(model: str, name: str) -> str:
    """The units of a swept parameter: rigid-body moments kg m^2; two-body m_i, n_i dimensionless or physical fields."""
    if model == "chain":
        return chain_units(name)
    return "kg m^2" if model == "rigid-body" else units(name)


class _Uncached(Exception):
    def __init__(self, missing: int):
        self.missing = missing


def estimated_seconds(
    spec: AtlasSpec, refine: int, probe: bool, store: PointStore, margins: bool = False
) -> float:
    """Seconds of solving still to do: missing grid points, then the refinement, walked through the store (with
    `margins`, a point stored without margins is missing)."""
    ends = [v for s in spec.sweeps for v in (s.start, s.stop)]
    per_point = (  # a chain's cost depends on its structure: judged at its points
        spec_point_seconds(spec)
        if spec.model == "chain"
        else atlas_point_seconds(spec.model, [*spec.fixed.values(), *ends])
    )
    missing = sum(
        r is None for r in store.get_many(spec.model, [spec.params(i) for i in spec.indices()], margins)
    )
    if missing:
        return (missing + refine) * per_point

    def cached_only(batch, on_done) -> list[PointCount]:
        found = store.get_many(spec.model, batch, margins)
        absent = sum(r is None for r in found)
        if absent:
            raise _Uncached(absent)
        return found  # type: ignore[return-value]

    try:
        compute_atlas(model_of(spec), spec, cached_only, refine, probe=probe)
    except _Uncached as exc:
        return exc.missing * refine * per_point
    return 0.0


def wants_margins(req: AtlasRequest) -> bool:
    """The request maps margins (its `margins`, or a figure showing one): no point may then come without them."""
    return req.margins or getattr(req, "show", None) in MARGINS


def run(req: AtlasRequest, store: PointStore, budget: Budget) -> tuple[Atlas, PointCounter]:
    """The atlas of a request: budget checked, points from the store, the rest inline or (in a job) on Dask."""
    spec = spec_of(req)
    margins = wants_margins(req)
    budget.require(
        estimated_seconds(spec, req.refine, req.probe, store, margins), f"an atlas of {spec.size} points"
    )
    address = job_scheduler() if running_job() is not None else None
    with cluster_client(address) as client:
        counter = PointCounter(spec.model, store, client, margins)
        atlas = compute_atlas(
            model_of(spec), spec, counter, req.refine, progress=within(budget, spec), probe=req.probe
        )
    return atlas, counter


def within(budget: Budget, spec: AtlasSpec):
    """The progress callback of a synchronous atlas that outgrows its budget (the estimate cannot foresee the
    refinement): it stops with 413 at the next point. Every point counted so far is stored, so the job it is
    told to submit starts from them."""
    report = current_progress()
    if budget.unlimited:
        return report
    start = time.monotonic()

    def progress(fraction: float) -> None:
        report(fraction)
        elapsed = time.monotonic() - start
        if elapsed > budget.seconds and fraction < 1.0:
            raise UseAJob(
                f"an atlas of {spec.size} points ran past the synchronous budget of {budget.seconds:.3g} s "
                f"({100 * fraction:.0f}% done; the points counted are kept and a job starts from them)",
                elapsed / max(fraction, 1e-3),
                budget.seconds,
            )

    return progress


def _point_out(spec: AtlasSpec, values, result: PointCount, margins: bool = False) -> dict:
    d: dict[str, object] = {name: float(values[name]) for name in (s.name for s in spec.sweeps)}
    d["exact"] = {name: str(values[name]) for name in (s.name for s in spec.sweeps)}
    d.update(result.to_dict())
    d.pop("seconds")
    if not margins:
        d.pop("margins")
    return d


BOUNDARY_KINDS: dict[str, Literal["change", "point"]] = {"change": "change", "point": "point"}
"""The library's boundary kinds as the answer names them (the same words)."""


def response_of(req: AtlasRequest, atlas: Atlas, counter: PointCounter) -> AtlasResponse:
    spec = atlas.spec
    boundaries: list[BoundaryOut] = []
    bifurcations: dict[str, BifurcationOut] = {}
    for b in atlas.boundaries:
        boundaries.append(
            BoundaryOut(
                kind=BOUNDARY_KINDS[b.kind],
                axis=b.axis,
                at={k: str(v) for k, v in b.at.items()},
                interval=[str(b.interval[0]), str(b.interval[1])],
                interval_approx=[float(b.interval[0]), float(b.interval[1])],
                counts=[b.counts[0].count, b.counts[1].count],
                complex_counts=[b.counts[0].complex_count, b.counts[1].complex_count],
                families=[b.counts[0].families, b.counts[1].families],
                crossings=[
                    CrossingOut(name=c.name, source=c.source, value=c.value, approx=c.approx)
                    for c in b.crossings
                ],
                solves=b.solves,
            )
        )
        for c in b.crossings:
            entry = bifurcations.setdefault(
                c.name, BifurcationOut(name=c.name, source=c.source, values=[], approx=[])
            )
            if (c.value, b.axis) not in zip(entry.values, entry.axes):
                entry.values.append(c.value)
                entry.approx.append(c.approx)
                entry.axes.append(b.axis)
    incomplete = sum(not p.result.complete for p in atlas.points)
    notes = []
    if incomplete:
        notes.append(
            f"{incomplete} grid points are not proven complete (families or colliding solutions there)"
        )
    unexplained = sum(not b.crossings for b in boundaries)
    if unexplained:
        notes.append(
            f"{unexplained} boundaries match none of the closed-form conditions of the papers: bifurcations of the "
            "general (non-aligned) equilibria, located to the interval given"
        )
    if req.refine == 0 and boundaries:
        notes.append("refine = 0: boundaries are the grid edges themselves")
    return AtlasResponse(
        model=spec.model,
        fixed={k: str(v) for k, v in spec.fixed.items()},
        sweep=[
            SweepOut(name=s.name, units=units_of(spec.model, s.name), values=[str(v) for v in s.values()])
            for s in spec.sweeps
        ],
        shape=list(spec.shape),
        points=[_point_out(spec, p.values, p.result, req.margins) for p in atlas.points],
        boundaries=boundaries,
        bifurcations=list(bifurcations.values()),
        unexplained_boundaries=unexplained,
        complete=incomplete == 0,
        computed=counter.computed,
        cached=counter.cached,
        notes=notes,
        seconds=round(atlas.seconds, 3),
    )


@router.post("", response_model=AtlasResponse, summary="Counts of equilibria over a parameter grid")
def atlas(
    req: AtlasRequest, store: PointStore = Depends(get_point_store), budget: Budget = Depends(sync_budget)
) -> AtlasResponse:
    """Every grid point counted (real equilibria, per verdict, per alignment case); boundaries bisected and named."""
    return response_of(req, *run(req, store, budget))


def _margin_cells(r: PointCount) -> list[float | str]:
    """lo, hi of each margin (empty where the point has none)."""
    m = r.margins or {}
    blank: list[float | str] = ["", ""]
    return [x for name in MARGINS for x in (m.get(name) or blank)]


def csv_text(atlas: Atlas, margins: bool = False) -> str:
    """One row per grid point: swept values (decimal and exact), the counts, verdicts, families, exclusion; with
    `margins` the lo and hi of each margin (MARGINS) after them."""
    names = [s.name for s in atlas.spec.sweeps]
    out = io.StringIO()
    w = csv.writer(out, lineterminator="\n")
    extra = [f"{m}_{end}" for m in MARGINS for end in ("lo", "hi")] if margins else []
    w.writerow(
        names
        + [f"{n}_exact" for n in names]
        + ["count", "complete", "families", *VERDICTS, "excluded", *extra]
    )
    for p in atlas.points:
        r = p.result
        w.writerow(
            [float(p.values[n]) for n in names]
            + [str(p.values[n]) for n in names]
            + [
                r.count,
                str(r.complete).lower(),
                r.families,
                *(r.by_verdict.get(v, 0) for v in VERDICTS),
                r.excluded or "",
            ]
            + (_margin_cells(r) if margins else [])
        )
    return out.getvalue()


@router.post(
    "/csv",
    response_class=Response,
    summary="The atlas as CSV",
    responses={200: {"content": {"text/csv": {}}, "description": "one row per grid point"}},
)
def atlas_csv(
    req: AtlasRequest, store: PointStore = Depends(get_point_store), budget: Budget = Depends(sync_budget)
) -> Response:
    atlas_, _ = run(req, store, budget)
    return Response(content=csv_text(atlas_, req.margins), media_type="text/csv")


@router.post(
    "/figure",
    response_class=Response,
    summary="The atlas as a heat map with the bifurcation curves (SVG or PNG)",
    responses={200: {"content": {"image/svg+xml": {}, "image/png": {}}, "description": "the picture"}},
)
def atlas_figure(
    req: AtlasFigureRequest,
    store: PointStore = Depends(get_point_store),
    budget: Budget = Depends(sync_budget),
) -> Response:
    from mechanics.drawing.atlas import render

    start = time.perf_counter()
    atlas_, _ = run(req, store, budget)
    data = render(atlas_, req.show, req.format)
    media = "image/png" if req.format == "png" else "image/svg+xml"
    return Response(
        content=data, media_type=media, headers={"X-Orbeq-Seconds": f"{time.perf_counter() - start:.3f}"}
    )
