"""The mission: the glider's position through the water (its dead reckoning's speed log and compass), the
BallastController grown into the mission controller (heading autopilot, waypoints, surfacing and the GPS
fix, the current estimate), the mission system in the engine and in Ecos, and `harness mission`."""

import numpy as np
import pytest

from conftest import REPO
from harness import engine
from harness.fmu import BUILDS

HELD = engine.Schedule("ballast_mass", lambda t, o: 2.2, None, lambda start, stop, limit: [])


def ramp(name, value, rate):
    """An open-loop input value + rate * t, its slope given to the FMU."""
    return engine.Schedule(name, lambda t, o: value + rate * t, lambda t: rate, lambda start, stop, limit: [])


@pytest.mark.parametrize("version", [2, 3])
def test_the_position_through_the_water_is_the_ground_position_less_the_integral_of_the_current(fmu, version):
    """Zero current: the same numbers as north and east, to the bit; a ramped current, as FMI 2.0's input
    derivatives and FMI 3.0's rate inputs give it: less its exact integral, to rounding."""
    still = engine.fly(BUILDS[version], [HELD], 200, 1.0, start_values={"heading0": 0.5, "y0": 3.0})
    np.testing.assert_array_equal(still["water_north"], still["north"])
    np.testing.assert_array_equal(still["water_east"], still["east"])
    rows = engine.fly(BUILDS[version], [HELD, ramp("current_north", 0.1, 0.001), ramp("current_east", -0.2, -0.0005)],
                      200, 1.0, start_values={"heading0": 0.5, "y0": 3.0})
    t = rows["time"]
    np.testing.assert_allclose(rows["north"] - rows["water_north"], 0.1 * t + 0.0005 * t ** 2, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rows["east"] - rows["water_east"], -0.2 * t - 0.00025 * t ** 2, rtol=0, atol=1e-12)
    assert np.ptp(rows["north"] - still["north"]) > 10  # the current did carry the glider


def test_the_water_displacement_is_part_of_the_fmu_state_and_a_reset_clears_it(fmu):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(fmu))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    folder = extract(str(fmu))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=folder, modelIdentifier="Glider")
    slave.instantiate()
    try:
        for flight in range(2):
            slave.setupExperiment(startTime=0.0)
            slave.enterInitializationMode()
            slave.exitInitializationMode()
            slave.setReal([vr["current_north"]], [0.3])
            for i in range(10):
                slave.doStep(float(i), 1.0)
            saved = slave.getFMUstate()
            drift = slave.getReal([vr["north"]])[0] - slave.getReal([vr["water_north"]])[0]
            assert drift == pytest.approx(3.0, abs=1e-12)
            slave.setReal([vr["current_north"]], [-1.0])
            slave.doStep(10.0, 1.0)
            slave.setFMUstate(saved)
            assert slave.getReal([vr["north"]])[0] - slave.getReal([vr["water_north"]])[0] == drift
            slave.freeFMUstate(saved)
            slave.reset()
            slave.setupExperiment(startTime=0.0)
            slave.enterInitializationMode()
            assert slave.getReal([vr["water_north"]]) == slave.getReal([vr["north"]])
            slave.exitInitializationMode()
            slave.reset()
    finally:
        slave.freeInstance()


# ---- the controller in the system (harness.mission flies systems/mission.ssp through the engine)

import math  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402

from harness import mission  # noqa: E402

EAST = mission.Route((0.0, 0.0), [(0.0, 400.0), (300.0, 700.0)], [None, None], "east")
DEADBAND = 0.087  # rad, the controller's heading_deadband
CONVERGENCE = 150.0  # s: docs/mission.md's time for the autopilot to bring a 90-degree turn within its deadband


def heading_error(flown):
    return np.angle(np.exp(1j * (flown.rows["heading"][1:] - flown.controller["heading_command"][1:])))


