"""Every operation on /docs says what it does in a sentence, not a word (issue 18)."""

from service.app import create_app


def test_every_operation_has_a_summary_of_several_words():
    spec = create_app().openapi()
    short = [
        f"{method.upper()} {path}: {op.get('summary')!r}"
        for path, ops in spec["paths"].items()
        for method, op in ops.items()
        if len((op.get("summary") or "").split()) < 3
    ]
    assert not short, short
