"""The flight engine (harness/engine.py): the same numbers through FMI 2.0 and FMI 3.0 (the paper's flight,
a replay, a calibration), and its own behaviour in both: a refused value surfaces as FlightError with the
FMU's message, corners are communication points, rates reach the FMU, a reset leaves no trace, warnings
reach the caller, the model-exchange derivatives; and --fmi on the command line."""

import math
import shutil

import numpy as np
import pytest

from conftest import REPO, harness, one_line_error
from harness import engine, fly
from harness.calibrate import calibrate
from harness.errors import FlightError
from harness.replay import Replayer
from harness.schedules import CsvSchedule, PaperSchedule

BUILDS = {2: REPO / "build" / "Glider.fmu", 3: REPO / "build" / "fmi3" / "Glider.fmu"}
AMADEUS = REPO / "recordings" / "amadeus-2014-204-05-000.[de]bd"
VERSIONS = pytest.mark.parametrize("version", [2, 3])


def assert_same(a, b):
    assert a.dtype.names == b.dtype.names and len(a) == len(b)
    for name in a.dtype.names:
        np.testing.assert_array_equal(a[name], b[name], err_msg=name)


@pytest.fixture(scope="module")
def amadeus(fmu):
    from harness.recordings import load_recording
    return load_recording(AMADEUS)


# ---- the same numbers through both versions (co-simulation: the same C model behind both layers)

def test_the_paper_flight_is_the_same_through_fmi2_and_fmi3(fmu):
    flights = [fly(PaperSchedule(), 2000, 1.0, fmu=BUILDS[v]) for v in (2, 3)]
    assert flights[0]["x"][-1] > 500 and np.ptp(flights[0]["z"]) > 20
    assert_same(*flights)  # bit for bit: every output at every second


def test_check_flies_the_fmi3_build_to_the_golden_result(fmu):
    run = harness("check", "--fmi", "3")
    assert run.returncode == 0, run.stdout + run.stderr
    assert "PASS  matches the golden result" in run.stdout and "8 passed, 0 failed" in run.stdout


def test_a_replay_is_the_same_through_fmi2_and_fmi3(amadeus):
    flown = []
    for v in (2, 3):
        replayer = Replayer(BUILDS[v])
        try:
            flown.append(replayer.fly(amadeus, {}))
        finally:
            replayer.close()
    assert set(flown[0]) == set(flown[1]) and len(flown[0]["z"]) == len(amadeus.time)
    assert np.ptp(flown[0]["heading"]) > 1.0 and np.ptp(flown[0]["rudder_angle"]) > 0.5  # a replay in 3-D
    for name in flown[0]:
        for key, values in (flown[0][name].items() if name == "track" else [(name, flown[0][name])]):
            other = flown[1][name][key] if name == "track" else flown[1][name]
            np.testing.assert_array_equal(values, other, err_msg=f"{name} {key}")


def test_a_calibration_is_the_same_through_fmi2_and_fmi3(amadeus):
    fits = [calibrate(amadeus, ("ballast_density", "K_D0", "K_M"), (0.0, 2000.0), fmu=BUILDS[v]) for v in (2, 3)]
    (fitted2, report2), (fitted3, report3) = fits
    assert report2["flights"] > 5
    assert fitted2 == fitted3  # every fitted value bit for bit
    assert report2 == dict(report3)


# ---- the engine's own behaviour, in both versions

@VERSIONS
def test_a_refused_value_is_a_flight_error_with_the_fmus_reason(fmu, version):
    call = "fmi2SetReal" if version == 2 else "fmi3SetFloat64"
    with pytest.raises(FlightError, match=f"the FMU stopped the flight: {call} failed with status 3.*"
                                          f"ballast_mass must be a finite number"):
        engine.fly(BUILDS[version], [engine.Controller("ballast_mass", lambda t, outputs: math.nan)], 10.0)
    exit_init = "fmi2ExitInitializationMode" if version == 2 else "fmi3ExitInitializationMode"
    with pytest.raises(FlightError, match=f"{exit_init} failed.*the volume v must be positive"):
        engine.fly(BUILDS[version], stop_time=10.0, start_values={"v": 0.0})
    with pytest.raises(FlightError, match="stopped at t = .*: "):  # a diverging flight: fmi2Discard / fmi3Discard
        engine.fly(BUILDS[version], stop_time=600.0, step=600.0, start_values={"K_Q": 0.0, "K_M": -1e5})


class Spy(engine.Input):
    """A source that passes another's values on and notes every point it is read at and every step."""
    coupled = True

    def __init__(self, inner):
        self.inner, self.names, self.has_rates = inner, inner.names, inner.has_rates
        self.read, self.steps = [], []

    def corners(self, start, stop, limit):
        return self.inner.corners(start, stop, limit)

    def values(self, t, outputs):
        self.read.append(t)
        return self.inner.values(t, outputs)

    def rates(self, t, h):
        return self.inner.rates(t, h)

    def advance(self, t, h):
        self.steps.append((t, h))


