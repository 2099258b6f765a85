"""Replay and calibration on recorded missions: the real Slocum recording and synthetic ones the FMU flew."""

import json
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from conftest import harness
from harness.calibrate import CalibrationError, calibrate, default_fit
from harness.errors import UsageError
from harness.first_guess import first_guess
from harness.recordings import RecordingError, load_recording, write_csv
from harness.replay import VEHICLE, Replayer, displaced_volume, glider, hull_attitude
from harness.vehicles import load_vehicle, vehicle_names

REPO = Path(__file__).resolve().parent.parent
RECORDINGS = REPO / "recordings"
AMADEUS = RECORDINGS / "amadeus-2014-204-05-000.[de]bd"
COLUMNS = "time,depth,pitch,ballast_pumped,battery_position"


def refused(run, status, *words):
    """One line on stderr, the exit status, every word in it, no traceback."""
    assert run.returncode == status, (run.returncode, run.stdout, run.stderr)
    lines = [line for line in run.stderr.splitlines() if line.strip() and not line.startswith("harness: note: ")]
    assert len(lines) == 1 and "Traceback" not in run.stderr, run.stderr
    for word in words:
        assert word in lines[0], lines[0]


@pytest.fixture(scope="module")
def amadeus(fmu):
    if not (RECORDINGS / "amadeus-2014-204-05-000.ebd").exists():
        pytest.fail("the sample recording is missing: run ./setup.sh (it fetches it through pip)")
    return load_recording(AMADEUS)


@pytest.fixture(scope="module")
def short(amadeus):
    """The first 1300 s of the sample recording (two yos), with the pressure taken from the depth."""
    return replace(amadeus.part(amadeus.time <= 1300.0, "short"), pressure=None, speed=None)


def synthetic(rec, truth, path=None):
    """The recording's inputs, with the depth and pitch the FMU flew in the plane with the parameters `truth`;
    the pressure (from the depth) made consistent with the flown depth by flying again, and written through
    the CSV reader when a path is given."""
    rec = rec.in_the_plane()
    replayer = Replayer()
    try:
        for _ in range(5):
            flown = replayer.fly(rec, truth)
            rec = replace(rec, source="synthetic", depth=flown["z"], pitch=flown["theta"], pressure=None)
    finally:
        replayer.close()
    if path is None:
        return rec
    write_csv(path, rec)
    return load_recording(path)


def relative_errors(fitted, truth):
    return {name: abs(fitted[name] - value) / abs(value) for name, value in truth.items()}


# ------------------------------------------------------------------ the real recording

def test_the_slocum_recording_is_read_in_si_units(amadeus):
    r = amadeus
    assert len(r.time) > 800 and r.time[0] == 0 and 4000 < r.time[-1] < 4400
    assert 40 < r.depth.max() < 42
    assert 230e-6 < r.ballast_pumped.max() < 240e-6 and -240e-6 < r.ballast_pumped.min() < -225e-6  # m3
    assert 0.02 < r.battery_position.max() < 0.026 and r.battery_recorded  # about 1 inch
    assert 1023 < r.density.min() < r.density.max() < 1026  # TEOS-10 from the CTD
    assert r.vehicle == "amadeus" and r.notes == []
    assert np.nanmax(r.speed) < 1.0 and np.isnan(r.speed).any()  # m_speed, missing where the glider logs none
    glides = r.glides()
    assert 400 < glides.sum() < 700 and np.all(r.depth[glides] > 6) and np.all(r.depth[glides] < 35)


def test_replay_writes_recorded_and_simulated_series_and_the_rms_table(amadeus, tmp_path):
    out = tmp_path / "replay"
    run = harness("replay", AMADEUS, "--output-dir", out)
    assert run.returncode == 0, run.stderr
    assert run.stdout.startswith("first guess from ") and "glides" in run.stdout and "cm/s" in run.stdout
    table = np.genfromtxt(out / "replay.csv", delimiter=",", names=True)
    for name in ("time", "depth_recorded", "depth", "pitch_recorded", "pitch", "x", "speed", "alpha", "m_speed",
                 "heading_recorded", "heading", "heading_rate_recorded", "heading_rate", "roll_recorded", "roll",
                 "north", "east", "rudder_angle", "current_north", "current_east"):
        assert name in table.dtype.names
    assert len(table) == len(amadeus.time) and table["time"][0] == 0
    np.testing.assert_allclose(table["depth_recorded"], amadeus.depth, rtol=1e-9)
    assert table["depth"][0] == table["depth_recorded"][0]
    # theta0: the hull's pitch the turned attitude sensor's first reading means (the vehicle's attitude_misalignment)
    hull_pitch = float(hull_attitude(amadeus, glider())[1][0])
    assert table["pitch"][0] == pytest.approx(hull_pitch, abs=1e-9)
    assert abs(hull_pitch - table["pitch_recorded"][0]) > 1e-4
    assert table["heading"][0] == pytest.approx(table["heading_recorded"][0], abs=1e-12)  # heading0
    assert table["roll"][0] == pytest.approx(table["roll_recorded"][0], abs=1e-12)  # roll0, less the sensor's offset
    np.testing.assert_allclose(table["rudder_angle"], amadeus.fin - VEHICLE["fin_offset"], atol=1e-9)
    assert 0.1 < np.median(table["speed"][table["scored"] > 0]) < 0.6
    rms = (out / "rms.csv").read_text().splitlines()
    assert rms[0].startswith("glides,samples") and rms[0].endswith("heading_rate_rms_rad_per_s,roll_rms_rad")
    assert len(rms) == 4
    assert "surfacing at 3740 s" in run.stdout and "the glider's dead reckoning 1620 m" in run.stdout
    assert (out / "replay.png").stat().st_size > 10000


def test_the_first_guess_replays_the_sample_recording_near_it(amadeus):
    """The README's first replay: uncalibrated, from the recording's steady glides (the 5 cm/s and 5 degree
    target is bench/validate.py's; this holds it to well within that, where today's start missed it by
    33 cm/s and 52 deg)."""
    guess, text = first_guess([amadeus], glider())
    assert 1015 < guess["ballast_density"] < 1024 and "the water's median 1025.0" in text
    replayer = Replayer()
    try:
        flown = replayer.fly(amadeus, guess)
    finally:
        replayer.close()
    glides = amadeus.glides()
    assert np.sqrt(np.mean((flown["depth_rate"] - amadeus.depth_rate())[glides] ** 2)) < 0.03
    assert np.degrees(np.sqrt(np.mean((flown["theta"] - amadeus.pitch)[glides] ** 2))) < 3.0


