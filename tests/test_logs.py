"""hydrajax.logs: the rig-log CSV format, round trip and one-line errors naming the row."""

from __future__ import annotations

import numpy as np
import pytest

from hydrajax import logs

HEADER = "t_s,u_ma,x_p_m,p1s_pa,p2s_pa,force_n"


def sample_log(n=5, force=True):
    t = np.arange(n) * 0.01
    return logs.Log(
        t_s=t,
        u_ma=np.linspace(-9.5, 9.5, n),
        x_p_m=1e-4 * np.sin(t) + 1e-17,
        p1s_pa=7.5e6 + np.arange(n) * 1234.5678,
        p2s_pa=7.5e6 - np.arange(n) / 3.0,
        force_n=np.cos(t) * 4000.0 if force else None,
    )


def test_round_trip_is_exact(tmp_path):
    path = tmp_path / "run.csv"
    log = sample_log()
    logs.write_log(path, log)
    back = logs.read_log(path)
    assert path.read_text().splitlines()[0] == HEADER
    for name in logs.COLUMNS:
        # repr of a float64 parses back to the same float: exact equality.
        np.testing.assert_array_equal(getattr(back, name), getattr(log, name), err_msg=name)
    assert back.source == str(path)


def test_force_is_optional_and_columns_may_come_in_any_order():
    text = "u_ma,t_s,p2s_pa,p1s_pa,x_p_m\n1,0,2,3,4\n-1,0.01,2,3,4\n"
    log = logs.parse_log(text)
    assert log.force_n is None
    np.testing.assert_array_equal(log.u_ma, [1.0, -1.0])  # exact: small integers
    np.testing.assert_array_equal(log.t_s, [0.0, 0.01])


def rows(*lines, header=HEADER):
    return "\n".join([header, *lines]) + "\n"


GOOD = "0,0,0,1,1,0"
BAD_LOGS = {
    "missing column": (rows(GOOD, header="t_s,u_ma,x_p_m,p1s_pa"), "line 1: missing column p2s_pa"),
    "unknown column": (
        rows(GOOD, header="t_s,u_ma,x_p_m,p1s_pa,p2s_pa,forc_n"),
        "did you mean 'force_n'",
    ),
    "repeated column": (rows(GOOD, header="t_s,u_ma,x_p_m,p1s_pa,p2s_pa,t_s"), "appears twice"),
    "non-numeric": (rows(GOOD, "0.01,0,abc,1,1,0"), "line 3: column x_p_m: 'abc' is not a number"),
    "nan": (rows(GOOD, "0.01,0,0,nan,1,0"), "line 3: column p1s_pa: NaN"),
    "empty cell": (rows(GOOD, "0.01,0,0,1,,0"), "line 3: column p2s_pa: empty cell"),
    "empty row": (rows(GOOD, "", "0.02,0,0,1,1,0"), "line 3: empty row"),
    "short row": (rows(GOOD, "0.01,0,0"), "line 3: 3 cells"),
    "one row": (rows(GOOD), "1 data row(s)"),
    "empty file": ("", "empty file"),
    "time decreasing": (rows(GOOD, "0.01,0,0,1,1,0", "0.005,0,0,1,1,0"), "line 4: column t_s"),
    "skipped sample": (
        rows(GOOD, "0.01,0,0,1,1,0", "0.03,0,0,1,1,0"),
        "line 4: column t_s: step 0.02 s",
    ),
    "command over limit": (rows(GOOD, "0.01,10.5,0,1,1,0"), "line 3: column u_ma: 10.5 mA"),
}


@pytest.mark.parametrize(("text", "expected"), BAD_LOGS.values(), ids=BAD_LOGS.keys())
def test_bad_logs_are_one_line_naming_the_row(tmp_path, text, expected):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(logs.LogError) as err:
        logs.read_log(path)
    message = str(err.value)
    assert "\n" not in message and message.startswith(str(path)), message
    assert expected in message, message
    assert isinstance(err.value, ValueError)


def test_period_and_limit_are_the_rigs():
    text = rows("0,12,0,1,1,0", "0.02,12,0,1,1,0")
    # A 20 ms rig with a 15 mA valve accepts what the default (10 ms, 10 mA) refuses.
    log = logs.parse_log(text, ts_s=0.02, u_max_ma=15.0)
    assert log.t_s.shape == (2,)
    with pytest.raises(logs.LogError, match="sampling period 0.01 s"):
        logs.parse_log(text, u_max_ma=15.0)


def test_time_rounded_to_microseconds_passes():
    # A log printed with 6 decimals of a second: steps of 0.01 +- 1e-6 s (1e-4 Ts).
    lines = [f"{k * 0.01 + (1e-6 if k % 2 else 0.0):.6f},0,0,1,1,0" for k in range(4)]
    assert logs.parse_log(rows(*lines)).t_s.shape == (4,)


def test_missing_file_is_a_log_error(tmp_path):
    with pytest.raises(logs.LogError, match="cannot read log"):
        logs.read_log(tmp_path / "nope.csv")