def write_schedule(path, rows):
    path.write_text("time,ballast_mass\n" + "".join(f"{t!r},{m!r}\n" for t, m in rows))
    return path


@VERSIONS
def test_corners_are_communication_points_not_recorded(fmu, tmp_path, version):
    schedule = CsvSchedule(write_schedule(tmp_path / "s.csv", [(0.0, 2.2), (140.5, 2.2), (140.5, 0.56),
                                                                 (333.3, 0.56), (350.0, 1.5), (600.0, 1.5)]))
    spy = Spy(engine.Schedule.of("ballast_mass", schedule))
    rows = engine.fly(BUILDS[version], [spy], 600.0, 100.0)
    assert rows["time"].tolist() == [0.0, 100.0, 200.0, 300.0, 400.0, 500.0, 600.0]  # the grid only
    ends = [t + h for t, h in spy.steps]
    assert [t for t, _ in spy.steps] == [0.0, 100.0, 140.5, 200.0, 300.0, 333.3, 350.0, 400.0, 500.0]
    assert ends == [t for t, _ in spy.steps[1:]] + [600.0]
    assert 140.5 in spy.read and 333.3 in spy.read
    fine = engine.fly(BUILDS[version], [engine.Schedule.of("ballast_mass", schedule)], 600.0, 0.5)
    on_grid = np.searchsorted(fine["time"], rows["time"])
    assert np.max(np.abs(rows["z"] - fine["z"][on_grid])) < 1e-5  # the tolerance, not the step


@VERSIONS
def test_rates_reach_the_fmu(fmu, version):
    """A 50 s ramp flown as one communication step: with its slope the tank follows the ramp as the 0.1 s flight
    does; held, it does not."""
    heavy, light = 2.2, 1.2  # the ramp 2.2 -> 1.2 kg over [0, 50] s, a schedule with its slope and corners
    value = lambda t, outputs=None: heavy + (light - heavy) * min(max(t, 0.0), 50.0) / 50.0  # noqa: E731
    slope = lambda t: (light - heavy) / 50.0 if 0.0 <= t < 50.0 else 0.0  # noqa: E731
    corners = lambda start, stop, limit: [0.0, 50.0]  # noqa: E731
    one_step = engine.fly(BUILDS[version], [engine.Schedule("ballast_mass", value, slope, corners)], 50.0, 50.0)
    fine = engine.fly(BUILDS[version], [engine.Schedule("ballast_mass", value, slope, corners)], 50.0, 0.1)
    held = engine.fly(BUILDS[version], [engine.Schedule("ballast_mass", value, None, corners)], 50.0, 50.0)
    assert abs(one_step["tank_mass"][-1] - fine["tank_mass"][-1]) < 1e-6
    assert abs(one_step["z"][-1] - fine["z"][-1]) < 1e-6
    assert abs(held["tank_mass"][-1] - fine["tank_mass"][-1]) > 0.1  # held at 2.2 kg, the tank never left it
    if version == 3:
        assert_same(one_step, engine.fly(BUILDS[2], [engine.Schedule("ballast_mass", value, slope, corners)],
                                         50.0, 50.0))


@VERSIONS
def test_a_reset_between_flights_leaves_no_trace(fmu, amadeus, version):
    from harness.replay import glider, inputs
    u = inputs(amadeus, glider())
    start = dict(x0=0.0, z0=float(amadeus.depth[0]), theta0=float(amadeus.pitch[0]), U0=0.0, W0=0.0, Q0=0.0,
                 rudder_limit=0.5)
    recording = engine.Recording(amadeus.time, u)
    held = engine.Controller(["ballast_mass", "battery_position", "density_offset"], lambda t, o: (2.2, 0.0, 0.0))
    with engine.CoSimulation(BUILDS[version]) as instance:
        first = instance.fly([recording], times=amadeus.time, start_values=start)
        with pytest.raises(FlightError, match="volume v must be positive"):
            instance.fly([recording], times=amadeus.time, start_values={**start, "v": 0.0})
        again = instance.fly([recording], times=amadeus.time, start_values=start)
        after_rates = instance.fly([held], 600.0, 10.0)  # FMI 3.0: the rates the replay set are gone
    assert_same(first, again)
    assert_same(after_rates, engine.fly(BUILDS[version], [held], 600.0, 10.0))