# ------------------------------------------------------------------ ballasting (part 1) and the first guess

@pytest.mark.parametrize("water, truth_density, vehicle_density", [(1005.0, 1002.5, 1025.0), (1027.0, 1024.5, 1005.0)])
def test_a_glider_ballasted_for_its_water_is_recovered_from_a_start_ballasted_elsewhere(short, tmp_path, water,
                                                                                     truth_density, vehicle_density):
    truth = dict(ballast_density=truth_density, K_D0=6.8, z_CB_h=0.0061, x_CB_h=-0.0091)
    rec = synthetic(replace(short, density=short.density - np.median(short.density) + water), truth,
                    tmp_path / "synthetic.csv")
    elsewhere = glider(dict(ballast_density=vehicle_density))
    # the steady balances alone land near the truth (within 0.3 kg/m3 and 10 %) ...
    guess, text = first_guess([rec], elsewhere)
    assert abs(guess["ballast_density"] - truth_density) < 0.3, text
    for name in ("K_D0", "z_CB_h", "x_CB_h"):
        assert abs(guess[name] - truth[name]) < 0.1 * abs(truth[name]), (name, guess[name])
    # ... and the fit recovers every parameter
    fitted, report = calibrate(rec, tuple(truth), vehicle=elsewhere)
    errors = relative_errors(fitted, truth)
    assert max(errors.values()) < 1e-3, errors
    assert report["depth_rate_rms"] < 1e-5 and "first_guess" in report


def test_the_displaced_volume_follows_the_ballasting():
    p = glider(dict(ballast_density=1005.0, ballast_pumped=50e-6))
    assert displaced_volume(p) == pytest.approx((p["m_h"] + p["neutral_mass"]) / 1005.0 - 50e-6, rel=1e-15)
    # a parameter file from before ballast_density gives v: it keeps it, as the density it stands for
    old = glider(dict(v=0.051, neutral_mass=0.8))
    assert displaced_volume(old) == pytest.approx(0.051, rel=1e-12)
    assert old["ballast_density"] == pytest.approx((VEHICLE["m_h"] + 0.8) / 0.051)
    with pytest.raises(UsageError, match="v = 0.051 m3 and ballast_density = 1005 kg/m3 disagree"):
        glider(dict(v=0.051, ballast_density=1005.0))
    with pytest.raises(UsageError, match=r"hull_compressibility = -1e-06 1/Pa is outside \[0, 1e-08\] 1/Pa"):
        glider(dict(hull_compressibility=-1e-6))


