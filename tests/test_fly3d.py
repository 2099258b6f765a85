"""fly and trim in three dimensions through the command line: the rudder, the battery roll and the current held
or scheduled, trim's steady spiral and a long flight settling onto it, mirrored turns, the track's plots, and
every bad command refused in one line with nothing written."""

import json
import math

import numpy as np
import pytest

from conftest import REPO, harness
from harness import checks, results as results_io
from harness.spiral import steady_spiral
from harness.trim import SPIRAL_STATES, spiral_stability

# A 1500 s flight at tolerance 1e-10 ends on the spiral to about 1e-10 relative (measured: turn rate 6.3e-11,
# roll 6.7e-12, pitch 3.3e-11, descent rate 6.0e-11 at a rudder of -10 deg): its slowest mode decays at
# 0.25/s, so what is left is the integrator's.
SETTLED = 1e-8
PRINTED = 2e-5  # trim prints six significant digits (rates) or six decimals (angles in rad, speeds)


def constant_ballast(tmp_path, mass=2.2, **columns):
    """A schedule of one row: the ballast (and any steering columns) held from 0 s on."""
    path = tmp_path / "constant.csv"
    header = ",".join(["time", "ballast_mass", *columns])
    path.write_text(f"{header}\n" + ",".join(repr(float(v)) for v in (0.0, mass, *columns.values())) + "\n")
    return path


def printed(stdout, label):
    """The first number trim prints on the line that starts with label."""
    line = next(line for line in stdout.splitlines() if line.strip().startswith(label))
    return float(line.strip()[len(label):].split()[0])


def refused(run):
    """Exit 2, one line on stderr, no traceback."""
    return run.returncode == 2 and run.stderr.count("\n") == 1 and "Traceback" not in run.stderr


def test_trim_with_the_rudder_amidships_is_the_planes_trim_exactly(fmu):
    plane = harness("trim", "--ballast-mass", 2.2)
    assert plane.returncode == 0, plane.stderr
    for extra in (("--rudder", 0), ("--rudder", 0, "--battery-roll", 0), ("--battery-roll", "-0")):
        run = harness("trim", "--ballast-mass", 2.2, *extra)
        assert run.returncode == 0 and run.stdout == plane.stdout, (extra, run.stdout, run.stderr)


def test_trim_does_not_depend_on_the_start_values(fmu):
    """The steady motion and its stability are the glider's, not its start's: trim linearized the glide in the
    plane at the user's roll0 and V0 (roll0 = 3 rad made the default dive "UNSTABLE", and the spiral at 10 deg
    of rudder then "no stable steady glide")."""
    for steering in ((), ("--rudder", 10)):
        plain = harness("trim", "--ballast-mass", 2.2, *steering)
        assert plain.returncode == 0, plain.stderr
        for start in (("roll0=3.0",), ("V0=1",), ("roll0=1", "P0=0.1", "R0=0.3")):
            run = harness("trim", "--ballast-mass", 2.2, *steering, *(a for s in start for a in ("--param", s)))
            assert run.returncode == 0 and run.stdout == plain.stdout, (steering, start, run.stdout, run.stderr)


@pytest.fixture(scope="module")
def turns(fmu, tmp_path_factory):
    """trim and a 1500 s fly at a held rudder of +10 and -10 deg, diving at 2.2 kg."""
    found = {}
    for degrees in (10, -10):
        out = tmp_path_factory.mktemp(f"rudder{degrees}")
        trim = harness("trim", "--ballast-mass", 2.2, "--rudder", degrees)
        assert trim.returncode == 0, trim.stderr
        fly = harness("fly", "--schedule-csv", constant_ballast(out), "--stop-time", 1500, "--step", 10,
                      "--param", "tolerance=1e-10", "--rudder", degrees, "--output-dir", out / "flight")
        assert fly.returncode == 0, fly.stderr
        found[degrees] = (trim.stdout, out / "flight", fly.stdout)
    return found


