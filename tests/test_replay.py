"""Replay and calibration on recorded missions: the real Slocum recording and synthetic ones the FMU flew."""

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from harness.calibrate import DEFAULT_FIT, CalibrationError, calibrate
from harness.recordings import RecordingError, load_recording, write_csv
from harness.replay import SLOCUM, Replayer

REPO = Path(__file__).resolve().parent.parent
AMADEUS = REPO / "recordings" / "amadeus-2014-204-05-000.[de]bd"
COLUMNS = "time,depth,pitch,ballast_pumped,battery_position"


def harness(*args, cwd=REPO):
    return subprocess.run([sys.executable, "-m", "harness", *map(str, args)], cwd=cwd, capture_output=True, text=True)


@pytest.fixture(scope="module")
def amadeus(fmu):
    if not (REPO / "recordings" / "amadeus-2014-204-05-000.ebd").exists():
        pytest.fail("the sample recording is missing: run ./setup.sh (it fetches it through pip)")
    return load_recording(AMADEUS)


def test_the_slocum_recording_is_read_in_si_units(amadeus):
    r = amadeus
    assert len(r.time) > 800 and r.time[0] == 0 and 4000 < r.time[-1] < 4400
    assert 40 < r.depth.max() < 42
    assert 230e-6 < r.ballast_pumped.max() < 240e-6 and -240e-6 < r.ballast_pumped.min() < -225e-6  # m3
    assert 0.02 < r.battery_position.max() < 0.026  # about 1 inch
    assert 1023 < r.density.min() < r.density.max() < 1026  # TEOS-10 from the CTD
    glides = r.glides()
    assert 400 < glides.sum() < 700 and np.all(r.depth[glides] > 6) and np.all(r.depth[glides] < 35)


def test_replay_writes_recorded_and_simulated_series_and_the_rms_table(amadeus, tmp_path):
    out = tmp_path / "replay"
    run = harness("replay", AMADEUS, "--output-dir", out)
    assert run.returncode == 0, run.stderr
    assert "glides" in run.stdout and "cm/s" in run.stdout
    table = np.genfromtxt(out / "replay.csv", delimiter=",", names=True)
    for name in ("time", "depth_recorded", "depth", "pitch_recorded", "pitch"):
        assert name in table.dtype.names
    assert len(table) == len(amadeus.time) and table["time"][0] == 0
    np.testing.assert_allclose(table["depth_recorded"], amadeus.depth, rtol=1e-9)
    assert table["depth"][0] == table["depth_recorded"][0] and table["pitch"][0] == table["pitch_recorded"][0]
    rms = (out / "rms.csv").read_text().splitlines()
    assert rms[0].startswith("glides,samples") and len(rms) == 4
    assert (out / "replay.png").stat().st_size > 10000


def synthetic(rec, truth):
    """The recording's inputs, with the depth and pitch the FMU flew with the parameters `truth`."""
    replayer = Replayer()
    try:
        flown = replayer.fly(rec, truth)
    finally:
        replayer.close()
    return replace(rec, source="synthetic", depth=flown["z"], pitch=flown["theta"])


def test_calibration_recovers_the_parameters_of_a_recording_the_fmu_flew(amadeus, tmp_path):
    truth = dict(neutral_mass=0.85, K_D0=6.5, K_alpha=250.0, K_M=25.0, z_CB_h=0.0055, x_CB_h=-0.007,
                 battery_mass=10.0, hull_compressibility=2e-9)
    assert set(truth) == set(DEFAULT_FIT)
    path = tmp_path / "synthetic.csv"
    write_csv(path, synthetic(amadeus, truth))
    rec = load_recording(path)  # through the CSV reader, in Slocum units
    fitted, report = calibrate(rec)  # from the documented shallow Slocum
    for name, value in truth.items():
        assert abs(fitted[name] - value) < 1e-3 * abs(value), (name, fitted[name], value, SLOCUM[name])
        assert report["fitted"][name]["standard_error"] < 1e-3 * abs(value)
    assert report["depth_rate_rms"] < 1e-5 and report["pitch_rms"] < 1e-5


def test_calibrate_writes_a_parameter_file_that_fly_trim_and_replay_take(amadeus, tmp_path):
    params = tmp_path / "slocum.json"
    run = harness("calibrate", AMADEUS, "--fit", "neutral_mass,K_D0", "--train", "0:2000", "--output", params)
    assert run.returncode == 0, run.stderr
    data = json.loads(params.read_text())
    assert data["neutral_mass"] == data["fit"]["fitted"]["neutral_mass"]["value"]
    assert data["fit"]["fitted"]["K_D0"]["standard_error"] > 0 and data["fit"]["train"] == [0.0, 2000.0]
    assert harness("trim", "--ballast-mass", "1.2", "--params", params).returncode == 0
    fly = harness("fly", "--params", params, "--scenario", "depth", "--target-depth", "10", "--surface-depth", "3",
                  "--cycles", "1", "--heavy", str(data["neutral_mass"] + 0.2), "--light", str(data["neutral_mass"] - 0.2),
                  "--output-dir", tmp_path / "fly")
    assert fly.returncode == 0, fly.stderr
    assert harness("replay", AMADEUS, "--params", params, "--output-dir", tmp_path / "r").returncode == 0


# ------------------------------------------------------------------ bad input

