"""The mission as a system of FMUs (systems/mission.ssp and its FMI 3.0 twin systems/mission-fmi3.ssp) under
the harness's flight engine, fmpy's SSP support, the Ecos engine and libcosim, against the harness's closed
loop, with the controller's defaults (the depth mission of three yos) and with waypoints; and the
BallastController FMU on its own."""

import tempfile
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import REPO
from harness import fly, system
from harness.errors import UsageError
from harness.schedules import DepthSchedule

CONTROLLER = REPO / "build" / "BallastController.fmu"
MISSION = dict(target_depth=30.0, surface_depth=5.0, cycles=3)  # as in systems/SystemStructure.ssd
DURATION = 2161.0  # s: the harness's 3-cycle mission at 1 s steps from the system's start ends here


class OneStepLate:
    """The harness's depth logic as a co-simulation master couples two FMUs (Jacobi): the glider
    flies each step on the command the controller computed from the depth one step earlier."""

    def __init__(self, inner, first):
        self.inner, self.pending = inner, first

    def __call__(self, t, outputs):
        command, self.pending = self.pending, self.inner(t, outputs)
        return command


@pytest.fixture(scope="module")
def harness_flights(fmu):
    """The harness's depth mission from the system's start (the glider's parameter bindings: at rest, 0.1 m
    under the sea surface), reacting within the step and one step late."""
    start = system.parameters()["glider"]
    depth = DepthSchedule(MISSION["target_depth"], MISSION["surface_depth"], MISSION["cycles"])
    direct = fly(depth, 20000, 1.0, params=start, stop_when=depth.done, fmu=fmu)
    assert direct["time"][-1] == DURATION
    late = fly(OneStepLate(DepthSchedule(MISSION["target_depth"], MISSION["surface_depth"], MISSION["cycles"]), 2.2),
               DURATION, 1.0, params=start, fmu=fmu)
    return direct, late


def test_controller_fmu_validates_and_inflects_at_its_depths(fmu):
    assert validate_fmu(str(CONTROLLER)) == []
    # a depth that sweeps 0 -> 40 -> 0 m twice: dive, climb, dive, climb, then light for good (2 cycles)
    t = np.arange(0.0, 401.0)
    depth = 40 * np.abs(np.sin(np.pi * t / 200))
    signal = np.array(list(zip(t, depth)), dtype=[("time", float), ("depth", float)])
    r = simulate_fmu(str(CONTROLLER), stop_time=400, output_interval=1, input=signal,
                     start_values={"target_depth": 30, "surface_depth": 5, "cycles": 2},
                     output=["ballast_command", "diving", "cycles_completed"])
    changes = np.flatnonzero(np.diff(r["ballast_command"])) + 1
    assert len(changes) == 3  # heavy -> light at 30 m, light -> heavy at 5 m, heavy -> light at 30 m
    depth_at = np.interp(r["time"][changes] - 1, t, depth)  # the depth it read at the step before
    assert depth_at[0] >= 30 and depth_at[1] <= 5 and depth_at[2] >= 30
    assert r["cycles_completed"][-1] == 2 and r["ballast_command"][-1] == 0.56 and r["diving"][-1] == 0


def test_controller_fmu_refuses_bad_values(fmu):
    from fmpy import extract, read_model_description
    from fmpy.fmi2 import FMU2Slave
    md = read_model_description(str(CONTROLLER))
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slave = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(CONTROLLER)), modelIdentifier="BallastController")
    slave.instantiate()
    slave.setupExperiment()
    slave.enterInitializationMode()
    with pytest.raises(Exception, match="status 3"):
        slave.setReal([vr["depth"]], [float("nan")])
    slave.setReal([vr["surface_depth"]], [40.0])  # shallower-than-target is checked at the end
    with pytest.raises(Exception, match="status 3"):
        slave.exitInitializationMode()
    slave.setReal([vr["surface_depth"]], [5.0])
    slave.exitInitializationMode()  # fixed, the instance goes on
    with pytest.raises(Exception, match="status 3"):
        slave.setReal([vr["target_depth"]], [10.0])  # fixed parameter after initialization
    with pytest.raises(Exception, match="status 3"):
        slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.0)
    slave.doStep(currentCommunicationPoint=0.0, communicationStepSize=1.0)
    assert slave.getReal([vr["ballast_command"]]) == [2.2]
    slave.terminate()
    slave.freeInstance()


