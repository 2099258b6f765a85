"""The mission's targets, measured (python3 -m harness.mission_targets [--json FILE]): not unit tests.

1. A 2 km transect east with four waypoints in a 0.2 m/s current across it (north), surfacing every yo,
   120 s at the surface, flown by the shallow Slocum of the sample recording (the glider whose autopilot
   the controller copies) and by the system's own glider, each with homing (Slocum's) and line-of-sight
   guidance: every waypoint reached, how far the true track strays from the line of the leg it is on after
   the first fix, from when on it stays within 50 m, and how far on the legs after the first waypoint.
2. A one-day mission (86 400 simulated seconds: a 16-waypoint survey in a 0.1 m/s current, surfacing every
   three yos) of the FMI 2.0 system, glider and controller through the engine: its wall time at
   communication steps of 1, 2 and 4 s, and how far its track moves from the 1 s flight's.
3. The heading autopilot's convergence: launched north, told to hold east, in 0.2 m/s across it.
4. With --sweep N: N such one-day missions (heavy and light sampled) swept by `python3 -m harness sweep` on a
   local Dask cluster of two workers, with its progress bar: the wall time.
"""

import argparse
import json
import math
import time

import numpy as np

from . import mission
from .fmu import REPO

TRANSECT = mission.Route((0.0, 0.0), [(0.0, 500.0), (0.0, 1000.0), (0.0, 1500.0), (0.0, 2000.0)], [None] * 4,
                         "2 km transect east, four waypoints")
# a lawn-mower survey: 2.4 km legs east and west, 500 m apart (about 23 km: more than a day in this current)
SURVEY = mission.Route((0.0, 0.0), [(n, e) for k in range(8) for n, e in
                                    (((500.0 * k, 2400.0 * ((k + 1) % 2))), (500.0 * k + 500.0, 2400.0 * ((k + 1) % 2)))],
                       [None] * 16, "16-waypoint survey")
RECORDING = REPO / "recordings" / "amadeus-2014-204-05-000.[de]bd"
OFF_LINE = 50.0  # m: the transect's target
# the guidance flown on the transect: homing, and line of sight with these lookaheads (m)
GUIDANCE = [("homing", {})] + [(f"line of sight, {d:g} m", {"line_of_sight": 1, "lookahead": d})
                               for d in (25.0, 50.0, 100.0, 200.0)]


def slocum():
    """The shallow Slocum of the sample recording as the mission flies it: the vehicle file
    (harness/data/vehicles/shallow-slocum.json) with its trim (the hull's centre of mass) and drag from the
    recording's first guess (harness.first_guess), ballasted neutral in the mission's water at zero pumped
    volume (the vehicle's ballast_density, as a pilot ballasts for the water ahead), its battery held where the
    recording's glides hold it, and the pump's stroke of those glides either way. Returns the glider's start
    values, the controller's heavy and light masses, and what was taken from the recording."""
    from . import recordings, replay
    from .first_guess import first_guess
    from .params import fmu_params
    from .vehicles import DEFAULT_VEHICLE, load_vehicle
    rec = recordings.load_recording(str(RECORDING))
    vehicle = load_vehicle(DEFAULT_VEHICLE)
    guess, _ = first_guess([rec], replay.glider(vehicle, base=vehicle))
    trim = {name: guess[name] for name in ("K_D0", "x_CB_h", "z_CB_h")}
    p = replay.with_volume(replay.glider(trim, base=vehicle))
    glides = rec.glides() & (np.abs(rec.depth_rate()) > 0.03)
    pumped = float(np.median(np.abs(rec.ballast_pumped[glides])))  # m3
    battery = float(np.median(rec.battery_position[glides]))  # m
    glider = {**fmu_params(p), "battery_position": battery, "z0": p["hull_height"] / 2}
    water = p["rho"] * pumped
    controller = {"heavy_mass": p["neutral_mass"] + water, "light_mass": p["neutral_mass"] - water}
    taken = {**{k: round(v, 6) for k, v in trim.items()}, "pumped_cc": round(pumped * 1e6, 1),
             "battery_position_mm": round(battery * 1e3, 2)}
    return glider, controller, taken


def fly_transect(glider=None, controller=None):
    """The transect flown, and its figures."""
    flown = mission.fly(TRANSECT, mission.uniform(0.2, 0.0), surface_interval=120.0, controller=controller,
                        glider=glider)
    rows, c = flown.rows, flown.controller
    t = rows["time"]
    track = mission.cross_track(flown)
    info = mission.summary(flown)
    first = int(np.flatnonzero(np.diff(c["surfacings"]) > 0)[0])  # the first fix
    beyond = first + np.flatnonzero(track[first:] > OFF_LINE)
    inside = int(beyond[-1]) + 1 if len(beyond) else first  # within OFF_LINE from here on
    later_legs = c["waypoint_index"] >= 2
    through_water = np.hypot(np.diff(rows["water_north"]), np.diff(rows["water_east"])) / np.diff(t)
    underwater = c["mode"][1:] != 0
    return dict(
        waypoints_reached=sum(w["reached_at"] is not None for w in info["waypoints"]),
        closest_approach_m=[round(w["closest"], 1) for w in info["waypoints"]],
        arrival_times_s=[w["reached_at"] for w in info["waypoints"]],
        first_fix_s=float(t[first]), first_yo_drift_m=round(info["fixes"][0]["error"], 1),
        max_off_line_after_first_fix_m=round(float(np.nanmax(track[first:])), 1),
        within_50_m_from_s=float(t[inside]), within_50_m_from_east_m=round(float(rows["east"][inside]), 1),
        max_off_line_after_waypoint_1_m=round(float(np.nanmax(track[later_legs])), 1),
        mean_speed_through_water=round(float(np.mean(through_water[underwater])), 3),
        duration_s=info["duration"], yos=info["yos"], wall_s=round(flown.wall_time, 3))