def test_the_autopilot_turns_onto_a_heading_and_holds_it_in_a_cross_current(fmu):
    """Launched north, told to hold east, in 0.2 m/s across it: within the deadband by the documented time,
    and held within it (to the rudder's rate and the one-step coupling: twice it) while steering."""
    flown = mission.fly(None, mission.uniform(0.2, 0.0), controller={"heading_hold": 1, "heading_setpoint": math.pi / 2})
    t = flown.rows["time"][1:]
    steering = flown.controller["mode"][1:] != 0
    error = heading_error(flown)
    inside = np.flatnonzero(np.abs(error) <= DEADBAND)[0]
    assert abs(error[0]) > 1.5 and t[inside] <= CONVERGENCE
    held = steering & (t > CONVERGENCE)
    assert np.max(np.abs(error[held])) < 2 * DEADBAND
    assert np.ptp(flown.rows["north"]) > 300  # the current did push it across its heading


def test_with_no_current_the_dead_reckoning_is_the_true_position(fmu):
    flown = mission.fly(EAST, None, surface_interval=60)
    c, rows = flown.controller, flown.rows
    # the controller's row k is what it reckoned at its step from t[k - 1]
    error = np.hypot(c["dr_north"][1:] - rows["north"][:-1], c["dr_east"][1:] - rows["east"][:-1])
    assert c["surfacings"][-1] >= 2 and np.max(error) < 1e-6
    assert np.max(np.abs(c["fix_error_north"])) < 1e-6 and np.max(np.abs(c["current_north_estimate"])) < 1e-9


@pytest.mark.parametrize("current", [(0.15, -0.1), (-0.05, 0.2)])
def test_a_known_uniform_current_is_recovered_from_the_first_fix(fmu, current):
    flown = mission.fly(EAST, mission.uniform(*current), surface_interval=60)
    first = mission.segments(flown)[0]
    assert first["error"] > 100  # the first yo was flown without knowing it
    np.testing.assert_allclose(first["estimate"], current, rtol=0.01)  # the 1 %
    np.testing.assert_allclose(first["estimate"], current, rtol=0, atol=1e-9)  # what an exact dead reckoning gives
    later = mission.segments(flown)[1:]
    assert later and max(s["error"] for s in later) < 1e-6  # known, it is reckoned with


def test_a_current_profile_is_estimated_as_its_mean_over_the_segment(fmu, tmp_path):
    path = tmp_path / "profile.csv"
    path.write_text("depth,north,east\n0,0.2,0.0\n10,0.1,0.05\n30,-0.1,0.1\n")
    profile = mission.read_current_profile(path)
    flown = mission.fly(EAST, profile, surface_interval=60)
    rows = flown.rows
    north, east = profile.at(rows["z"])
    np.testing.assert_allclose(rows["current_north"], north, atol=1e-12)  # at the glider's depth
    first = mission.segments(flown)[0]
    np.testing.assert_allclose(first["estimate"], first["true_mean_current"], rtol=0.01, atol=1e-4)


def test_waypoints_are_reached_in_order_within_their_radius(fmu):
    results = {}
    for radius in (20.0, 150.0):
        route = mission.Route((0.0, 0.0), [(0.0, 400.0), (300.0, 700.0), (300.0, 300.0)], [radius] * 3, "r")
        flown = mission.fly(route, mission.uniform(0.05, 0.05), surface_interval=60)
        arrivals = mission.arrivals(flown)
        times = [a["reached_at"] for a in arrivals]
        assert None not in times and times == sorted(times)
        c, t = flown.controller, flown.rows["time"]
        for a in arrivals:
            k = int(np.flatnonzero(t == a["reached_at"])[0]) + 1  # the row of the step that counted it
            dr = math.hypot(c["dr_north"][k] - a["north"], c["dr_east"][k] - a["east"])
            before = math.hypot(c["dr_north"][k - 1] - a["north"], c["dr_east"][k - 1] - a["east"])
            assert dr <= radius < before or c["mode"][k] == 0  # within it now, not a step before (or at a fix)
        results[radius] = times
    assert all(wide < narrow for wide, narrow in zip(results[150.0], results[20.0]))


