"""Design sweeps on Dask: the same table as a serial run, failed samples recorded, not fatal."""

import csv
import subprocess
import sys

import numpy as np
import pytest

from conftest import REPO
from harness import sweep


def test_twenty_samples_on_a_local_dask_cluster_give_the_serial_table(fmu):
    ranges = [sweep.parse_range("heavy=1.8:2.4"), sweep.parse_range("K_D=+-20%"), sweep.parse_range("z_CB_h=0.08:0.12")]
    samples = sweep.random_samples(ranges, 20, seed=7)
    assert samples == sweep.random_samples(ranges, 20, seed=7)  # the seed fixes the samples
    on_dask = sweep.run_sweep(samples, workers=2, progress=False)
    serial = sweep.run_sweep(samples, serial=True, progress=False)
    assert on_dask == serial
    assert [r["sample"] for r in on_dask] == list(range(20))
    assert all(r["status"] == "ok" for r in on_dask), [r["error"] for r in on_dask]
    for r in on_dask:
        assert 0.1 < r["mean_horizontal_speed"] < 1.0
        assert 0.05 < r["mean_glide_path_angle"] < 0.8
        assert r["distance_per_cycle"] > 50 and r["pump_volume_per_km"] > 0
    # heavier dives are faster: the trade-off the sweep is for
    fast = max(on_dask, key=lambda r: r["heavy"])
    slow = min(on_dask, key=lambda r: r["heavy"])
    assert fast["mean_horizontal_speed"] > slow["mean_horizontal_speed"]


def test_a_turning_gliders_figures_are_over_ground(fmu):
    """An asymmetric glider (its lift yaws it, K_MY_alpha) circles on every glide: its mission's speed and
    distance are along its track over ground. Along x alone they were 0.089 and -0.011 m/s, and the water
    pumped per km infinite."""
    samples = [dict(K_MY_alpha=10.0), dict(K_MY_alpha=20.0)]
    rows = sweep.run_sweep(samples, serial=True, progress=False)
    assert all(r["status"] == "ok" for r in rows), [r["error"] for r in rows]
    for r in rows:
        assert 0.2 < r["mean_horizontal_speed"] < 0.5 and r["distance_per_cycle"] > 50, r
        assert np.isfinite(r["pump_volume_per_km"]) and r["pump_volume_per_km"] > 0, r