FLOWN_AS = dict(turn_rate="turn_rate", roll="roll", pitch="theta", descent_rate="z_rate", speed="speed",
                side_slip="side_slip", alpha="alpha")
TRIM_LINES = dict(turn_rate="turn rate", roll="roll", pitch="pitch", descent_rate="descent rate", speed="speed",
                  side_slip="side-slip", alpha="angle of attack")


@pytest.mark.parametrize("degrees", [10, -10])
def test_a_long_flight_at_the_held_rudder_settles_on_trims_spiral(turns, degrees):
    stdout, folder, flown = turns[degrees]
    assert stdout.startswith("stable steady spiral (dive, turning to " + ("starboard" if degrees > 0 else "port"))
    spiral = steady_spiral(2.2, math.radians(degrees))
    end = results_io.read_csv(folder / "results.csv")[-1]
    for name, column in FLOWN_AS.items():
        assert end[column] == pytest.approx(getattr(spiral, name), rel=SETTLED), name
        assert end[column] == pytest.approx(printed(stdout, TRIM_LINES[name]), rel=PRINTED), name
    radius = math.hypot(end["north_rate"], end["east_rate"]) / abs(end["turn_rate"])  # no current: over ground
    assert radius == pytest.approx(spiral.turn_radius, rel=SETTLED)
    assert radius == pytest.approx(printed(stdout, "turn radius"), rel=PRINTED)
    assert abs(spiral.turn_rate) > 5e-3 and abs(spiral.roll) > 5e-3  # a real turn
    # the summary's steady part is compared with the spiral, not with the glide in the plane
    glide = json.loads((folder / "summary.json").read_text())["glides"][0]
    assert glide["trim"]["turn_rate"] == spiral.turn_rate
    assert all(abs(v) < 1e-8 for v in glide["trim_difference"].values()), glide["trim_difference"]
    assert "left the plane" in flown


def test_a_turning_flights_summary_measures_its_way_over_ground(turns):
    """summary.json's distances out of the plane are along the track over ground, x and y: x alone (as in the
    plane) made a circling glider's mean horizontal speed 0.085 m/s, and its glides' distances negative."""
    _, folder, _ = turns[10]
    summary = json.loads((folder / "summary.json").read_text())
    flown = results_io.read_csv(folder / "results.csv")
    spiral = steady_spiral(2.2, math.radians(10))
    over_ground = spiral.turn_radius * abs(spiral.turn_rate)  # no current
    assert summary["totals"]["mean_horizontal_speed"] == pytest.approx(over_ground, rel=0.02)
    assert abs(flown["x"][-1] - flown["x"][0]) < 0.5 * summary["totals"]["horizontal_distance"]  # it circled
    assert all(glide["horizontal_distance"] > 0 for glide in summary["glides"])


def test_the_two_turns_mirror(turns):
    """Rudder +10 and -10 deg: the same speed, pitch, descent; turn rate, roll, side-slip and the track's
    lateral position opposite (the start heads north: east is the lateral axis)."""
    plus = results_io.read_csv(turns[10][1] / "results.csv")
    minus = results_io.read_csv(turns[-10][1] / "results.csv")
    for name in ("speed", "theta", "alpha", "z", "z_rate", "north", "x"):
        np.testing.assert_allclose(plus[name], minus[name], rtol=1e-9, atol=1e-9, err_msg=name)
    for name in ("turn_rate", "roll", "side_slip", "east", "y", "yaw"):
        np.testing.assert_allclose(plus[name], -minus[name], rtol=1e-9, atol=1e-9, err_msg=name)
    for label in ("turn rate", "roll", "side-slip"):
        assert printed(turns[10][0], label) == -printed(turns[-10][0], label)
    for label in ("speed", "pitch", "descent rate", "turn radius"):
        assert printed(turns[10][0], label) == printed(turns[-10][0], label)