def controller_slave(messages=None):
    from fmpy import read_model_description
    from fmpy.fmi2 import FMU2Slave
    from harness.engine import fmi2_callbacks, unzipped
    md = read_model_description(str(CONTROLLER))
    slave = FMU2Slave(guid=md.guid, unzipDirectory=str(unzipped(CONTROLLER)), modelIdentifier="BallastController",
                      instanceName="controller")
    slave.instantiate(callbacks=fmi2_callbacks(messages if messages is not None else []))
    slave.vr = {v.name: v.valueReference for v in md.modelVariables}
    return slave


@pytest.mark.parametrize("bad, words", [
    (dict(surface_depth=-1.0), "surface_depth -1 m and gps_depth 0.5 m must be at or below the surface"),
    (dict(gps_depth=-1.0), "must be at or below the surface (0 m)"),
    (dict(gps_depth=40.0), "gps_depth 40 m must not be deeper than surface_depth"),
    (dict(heavy_mass=0.5), "heavy_mass 0.5 kg must be more than light_mass 0.56 kg"),
    (dict(heading_gain=-1.0), "heading_gain -1 and heading_igain 0.02 must not be negative"),
])
def test_controller_fmu_refuses_parameters_no_mission_can_fly(fmu, bad, words):
    """Found by fuzzing: above the surface no climb counted a yo or ended in a fix (the glider floated for ever),
    with heavy at most light it never dived, with a negative gain it steered away from its waypoint."""
    said = []
    slave = controller_slave(said)
    slave.setupExperiment()
    slave.enterInitializationMode()
    slave.setReal([slave.vr[name] for name in bad], list(bad.values()))
    with pytest.raises(Exception, match="status 3"):
        slave.exitInitializationMode()
    assert any(words in m for m in said), said
    slave.freeInstance()


def test_a_climb_that_starts_above_surface_depth_is_no_yo(fmu):
    """Found by fuzzing: with a segment over before the dive got below surface_depth (or a waypoint at the launch)
    every climb counted a yo, and the mission ended without one."""
    slave = controller_slave()
    slave.setupExperiment(startTime=0.0)
    slave.enterInitializationMode()
    names = ("cycles", "segment_time", "yos_per_segment", "surface_interval")
    slave.setReal([slave.vr[n] for n in names], [2, 1, 1, 0])
    slave.exitInitializationMode()
    for t in range(7):
        slave.setReal([slave.vr["depth"]], [0.1])
        slave.doStep(t, 1.0)
        assert slave.getReal([slave.vr["cycles_completed"]]) == [0.0]
    slave.freeInstance()


def test_ecos_flies_the_ssp_system_as_the_harness_flies_the_coupled_loop(harness_flights):
    direct, late = harness_flights
    before = set(Path(tempfile.gettempdir()).iterdir())
    ecos = system.fly_ecos(DURATION)
    # Ecos unpacks the system into the temporary folder and leaves it there: fly_ecos removes it
    assert not [path.name for path in set(Path(tempfile.gettempdir()).iterdir()) - before if "ecos" in path.name]
    for name in ("x", "z", "theta", "tank_mass"):
        np.testing.assert_array_equal(ecos[name], late[name], err_msg=name)  # bit for bit
    # and the harness's own (same-step) loop within the coupling's one-step delay
    assert np.max(np.abs(ecos["x"] - direct["x"])) < 2.0
    assert np.max(np.abs(ecos["z"] - direct["z"])) < 1.5


@pytest.fixture(scope="module")
def engine_system(fmu):
    return system.fly_engine(DURATION)


def test_a_held_heading_is_commanded_as_a_compass_heading(fmu):
    """heading_setpoint -1 rad is the compass heading 2 pi - 1 (heading_command in [0, 2 pi), as the waypoints'
    courses; found by fuzzing: it gave -1), and steers as that heading does."""
    runs = [simulate_fmu(str(CONTROLLER), stop_time=20, output_interval=1, output=["heading_command", "rudder_command"],
                         start_values=dict(heading_hold=1, heading_setpoint=setpoint))
            for setpoint in (-1.0, 2 * np.pi - 1.0)]
    assert runs[0]["heading_command"][-1] == pytest.approx(2 * np.pi - 1.0, abs=1e-15)
    np.testing.assert_array_equal(runs[0]["rudder_command"], runs[1]["rudder_command"])