def test_an_impossible_sample_is_recorded_as_failed_and_the_sweep_finishes(fmu, tmp_path):
    run = subprocess.run([sys.executable, "-m", "harness", "sweep", "--vary", "v=0:0.0274", "--grid", "3",
                          "--no-progress", "--output-dir", str(tmp_path)], cwd=REPO, capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, run.stderr
    assert "3 missions, 2 failed" in run.stdout
    with open(tmp_path / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["failed", "failed", "ok"]
    assert "the volume v must be positive" in rows[0]["error"]  # refused by the FMU
    assert "cycles were not done" in rows[1]["error"]  # 9 litres: too heavy ever to climb
    assert rows[0]["mean_horizontal_speed"] == "nan"
    assert float(rows[2]["mean_horizontal_speed"]) > 0
    assert (tmp_path / "trade_offs.png").stat().st_size > 10000


@pytest.mark.parametrize("args,message", [
    (["--vary", "no_such=1:2"], "--vary expects NAME=LOW:HIGH"),
    (["--vary", "K_D=3:1"], "need finite LOW <= HIGH"),
    (["--vary", "K_D=fast"], "is not LOW:HIGH or +-P%"),
    ([], "sweep needs at least one --vary"),
])
def test_bad_sweeps_are_refused(fmu, tmp_path, args, message):
    run = subprocess.run([sys.executable, "-m", "harness", "sweep", *args, "--output-dir", str(tmp_path / "out")],
                         cwd=REPO, capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and message in run.stderr
    assert not (tmp_path / "out").exists()


def test_a_sweep_runs_on_an_existing_dask_cluster_by_its_address(fmu):
    import os
    from dask.distributed import LocalCluster
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")]))
    samples = sweep.random_samples([sweep.parse_range("light=0.4:0.8")], 4, seed=3)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=40) as cluster:
        rows = sweep.run_sweep(samples, scheduler=cluster.scheduler_address, progress=False)
    assert rows == sweep.run_sweep(samples, serial=True, progress=False)
    assert all(r["status"] == "ok" for r in rows)


# ---- the waypoint mission (harness.mission's system) as the sweep's mission

def two_waypoints():
    from harness import mission
    return sweep.WaypointMission(mission.Route((0.0, 0.0), [(0.0, 300.0), (200.0, 400.0)], [None, None], "two"),
                                 mission.uniform(0.05, 0.0), surface_interval=60.0)


def test_a_waypoint_mission_sweep_tabulates_each_mission_as_it_flew(fmu):
    """Each row holds what the mission flown alone gives (the time to each waypoint, the distance and speed
    over ground, the yos), the water the pump moved (its total over the flight), the same on a local Dask
    cluster as here; a heavier dive reaches the last waypoint sooner and pumps more."""
    from harness import mission
    waypoints = two_waypoints()
    samples = [{"heavy": 1.8}, {"heavy": 2.4, "line_of_sight": 1.0}, {"heavy": 2.1, "battery_position": 0.01}]
    rows = sweep.run_sweep(samples, serial=True, progress=False, waypoints=waypoints)
    assert rows == sweep.run_sweep(samples, workers=2, progress=False, waypoints=waypoints)
    for row, sample in zip(rows, samples):
        assert row["status"] == "ok", row["error"]
        controller = {"heavy_mass": sample["heavy"], **({"line_of_sight": 1.0} if "line_of_sight" in sample else {})}
        glider = {"battery_position": sample["battery_position"]} if "battery_position" in sample else {}
        flown = mission.fly(waypoints.route, waypoints.current, surface_interval=60.0, controller=controller,
                            glider=glider)
        info = mission.summary(flown)
        assert row["waypoints_reached"] == 2
        assert [row["time_to_waypoint_1"], row["time_to_waypoint_2"]] == [w["reached_at"] for w in info["waypoints"]]
        assert row["distance_over_ground"] == info["distance_over_ground"] and row["yos"] == info["yos"]
        litres = np.sum(np.abs(np.diff(flown.rows["tank_mass"]))) / 1023.6 * 1000  # the default water's density
        assert row["pumped_volume"] == pytest.approx(litres, rel=1e-12)
        assert row["max_cross_track"] == info["max_cross_track_after_first_fix"]
    slow, fast = rows[0], rows[1]
    assert fast["time_to_waypoint_2"] < slow["time_to_waypoint_2"] and fast["pumped_volume"] > slow["pumped_volume"]


def test_a_waypoint_mission_sweep_records_failed_and_unfinished_missions(fmu, tmp_path):
    """From the command line: a command beyond the tank fails (its figures nan), a glider that cannot climb
    sinks until it is refused, and a mission stopped before its last waypoint is a mission that flew, with the
    waypoints it reached."""
    route = tmp_path / "route.csv"
    route.write_text("north,east\n0,0\n0,300\n200,400\n")
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, "-m", "harness", "sweep", "--waypoints", str(route), "--current", "0.05,0",
                          "--surface-interval", "60", "--stop-time", "1500", "--vary", "heavy=2.0:3.0", "--grid", "3",
                          "--serial", "--no-progress", "--output-dir", str(out)], cwd=REPO, capture_output=True,
                         text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "3 missions, 1 failed" in run.stdout
    with open(out / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["ok", "ok", "failed"]
    assert "ballast command 3 kg (heavy) is outside [0, tank_capacity = 2.5 kg]" in rows[2]["error"]
    assert rows[2]["time_to_waypoint_1"] == "nan"
    for r in rows[:2]:  # 1500 s: the first waypoint, not the second
        assert r["waypoints_reached"] == "1" and float(r["time_to_waypoint_1"]) < 1500
        assert r["time_to_waypoint_2"] == "nan"
    assert (out / "trade_offs.png").stat().st_size > 10000
    sinking = two_waypoints().run(0, {"heavy": 2.5, "light": 2.4})  # both too heavy to climb
    assert sinking["status"] == "failed" and "deeper than any ocean" in sinking["error"]


@pytest.mark.parametrize("args,message", [
    (["--vary", "heavy=2:2.2", "--current", "0.1,0"], "--current is an option of a waypoint mission"),
    (["--vary", "heavy=2:2.2", "--stop-time", "100"], "--stop-time is an option of a waypoint mission"),
    (["--vary", "heavy=2:2.2", "--guidance", "line-of-sight"], "--guidance is an option of a route"),
    (["--route", "--vary", "heavy=2:2.2", "--cycles", "3"], "--cycles counts a depth mission's yos"),
    (["--route", "--vary", "heavy=2:2.2", "--fmu", "build/Glider.fmu"], "--fmu is the depth mission's"),
    (["--route", "--vary", "waypoint_north_1=0:10"], "--vary expects NAME=LOW:HIGH"),
    (["--route", "--vary", "rudder_angle=0:0.1"], "--vary expects NAME=LOW:HIGH"),
    (["--route", "--vary", "lookahead=-5:10"], "leaves lookahead's range [0, 1000000000]"),
    (["--route", "--vary", "heavy=2:2.2", "--lookahead", "30"], "--lookahead is line-of-sight guidance's"),
    (["--route", "--vary", "heavy=2:2.2", "--step", "1e-6"], "more than the limit"),
])
def test_bad_waypoint_mission_sweeps_are_refused(fmu, tmp_path, args, message):
    route = tmp_path / "route.csv"
    route.write_text("north,east\n0,0\n0,300\n")
    args = [a for a in args if a != "--route"] + (["--waypoints", str(route)] if "--route" in args else [])
    run = subprocess.run([sys.executable, "-m", "harness", "sweep", *args, "--output-dir", str(tmp_path / "out")],
                         cwd=REPO, capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and message in run.stderr and len(run.stderr.strip().splitlines()) == 1, run.stderr
    assert not (tmp_path / "out").exists()
