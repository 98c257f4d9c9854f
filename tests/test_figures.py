"""Smoke test of `ehd figures` at the coarsest resolution."""

import json

from ehdcollide.cli import main


def test_figures_smoke(tmp_path, capsys):
    assert main(["figures", "--out", str(tmp_path), "--smoke", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for n in range(2, 9):
        for ext in ("png", "svg"):
            assert (tmp_path / f"figure{n}.{ext}").stat().st_size > 5_000
    assert len(out["claims"]) == 6 and all(isinstance(c["holds"], bool) for c in out["claims"])
    md = (tmp_path / "figures.md").read_text()
    assert "figure6.png" in md and md.count("| ") > 6
    saved = json.loads((tmp_path / "claims.json").read_text())
    assert saved["critical"]["St_c"][0] > saved["critical"]["St_c"][1] > 0  # St_c falls with eps
