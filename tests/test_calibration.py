"""ck calibration: recovery of a known ck, auto_ck and its data file, the command."""

import argparse
import json
import math

import numpy as np
import pytest

from ehdcollide.studies.calibration import (CK_MAX, CK_MIN, auto_ck, calibrate, ck_argument,
                                    lat_restitution, load_calibration, write_calibration)
from ehdcollide.io.params import InputError

St = np.array([3.0, 5.0, 10.0, 30.0, 3.0, 5.0, 10.0, 30.0])
eps = np.array([1e-4] * 4 + [1e-2] * 4)


def test_recovers_a_known_constant_ck():
    e_ref = lat_restitution(St, eps, 0.15)
    r = calibrate(St, eps, e_ref, loo=False)
    assert r["constant"]["ck"] == pytest.approx(0.15, abs=2e-3)
    assert r["constant"]["rms"] < 1e-4
    for p in r["points"]:
        if p["e_ref"] > 1e-3:
            assert p["ck_best"] == pytest.approx(0.15, abs=1e-3)
        else:  # St = 3, eps = 1e-4 sticks: no single ck reproduces it
            assert p["ck_best"] is None and "sticks" in p["ck_best_note"]
    # ck = 0.25 is then measurably off, and over-predicts (larger ck, livelier rebound)
    assert r["paper_ck"]["rms"] > 0.01 and r["paper_ck"]["mean"] > 0


def test_recovers_a_ck_that_varies_and_prefers_the_fit():
    ck_true = np.clip(0.3 - 0.05 * np.log(St), CK_MIN, CK_MAX)
    e_ref = lat_restitution(St, eps, ck_true)
    r = calibrate(St, eps, e_ref, loo=True, forms=("linear",))
    assert r["choice"] == "fitted" and r["fitted"]["name"] == "linear"
    assert r["fitted"]["loo_rms"] < r["constant"]["loo_rms"]
    assert r["fitted"]["rms"] < 2e-3
    c = r["fitted"]["c"]
    assert c[1] == pytest.approx(-0.05, abs=0.01) and abs(c[2]) < 0.01


def test_stick_points_have_no_best_ck():
    St2, eps2 = np.array([0.5, 10.0]), np.array([1e-5, 1e-3])
    r = calibrate(St2, eps2, np.array([0.0, float(lat_restitution(10.0, 1e-3, 0.2))]), loo=False)
    assert r["points"][0]["ck_best"] is None and "sticks" in r["points"][0]["ck_best_note"]
    assert r["points"][1]["ck_best"] == pytest.approx(0.2, abs=1e-3)


def test_calibrate_input_errors():
    with pytest.raises(InputError, match="two points"):
        calibrate([1.0], [1e-3], [0.1])
    with pytest.raises(InputError, match="finite"):
        calibrate([1.0, 2.0], [1e-3, 1e-3], [0.1, np.nan])
    with pytest.raises(InputError, match="forms"):
        calibrate([1.0, 2.0], [1e-3, 1e-3], [0.1, 0.2], forms=("cubic",))


def test_shipped_calibration_file():
    data = load_calibration()
    assert data["generated"]["reference_model"] == "ehd" and data["choice"] in ("constant", "fitted")
    assert len(data["points"]) >= 20 and len(data["generated"]["grid"]["St"]) >= 5
    # the numbers in the file are what the LAT kernel gives now
    pts = data["points"]
    S = np.array([p["St"] for p in pts])
    E = np.array([p["eps"] for p in pts])
    e_ref = np.array([p["e_ref"] for p in pts])
    e25 = lat_restitution(S, E, 0.25)
    np.testing.assert_allclose(e25, [p["e_lat_paper_ck"] for p in pts], atol=1e-9)
    assert data["paper_ck"]["rms"] == pytest.approx(np.sqrt(np.mean((e25 - e_ref) ** 2)), rel=1e-9)
    ck = np.array([auto_ck(s, e) for s, e in zip(S, E)])
    if data["choice"] == "fitted":
        np.testing.assert_allclose(ck, [p["ck_fitted"] for p in pts], atol=1e-12)
    e_auto = lat_restitution(S, E, ck)
    chosen = data["fitted"] if data["choice"] == "fitted" else data["constant"]
    assert np.sqrt(np.mean((e_auto - e_ref) ** 2)) == pytest.approx(chosen["rms"], rel=1e-6)
    # auto beats the paper's constant on its own grid
    assert chosen["rms"] < data["paper_ck"]["rms"]