def test_a_turn_by_the_battery_roll_settles_on_trims_spiral(fmu, tmp_path):
    params = ("--param", "battery_mass=9", "--param", "battery_z=0.05")
    trim = harness("trim", "--ballast-mass", 0.56, "--battery-roll", -15, *params)
    assert trim.returncode == 0, trim.stderr
    assert trim.stdout.startswith("stable steady spiral (climb, turning to port")
    out = tmp_path / "flight"
    fly = harness("fly", "--schedule-csv", constant_ballast(tmp_path, 0.56), "--stop-time", 1500, "--step", 10,
                  "--param", "tolerance=1e-10", "--battery-roll", -15, *params, "--output-dir", out)
    assert fly.returncode == 0, fly.stderr
    spiral = steady_spiral(0.56, 0.0, math.radians(-15), dict(battery_mass=9.0, battery_z=0.05))
    end = results_io.read_csv(out / "results.csv")[-1]
    for name, column in FLOWN_AS.items():
        assert end[column] == pytest.approx(getattr(spiral, name), rel=SETTLED), name
        assert end[column] == pytest.approx(printed(trim.stdout, TRIM_LINES[name]), rel=PRINTED), name
    assert end["battery_roll_angle"] == math.radians(-15)


@pytest.mark.parametrize("ballast, rudder", [(2.2, 0.2), (0.56, -0.3)])
def test_trims_spiral_is_an_equilibrium_of_the_fmus_own_derivatives(fmu, ballast, rudder):
    """What trim linearizes about: the FMU's derivatives of the turn's states vanish there (to round-off), and
    the turn rate is the FMU's yaw rate: harness/spiral.py's balances, solved apart, are the FMU's."""
    from harness.engine import ModelExchange
    spiral = steady_spiral(ballast, rudder)
    (U, V, W), (P, Q, R) = spiral.body_velocity, spiral.body_rates
    start = dict(roll0=spiral.roll, theta0=spiral.pitch, U0=U, V0=V, W0=W, P0=P, Q0=Q, R0=R, z0=5.0)
    with ModelExchange(fmu, start, dict(ballast_mass=ballast, rudder_angle=rudder)) as model:
        rates = dict(zip(model.fmu.states, model.derivatives()))
    assert max(abs(rates[name]) for name in SPIRAL_STATES) < 1e-14
    assert rates["yaw"] == pytest.approx(spiral.turn_rate, rel=1e-14)
    assert spiral_stability(spiral, fmu=fmu).stable


def test_a_scheduled_rudder_is_the_held_one_bit_for_bit_and_claims_no_steady_motion(fmu, tmp_path):
    rudder = math.radians(10)
    held, scheduled = tmp_path / "held", tmp_path / "scheduled"
    (tmp_path / "h").mkdir()
    (tmp_path / "s").mkdir()
    run = harness("fly", "--schedule-csv", constant_ballast(tmp_path / "h"), "--stop-time", 300, "--rudder", 10,
                  "--output-dir", held)
    assert run.returncode == 0, run.stderr
    run = harness("fly", "--schedule-csv", constant_ballast(tmp_path / "s", rudder_angle=rudder), "--stop-time", 300,
                  "--output-dir", scheduled)
    assert run.returncode == 0, run.stderr
    a, b = (results_io.read_csv(f / "results.csv") for f in (held, scheduled))
    assert list(b["rudder_angle"]) == [rudder] * len(b)
    for name in a.dtype.names:
        assert np.array_equal(a[name], b[name]), name
    glide = json.loads((scheduled / "summary.json").read_text())["glides"][0]
    assert glide["trim"] == dict(error="rudder_angle scheduled: no steady motion to compare")
    assert json.loads((scheduled / "summary.json").read_text())["flight"]["schedule"]["inputs"] == ["rudder_angle"]