@VERSIONS
def test_the_fmus_warnings_reach_the_caller(fmu, version):
    said = []
    engine.fly(BUILDS[version], [engine.Controller("ballast_mass", lambda t, o: 3.0)], 5.0, on_warning=said.append)
    assert said and said[0].startswith("[WARNING]") and "ballast_mass 3 kg is outside" in said[0]
    with pytest.warns(engine.FMUWarning, match="clamped"):
        engine.fly(BUILDS[version], [engine.Controller("ballast_mass", lambda t, o: 3.0)], 5.0)


def test_a_recording_of_the_paper_corners_flies_the_paper_schedule(fmu):
    corners = PaperSchedule().corners(2000.0)
    recording = engine.Recording([t for t, _ in corners], {"ballast_mass": [m for _, m in corners]})
    flown = engine.fly(BUILDS[3], [recording], 2000.0, 1.0)
    paper = fly(PaperSchedule(), 2000, 1.0, fmu=BUILDS[3])
    np.testing.assert_allclose(flown["ballast_mass"], paper["ballast_mass"], rtol=0, atol=1e-12)
    for name in ("x", "z", "theta", "tank_mass"):
        np.testing.assert_allclose(flown[name], paper[name], rtol=0, atol=1e-9, err_msg=name)


def test_sources_are_checked_before_anything_flies(fmu):
    from harness.errors import UsageError
    paper = engine.Schedule.of("ballast_mass", PaperSchedule())
    with pytest.raises(UsageError, match="no input.*thruster_speed.*its inputs: ballast_mass"):
        engine.fly(BUILDS[2], [engine.Controller("thruster_speed", lambda t, o: 0.0)], 10.0)
    with pytest.raises(UsageError, match="ballast_mass are driven by more than one source"):
        engine.fly(BUILDS[2], [paper, engine.Controller("ballast_mass", lambda t, o: 2.2)], 10.0)
    with pytest.raises(UsageError, match="BallastController.fmu takes no rate for depth"):
        engine.fly(REPO / "build" / "BallastController.fmu", [engine.Schedule("depth", lambda t, o: t, lambda t: 1.0,
                                                                               lambda a, b, limit: [])], 10.0)


def test_model_exchange_derivatives_vanish_at_the_steady_glide_in_both_versions(fmu):
    from harness.trim import steady_glide
    glide = steady_glide(2.2)
    start = dict(theta0=glide.theta, U0=glide.speed * math.cos(glide.alpha), W0=glide.speed * math.sin(glide.alpha),
                 Q0=0.0)
    found = []
    for version in (2, 3):
        with engine.ModelExchange(BUILDS[version], start, {"ballast_mass": 2.2}) as model:
            found.append((model.fmu.states, model.states(), model.derivatives()))
    (names, x2, dx2), (names3, x3, dx3) = found
    assert names == names3 and np.array_equal(x2, x3) and np.array_equal(dx2, dx3)
    rates = dict(zip(names, dx2))
    for state in ("theta", "momentum_U", "momentum_W", "angular_momentum_CB", "tank_mass"):
        assert abs(rates[state]) < 1e-9, (state, rates[state])
    assert rates["x"] == pytest.approx(glide.horizontal_speed, rel=1e-9)
    assert rates["z"] == pytest.approx(glide.vertical_speed, rel=1e-9)


# ---- --fmi on the command line


COMMANDS = [["fly"], ["check"], ["trim", "--ballast-mass", "2.2"], ["sweep", "--vary", "heavy=2:2.2"], ["golden"],
            ["replay", AMADEUS], ["calibrate", AMADEUS]]


@pytest.fixture(scope="module")
def fmi2_only_checkout(fmu, tmp_path_factory):
    """A copy of the harness beside a build with no build/fmi3/."""
    root = tmp_path_factory.mktemp("checkout")
    shutil.copytree(REPO / "harness", root / "harness", ignore=shutil.ignore_patterns("__pycache__"))
    shutil.copy(REPO / "modelDescription.xml", root)
    (root / "build").mkdir()
    shutil.copy(BUILDS[2], root / "build")
    return root


@pytest.mark.parametrize("command", COMMANDS, ids=lambda c: c[0])
def test_fmi3_without_an_fmi3_build_says_how_to_build_it(fmi2_only_checkout, command, tmp_path):
    run = harness(*command, "--fmi", "3", cwd=fmi2_only_checkout, timeout=120)
    one_line_error(run, 2, f"harness {command[0]}: ", "build/fmi3/Glider.fmu does not exist", "run ./build.sh first")
    assert not (fmi2_only_checkout / "out").exists()


@pytest.mark.parametrize("command", COMMANDS, ids=lambda c: c[0])
def test_fmi_and_an_fmu_of_another_version_are_refused(fmu, command):
    run = harness(*command, "--fmi", "3", "--fmu", BUILDS[2], timeout=120)
    one_line_error(run, 2, "--fmi 3:", "is an FMI 2.0 FMU")