def test_ecos_refuses_a_system_the_engine_refuses(fmu, tmp_path):
    """ecospy reports no FMU's refusal: a controller that refused its parameters flew on as a dead one (the
    glider diving at 2.2 kg for ever). fly_ecos refuses such a system as the engine does, with the FMU's reason."""
    from harness.errors import FlightError
    bad = system.with_parameters(system.MISSION_SSP, {"controller": {"waypoint_count": 1.5}}, tmp_path / "bad.ssp")
    with pytest.raises(FlightError, match=r"waypoint_count must be a whole number \(got 1.5\)"):
        system.fly_ecos(100, ssp=bad)


def test_the_engine_flies_the_ssp_system_as_ecos_does(harness_flights, engine_system):
    """The harness's own master, wired from the SSD, connectors from the FMUs' initialization: the coupled
    loop and Ecos bit for bit, the command included."""
    direct, late = harness_flights
    ecos = system.fly_ecos(DURATION)
    for name in system.COLUMNS:
        np.testing.assert_array_equal(engine_system[name], ecos[name], err_msg=name)
    np.testing.assert_array_equal(engine_system["time"], ecos["time"])
    np.testing.assert_array_equal(engine_system["ballast_command"], late["ballast_mass"])


def test_the_fmi3_twin_flies_the_fmi2_system_through_the_engine_and_ecos(engine_system):
    assert zipfile.ZipFile(system.SYSTEMS[3]).read("SystemStructure.ssd") == (REPO / "systems/SystemStructure.ssd").read_bytes()
    twin = system.fly_engine(DURATION, ssp=system.SYSTEMS[3])
    ecos = system.fly_ecos(DURATION, ssp=system.SYSTEMS[3])
    for name in system.COLUMNS:
        np.testing.assert_array_equal(twin[name], engine_system[name], err_msg=name)  # bit for bit
        np.testing.assert_array_equal(ecos[name], engine_system[name], err_msg=name)


def test_libcosim_flies_the_ssp_system_as_the_engine_does(engine_system):
    """libcosim (the Open Simulation Platform's master) reads the step from the SSD's OSP annotation: bit for
    bit the engine. Without the annotation libcosim crashes; fly_libcosim refuses such a system first."""
    flown = system.fly_libcosim(DURATION)
    for name in system.COLUMNS:
        np.testing.assert_array_equal(flown[name], engine_system[name], err_msg=name)


def test_libcosim_is_not_handed_a_system_without_a_step(fmu, tmp_path):
    ssd = zipfile.ZipFile(system.MISSION_SSP).read("SystemStructure.ssd").decode()
    start, end = ssd.index("<ssd:DefaultExperiment"), ssd.index("</ssd:DefaultExperiment>")
    stepless = ssd[:start] + '<ssd:DefaultExperiment startTime="0" stopTime="3000"/>' + \
        ssd[end + len("</ssd:DefaultExperiment>"):]
    ssp = tmp_path / "stepless.ssp"
    with zipfile.ZipFile(system.MISSION_SSP) as source, zipfile.ZipFile(ssp, "w") as copy:
        for entry in source.infolist():
            copy.writestr(entry, stepless if entry.filename == "SystemStructure.ssd" else source.read(entry))
    with pytest.raises(UsageError, match="names no step"):
        system.fly_libcosim(10, ssp=ssp)


def test_fmpy_runs_fmi2_systems_only(fmu):
    """fmpy 0.3.32's simulate_ssp instantiates every component as an FMI 1.0 or 2.0 FMU (docs/systems.md
    says so): the FMI 3.0 twin is refused for want of an FMI 2.0 binary."""
    with pytest.raises(Exception, match="binaries/linux64/Glider.so"):
        system.fly_fmpy(10.0, ssp=system.SYSTEMS[3])


def test_fmpy_flies_the_ssp_system_within_its_first_step(harness_flights):
    """fmpy starts every connector at 0, so the glider's first second is flown with an empty-tank
    command; from there on the coupling is the same as Ecos'."""
    direct, late = harness_flights
    flown = system.fly_fmpy(DURATION)
    assert np.max(np.abs(flown["x"] - late["x"])) < 0.5
    assert np.max(np.abs(flown["z"] - late["z"])) < 0.25
    assert np.max(np.abs(flown["x"] - direct["x"])) < 2.0
    assert np.max(np.abs(flown["z"] - direct["z"])) < 1.5
    assert flown["tank_mass"][1] < 2.2  # that first second, pumping out


