"""``hydrajax reproduce``: writes the report; accepts tuned gain files; one-line errors."""

import pytest

from hydrajax import cli, gains_io


# slow: the whole 3-controller comparison through the CLI (270 s); the library path is covered
# by test_reproduce.py
@pytest.mark.slow
def test_reproduce_writes_tables_and_figures(capsys, tmp_path):
    g = tmp_path / "eabc.yaml"
    gains_io.save_gains(g, gains_io.load_preset("paper_literal", "eabc"))
    out = tmp_path / "report"
    code = cli.main(["reproduce", "--out", str(out), "--duration-s", "2", "--gains", str(g)])
    stdout, err = capsys.readouterr()
    assert code == 0 and "by sine M_e" in stdout
    # The paper-literal EABC saturates all the time (README): unhealthy, said once on
    # stderr and per run in diagnostics.md.
    warnings = [line for line in err.splitlines() if line.startswith("hydrajax: warning:")]
    assert len(warnings) == 1 and "EABC" in warnings[0] and "saturated" in warnings[0]
    diagnostics = (out / "diagnostics.md").read_text()
    assert "UNHEALTHY: error RMS" in diagnostics and "command saturated 100 %" in diagnostics
    for name in ("table3.md", "table4.md", "metrics.csv", "tracking_sine.png"):
        assert (out / name).stat().st_size > 0
    text = (out / "table4.md").read_text()
    assert "nan" not in text.lower()  # undefined indices print as n/a, divergence as text
    assert "eabc.yaml" in text  # the tuned file is credited in the title


def test_reproduce_rejects_bad_gain_file(capsys, tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("schema: hydrajax.gains/v0\n")
    code = cli.main(["reproduce", "--out", str(tmp_path / "o"), "--gains", str(bad)])
    _, err = capsys.readouterr()
    assert code == 2 and err.startswith("hydrajax: error:") and err.count("\n") == 1