def test_a_rudder_schedule_steps_and_ramps_as_the_ballast_does_fmi_2_and_3_alike(fmu, tmp_path):
    schedule = tmp_path / "steer.csv"
    schedule.write_text("time,ballast_mass,rudder_angle,battery_roll\n0,2.2,0,0\n50.5,2.2,0,0\n50.5,2.2,0.2,0\n"
                        "100,2.2,-0.2,0.1\n150,2.2,-0.2,0.1\n")
    flights = {}
    for fmi in (2, 3):
        out = tmp_path / f"fmi{fmi}"
        run = harness("fly", "--schedule-csv", schedule, "--stop-time", 200, "--fmi", fmi, "--output-dir", out)
        assert run.returncode == 0, run.stderr
        flights[fmi] = results_io.read_csv(out / "results.csv")
    r = flights[2]
    for name in r.dtype.names:
        assert np.array_equal(r[name], flights[3][name]), name
    t = r["time"]
    expected = np.interp(t, [0, 50.5, 100, 150], [0, 0.2, -0.2, -0.2])
    expected[t < 50.5] = 0.0
    np.testing.assert_allclose(r["rudder_angle"], expected, rtol=0, atol=1e-15)
    assert np.all(r["turn_rate"][t <= 50] == 0) and r["turn_rate"][t == 60][0] > 0  # in the plane until the step
    assert r["battery_roll_angle"][-1] == pytest.approx(0.1, abs=1e-12)


def test_a_cross_current_drifts_the_track_and_changes_nothing_through_the_water(fmu, tmp_path):
    still, drift = tmp_path / "still", tmp_path / "drift"
    for out, extra in ((still, ()), (drift, ("--current", "0.05,0.1"))):
        run = harness("fly", "--stop-time", 600, "--param", "tolerance=1e-10", "--output-dir", out, *extra)
        assert run.returncode == 0, run.stderr
    a, b = (results_io.read_csv(f / "results.csv") for f in (still, drift))
    # the positions enter the integrator's error scale, so the two take steps apart by round-off
    # (docs/three-dimensions.md: 1.4e-9 m at tolerance 1e-8, a hundred times less at 1e-10)
    for name in ("speed", "theta", "alpha", "z"):
        np.testing.assert_allclose(a[name], b[name], rtol=0, atol=1e-10, err_msg=name)
    np.testing.assert_allclose(b["north"] - a["north"], 0.05 * a["time"], atol=1e-8)
    np.testing.assert_allclose(b["east"] - a["east"], 0.1 * a["time"], atol=1e-8)
    assert not (still / "track.png").exists() and (drift / "track.png").exists()
    summaries = [json.loads((f / "summary.json").read_text())["glides"][0] for f in (still, drift)]
    assert summaries[0]["trim"] == summaries[1]["trim"]


def test_a_turning_flight_plots_its_track_from_above(turns):
    folder = turns[10][1]
    for name in ("track.png", "roll_heading.png"):
        png = folder / name
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000, name
    assert "9 plots" in turns[10][2]



def test_check_judges_a_turning_flight_by_its_way_through_the_water(turns):
    """In a turn x decreases, as it should: out of the plane check asks instead that the horizontal velocity
    through the water along the heading never be negative. It passes on the turn and fails on the same flight
    with its body velocities reversed."""
    folder = turns[10][1]
    run = harness("check", folder, "--no-golden")  # one long dive: "has dives and climbs" fails, as it should
    assert "PASS  flies forwards through the water" in run.stdout, run.stdout + run.stderr
    assert "x never decreases" not in run.stdout
    flown = results_io.read_csv(folder / "results.csv")
    assert np.diff(flown["x"]).min() < -1.0  # the turn takes x back
    backwards = flown.copy()
    for name in ("U", "V", "W"):
        backwards[name] = -flown[name]
    found = {c.name: c for c in checks.check_flight(backwards, [])}
    assert not found["flies forwards through the water"].passed