@pytest.mark.parametrize("line_of_sight", [0, 1], ids=["homing", "line of sight"])
def test_mirrored_waypoints_fly_a_mirrored_mission(fmu, line_of_sight):
    """The route and the current mirrored across the first leg's line (north -> -north): the track mirrored,
    the heading h -> pi - h, the rudder and the cross-track error reversed, to round-off."""
    route = mission.Route((0.0, 0.0), [(0.0, 300.0), (200.0, 500.0)], [None, None], "a")
    mirror = mission.Route((0.0, 0.0), [(0.0, 300.0), (-200.0, 500.0)], [None, None], "b")
    guidance = {"line_of_sight": line_of_sight}
    a = mission.fly(route, mission.uniform(0.05, 0.03), surface_interval=60, controller=guidance)
    b = mission.fly(mirror, mission.uniform(-0.05, 0.03), surface_interval=60, controller=guidance)
    assert len(a.rows) == len(b.rows)
    np.testing.assert_allclose(b.rows["north"], -a.rows["north"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(b.rows["east"], a.rows["east"], rtol=0, atol=1e-6)
    np.testing.assert_allclose(b.rows["z"], a.rows["z"], rtol=0, atol=1e-6)
    turned = np.angle(np.exp(1j * (b.rows["heading"] - (math.pi - a.rows["heading"]))))
    assert np.max(np.abs(turned)) < 1e-6
    np.testing.assert_allclose(b.rows["rudder_angle"], -a.rows["rudder_angle"], rtol=0, atol=1e-6)
    assert np.max(np.abs(a.rows["rudder_angle"])) > 0.1
    np.testing.assert_allclose(b.controller["cross_track_error"], -a.controller["cross_track_error"], rtol=0,
                               atol=1e-6)
    assert np.max(np.abs(a.controller["cross_track_error"])) > 10


def test_line_of_sight_guidance_regains_the_line_that_homing_leaves(fmu):
    """In 0.15 m/s across an 800 m leg the first yo, flown blind, leaves the glider some 120 m off the line.
    Homing (Slocum's) then steers straight for the waypoint and closes the line only there; line of sight
    turns back onto it: over the leg's last 300 m the track is within a quarter of that drift of the line,
    homing's beyond half of it. With the current known after the first fix the controller's cross-track
    error (of its dead reckoning) is the true track's, to the integrator's tolerance."""
    route = mission.Route((0.0, 0.0), [(0.0, 800.0)], [None], "east")
    off_line = {}
    for line_of_sight in (0, 1):
        flown = mission.fly(route, mission.uniform(0.15, 0.0), surface_interval=60,
                            controller={"line_of_sight": line_of_sight})
        rows, c = flown.rows, flown.controller
        drift = mission.segments(flown)[0]["error"]
        assert drift > 100
        last_300_m = (rows["east"] > 500) & (c["waypoint_index"] == 1)
        off_line[line_of_sight] = np.nanmax(mission.cross_track(flown)[last_300_m])
        # the controller's row k is what it reckoned from the glider's row k - 1; east is the leg, so the
        # true cross-track error (to starboard, south) is -north
        first_fix = int(np.flatnonzero(np.diff(c["surfacings"]) > 0)[0]) + 1
        steering = (np.arange(len(rows)) > first_fix) & (c["mode"] != 0) & (c["waypoint_index"] == 1)
        np.testing.assert_allclose(c["cross_track_error"][1:][steering[1:]], -rows["north"][:-1][steering[1:]],
                                   rtol=0, atol=1e-6)
    assert off_line[1] < drift / 4 and off_line[0] > drift / 2, off_line


# ---- the command line: `harness mission`, its files and its refusals

def run_cli(*args, cwd=REPO, command="mission"):
    return subprocess.run([sys.executable, "-m", "harness", command, *map(str, args)], cwd=cwd,
                          capture_output=True, text=True, timeout=300)


def test_harness_mission_writes_the_track_the_modes_the_map_and_the_summary(fmu, tmp_path):
    route = tmp_path / "route.csv"
    route.write_text("# launch, then one waypoint 300 m east\nnorth,east,capture_radius\n0,0,30\n0,300,25\n")
    out = tmp_path / "out"
    run = run_cli("--waypoints", route, "--current", "0.05,0", "--surface-interval", "60", "--guidance",
                  "line-of-sight", "--lookahead", "40", "--output-dir", out, "--no-progress")
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in out.iterdir()) == [".harness-output", "map.png", "mission.ssp", "modes.csv",
                                                     "summary.json", "track.csv"]
    import json
    info = json.loads((out / "summary.json").read_text())
    assert info["waypoints"][0]["reached_at"] is not None and info["surfacings"] >= 1
    assert info["fixes"][0]["estimate"] == pytest.approx([0.05, 0.0], abs=1e-9)
    assert info["parameters"]["controller"]["line_of_sight"] == 1 and info["parameters"]["controller"]["lookahead"] == 40
    assert "1 of 1 waypoints reached" in run.stdout


def test_an_fmi3_mission_names_and_writes_the_fmi3_system(fmu, tmp_path):
    """Found by fuzzing: --fmi 3 flew the FMI 3.0 twin but its summary named the FMI 2.0 system, and mission.ssp
    held the FMI 2.0 FMUs."""
    import json
    import zipfile
    route = tmp_path / "route.csv"
    route.write_text("north,east\n0,0\n0,300\n")
    run = run_cli("--waypoints", route, "--fmi", 3, "--stop-time", 100, "--output-dir", tmp_path / "out", "--no-progress")
    assert run.returncode == 0, run.stderr
    assert json.loads((tmp_path / "out" / "summary.json").read_text())["system"] == "systems/mission-fmi3.ssp"
    with zipfile.ZipFile(tmp_path / "out" / "mission.ssp") as ssp, zipfile.ZipFile(ssp.open("resources/Glider.fmu")) as g:
        assert 'fmiVersion="3.0"' in g.read("modelDescription.xml").decode()


def test_a_route_in_latitude_and_longitude_is_flattened_about_its_launch_point(tmp_path):
    path = tmp_path / "route.csv"
    path.write_text("lat,lon\n54.0,7.0\n54.001,7.0\n54.0,7.001\n")
    route = mission.read_waypoints(path)
    assert route.start == (0.0, 0.0)
    assert route.waypoints[0] == pytest.approx((111.195, 0.0), abs=1e-3)
    assert route.waypoints[1] == pytest.approx((0.0, 111.195 * math.cos(math.radians(54))), abs=1e-3)
    assert route.bindings()["glider"]["heading0"] == 0.0


BAD = [
    ("waypoints", "north,east,depth\n0,0,1\n0,100,1\n", "unknown or repeated column(s) depth"),
    ("waypoints", "north,east\n0,0\n0,nan\n", "row 3: east is not a finite number"),
    ("waypoints", "north,east\n0,0\n0,inf\n", "row 3: east is not a finite number"),
    ("waypoints", "lat,lon\n54,7\n91,7\n", "row 3: latitude 91 or longitude 7 is out of range"),
    ("waypoints", "lat,lon\n54,7\n54,181\n", "latitude 54 or longitude 181 is out of range"),
    ("waypoints", "north,east,capture_radius\n0,0,10\n0,100,0\n", "capture_radius 0 m must be positive"),
    ("waypoints", "north,east,capture_radius\n0,0,10\n0,100,-5\n", "capture_radius -5 m must be positive"),
    ("waypoints", "north\n0\n", "the header must name north,east or lat,lon"),
    ("waypoints", "north,east\n0,0\n", "a route needs the launch point and at least one waypoint"),
    ("current-profile", "depth,north,east\n0,0.1,0\n20,0.1,0\n10,0,0\n", "the depths must increase row by row"),
    ("current-profile", "depth,north,east\n0,0.1,0\n10,nan,0\n", "row 3: north is not a finite number"),
    ("current-profile", "depth,north,speed\n0,0.1,0\n", "unknown or repeated column(s) speed"),
    # found by fuzzing: float() read 1_0 as 10 (the command line refuses it), and rows were counted without
    # the comment and blank lines
    ("current-profile", "depth,north,east\n0,1_0,0\n", "row 2 holds a value that is not a number: 0,1_0,0"),
    ("waypoints", "north,east\n# the launch\n\n0,0\n# then\n0,x\n", "row 6 holds a value that is not a number"),
]


@pytest.mark.parametrize("command", ["mission", "sweep"])
@pytest.mark.parametrize("option, text, said", BAD, ids=[b[2][:40] for b in BAD])
def test_a_bad_route_or_profile_is_refused_in_one_line_and_nothing_is_written(tmp_path, option, text, said, command):
    """By `mission`, and by `sweep`, which flies the same waypoint mission."""
    path = tmp_path / "input.csv"
    path.write_text(text)
    out = tmp_path / "out"
    extra = ["--waypoints", tmp_path / "ok.csv"] if option == "current-profile" else []
    (tmp_path / "ok.csv").write_text("north,east\n0,0\n0,100\n")
    if command == "sweep":
        extra += ["--vary", "heavy=2:2.2"]
    run = run_cli(f"--{option}", path, *extra, "--output-dir", out, command=command)
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and str(path) in lines[0] and said in lines[0], run.stderr
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["input.csv", "ok.csv"]


@pytest.mark.parametrize("command", ["mission", "sweep"])
def test_a_bad_current_is_refused_in_one_line(tmp_path, command):
    (tmp_path / "ok.csv").write_text("north,east\n0,0\n0,100\n")
    extra = ["--waypoints", tmp_path / "ok.csv", "--vary", "heavy=2:2.2"] if command == "sweep" else []
    for text in ("0.2", "a,b", "nan,0", "1_0,0"):
        run = run_cli("--current", text, *extra, "--output-dir", tmp_path / "out", command=command)
        assert run.returncode == 2 and len(run.stderr.strip().splitlines()) == 1 and "--current" in run.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("args, said", [
    (["--lookahead", "80"], "--lookahead is line-of-sight guidance's"),
    (["--guidance", "line-of-sight"], "--guidance is an option of a route: give --waypoints FILE"),
    (["--guidance", "line-of-sight", "--lookahead", "0"], "expected a positive number"),
    # found by fuzzing: refused only by the controller, in flight (exit 1); an empty value was taken as no option
    (["--guidance", "line-of-sight", "--lookahead", "1e12"], "--lookahead 1000000000000 m is beyond the controller's "
                                                             "bound of 1000000000 m"),
    (["--waypoints="], "--waypoints is given an empty value"),
    (["--current="], "--current is given an empty value"),
    (["--current-profile="], "--current-profile is given an empty value"),
    (["--stop-time", "1e-9"], "the step 1 s is longer than the mission's 1e-09 s"),
])
def test_guidance_options_without_their_route_or_mode_are_refused(tmp_path, args, said):
    extra = [] if "of a route" in said or "--waypoints=" in args else ["--waypoints", tmp_path / "ok.csv"]
    (tmp_path / "ok.csv").write_text("north,east\n0,0\n0,100\n")
    run = run_cli(*args, *extra, "--output-dir", tmp_path / "out")
    assert run.returncode == 2 and len(run.stderr.strip().splitlines()) == 1 and said in run.stderr, run.stderr
    assert not (tmp_path / "out").exists()


def test_the_readmes_mission_flies_as_the_readme_says(fmu, tmp_path):
    """The README's mission command, as written there: all four waypoints of docs/transect.csv reached, in
    the time the README gives."""
    import json
    import shlex

    from conftest import harness
    line = next(line for line in (REPO / "README.md").read_text().splitlines()
                if line.startswith("python3 -m harness mission "))
    run = harness(*shlex.split(line)[3:], "--output-dir", tmp_path / "out", "--no-progress")
    assert run.returncode == 0, run.stderr
    assert "4 of 4 waypoints reached" in run.stdout
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["duration"] == pytest.approx(15116.0, abs=1.0)
    assert "15 116 s" in (REPO / "README.md").read_text()
