"""Experiments: `teamplay reproduce` trains, evaluates and writes every table and figure."""

from __future__ import annotations

import math

from teamplay.cli.main import main


def _cli(capsys, *args):
    code = main(list(args))
    out = capsys.readouterr()
    return code, out.out, out.err


def test_reproduce_writes_the_report_with_every_table_and_figure(tmp_path, capsys):
    out = tmp_path / "rep"
    code, text, _ = _cli(
        capsys,
        "reproduce",
        "--out",
        str(out),
        "--matches",
        "2",
        "--train-matches",
        "2",
        "--duration",
        "8",
        "--workers",
        "1",
        "--quiet",
    )
    assert code == 0, text
    report = (out / "report.md").read_text()
    for name in ("SchemaNewHetero", "AIKHomoG", "RIYTeam", "MarketTeam", "MarketQL"):
        assert f"| {name} | 2 |" in report
    assert "95% CI" in report and "Fig. 6" in report
    for name in ("learning-curve.png", "opponent-cells.png", "opponent-cells.csv"):
        assert (out / name).exists()
    shares = [
        float(v)
        for row in (out / "opponent-cells.csv").read_text().splitlines()[1:]
        for v in row.split(",")[1:]
    ]
    assert len(shares) == 12 and math.isclose(sum(shares), 100.0, abs_tol=0.01)
    assert (out / "models" / "market-ql.npz").exists()


def test_wilson_interval_matches_known_values():
    from teamplay.apps.report import wilson

    low, high = wilson(60, 90)
    assert math.isclose(low, 0.5642, abs_tol=1e-4) and math.isclose(high, 0.7555, abs_tol=1e-4)
    assert wilson(0, 10)[0] == 0.0 and wilson(10, 10)[1] == 1.0


def test_reproduce_with_the_shipped_models_skips_training(tmp_path, capsys):
    out = tmp_path / "shipped"
    code, text, _ = _cli(
        capsys,
        "reproduce",
        "--out",
        str(out),
        "--matches",
        "2",
        "--duration",
        "8",
        "--workers",
        "1",
        "--shipped-models",
        "--quiet",
    )
    assert code == 0, text
    report = (out / "report.md").read_text()
    assert "shipped with teamplay" in report and "--shipped-models" in report
    assert "| 6 | 50 |" in report  # the shipped model's own training record: six epochs
    assert not (out / "models").exists()