def seaglider_mission():
    """A Seaglider's yos as its pilot would fly them: the VBD at -+300 cc and the battery at +-15 mm, switched
    every 600 s over 40 s, in water of 1026.8 kg/m3 (depth and pitch to be flown)."""
    from harness.recordings import Recording
    t = np.arange(0.0, 2400.0, 5.0)
    sign = np.where((t // 600) % 2 == 0, 1.0, -1.0)
    s = -sign + 2 * sign * np.clip((t % 600) / 40.0, 0, 1)
    s[t < 600] = np.clip(t[t < 600] / 40.0, 0, 1)
    return Recording("seaglider", t, np.full_like(t, 0.5), np.zeros_like(t), -300e-6 * s, 0.015 * s,
                     density=np.full_like(t, 1026.8))


@pytest.mark.parametrize("condition", ["no battery record", "no density", "a seaglider", "a deep slocum"])
def test_the_fit_recovers_gliders_in_the_conditions_users_bring(short, tmp_path, condition):
    truth = dict(ballast_density=1021.5, K_D0=6.8, z_CB_h=0.0061, x_CB_h=-0.0091)
    rec, vehicle = short, None
    if condition == "no battery record":  # trimmed for the battery at 0
        rec = replace(short, battery_position=np.zeros_like(short.time), battery_recorded=False)
        truth.update(x_CB_h=-0.011)
    elif condition == "no density":
        rec = replace(short, density=None)
    elif condition == "a seaglider":
        rec, vehicle = seaglider_mission(), glider(base=load_vehicle("seaglider"))
        truth = dict(ballast_density=1026.5, K_D0=7.8, z_CB_h=0.0044, x_CB_h=0.001)
    else:
        vehicle = glider(base=load_vehicle("deep-slocum"))
    synthetic_rec = synthetic(rec, dict(vehicle or {}, **truth), tmp_path / "synthetic.csv")
    glides = synthetic_rec.glides()
    assert np.ptp(synthetic_rec.depth) > 30 and np.max(np.abs(synthetic_rec.pitch[glides])) < 0.8  # yos, upright
    if condition == "no battery record":
        assert not synthetic_rec.battery_recorded and "no battery_position column" in synthetic_rec.notes[0]
        assert "battery_mass" not in default_fit([synthetic_rec])
    if condition == "no density":
        assert synthetic_rec.density is None and any("no density column" in n for n in synthetic_rec.notes)
    fitted, report = calibrate(synthetic_rec, tuple(truth), vehicle=vehicle)
    errors = relative_errors(fitted, truth)
    assert max(errors.values()) < 1e-3, errors


def test_one_fit_to_two_recordings_of_one_glider_in_different_water(short):
    truth = dict(ballast_density=1021.5, K_D0=6.8, z_CB_h=0.0061, x_CB_h=-0.0091)
    salty = synthetic(short, truth)
    fresher = synthetic(replace(short, density=short.density - 1.5, ballast_pumped=0.8 * short.ballast_pumped), truth)
    assert np.ptp(salty.depth - np.interp(salty.time, fresher.time, fresher.depth)) > 1.0
    fitted, report = calibrate([salty, fresher], tuple(truth))
    assert max(relative_errors(fitted, truth).values()) < 1e-3
    assert report["recordings"] == ["synthetic", "synthetic"] and report["samples"] == int(
        salty.glides().sum() + fresher.glides().sum())
    with pytest.raises(CalibrationError, match=r"the recordings are of 2 gliders \(amadeus, sebastian\)"):
        calibrate([replace(salty, vehicle="amadeus"), replace(fresher, vehicle="sebastian")], ("K_D0",))


# ------------------------------------------------------------------ fits that cannot fool (part 3)

def test_a_fit_on_a_bound_or_with_a_singular_jacobian_is_refused(short, tmp_path):
    # the point law at the surface, undamped there: the glider this fit's bound was found with
    truth = dict(ballast_density=1021.5, K_D0=6.8, z_CB_h=0.0061, x_CB_h=-0.0091, hull_length=0.0, K_Q_linear=0.0)
    rec = replace(synthetic(short, truth), battery_position=np.zeros_like(short.time), battery_recorded=False)
    # a start 2.5 kg/m3 too light with only the drag to fit: the drag runs to its bound
    with pytest.raises(CalibrationError, match=r"the data do not determine K_D0: K_D0 ended on a bound"):
        calibrate(rec, ("K_D0",), params=dict(truth, ballast_density=1019.0))
    # a battery that never moves: its mass does nothing, the Jacobian is singular
    with pytest.raises(CalibrationError, match=r"the data do not determine .*battery_mass: the Jacobian is singular"):
        calibrate(rec, ("K_D0", "battery_mass"), params=truth)
    fitted, report = calibrate(rec, ("K_D0", "battery_mass"), params=truth, allow_degenerate=True)
    assert report["degenerate"].startswith("the data do not determine") and "battery_mass" in report["degenerate"]


def test_a_recording_where_nothing_moves_is_refused(amadeus, tmp_path):
    still = replace(amadeus.in_the_plane(), ballast_pumped=np.full_like(amadeus.time, 1e-6),
                    battery_position=np.zeros_like(amadeus.time))
    path = tmp_path / "still.csv"
    write_csv(path, still)
    out = tmp_path / "p.json"
    run = harness("calibrate", path, "--output", out)
    refused(run, 1, "harness calibrate: still.csv: the data do not determine", "--allow-degenerate")
    assert not out.exists() and list(tmp_path.iterdir()) == [path]
    run = harness("calibrate", path, "--output", out, "--allow-degenerate")
    assert run.returncode == 0, run.stderr
    assert "degenerate (kept with --allow-degenerate)" in run.stdout
    assert json.loads(out.read_text())["fit"]["degenerate"].startswith("the data do not determine")


def test_the_default_fit_holds_what_the_recording_does_not_determine(amadeus):
    assert default_fit([amadeus]) == ("ballast_density", "K_D0", "K_M", "z_CB_h", "x_CB_h", "battery_mass",
                                      "hull_compressibility")
    held = replace(amadeus, battery_position=np.zeros_like(amadeus.time), battery_recorded=False)
    assert "battery_mass" not in default_fit([held])
    still = replace(amadeus, battery_position=np.full_like(amadeus.time, 0.01))
    assert "battery_mass" not in default_fit([still])


def test_calibrate_writes_a_parameter_file_that_fly_trim_and_replay_take(amadeus, tmp_path):
    params = tmp_path / "slocum.json"
    run = harness("calibrate", AMADEUS, "--fit", "ballast_density,K_D0", "--train", "0:2000", "--output", params)
    assert run.returncode == 0, run.stderr
    data = json.loads(params.read_text())
    assert data["ballast_density"] == data["fit"]["fitted"]["ballast_density"]["value"]
    assert data["v"] == pytest.approx((data["m_h"] + data["neutral_mass"]) / data["ballast_density"], rel=1e-12)
    assert data["fit"]["fitted"]["K_D0"]["standard_error"] > 0 and data["fit"]["train"] == [0.0, 2000.0]
    assert data["fit"]["written_by"] == "python -m harness calibrate" and "first guess" in data["fit"]["first_guess"]
    assert harness("trim", "--ballast-mass", "1.2", "--params", params).returncode == 0
    fly = harness("fly", "--params", params, "--scenario", "depth", "--target-depth", "10", "--surface-depth", "3",
                  "--cycles", "1", "--heavy", str(data["neutral_mass"] + 0.2), "--light", str(data["neutral_mass"] - 0.2),
                  "--output-dir", tmp_path / "fly")
    assert fly.returncode == 0, fly.stderr
    flown = json.loads((tmp_path / "fly" / "summary.json").read_text())["flight"]["params"]
    assert flown["v"] == data["v"] and "ballast_density" not in flown
    assert harness("replay", AMADEUS, "--params", params, "--output-dir", tmp_path / "r").returncode == 0
    # calibrate may replace the file it wrote
    again = harness("calibrate", AMADEUS, "--fit", "K_D0", "--train", "0:2000", "--output", params)
    assert again.returncode == 0, again.stderr
    assert list(json.loads(params.read_text())["fit"]["fitted"]) == ["K_D0"]


# ------------------------------------------------------------------ vehicles (part 6)

def test_the_vehicles_are_complete_and_cite_their_sources():
    assert vehicle_names() == ["deep-slocum", "seaglider", "shallow-slocum"]
    reference = set(load_vehicle("shallow-slocum"))
    for name in vehicle_names():
        data = json.loads((REPO / "harness" / "data" / "vehicles" / f"{name}.json").read_text())
        assert data["vehicle"]["name"] == name and data["vehicle"]["sources"]
        assert set(load_vehicle(name)) == reference and "v" not in data
        p = glider(base=load_vehicle(name))
        assert 0.04 < displaced_volume(p) < 0.06 and p["ballast_density"] == p["rho"]


def test_a_vehicle_is_selected_by_name_or_file_in_every_command(amadeus, tmp_path):
    deep = load_vehicle("deep-slocum")
    trim = harness("trim", "--ballast-mass", "1.2", "--vehicle", "deep-slocum")
    # the Slocum files' lift yaw moment (K_MY_alpha, fitted on amadeus) turns the dive slowly, rudder amidships
    assert trim.returncode == 0 and "steady spiral (dive, turning to port)" in trim.stdout, trim.stderr
    assert deep["K_MY_alpha"] < 0.0
    fly = harness("fly", "--vehicle", "deep-slocum", "--scenario", "depth", "--target-depth", "10", "--surface-depth",
                  "3", "--cycles", "1", "--heavy", "1.2", "--light", "0.8", "--output-dir", tmp_path / "fly")
    assert fly.returncode == 0, fly.stderr
    flown = json.loads((tmp_path / "fly" / "summary.json").read_text())["flight"]["params"]
    assert flown["m_h"] == deep["m_h"] and flown["v"] == pytest.approx(54.0 / 1028.0)
    own = tmp_path / "my-glider.json"
    own.write_text(json.dumps(dict(deep, m_h=53.5)))
    run = harness("replay", AMADEUS, "--vehicle", own, "--output-dir", tmp_path / "r")
    assert run.returncode == 0, run.stderr
    sweep = harness("sweep", "--vehicle", "deep-slocum", "--vary", "heavy=1.2:1.25", "--vary", "light=0.75:0.8",
                    "--samples", "1", "--serial",
                    "--no-progress", "--cycles", "1", "--output-dir", tmp_path / "s")
    assert sweep.returncode == 0 and "1 missions, 0 failed" in sweep.stdout, sweep.stdout + sweep.stderr
    refused(harness("fly", "--vehicle", "glider-of-theseus"), 2, "--vehicle glider-of-theseus: no such vehicle",
            "deep-slocum, seaglider, shallow-slocum")
    partial = tmp_path / "partial.json"
    partial.write_text(json.dumps({"m_h": 50.0}))
    refused(harness("calibrate", AMADEUS, "--vehicle", partial, "--output", tmp_path / "p.json"), 2,
            "a vehicle file names every parameter of the glider; it lacks")


# ------------------------------------------------------------------ recordings as they come (part 4, issue 21)

def recording_csv(tmp_path, amadeus, edit=None, header=COLUMNS, name="recording.csv"):
    table = np.column_stack([amadeus.time, amadeus.depth, amadeus.pitch, amadeus.ballast_pumped * 1e6,
                             amadeus.battery_position / 0.0254])
    if edit:
        table = edit(table.copy())
    path = tmp_path / name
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


def centimetres(t):
    t[:, 1] *= 100.0
    return t


def minutes(t):
    t[:, 0] /= 60.0
    return t


def with_pressure(factor):
    def edit(t):
        return np.column_stack([t, 1.01 * np.maximum(t[:, 1], 0.0) * factor])
    return edit


def no_battery_column(t):
    return t[:, :3]


@pytest.mark.parametrize("edit, header, problem", [
    (no_battery_column, "time,depth,pitch", "lacks the column(s) ballast_pumped"),
    (nan_row, COLUMNS, "row 102 has a value that is not a finite number"),
    (backwards, COLUMNS, "time goes backwards or repeats at sample 51 of"),
    (gap, COLUMNS, "a gap of 10"),
    (cubic_metres, COLUMNS, "cc expected, not m3"),
    (degrees, COLUMNS, "radians expected, not degrees"),
    (centimetres, COLUMNS, "faster than any glider: depth in m and time in s expected"),
    (minutes, COLUMNS, "faster than any glider: depth in m and time in s expected"),
    (with_pressure(0.1), COLUMNS + ",pressure", "dbar expected (about 1 per metre), not bar"),
    (with_pressure(1e4), COLUMNS + ",pressure", "dbar expected (about 1 per metre), not Pa"),
    (None, "time,depth,pitch,ballast_pumped,Density", "column 'Density' is not a recording column (did you mean "
                                                      "'density'? names are case-sensitive)"),
    (None, "time,depth,pitch,ballast_pumped,depth", "the header names the column 'depth' twice"),
])
def test_a_bad_recording_is_refused_in_one_line_and_nothing_is_written(amadeus, tmp_path, edit, header, problem):
    path = recording_csv(tmp_path, amadeus, edit, header)
    out = tmp_path / "out"
    commands = [["replay", path, "--output-dir", out]]
    if edit in (nan_row, degrees):  # calibrate reads recordings the same way
        commands.append(["calibrate", path, "--output", out / "p.json"])
    for command in commands:
        refused(harness(*command), 1, f"harness {command[0]}: {path}: ", problem)
        assert not out.exists()


@pytest.mark.parametrize("content, problem", [
    ("", "the file is empty"),
    (COLUMNS + "\n", "has a header but no rows of samples"),
    (COLUMNS + "\n0,1,0,0,0\n1,2,0,0\n", "row 3 has 4 values but the header names 5 columns"),
    (COLUMNS + "\n0,1_0,0,0,0\n", "row 2 has a value that is not a finite number (depth = '1_0')"),
])
def test_a_broken_csv_is_named_in_one_line(tmp_path, content, problem):
    path = tmp_path / "broken.csv"
    path.write_text(content)
    refused(harness("replay", path, "--output-dir", tmp_path / "out"), 1, f"{path}: {problem}")  # no numpy warning


def test_recordings_as_they_come(amadeus, tmp_path):
    # a byte-order mark and no battery column: read, the battery held (said in one line)
    path = recording_csv(tmp_path, amadeus, no_battery_column_keep_pump, "time,depth,pitch,ballast_pumped")
    path.write_bytes(b"\xef\xbb\xbf" + path.read_bytes())
    run = harness("replay", path, "--output-dir", tmp_path / "r")
    assert run.returncode == 0, run.stderr
    notes = [line for line in run.stderr.splitlines() if line.strip()]
    assert notes == ["harness: note: recording.csv has no battery_position column: the battery is held at 0",
                     "harness: note: recording.csv has no density column: uniform water of the parameter rho",
                     "harness: note: recording.csv has no fin, heading or roll columns: the rudder is held at 0 "
                     "(amidships); the replay starts from heading 0 and roll 0 and does not score them"]
    table = np.genfromtxt(tmp_path / "r" / "replay.csv", delimiter=",", names=True)
    assert np.all(table["battery_position"] == 0) and "m_speed" not in table.dtype.names
    # a folder with glob brackets in its name, given as the plain path it is
    odd = tmp_path / "run[1]"
    odd.mkdir()
    (odd / "recording.csv").write_bytes(path.read_bytes())
    assert harness("replay", odd / "recording.csv", "--output-dir", tmp_path / "r2").returncode == 0
    refused(harness("replay", path, "--cache-dir", tmp_path, "--output-dir", tmp_path / "r3"), 2,
            "--cache-dir", "is a CSV recording, which needs no dbdreader cache files")


def no_battery_column_keep_pump(t):
    return t[:, :4]


def test_slocum_files_as_they_come(amadeus, tmp_path):
    # the dbd without its ebd holds every flight sensor: uniform water, said in one line
    dbd = RECORDINGS / "amadeus-2014-204-05-000.dbd"
    run = harness("replay", dbd, "--output-dir", tmp_path / "r")
    assert run.returncode == 0, run.stderr
    assert run.stderr.strip() == ("harness: note: amadeus-2014-204-05-000.dbd: no science file (.ebd) beside it, so "
                                  "no CTD: uniform water of the parameter rho")
    refused(harness("replay", "recordings", "--output-dir", tmp_path / "r2"), 1,
            "recordings is a folder: give a CSV file or a quoted glob of dbd/ebd files in it")
    ebd_only = RECORDINGS / "amadeus-2014-204-05-000.ebd"
    with pytest.raises(RecordingError, match="lacks the sensor"):
        load_recording(ebd_only)
    # a pump that is recorded but never moves is said to be so, not missing
    still = harness("replay", str(RECORDINGS / "sebastian-2014-204-05-001.[de]bd"), "--output-dir", tmp_path / "s")
    refused(still, 1, "its pump record does not move (m_ballast_pumped has 39 samples spanning 0.494522 cc; a replay "
                      "needs at least 20 samples spanning more than 1 cc)")
    refused(harness("replay", AMADEUS, "--cache-dir", tmp_path / "nowhere", "--output-dir", tmp_path / "out"), 1,
            "no cache folder")
    (tmp_path / "empty").mkdir()
    refused(harness("replay", AMADEUS, "--cache-dir", tmp_path / "empty", "--output-dir", tmp_path / "out"), 1,
            "no cache file 468fd1be.cac for amadeus-2014-204-05-000.dbd", "give --cache-dir")
    assert not (tmp_path / "out").exists()
    refused(harness("replay", tmp_path / "none-*.dbd"), 1, "no such file")
    if not (RECORDINGS / "sebastian-2014-204-05-000.dbd").exists():
        pytest.fail("the second glider's recording is missing: run ./setup.sh (it fetches it through pip)")
    refused(harness("calibrate", AMADEUS, RECORDINGS / "sebastian-2014-204-05-000.[de]bd", "--output",
                    tmp_path / "p.json"), 1, "the recordings are of 2 gliders (amadeus, sebastian)")


def damaged(tmp_path, name, data):
    folder = tmp_path / name
    folder.mkdir()
    (folder / "cac").symlink_to(RECORDINGS / "cac")
    (folder / "amadeus-2014-204-05-000.dbd").write_bytes(data)
    (folder / "amadeus-2014-204-05-000.ebd").write_bytes((RECORDINGS / "amadeus-2014-204-05-000.ebd").read_bytes())
    return folder / "amadeus-2014-204-05-000.[de]bd"


def test_a_damaged_slocum_file_is_said_to_be_damaged(amadeus, tmp_path):
    dbd = (RECORDINGS / "amadeus-2014-204-05-000.dbd").read_bytes()
    header = dbd[:dbd.index(b"sensor_list_factored") + 200]
    noise = np.random.default_rng(1).integers(0, 256, 300000, dtype=np.uint8).tobytes()
    for name, data in (("truncated", dbd[:300000]), ("random", header + noise)):
        run = harness("replay", damaged(tmp_path, name, data), "--output-dir", tmp_path / "out")
        refused(run, 1, "the file is damaged", "amadeus-2014-204-05-000.dbd lacks the end-of-file tag (truncated?)")
        assert "radians expected" not in run.stderr


# ------------------------------------------------------------------ bad options and parameters

@pytest.mark.parametrize("args, problem", [
    (["--fit", "m_h"], "--fit m_h: not a tunable parameter"),
    (["--fit", "neutral_mass"], "--fit neutral_mass: not a tunable parameter (the buoyancy is fitted as ballast_density)"),
    (["--fit", "speed_of_light"], "--fit speed_of_light: unknown parameter"),
    (["--fit", "K_D0,K_D0"], "--fit names each parameter once"),
    (["--train", "2000:100"], "--train expects T0:T1 with T0 < T1"),
    (["--train", "soon"], "--train expects T0:T1 in seconds"),
])
def test_calibrate_refuses_bad_options(amadeus, tmp_path, args, problem):
    run = harness("calibrate", AMADEUS, *args, "--output", tmp_path / "p.json")
    refused(run, 2, problem)
    assert not (tmp_path / "p.json").exists()


def test_a_training_window_before_the_recording_is_no_option_error(amadeus, tmp_path):
    run = harness("calibrate", AMADEUS, "--train", "-100:-1", "--output", tmp_path / "p.json")
    refused(run, 1, "--train -100:-1 holds none of the recordings' glide samples (amadeus-2014-204-05-000.[de]bd spans 0..4305 s)")


@pytest.mark.parametrize("where, problem", [
    ("copy", "exists and is not a parameter file calibrate wrote"),
    ("source", "exists and is not a parameter file calibrate wrote"),
    ("folder", "is a folder: give the name of a file to write"),
    ("empty", "must name a file"),
    ("under a file", "is a file, not a folder"),
    ("/proc/x.json", "cannot write there"),
    ("/sys/x.json", "cannot write there"),
])
def test_calibrate_writes_only_a_new_file_or_its_own_and_checks_before_fitting(amadeus, tmp_path, where, problem):
    copy = tmp_path / "recording.csv"
    copy.write_text("time,depth\n")
    source = tmp_path / "cli.py"
    source.write_text((REPO / "harness" / "cli.py").read_text())
    targets = {"copy": copy, "source": source, "folder": tmp_path, "empty": "", "under a file": copy / "p.json"}
    target = targets.get(where, where)
    before = {p: p.read_bytes() for p in (copy, source)}
    run = harness("calibrate", AMADEUS, "--output", target, timeout=60)
    refused(run, 2, problem)
    assert "fitted on" not in run.stdout  # refused before the fit
    assert {p: p.read_bytes() for p in (copy, source)} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["cli.py", "recording.csv"]  # no .partial left


def test_replay_and_calibrate_refuse_a_tank_that_cannot_hold_the_pump(amadeus, tmp_path):
    for bad, words in (({"neutral_mass": 5.0}, ("with neutral_mass = 5 kg the tank would hold", "tank_capacity = 2 kg")),
                       ({"tank_capacity": 0.1}, ("outside [0, tank_capacity = 0.1 kg]",))):
        params = tmp_path / "bad.json"
        params.write_text(json.dumps(bad))
        for command in (["replay", AMADEUS, "--params", params, "--output-dir", tmp_path / "r"],
                        ["calibrate", AMADEUS, "--params", params, "--output", tmp_path / "p.json"]):
            refused(harness(*command), 2, *words)
    assert not (tmp_path / "r").exists() and not (tmp_path / "p.json").exists()


def test_a_bad_parameter_file_is_refused(amadeus, tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"K_D0": 7.0, "warp_factor": 9}))
    for command in (["replay", AMADEUS, "--params", bad], ["fly", "--params", bad], ["trim", "--ballast-mass", "1",
                                                                                    "--params", bad]):
        refused(harness(*command), 2, "unknown parameter 'warp_factor'")
    bad.write_text('{"K_D0": "fast"}')
    refused(harness("trim", "--ballast-mass", "1", "--params", bad), 2, "K_D0 must be a finite number")
    bad.write_text('{"hull_compressibility": -1e-6}')
    refused(harness("replay", AMADEUS, "--params", bad), 2, "hull_compressibility = -1e-06 1/Pa is outside")