@pytest.mark.parametrize("args, message", [
    (("fly", "--rudder", 30), "--rudder 30 deg is beyond +-rudder_limit = 0.45 rad"),
    (("fly", "--rudder", -25.8), "--rudder -25.8 deg is beyond +-rudder_limit"),
    (("fly", "--battery-roll", 40), "--battery-roll 40 deg is beyond +-battery_roll_limit = 0.52 rad"),
    (("fly", "--battery-roll", 10, "--param", "battery_roll_limit=0.1"), "beyond +-battery_roll_limit = 0.1 rad"),
    (("fly", "--param", "rudder_angle=0.5"), "rudder_angle 0.5 rad (28.65 deg) (held by --param or --params) is beyond"),
    (("fly", "--rudder", "nan"), "argument --rudder: expected a finite number, got 'nan'"),
    (("fly", "--rudder", "1_0"), "argument --rudder: expected a finite number"),
    (("fly", "--battery-roll", "inf"), "argument --battery-roll: expected a finite number"),
    (("fly", "--current", "0.1"), "two or three comma-separated numbers"),
    (("fly", "--current", "0.1,0.2,0.3,0.4"), "two or three comma-separated numbers"),
    (("fly", "--current", "0.1,north"), "expected N,E or N,E,D in m/s"),
    (("fly", "--current", "nan,0"), "must be finite"),
    (("fly", "--rudder", 5, "--param", "rudder_angle=0.1"), "--rudder and --param rudder_angle both set rudder_angle"),
    (("fly", "--current", "0,0.1", "--param", "current_east=0.1"), "--current and --param current_east both set"),
    (("trim", "--ballast-mass", 2.2, "--rudder", 26), "--rudder 26 deg is beyond +-rudder_limit"),
    (("trim", "--ballast-mass", 2.2, "--battery-roll", -30), "--battery-roll -30 deg is beyond"),
    (("trim", "--ballast-mass", 2.2, "--current", "0,1"), "unrecognized arguments: --current"),
    (("check", "--rudder", 5), "unrecognized arguments: --rudder"),
])
def test_bad_steering_is_refused_in_one_line_with_nothing_written(fmu, tmp_path, args, message):
    out = tmp_path / "out"
    run = harness(*args, *(("--output-dir", out) if args[0] == "fly" else ()))
    assert refused(run), (run.returncode, run.stderr)
    assert message in run.stderr, run.stderr
    assert not out.exists()


@pytest.mark.parametrize("rows, extra, message", [
    ("time,ballast_mass,rudder_angle\n0,2.2,0\n10,2.2,0.5\n", (), "row 3: rudder_angle 0.5 rad is beyond +-0.45 rad"),
    ("time,ballast_mass,battery_roll\n0,2.2,-0.6\n", (), "row 2: battery_roll -0.6 rad is beyond +-0.52 rad"),
    ("time,ballast_mass,rudder_angle\n0,2.2,nan\n", (), "must be finite"),
    ("time,ballast_mass,rudder_angle\n0,2.2\n", (), "row 2: expected 3 columns, got 2"),
    ("time,ballast_mass,rudder\n0,2.2,0\n", (), "optionally followed by rudder_angle and battery_roll"),
    ("time,ballast_mass,rudder_angle,rudder_angle\n0,2.2,0,0\n", (), "each once"),
    ("time,ballast_mass,rudder_angle\n0,2.2,0.1\n", ("--rudder", 5), "rudder_angle is both held"),
    ("time,ballast_mass,battery_roll\n0,2.2,0.1\n", ("--param", "battery_roll=0.1"), "battery_roll is both held"),
])
def test_bad_steering_schedules_are_refused_in_one_line_with_nothing_written(fmu, tmp_path, rows, extra, message):
    schedule = tmp_path / "s.csv"
    schedule.write_text(rows)
    out = tmp_path / "out"
    run = harness("fly", "--schedule-csv", schedule, "--stop-time", 10, *extra, "--output-dir", out)
    assert refused(run), (run.returncode, run.stderr)
    assert message in run.stderr, run.stderr
    assert not out.exists()