def transect():
    glider, controller, taken = slocum()
    out = {"slocum": {"from the recording": taken, "heavy_mass": round(controller["heavy_mass"], 4),
                      "light_mass": round(controller["light_mass"], 4)}, "system's glider": {}}
    for name, guidance in GUIDANCE:
        out["slocum"][name] = fly_transect(glider, {**controller, **guidance})
    for name, guidance in GUIDANCE[:3]:
        out["system's glider"][name] = fly_transect(None, guidance)
    return out


def one_day():
    out = {}
    reference = None
    for step in (1.0, 2.0, 4.0):
        began = time.perf_counter()
        flown = mission.fly(SURVEY, mission.uniform(0.1, -0.05), stop_time=mission.DAY, step=step,
                            yos_per_segment=3)
        wall = time.perf_counter() - began
        rows = flown.rows
        row = dict(wall_s=round(wall, 3), steps=len(rows) - 1, waypoints=int(flown.controller["waypoint_index"][-1]) - 1,
                   yos=int(flown.controller["cycles_completed"][-1]),
                   distance_km=round(float(np.sum(np.hypot(np.diff(rows["north"]), np.diff(rows["east"])))) / 1000, 2))
        if reference is None:
            reference = rows
        else:
            at = np.searchsorted(reference["time"], rows["time"])
            row["max_position_difference_from_1s_m"] = round(float(np.max(np.hypot(
                rows["north"] - reference["north"][at], rows["east"] - reference["east"][at]))), 1)
        out[f"step_{step:g}s"] = row
    return out


def sweep_of_days(n=100, workers=2):
    """n one-day missions of the survey (heavy and light, the pump's stroke, sampled) swept by
    `python3 -m harness sweep` on a local Dask cluster, its progress bar on stderr: the wall time, and the
    table's range of waypoints reached and distance."""
    import csv
    import subprocess
    import sys
    import tempfile
    from pathlib import Path
    with tempfile.TemporaryDirectory() as folder:
        route = Path(folder) / "survey.csv"
        route.write_text("north,east\n" + "".join(f"{n:g},{e:g}\n" for n, e in [SURVEY.start, *SURVEY.waypoints]))
        command = [sys.executable, "-m", "harness", "sweep", "--waypoints", str(route), "--current", "0.1,-0.05",
                   "--yos-per-segment", "3", "--stop-time", str(mission.DAY), "--vary", "heavy=1.8:2.5",
                   "--vary", "light=0.3:0.9", "--samples", str(n), "--seed", "0", "--workers", str(workers),
                   "--output-dir", str(Path(folder) / "sweep")]
        began = time.perf_counter()
        run = subprocess.run(command, cwd=REPO, stdout=subprocess.PIPE, text=True)
        wall = time.perf_counter() - began
        if run.returncode != 0:
            raise SystemExit(f"the sweep failed ({run.returncode}): {run.stdout}")
        with open(Path(folder) / "sweep" / "sweep.csv") as f:
            rows = list(csv.DictReader(f))
    ok = [r for r in rows if r["status"] == "ok"]
    reached = [int(r["waypoints_reached"]) for r in ok]
    distance = [float(r["distance_over_ground"]) / 1000 for r in ok]
    return dict(missions=len(rows), ok=len(ok), wall_s=round(wall, 1), per_mission_s=round(wall / len(rows), 2),
                waypoints_reached=[min(reached), max(reached)], distance_km=[round(min(distance), 2), round(max(distance), 2)],
                said=run.stdout.strip().splitlines()[0])


def autopilot():
    flown = mission.fly(None, mission.uniform(0.2, 0.0), controller={"heading_hold": 1, "heading_setpoint": math.pi / 2})
    t = flown.rows["time"][1:]
    error = np.angle(np.exp(1j * (flown.rows["heading"][1:] - flown.controller["heading_command"][1:])))
    deadband = 0.087
    steering = flown.controller["mode"][1:] != 0
    inside = int(np.flatnonzero(np.abs(error) <= deadband)[0])
    settled = steering & (t > t[inside] + 60)
    return dict(turn_deg=round(math.degrees(abs(error[0])), 1), within_deadband_after_s=float(t[inside]),
                max_error_after_deg=round(math.degrees(float(np.max(np.abs(error[settled])))), 2),
                rms_error_after_deg=round(math.degrees(float(np.sqrt(np.mean(error[settled] ** 2)))), 2))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--json", help="also write the measurements here")
    parser.add_argument("--sweep", type=int, metavar="N", help="also sweep N one-day missions on a local Dask "
                                                               "cluster (100: the target; minutes)")
    args = parser.parse_args(argv)
    results = dict(transect=transect(), one_day=one_day(), autopilot=autopilot())
    if args.sweep:
        results["sweep_of_one_day_missions"] = sweep_of_days(args.sweep)
    print(json.dumps(results, indent=2))
    if args.json:
        with open(args.json, "w") as f:
            json.dump(results, f, indent=2)


if __name__ == "__main__":
    main()