def test_a_replay_the_fmu_warns_in_is_refused(amadeus, monkeypatch):
    import harness.replay
    from harness.errors import FlightError
    monkeypatch.setattr(harness.replay, "check_tank", lambda *args: None)  # as if the tank were not checked first
    replayer = Replayer()
    try:
        with pytest.raises(FlightError, match=r"the FMU warned in the replay of .*: \[WARNING\] .*clamped to 2 kg "
                                              r"\(and \d+ more\); that flight is not the recorded one"):
            replayer.fly(amadeus, {"neutral_mass": 5.0})
    finally:
        replayer.close()


def test_a_fit_that_does_not_converge_says_so(amadeus):
    with pytest.raises(CalibrationError, match="the fit did not converge within 3 flights"):
        calibrate(amadeus, ("K_D0", "K_M"), max_flights=3)


def test_replay_help_and_progress(amadeus, tmp_path):
    assert "between 15 % and 85 % of the recording's range" in harness("replay", "--help").stdout
    # on a terminal calibrate says what it does as it goes
    import pty
    leader, follower = pty.openpty()
    run = subprocess.run([sys.executable, "-m", "harness", "calibrate", str(AMADEUS), "--fit", "K_D0", "--output",
                          str(tmp_path / "p.json")], cwd=REPO, stdout=subprocess.PIPE, stderr=follower, timeout=120)
    import os
    os.close(follower)
    shown = b""
    try:
        while True:
            chunk = os.read(leader, 65536)
            if not chunk:
                break
            shown += chunk
    except OSError:
        pass
    os.close(leader)
    assert run.returncode == 0
    assert b"reading 1 recording(s)" in shown and b"fit: 1 flights" in shown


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