def test_auto_ck_range_and_errors():
    for s, e in ((0.01, 1e-9), (1e4, 10.0), (5.0, 1e-2)):
        assert CK_MIN <= auto_ck(s, e) <= CK_MAX
    # outside the grid it is clamped to the grid's edge
    assert auto_ck(1e4, 1e-2) == auto_ck(100.0, 1e-2)
    with pytest.raises(InputError, match="St"):
        auto_ck(-1.0, 1e-3)
    with pytest.raises(InputError, match="eps"):
        auto_ck(1.0, math.nan)


def test_write_and_load_round_trip(tmp_path):
    e_ref = lat_restitution(St, eps, 0.2)
    r = calibrate(St, eps, e_ref, loo=False, forms=("linear",))
    path = tmp_path / "ck.json"
    write_calibration(r, path, provenance={"command": "test"})
    data = json.loads(path.read_text())
    assert data["generated"]["command"] == "test" and "date" in data["generated"]
    assert auto_ck(5.0, 1e-3, path=str(path)) == pytest.approx(0.2, abs=0.02)
    with pytest.raises(InputError, match="no calibration file"):
        load_calibration(str(tmp_path / "missing.json"))


def test_ck_argument():
    assert ck_argument("auto") == "auto" and ck_argument("0.3") == 0.3
    for bad in ("0", "0.6", "x", "nan"):
        with pytest.raises(argparse.ArgumentTypeError):
            ck_argument(bad)


def test_calibrate_command_tiny_grid(capsys, tmp_path):
    """Against the Wells model (~0.6 s a point) on two points, in this process."""
    from ehdcollide.cli import main

    out = tmp_path / "ck.json"
    code = main(["calibrate", "--against", "wells", "--St", "5,10", "--eps", "1e-2", "--workers", "1",
                 "--no-loo", "--write", str(out), "--json", "--quiet"])
    d = json.loads(capsys.readouterr().out)
    assert code == 0 and len(d["points"]) == 2 and d["generated"]["reference_model"] == "wells"
    assert d["generated"]["grid"]["St"] == [5.0, 10.0]
    saved = json.loads(out.read_text())
    assert saved["constant"]["ck"] == d["constant"]["ck"] and CK_MIN <= d["constant"]["ck"] <= CK_MAX
    # the per-point ck reproduces the reference restitution
    for p in d["points"]:
        if p["ck_best"] is not None:
            assert float(lat_restitution(p["St"], p["eps"], p["ck_best"])) == pytest.approx(p["e_ref"], abs=1e-5)
    code = main(["calibrate", "--against", "lat"])
    assert code == 2 and "--against" in capsys.readouterr().err


def test_map_with_ck_auto(tmp_path):
    from ehdcollide.studies.sweep import SweepSpec, run_map

    ds = run_map(SweepSpec("lat", [2.0, 20.0], [1e-4, 1e-2], {"ck": "auto"}), tmp_path / "a.nc",
                 progress="none").dataset
    for i, s in enumerate([2.0, 20.0]):
        for j, e in enumerate([1e-4, 1e-2]):
            assert ds["ck"].values[i, j] == auto_ck(s, e)
            assert ds["restitution"].values[i, j] == float(lat_restitution(s, e, auto_ck(s, e)))
    assert ds.attrs["option_ck"] == "auto"