def test_a_negative_number_in_exponent_form_is_a_value(fmu):
    """`--rudder -1e-3` is the value -1e-3 (argparse took -1 and -.5 as values but -1e-3 as an option, and refused
    the command as "expected one argument")."""
    spaced, joined = harness("trim", "--ballast-mass", 2.2, "--rudder", "-1e-3"), harness("trim", "--ballast-mass", 2.2,
                                                                                        "--rudder=-1e-3")
    assert spaced.returncode == 0 and spaced.stdout == joined.stdout and "turning to port" in spaced.stdout, spaced.stderr


def test_a_raised_limit_lets_the_command_through(fmu, tmp_path):
    run = harness("trim", "--ballast-mass", 2.2, "--rudder", 30, "--param", "rudder_limit=0.6")
    assert run.returncode == 0 and "rudder +0.523599 rad (+30.000 deg)" in run.stdout, run.stderr


def test_a_flight_whose_steering_turns_nothing_is_summarized_with_no_radius(fmu, tmp_path):
    """The battery rolled on the default glider (its battery has no mass): the spiral the summary compares with
    does not turn, and its radius is null in summary.json (JSON has no infinity: fly once stopped on it with an
    internal error)."""
    out = tmp_path / "out"
    run = harness("fly", "--stop-time", 600, "--battery-roll", 15, "--output-dir", out, "--no-progress")
    assert run.returncode == 0, run.stderr
    trim = json.loads((out / "summary.json").read_text())["glides"][0]["trim"]
    assert trim["turn_rate"] == 0.0 and trim["turn_radius"] is None
    assert harness("check", out).returncode == 0


def test_trim_says_no_turn_when_the_commands_move_nothing_that_turns(fmu):
    """The default glider's battery has no mass (battery_mass = 0): rolling it turns nothing, and trim says so
    rather than a turn rate of round-off on a circle of 1e42 m."""
    run = harness("trim", "--ballast-mass", 2.2, "--battery-roll", 10)
    assert run.returncode == 0, run.stderr
    assert "no turn: the commands move nothing that turns it" in run.stdout.splitlines()[0]
    assert printed(run.stdout, "turn rate") == 0 and "infinite (no turn)" in run.stdout
    plane = harness("trim", "--ballast-mass", 2.2)
    for label in ("speed", "angle of attack", "pitch", "glide-path angle", "horizontal speed"):
        assert printed(run.stdout, label) == printed(plane.stdout, label), label


def test_trim_does_not_say_a_rudder_turns_nothing(fmu):
    """A rudder of 1e-10 deg turns the glider at some 1e-13 rad/s, below what the balances resolve: trim says that,
    not that the commands move nothing (found by fuzzing)."""
    run = harness("trim", "--ballast-mass", 2.2, "--rudder=1e-10")
    assert run.returncode == 0, run.stderr
    first = run.stdout.splitlines()[0]
    assert "no turn the balances resolve" in first and "move nothing" not in first


def test_trim_of_a_spiral_is_the_same_with_either_fmi_version(fmu):
    runs = [harness("trim", "--ballast-mass", 0.56, "--rudder", -12, "--fmi", fmi) for fmi in (2, 3)]
    assert runs[0].returncode == 0 and runs[0].stdout == runs[1].stdout, (runs[0].stderr, runs[1].stderr)


def test_a_capsized_glider_spirals_upside_down_and_trim_says_so(fmu):
    run = harness("trim", "--ballast-mass", 2.2, "--rudder", 10, "--param", "z_CB_h=-0.1")
    assert run.returncode == 0, run.stderr
    assert "upside down (|pitch| > 90 deg: the glider has capsized)" in run.stdout.splitlines()[0]
    assert abs(printed(run.stdout, "pitch")) > math.pi / 2