# ------------------------------------------------------------------ three dimensions (issue 16 item 5, issue 17)

def synthetic_3d(rec, truth):
    """The recording's pump, battery and fin (its heading and roll only as the start), with the depth, pitch,
    heading and roll the FMU flew with the parameters `truth` (the roll and pitch as an attitude sensor turned
    by attitude_misalignment about the hull's vertical axis reads them, its roll reading roll_offset when
    level); the pressure consistent with the flown depth by flying again."""
    from harness.replay import sensor_attitude
    rec = replace(rec, navigation=None, battery_roll=None)
    replayer = Replayer()
    try:
        for _ in range(5):
            flown = replayer.fly(rec, glider(truth))
            roll, pitch = sensor_attitude(flown["roll"], flown["theta"], truth["attitude_misalignment"])
            rec = replace(rec, source="synthetic", depth=flown["z"], pitch=pitch, pressure=None,
                          heading=np.mod(flown["heading"], 2 * math.pi), roll=roll + truth["roll_offset"])
    finally:
        replayer.close()
    return rec


def test_the_lateral_fit_recovers_the_rudder_and_lateral_coefficients_the_fmu_flew(short):
    """The recorded fin schedule flown with known lateral coefficients, fin offset, attitude-sensor offset and
    mounting (its frame turned by 1.5 deg about the vertical) and asymmetry (the lift's roll and yaw moments):
    calibrate's default lateral set with K_MR_alpha, from the vehicle's values (K_MR_alpha and the mounting 0),
    finds them again (K_delta follows K_MY_delta as one rudder does)."""
    from harness.calibrate import DEFAULT_LATERAL
    start = glider(dict(attitude_misalignment=0.0))
    truth = dict(start, K_MY_delta=1.05, K_MY=42.0, fin_offset=0.02, K_MR=7.5, K_MR_delta=-0.45, roll_offset=0.04,
                 K_MY_alpha=-0.3, K_MR_alpha=-6.0, attitude_misalignment=0.026)
    truth["K_delta"] = start["K_delta"] * truth["K_MY_delta"] / start["K_MY_delta"]
    assert start["K_MR_alpha"] == 0.0
    assert start["K_MY_alpha"] != truth["K_MY_alpha"] and "attitude_misalignment" in DEFAULT_LATERAL
    rec = synthetic_3d(short, truth)
    rate = np.degrees(np.gradient(np.unwrap(rec.heading), rec.time))
    assert np.ptp(rate[rec.glides()]) > 1.0 and np.ptp(np.degrees(rec.roll)) > 2.0  # it turns and rolls
    fit = DEFAULT_LATERAL + ("K_MR_alpha",)
    fitted, report = calibrate(rec, fit, params=start)
    names = set(fit) | {"K_delta"}
    errors = {n: abs(fitted[n] - truth[n]) / max(abs(truth[n]), 0.01) for n in names}
    assert max(errors.values()) < 1e-3, errors
    assert report["heading_rate_rms"] < 1e-3 * report["start_heading_rate_rms"]
    assert report["longitudinal"].startswith("held at the start")
    assert all(fitted[n] == start[n] for n in ("K_D0", "ballast_density", "z_CB_h", "K_R"))