def recording_csv(tmp_path, amadeus, edit=None, header=COLUMNS):
    table = np.column_stack([amadeus.time, amadeus.depth, amadeus.pitch, amadeus.ballast_pumped * 1e6,
                             amadeus.battery_position / 0.0254])
    if edit:
        table = edit(table.copy())
    path = tmp_path / "recording.csv"
    np.savetxt(path, table, delimiter=",", header=header, comments="")
    return path


def nan_row(t):
    t[100, 2] = np.nan
    return t


def backwards(t):
    t[50, 0] = t[48, 0]
    return t


def gap(t):
    t[300:, 0] += 1000.0
    return t


def cubic_metres(t):
    t[:, 3] *= 1e-6
    return t


def degrees(t):
    t[:, 2] = np.degrees(t[:, 2])
    return t


@pytest.mark.parametrize("edit, header, problem", [
    (None, "time,depth,pitch,ballast_pumped", "lacks the column(s) battery_position"),
    (nan_row, COLUMNS, "row 102 has a value that is not a finite number"),
    (backwards, COLUMNS, "time goes backwards or repeats at sample 51 of"),
    (gap, COLUMNS, "a gap of 10"),
    (cubic_metres, COLUMNS, "cc expected, not m3"),
    (degrees, COLUMNS, "radians expected, not degrees"),
])
def test_a_bad_recording_is_refused_in_one_line_and_nothing_is_written(amadeus, tmp_path, edit, header, problem):
    if header != COLUMNS:  # a missing sensor: drop its column
        path = recording_csv(tmp_path, amadeus, lambda t: t[:, :4], header)
    else:
        path = recording_csv(tmp_path, amadeus, edit)
    out = tmp_path / "out"
    for command in (["replay", path, "--output-dir", out], ["calibrate", path, "--output", out / "p.json"]):
        run = harness(*command)
        assert run.returncode == 1, run.stderr
        assert run.stderr.startswith(f"harness {command[0]}: {path}: ") and problem in run.stderr, run.stderr
        assert len(run.stderr.strip().splitlines()) == 1, run.stderr
        assert "Traceback" not in run.stderr
        assert not out.exists()


def test_slocum_files_without_a_sensor_or_their_cache_are_refused(amadeus, tmp_path):
    ebd_only = REPO / "recordings" / "amadeus-2014-204-05-000.ebd"
    with pytest.raises(RecordingError, match="lacks the sensor"):
        load_recording(ebd_only)
    run = harness("replay", AMADEUS, "--cache-dir", tmp_path / "nowhere", "--output-dir", tmp_path / "out")
    assert run.returncode == 1 and "no cache folder" in run.stderr and len(run.stderr.splitlines()) == 1
    assert not (tmp_path / "out").exists()
    run = harness("replay", tmp_path / "none-*.dbd")
    assert run.returncode == 1 and "no such file" in run.stderr


@pytest.mark.parametrize("args, problem", [
    (["--fit", "m_h"], "--fit m_h: not a tunable parameter"),
    (["--fit", "speed_of_light"], "--fit speed_of_light: unknown parameter"),
    (["--fit", "K_D0,K_D0"], "--fit names each parameter once"),
    (["--train", "2000:100"], "--train expects T0:T1 with T0 < T1"),
    (["--train", "soon"], "--train expects T0:T1 in seconds"),
])
def test_calibrate_refuses_bad_options(amadeus, tmp_path, args, problem):
    run = harness("calibrate", AMADEUS, *args, "--output", tmp_path / "p.json")
    assert run.returncode == 2 and problem in run.stderr, run.stderr
    assert not (tmp_path / "p.json").exists()


def test_a_bad_parameter_file_is_refused(amadeus, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"K_D0": 7.0, "warp_factor": 9}))
    for command in (["replay", AMADEUS, "--params", bad], ["fly", "--params", bad], ["trim", "--ballast-mass", "1",
                                                                                    "--params", bad]):
        run = harness(*command)
        assert run.returncode == 2 and "unknown parameter 'warp_factor'" in run.stderr, run.stderr
    bad.write_text('{"K_D0": "fast"}')
    run = harness("trim", "--ballast-mass", "1", "--params", bad)
    assert run.returncode == 2 and "K_D0 must be a finite number" in run.stderr


def test_a_fit_that_does_not_converge_says_so(amadeus):
    with pytest.raises(CalibrationError, match="the fit did not converge"):
        calibrate(amadeus, ("K_D0", "K_M"), max_evaluations=2)


def test_sweep_takes_its_base_parameters_from_a_file(tmp_path):
    params = tmp_path / "p.json"
    params.write_text(json.dumps({"K_D": 600.0, "fit": {"note": "skipped"}}))
    tables = []
    for extra in ([], ["--params", params]):
        out = tmp_path / f"sweep{len(extra)}"
        run = harness("sweep", "--vary", "K_D0=7:8", "--samples", "1", "--serial", "--no-progress", "--cycles", "1",
                      *extra, "--output-dir", out)
        assert run.returncode == 0, run.stderr
        assert "1 missions, 0 failed" in run.stdout
        tables.append((out / "sweep.csv").read_text().splitlines())
    assert tables[0][0] == tables[1][0] and tables[0][1] != tables[1][1]  # same sample, another K_D: other figures