@pytest.mark.parametrize("checker", ["plain", "sanitizers", "valgrind"])
def test_controller_fmu_from_c_under_sanitizers_and_valgrind(fmu, tmp_path, checker):
    import subprocess
    from conftest import FMI_HEADERS
    sources = REPO / "build" / "controller_fmu" / "sources"
    library = REPO / "build" / "controller_fmu" / "binaries" / "linux64" / "BallastController.so"
    flags = ["-fsanitize=address,undefined", "-fno-sanitize-recover=all", "-g"] if checker == "sanitizers" else []
    if checker == "sanitizers":
        library = tmp_path / "BallastController.so"
        subprocess.run(["cc", "-std=c99", *flags, "-fPIC", "-shared", "-I", FMI_HEADERS, "-I", str(sources),
                        *map(str, sorted(sources.glob("*.c"))), "-o", str(library), "-lm"], check=True)
    exe = tmp_path / "controller_check"
    subprocess.run(["cc", "-std=c99", "-O1", "-g", "-Wall", "-Wextra", "-Werror", *flags, "-I", FMI_HEADERS,
                    "-I", str(sources), str(REPO / "tests/c/controller_check.c"), "-o", str(exe), "-ldl", "-lm"],
                   check=True)
    command = [str(exe), str(library)]
    if checker == "valgrind":
        command = ["valgrind", "--quiet", "--leak-check=full", "--errors-for-leak-kinds=definite,indirect,possible",
                   "--error-exitcode=99", *command]
    run = subprocess.run(command, capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stdout[-2000:] + run.stderr[-2000:]
    assert "1 passed, 0 failed" in run.stdout


def test_the_default_experiment_covers_the_mission_and_the_glider_floats_at_its_end(engine_system):
    """The SSD's DefaultExperiment (its stop time and, for libcosim, its step in the OSP annotation) covers the
    three yos and the rise to the surface, where the glider floats instead of leaving the water."""
    start, stop, step = system.default_experiment()
    assert (start, step) == (0.0, 1.0)
    flown = system.fly_engine(stop)
    surfaced = flown["time"][np.flatnonzero(flown["mode"] == 0)[0]]
    assert surfaced < stop - 300  # on the surface well before the end
    hull_height = 0.2
    after = flown[flown["time"] >= surfaced + 200]
    assert np.all((after["z"] > 0) & (after["z"] < hull_height / 2))  # afloat, awash to its CB
    assert np.ptp(after["z"]) < 0.01


# a waypoint mission with line-of-sight guidance in a current held at the glider's input
WAYPOINTS = {"controller": {"waypoint_count": 2, "waypoint_north_1": 200, "waypoint_east_1": 200, "waypoint_north_2": 0,
                            "waypoint_east_2": 400, "yos_per_segment": 1, "surface_interval": 60, "cycles": 0,
                            "line_of_sight": 1},
             "glider": {"current_north": 0.03, "current_east": -0.02}}


@pytest.mark.parametrize("version", [2, 3])
def test_a_mission_with_waypoints_flies_alike_in_the_engine_ecos_and_libcosim(fmu, tmp_path, version):
    """The system with a waypoint mission bound into it (system.with_parameters): steering, surfacing, the
    fix; the engine and Ecos bit for bit, FMI 2.0 and 3.0 alike, and libcosim with FMI 2.0 (it refuses FMI
    3.0 FMUs)."""
    ssp = system.with_parameters(system.SYSTEMS[version], WAYPOINTS, tmp_path / "waypoints.ssp")
    engine = system.fly_engine(4000, ssp=ssp)
    ecos = system.fly_ecos(4000, ssp=ssp)
    for name in system.COLUMNS:
        np.testing.assert_array_equal(engine[name], ecos[name], err_msg=name)
    if version == 2:
        libcosim = system.fly_libcosim(4000, ssp=ssp)
        for name in system.COLUMNS:
            np.testing.assert_array_equal(engine[name], libcosim[name], err_msg=name)
    else:
        with pytest.raises(UsageError, match="Unsupported FMI version"):
            system.fly_libcosim(10, ssp=ssp)
    assert engine["waypoint_index"][-1] == 3  # both reached
    assert np.max(np.abs(engine["rudder_command"])) > 0.1 and 0 in engine["mode"]
    if version == 3:
        two = system.fly_engine(4000, ssp=system.with_parameters(system.SYSTEMS[2], WAYPOINTS, tmp_path / "two.ssp"))
        for name in system.COLUMNS:
            np.testing.assert_array_equal(engine[name], two[name], err_msg=name)