def rotation(axis, angle):
    c, s = math.cos(angle), math.sin(angle)
    k, i, j = axis, (axis + 1) % 3, (axis + 2) % 3
    m = np.eye(3)
    m[i, i], m[i, j], m[j, i], m[j, j] = c, -s, s, c
    return m


def euler_zyx(m):
    """(roll, pitch, yaw) of a rotation matrix R = Rz(yaw) Ry(pitch) Rx(roll)."""
    return math.atan2(m[2, 1], m[2, 2]), -math.asin(m[2, 0]), math.atan2(m[1, 0], m[0, 0])


def test_the_attitude_sensor_turned_about_the_vertical_reads_the_roll_and_pitch_of_its_rotated_frame():
    """sensor_attitude against the Euler ZYX angles of the rotation matrix R_body Rz(eps) (Rx, Ry, Rz built
    here apart), on attitudes a glider flies and a few beyond; its inverse (-eps) gives the hull's back; to
    first order in eps the roll reads roll + eps tan(pitch) (in the attitude, roll cos eps + pitch sin eps); eps 0
    returns its arguments to the bit."""
    from harness.replay import sensor_attitude
    rng = np.random.default_rng(16)
    for _ in range(200):
        roll, pitch, yaw = rng.uniform(-0.8, 0.8), rng.uniform(-1.2, 1.2), rng.uniform(-math.pi, math.pi)
        eps = rng.uniform(-0.2, 0.2)
        body = rotation(2, yaw) @ rotation(1, pitch) @ rotation(0, roll)
        expected = euler_zyx(body @ rotation(2, eps))
        measured = sensor_attitude(np.array([roll]), np.array([pitch]), eps)
        assert float(measured[0][0]) == pytest.approx(expected[0], abs=1e-12)
        assert float(measured[1][0]) == pytest.approx(expected[1], abs=1e-12)
        back = sensor_attitude(measured[0], measured[1], -eps)
        assert float(back[0][0]) == pytest.approx(roll, abs=1e-12)
        assert float(back[1][0]) == pytest.approx(pitch, abs=1e-12)
    roll, pitch, eps = 0.01, 0.45, 0.026  # a glide: to first order in eps the roll reads roll + eps tan(pitch)
    reading = float(sensor_attitude(roll, pitch, eps)[0])
    assert abs(reading - (roll + eps * math.tan(pitch))) < eps ** 2 < abs(reading - (roll + eps * pitch))
    roll, pitch = 1e-3, 2e-3  # and to first order in the attitude roll cos(eps) + pitch sin(eps)
    assert float(sensor_attitude(roll, pitch, eps)[0]) == pytest.approx(roll * math.cos(eps) + pitch * math.sin(eps),
                                                                       abs=1e-8)
    a, b = np.array([0.1, -0.2]), np.array([0.3, 0.4])
    same = sensor_attitude(a, b, 0.0)
    assert same[0] is a and same[1] is b


