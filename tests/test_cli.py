"""The ehd command: JSON keys, files, and one-line errors with exit code 2."""

import json
import subprocess
import sys

import pytest

from ehdcollide.cli import main

KEYS = {"model", "St", "eps", "restitution", "restitution_at_S0", "rebound", "escaped",
        "max_deformation", "min_gap"}


def run(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_json_dimensionless(capsys):
    code, out, _ = run(capsys, "collide", "--model", "lat", "--St", "5", "--eps", "0.01", "--json")
    d = json.loads(out)
    assert code == 0 and KEYS | {"ck"} <= d.keys()
    assert d["ck"] == 0.25 and d["rebound"] is True and 0.3 < d["restitution"] < 0.45


def test_json_physical(capsys):
    code, out, _ = run(capsys, "collide", "--material", "glass", "--fluid", "water", "--radius", "1mm",
                       "--velocity", "0.05m/s", "--gap", "10um", "--wall", "--json")
    d = json.loads(out)
    assert code == 0 and KEYS <= d.keys() and "si" in d
    assert d["si"]["separating_velocity_m_s"] == pytest.approx(d["restitution"] * 0.05)


def test_readable_and_files(capsys, tmp_path):
    csv, png = tmp_path / "h.csv", tmp_path / "h.png"
    code, out, _ = run(capsys, "collide", "--St", "5", "--eps", "0.01", "--csv", str(csv), "--plot", str(png))
    assert code == 0 and "restitution" in out
    lines = csv.read_text().splitlines()
    assert lines[0].startswith("# ehdcollide") and lines[2].startswith("t [S0/v0],S [S0],v [v0]")
    assert png.stat().st_size > 10_000


@pytest.mark.parametrize("args,word", [
    (["--St", "0", "--eps", "0.01"], "St"),
    (["--St", "-3", "--eps", "0.01"], "St"),
    (["--St", "nan", "--eps", "0.01"], "St"),
    (["--St", "5", "--eps", "0"], "eps"),
    (["--St", "5", "--eps", "inf"], "eps"),
    (["--St", "5", "--eps", "0.01", "--ck", "0.7"], "ck"),
    (["--St", "5", "--eps", "0.01", "--ck", "0"], "ck"),
    (["--model", "nope", "--St", "5", "--eps", "0.01"], "model"),
    (["--material", "cheese", "--radius", "1mm", "--velocity", "1m/s", "--gap", "1um"], "material"),
    (["--material", "glass", "--fluid", "honey", "--radius", "1mm", "--velocity", "1m/s", "--gap", "1um"], "fluid"),
    (["--material", "glass", "--nu", "0.5", "--radius", "1mm", "--velocity", "1m/s", "--gap", "1um"], "nu"),
    (["--material", "glass", "--nu", "-1.2", "--radius", "1mm", "--velocity", "1m/s", "--gap", "1um"], "nu"),
    (["--material", "glass", "--radius=-1mm", "--velocity", "1m/s", "--gap", "1um"], "radius"),
    (["--material", "glass", "--radius", "0mm", "--velocity", "1m/s", "--gap", "1um"], "radius"),
    (["--material", "glass", "--radius", "1mm", "--velocity", "nan", "--gap", "1um"], "velocity"),
    (["--material", "glass", "--radius", "1mm", "--velocity", "1m/s", "--gap", "1 kg"], "gap"),
    (["--material", "glass", "--radius", "1mmm", "--velocity", "1m/s", "--gap", "1um"], "radius"),
    (["--material", "glass", "--E", "-3GPa", "--radius", "1mm", "--velocity", "1m/s", "--gap", "1um"], "E"),
])
def test_bad_input_is_one_line_exit_2(capsys, args, word):
    code, out, err = run(capsys, "collide", *args)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1 and word in err and "Traceback" not in err


def test_console_script_runs():
    proc = subprocess.run([sys.executable, "-m", "ehdcollide.cli", "collide", "--St", "nan", "--eps", "1"],
                          capture_output=True, text=True)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1


def test_model_warnings_reach_the_json_not_stderr(capsys):
    # A deliberately coarse ehd grid is flagged as under-resolved.
    code, out, err = run(capsys, "collide", "--model", "ehd", "--St", "5", "--eps", "0.01",
                         "--set", "n_grid=60", "--set", "rtol=1e-3", "--json")
    d = json.loads(out)
    assert code == 0 and err == ""
    assert d["status"] != "ok" and any("under-resolved" in w for w in d["warnings"])
