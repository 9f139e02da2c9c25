import io
import json

from service.cli import call


def test_call_unknown_path_exits_one(tmp_path):
    f = tmp_path / "body.json"
    f.write_text("{}")
    out = io.StringIO()
    assert call("/v1/no-such-model", str(f), out=out) == 1
    assert "detail" in json.loads(out.getvalue())


def test_call_rejects_unreadable_json(tmp_path):
    f = tmp_path / "body.json"
    f.write_text("{not json")
    out = io.StringIO()
    assert call("/v1/two-body/equilibria", str(f), out=out) == 1