def test_the_replay_starts_and_scores_the_hulls_attitude_the_sensors_reading_means(short):
    """With attitude_misalignment 0 the recorded roll is m_roll less roll_offset and the start pitch m_pitch, to
    the bit; with a turned sensor the flight starts from the hull attitude that, read through the sensor, is
    the first recorded sample, and the scored roll is that inversion at every sample."""
    from harness.replay import sensor_attitude, start_attitude
    rec = replace(short, navigation=None)
    level = glider(dict(attitude_misalignment=0.0))
    start = start_attitude(rec, level)
    assert start["theta0"] == float(rec.pitch[0]) and start["roll0"] == float(rec.roll[0] - level["roll_offset"])
    turned = glider(dict(attitude_misalignment=0.03))
    with pytest.raises(UsageError, match=r"^the parameters: attitude_misalignment = 0\.3 rad is outside "
                                         r"\[-0\.2, 0\.2\] rad"):
        glider(dict(attitude_misalignment=0.3))
    replayer = Replayer()
    try:
        plain = replayer.fly(rec, level)
        np.testing.assert_array_equal(plain["roll_recorded"], rec.roll - level["roll_offset"])
        assert plain["theta"][0] == rec.pitch[0]
        flown = replayer.fly(rec, turned)
    finally:
        replayer.close()
    roll, pitch = sensor_attitude(flown["roll"][:1], flown["theta"][:1], 0.03)
    assert float(roll[0]) + turned["roll_offset"] == pytest.approx(rec.roll[0], abs=1e-12)
    assert float(pitch[0]) == pytest.approx(rec.pitch[0], abs=1e-12)
    assert abs(flown["roll"][0] - plain["roll"][0]) > 0.01 * abs(rec.pitch[0])  # the start moved: eps pitch
    hull_roll, hull_pitch = hull_attitude(rec, turned)
    np.testing.assert_array_equal(flown["roll_recorded"], hull_roll)
    roll, pitch = sensor_attitude(hull_roll, hull_pitch, 0.03)
    np.testing.assert_allclose(roll + turned["roll_offset"], rec.roll, atol=1e-12)
    np.testing.assert_allclose(pitch, rec.pitch, atol=1e-12)


def test_a_recording_in_the_plane_flies_an_asymmetric_glider_in_the_plane(short):
    """The longitudinal fit flies the recordings in the plane (Recording.in_the_plane): the Slocum files' lift
    yaw moment (K_MY_alpha) and a roll moment are left out there with the rest of the third dimension, so the
    flight is the symmetric glider's to the bit; with the steering and attitude recorded, the asymmetry acts."""
    symmetric = glider(dict(K_MY_alpha=0.0, K_MR_alpha=0.0))
    asymmetric = glider(dict(K_MY_alpha=-0.5, K_MR_alpha=-5.0))
    replayer = Replayer()
    try:
        flat = short.in_the_plane()
        plain, turned = replayer.fly(flat, symmetric), replayer.fly(flat, asymmetric)
        for name in ("z", "theta", "x", "roll", "yaw"):
            np.testing.assert_array_equal(turned[name], plain[name], err_msg=name)
        assert np.all(turned["roll"] == 0.0) and np.all(turned["yaw"] == 0.0)
        steered = replace(short, navigation=None)
        assert np.max(np.abs(replayer.fly(steered, asymmetric)["roll"] - replayer.fly(steered, symmetric)["roll"])) > 1e-3
    finally:
        replayer.close()


def test_a_lateral_fit_the_data_cannot_determine_is_refused(short):
    """The roll's offset and the rudder's roll moment on a recording whose fin never moves: a singular
    Jacobian, refused as the longitudinal fit refuses one."""
    held_fin = replace(short, fin=np.full_like(short.time, 0.03), navigation=None)
    with pytest.raises(CalibrationError, match=r"the lateral fit: .*(determine|singular)"):
        calibrate(held_fin, ("fin_offset", "K_MY_delta"), params=glider())


def test_the_default_lateral_set_is_what_the_recording_steers_and_records(short):
    """A glider that rolls its battery and records no fin gets no rudder in its default lateral set, one
    without a roll record no roll parameters; naming them is refused in one line, before any flight."""
    from harness.calibrate import default_lateral
    assert default_lateral([short]) == ("K_MY_delta", "K_MY", "fin_offset", "K_MR", "K_MR_delta", "roll_offset",
                                        "K_MY_alpha", "attitude_misalignment")
    rolled = replace(short, fin=None, battery_roll=np.zeros_like(short.time))
    assert default_lateral([rolled]) == ("K_MY", "K_MR", "roll_offset", "K_MY_alpha", "attitude_misalignment")
    assert default_lateral([replace(short, roll=None)]) == ("K_MY_delta", "K_MY", "fin_offset", "K_MY_alpha")
    with pytest.raises(CalibrationError, match=r"^short has no fin record: K_MY_delta, fin_offset cannot be fitted$"):
        calibrate(rolled, ("K_MY_delta", "fin_offset", "K_MY"), params=glider())
    with pytest.raises(CalibrationError, match=r"^short has no roll record: attitude_misalignment cannot be fitted$"):
        calibrate(replace(short, roll=None), ("K_MY", "attitude_misalignment"), params=glider())
    with pytest.raises(CalibrationError, match=r"^short has no heading record: the lateral fit \(K_MY\) needs"):
        calibrate(replace(short, heading=None), ("K_MY",), params=glider())


