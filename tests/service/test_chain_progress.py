"""A chain answer's progress covers its judging, not only its solve (session 27: four free bodies as a job stood at
99 % for the 12 s of their verdicts; a job's progress is also where it is cancelled)."""

from __future__ import annotations

import pytest

from schemas.chain import ChainRequest
from service.budget import Budget
from service.pipelines.chain import SOLVE_SHARE, answer
from service.progress import reporting_to

CUBE_BUS_AND_BOOM = {  # every family judged at its member (the directions engine)
    "bodies": [
        {"mass": 1000, "inertia": {"A": 400, "B": 400, "C": 400}, "next": ["1/2", "1/3", "1/2"]},
        {"mass": 10, "inertia": {"A": "1/2", "B": 40, "C": 40}, "prev": [-2, 0, 0]},
    ]
}
TWO_RODS = {  # equilibria judged once per orbit
    "bodies": [
        {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "next": [1, 0, 0]},
        {"mass": 1, "inertia": {"A": 1, "B": 2, "C": 2}, "prev": [-1, 0, 0]},
    ],
    "planar": True,
}


@pytest.mark.parametrize("body", [CUBE_BUS_AND_BOOM, TWO_RODS], ids=["families", "equilibria"])
def test_the_judging_reports_its_progress(body):
    told: list[float] = []
    with reporting_to(told.append):
        out = answer(ChainRequest.model_validate(body), Budget(float("inf")))
    assert told == sorted(told) and 0 <= told[0] and told[-1] == pytest.approx(1.0)
    judging = [f for f in told if f > SOLVE_SHARE]
    if out.families:  # one report per orbit of families judged at a member (at most 4 in an orbit)
        assert len(out.families) == 24 and len(judging) >= 24 / 4
    else:  # one per orbit: 16 equilibria, at least 2 orbits
        assert len(out.equilibria) == 16 and len(judging) >= 2