def test_what_the_lateral_fit_holds_is_said_with_what_it_means(short):
    """With no roll record the default lateral set leaves the roll's parameters at their start, and the report
    says so, and that the other values are as good as those (flown by the FMU with a true K_MR of 7.5 and the
    vehicle's 3.25 held, K_MY came out 16 % off at 200 of its standard errors: docs/real-gliders.md)."""
    from harness.calibrate import HELD_CAVEAT
    start = glider()
    fitted, report = calibrate(replace(short, roll=None), None, params=start, lateral=True)
    held = report["lateral"]["held"]
    assert {"K_MR", "roll_offset", "attitude_misalignment"} <= set(held), held
    assert "K_MR_delta" in report["lateral"]["scaled_with_the_rudder"]  # the one rudder's, said so
    for name, text in held.items():
        assert text.startswith(f"held at its start {start[name]:.6g}") and text.endswith(HELD_CAVEAT), text
        assert fitted[name] == start[name]
    assert "no roll record" in held["K_MR"]


def test_a_recording_without_a_fin_replays_with_the_rudder_at_0_and_says_so_in_one_line(amadeus, tmp_path):
    path = tmp_path / "no-fin.csv"
    write_csv(path, replace(amadeus.part(amadeus.time <= 1300.0), fin=None, battery_roll=None, navigation=None))
    rec = load_recording(path)
    assert rec.fin is None and rec.heading is not None and rec.roll is not None
    assert rec.notes == ["no-fin.csv has no fin column: the rudder is held at 0 (amidships)"]
    run = harness("replay", path, "--output-dir", tmp_path / "r")
    assert run.returncode == 0, run.stderr
    notes = [line for line in run.stderr.splitlines() if line.strip()]
    assert notes == ["harness: note: no-fin.csv has no fin column: the rudder is held at 0 (amidships)"]
    table = np.genfromtxt(tmp_path / "r" / "replay.csv", delimiter=",", names=True)
    assert "rudder_angle" not in table.dtype.names and "heading_recorded" in table.dtype.names
    assert table["heading"][0] == pytest.approx(table["heading_recorded"][0], abs=1e-12)


def test_a_recorded_battery_roll_that_moves_no_mass_is_said_in_one_line(amadeus, tmp_path):
    """The shallow Slocum's battery sits on its long axis (battery_z 0): a recorded battery roll is fed and turns
    nothing, and replay says so (it said nothing, and replay.csv listed the roll as flown)."""
    path = tmp_path / "rolled.csv"
    part = amadeus.part(amadeus.time <= 600.0)
    write_csv(path, replace(part, battery_roll=np.full_like(part.time, 0.1), navigation=None))
    run = harness("replay", path, "--output-dir", tmp_path / "r")
    assert run.returncode == 0, run.stderr
    assert ("harness: note: rolled.csv's battery roll is fed to the FMU, but the glider's battery_z is 0 (the battery "
            "on the long axis): the roll moves no mass and turns nothing") in run.stderr.splitlines()
    plain = tmp_path / "plain.csv"
    write_csv(plain, replace(part, battery_roll=None, navigation=None))
    assert "battery roll" not in harness("replay", plain, "--output-dir", tmp_path / "p").stderr


def test_local_north_and_east_of_a_fix():
    """WGS 84's meridian and parallel at 45 deg against the textbook series for a degree of each (111131.78 m
    and 78846.0 m per degree there), and the wrap at the antimeridian."""
    from harness.recordings import north_east
    north, east = north_east(45.01, 0.01, 45.0, 0.0)
    assert float(north) == pytest.approx(1111.3178, rel=2e-5) and float(east) == pytest.approx(788.460, rel=2e-5)
    north, east = north_east(45.0, -179.995, 45.0, 179.995)
    assert float(north) == 0.0 and float(east) == pytest.approx(788.460, rel=2e-5)


def test_the_surfacing_positions_on_a_constructed_segment():
    """One dive between two fixes: the glider reckons (90, 40), the fix is (100, 50), the FMU flies (80, 60)
    through the water in 1000 s and the current estimated at the fix is (0.01, 0.02) m/s, so that over ground
    it reaches (90, 80): the three distances are those of the plane geometry, and the track is put at the
    fix the dive starts from."""
    from harness.navigation import format_surfacings, surfacings, track
    from harness.recordings import Navigation, Recording
    from harness.replay import segment_currents
    t = np.arange(0.0, 1201.0, 10.0)
    depth = np.where((t > 100) & (t < 1100), 20.0 * np.sin(np.pi * (t - 100) / 1000) ** 2 + 0.5, 0.5)
    nav = Navigation((45.0, 7.0), dead_reckoning=np.array([[100.0, 5.0, -3.0], [1090.0, 95.0, 37.0]]),
                     fixes=np.array([[100.0, 5.0, -3.0], [1100.0, 105.0, 47.0]]),
                     currents=np.array([[1100.0, 0.01, 0.02]]))
    zeros = np.zeros_like(t)
    rec = Recording("constructed", t, depth, zeros, zeros, zeros, navigation=nav)
    assert nav.dives(rec.time, rec.depth) == [(0, 1)]
    current_north, current_east = segment_currents(rec)
    assert np.all(current_north == 0.01) and np.all(current_east == 0.02)
    s = np.clip((t - 100.0) / 1000.0, 0.0, 1.0)
    flown = dict(water_north=80.0 * s + 7.0, water_east=60.0 * s - 2.0, current_north=current_north,
                 current_east=current_east)
    flown["north"] = flown["water_north"] + current_north * t
    flown["east"] = flown["water_east"] + current_east * t
    placed = track(rec, flown)
    assert placed["water_north"][10] == pytest.approx(5.0) and placed["water_east"][10] == pytest.approx(-3.0)
    (row,) = surfacings(rec, flown)
    assert row["underwater"] == 1000.0 and row["fix"] == [105.0, 47.0]
    assert row["dead_reckoning"] == [95.0, 37.0] and row["dead_reckoning_error"] == pytest.approx(math.hypot(10, 10))
    assert row["through_water"] == pytest.approx([85.0, 57.0])
    assert row["through_water_error"] == pytest.approx(math.hypot(20, 10))
    assert row["over_ground"] == pytest.approx([95.0, 77.0])
    assert row["over_ground_error"] == pytest.approx(math.hypot(10, 30))
    assert format_surfacings([row]) == ("surfacing at 1100 s after 1000 s: from the GPS fix, the glider's dead "
                                        "reckoning 14 m, the FMU without current 22 m, the FMU with the glider's "
                                        "current estimate 32 m (current +0.010 N, +0.020 E m/s)")
