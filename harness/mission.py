"""A glider mission flown as a system of FMUs (systems/mission.ssp: the glider and the BallastController, its
mission controller) through the flight engine: the waypoints of a file bound into the controller, the
currents (uniform, or a profile by depth) an input source of the harness's, and what comes out: the track,
the modes, a map and a summary (docs/mission.md).

    from harness import mission
    route = mission.read_waypoints("route.csv")
    flown = mission.fly(route, current=mission.uniform(0.2, 0.0))
    mission.write(flown, folder)
"""

import csv
import functools
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import system
from .engine import Input
from .cli import DEEPEST_OCEAN
from .errors import FlightError, UsageError
from .fmu import REPO
from .validate import number, parse_number, parse_numbers

CONTROLLER_MD = REPO / "fmu_src" / "controller" / "modelDescription.xml"
EARTH_RADIUS = 6371008.8  # m, the mean radius (IUGG): north and east of a route's first point, locally flat
POSITION_LIMIT = 1e9  # m, the controller's bound on a position
MODE_NAMES = {0: "surface", 1: "diving", 2: "climbing"}
DAY = 86400.0
STOP_CAP = 2 * DAY  # s: a mission ends when its last waypoint is reached and it has surfaced, or here
AFTER = 60.0  # s flown at the surface after the end, so that the last fix is in the track
TRACK = ("north", "east", "z", "heading", "turn_rate", "ballast_mass", "rudder_angle", "tank_mass", "water_north",
         "water_east", "current_north", "current_east")
RECORD = ("mode", "waypoint_index", "heading_command", "dr_north", "dr_east", "current_north_estimate",
          "current_east_estimate", "surfacings", "fix_error_north", "fix_error_east", "cycles_completed",
          "cross_track_error")


@functools.lru_cache(maxsize=1)
def controller_variables():
    """{name: fmpy ScalarVariable} of the controller's modelDescription.xml."""
    from fmpy import read_model_description
    return {v.name: v for v in read_model_description(str(CONTROLLER_MD)).modelVariables}


def controller_parameters():
    return [name for name, v in controller_variables().items() if v.causality == "parameter"]


def max_waypoints():
    return sum(1 for i in range(1, 1000) if f"waypoint_north_{i}" in controller_variables())


# ---- the route

@dataclass
class Route:
    """A launch point and the waypoints after it, in metres north and east of the launch point's origin
    (the first row of a lat/lon file is the origin itself); radius None: the controller's default."""
    start: tuple
    waypoints: list
    radii: list
    source: str = ""

    def bindings(self):
        """The controller's parameters for this route, and the glider's start (on the first leg's bearing)."""
        controller = {"waypoint_count": len(self.waypoints)}
        for i, ((north, east), radius) in enumerate(zip(self.waypoints, self.radii), start=1):
            controller[f"waypoint_north_{i}"], controller[f"waypoint_east_{i}"] = north, east
            if radius is not None:
                controller[f"waypoint_radius_{i}"] = radius
        n0, e0 = self.start
        n1, e1 = self.waypoints[0]
        heading0 = math.atan2(e1 - e0, n1 - n0) % (2 * math.pi) if (n1, e1) != (n0, e0) else 0.0
        c, s = math.cos(heading0), math.sin(heading0)
        glider = {"heading0": heading0, "x0": n0 * c + e0 * s, "y0": -n0 * s + e0 * c}
        return {"controller": controller, "glider": glider}


def _rows(path, what, allowed, required_sets):
    """The rows of a CSV file with a header (lines starting with # are comments), as {column: float}."""
    path = Path(path)
    if not path.is_file():
        raise UsageError(f"{what} {path}: no such file")
    try:
        with open(path, newline="", encoding="utf-8-sig") as f:  # (the file's line numbers, for the messages)
            numbered = [(n, line) for n, line in enumerate(f, start=1) if line.strip() and not line.lstrip().startswith("#")]
    except UnicodeDecodeError:
        raise UsageError(f"{what} {path}: not a text file (UTF-8)") from None
    reader = csv.reader([line for _, line in numbered])
    header = [h.strip() for h in next(reader, [])]
    unknown = [h for h in header if h not in allowed]
    columns = " or ".join(",".join(s) for s in required_sets)
    optional = [a for a in allowed if not any(a in s for s in required_sets)]
    if unknown or len(set(header)) != len(header):
        raise UsageError(f"{what} {path}: unknown or repeated column(s) {', '.join(unknown) or ','.join(header)} (the "
                         f"columns are {columns}" + (f", and optionally {', '.join(optional)})" if optional else ")"))
    if not any(set(s) <= set(header) for s in required_sets):
        raise UsageError(f"{what} {path}: the header must name {columns} (got {','.join(header) or 'none'})")
    rows = []
    for (number, _), row in zip(numbered[1:], reader):
        if len(row) != len(header):
            raise UsageError(f"{what} {path}: row {number} has {len(row)} values for {len(header)} columns")
        values = {}
        for h, v in zip(header, row):
            try:
                values[h] = float(v)
                if math.isfinite(values[h]):
                    parse_number(v)  # plain decimal only, as on the command line (float() takes 1_0 for 10)
            except ValueError:
                raise UsageError(f"{what} {path}: row {number} holds a value that is not a number: {','.join(row)}") from None
        bad = [h for h, v in values.items() if not math.isfinite(v)]
        if bad:
            raise UsageError(f"{what} {path}: row {number}: {bad[0]} is not a finite number")
        rows.append(values)
    if not rows:
        raise UsageError(f"{what} {path}: no rows after the header")
    return rows


def read_waypoints(path):
    """A route from a CSV file: north,east (m) or lat,lon (degrees) and an optional capture_radius (m) per row.
    The first row is the launch point, the others the waypoints in order (a lat/lon route is flattened about
    the launch point: north and east along the local meridian and parallel). Any problem is a UsageError
    naming the file and the problem."""
    rows = _rows(path, "--waypoints", ("north", "east", "lat", "lon", "capture_radius"),
                 [("north", "east"), ("lat", "lon")])
    if {"north", "east"} <= set(rows[0]) and ({"lat", "lon"} & set(rows[0])):
        raise UsageError(f"--waypoints {path}: give north,east or lat,lon, not both")
    if len(rows) < 2:
        raise UsageError(f"--waypoints {path}: a route needs the launch point and at least one waypoint (got one row)")
    if len(rows) - 1 > max_waypoints():
        raise UsageError(f"--waypoints {path}: {len(rows) - 1} waypoints, more than the controller's {max_waypoints()}")
    if "lat" in rows[0]:
        for number, r in enumerate(rows, start=2):
            if not (-90 < r["lat"] < 90 and -180 <= r["lon"] <= 180):
                raise UsageError(f"--waypoints {path}: row {number}: latitude {r['lat']:g} or longitude {r['lon']:g} "
                                 f"is out of range (latitude strictly between -90 and 90, longitude -180 to 180)")
        lat0, lon0 = math.radians(rows[0]["lat"]), rows[0]["lon"]
        points = []
        for r in rows:
            dlon = (r["lon"] - lon0 + 180) % 360 - 180
            points.append((EARTH_RADIUS * math.radians(r["lat"] - rows[0]["lat"]),
                           EARTH_RADIUS * math.cos(lat0) * math.radians(dlon)))
    else:
        points = [(r["north"], r["east"]) for r in rows]
    for number, (north, east) in enumerate(points, start=2):
        if max(abs(north), abs(east)) > POSITION_LIMIT:
            raise UsageError(f"--waypoints {path}: row {number} lies more than {POSITION_LIMIT:g} m from the origin")
    radii = []
    for number, r in enumerate(rows, start=2):
        radius = r.get("capture_radius")
        if radius is not None and not 0 < radius <= POSITION_LIMIT:
            raise UsageError(f"--waypoints {path}: row {number}: capture_radius {radius:g} m must be positive "
                             f"(and at most {POSITION_LIMIT:g} m)")
        radii.append(radius)
    return Route(points[0], points[1:], radii[1:], str(path))


# ---- currents

@dataclass
class Currents(Input):
    """The glider's current_north and current_east from a profile of the current by depth (a uniform current
    is a profile of one depth), linear between its depths and held beyond them, read at the glider's depth
    at each communication point; over the step the current's slope is the profile's slope times the
    glider's depth rate, so that it changes continuously as the glider dives and climbs."""
    depth: np.ndarray
    north: np.ndarray
    east: np.ndarray
    source: str = "uniform"
    names: tuple = ("current_north", "current_east")
    has_rates: bool = True
    needs_outputs: bool = True
    _at: tuple = field(default=(0.0, 0.0), repr=False)

    def values(self, t, outputs):
        z = outputs["z"]
        self._at = (z, outputs["z_rate"])
        return (float(np.interp(z, self.depth, self.north)), float(np.interp(z, self.depth, self.east)))

    def rates(self, t, h):
        z, z_rate = self._at
        if len(self.depth) < 2 or not self.depth[0] <= z < self.depth[-1]:
            return (0.0, 0.0)
        i = int(np.searchsorted(self.depth, z, side="right")) - 1
        span = self.depth[i + 1] - self.depth[i]
        return ((self.north[i + 1] - self.north[i]) / span * z_rate, (self.east[i + 1] - self.east[i]) / span * z_rate)

    def at(self, z):
        """(north, east) at the depths z."""
        return np.interp(z, self.depth, self.north), np.interp(z, self.depth, self.east)


def uniform(north, east):
    return Currents(np.array([0.0]), np.array([float(north)]), np.array([float(east)]), f"uniform {north:g},{east:g} m/s")


def parse_current(text):
    """--current N,E in m/s."""
    try:
        north, east = parse_numbers(text or "", (2,))
    except ValueError as error:
        raise UsageError(f"--current expects N,E in m/s (e.g. 0.2,0): {error}") from None
    return uniform(north, east)


def read_current_profile(path):
    """A profile from a CSV file with the columns depth (m, increasing), north, east (m/s)."""
    rows = _rows(path, "--current-profile", ("depth", "north", "east"), [("depth", "north", "east")])
    depth = np.array([r["depth"] for r in rows])
    if np.any(np.diff(depth) <= 0):
        k = int(np.flatnonzero(np.diff(depth) <= 0)[0])
        raise UsageError(f"--current-profile {path}: the depths must increase row by row (row {k + 3}: "
                         f"{depth[k + 1]:g} m after {depth[k]:g} m)")
    return Currents(depth, np.array([r["north"] for r in rows]), np.array([r["east"] for r in rows]), str(path))


# ---- the flight

@dataclass
class Flown:
    """A mission as flown: the glider's table, the controller's outputs on the same times, what was asked."""
    rows: np.ndarray
    controller: np.ndarray
    route: Route
    currents: Currents
    bindings: dict
    wall_time: float = 0.0
    fmi: int = 2  # the FMI version of the system flown (systems.SYSTEMS)


def fly(route=None, current=None, stop_time=None, step=None, fmi=2, yos_per_segment=1, surface_interval=None,
        controller=None, glider=None, progress=None, max_steps=None, on_warning=None):
    """Fly the mission system (systems/mission.ssp, or its FMI 3.0 twin) through the engine: the route's
    waypoints bound into the controller (surfacing every `yos_per_segment` yos), the glider launched on the
    first leg's bearing, `current` (a Currents) on the glider's current inputs. With a route the flight ends
    AFTER seconds after the glider has reached its last waypoint and surfaced (by stop_time, default
    STOP_CAP); without one it flies the SSD's default mission to its DefaultExperiment's stop time.
    `controller`, `glider`: more parameters ({name: value}) over those."""
    import time as clock
    ssp = system.SYSTEMS[fmi]
    start, default_stop, default_step = system.default_experiment(ssp)
    bindings = route.bindings() if route is not None else {"controller": {}, "glider": {}}
    if route is not None:
        bindings["controller"].update(yos_per_segment=yos_per_segment, cycles=0)
        if surface_interval is not None:
            bindings["controller"]["surface_interval"] = surface_interval
    bindings["controller"].update(controller or {})
    bindings["glider"].update(glider or {})
    base = system.parameters(ssp)
    current = current or uniform(0.0, 0.0)
    step = step or default_step
    stop = stop_time or (STOP_CAP if route is not None else default_stop)
    if step > stop - start:
        raise UsageError(f"the step {number(step)} s is longer than the mission's {number(stop - start)} s")
    stop = start + math.ceil((stop - start) / step - 1e-9) * step  # whole steps, the last one past stop_time
    ended = {}

    def stop_when(t, outputs):
        if outputs["z"] > DEEPEST_OCEAN:
            return True
        if route is None:
            return False
        done = outputs["controller.waypoint_index"] > len(route.waypoints) and outputs["controller.mode"] == 0
        if done and "at" not in ended:
            ended["at"] = t
        return done and t >= ended["at"] + AFTER

    began = clock.perf_counter()
    rows, recorded = system.fly_system(
        stop, step, ssp, sources=[current], record={"controller": RECORD}, stop_when=stop_when,
        parameters={name: {**base.get(name, {}), **values} for name, values in bindings.items()},
        progress=progress, max_steps=max_steps, on_warning=on_warning)
    if rows["z"][-1] > DEEPEST_OCEAN:
        raise FlightError(f"the glider sank to {rows['z'][-1] / 1000:.1f} km by {rows['time'][-1]:.0f} s, deeper than "
                          f"any ocean: it cannot climb with the controller's light_mass")
    return Flown(rows, recorded["controller"], route, current, bindings, clock.perf_counter() - began, fmi)


# ---- what a mission says

def segments(flown):
    """The surfacings: for each fix on reaching the surface, its time, the fix, the dead reckoning there, the
    estimate it gave and the true current averaged over the segment (at the glider, over its time)."""
    rows, c = flown.rows, flown.controller
    t = rows["time"]
    # the controller's row k holds what it decided at its step from t[k - 1]: a fix there, or a dive's fix
    fixes = np.flatnonzero(np.diff(c["surfacings"]) > 0) + 1
    dives = [0] + [int(k) for k in np.flatnonzero((c["mode"][1:] == 1) & (c["mode"][:-1] == 0))]
    out = []
    for k in fixes:
        at = k - 1
        began = max(d for d in dives if d < at)
        window = slice(began, at + 1)
        mean = [float(np.trapezoid(rows[name][window], t[window]) / (t[at] - t[began]))
                for name in ("current_north", "current_east")]
        error = (float(c["fix_error_north"][k]), float(c["fix_error_east"][k]))
        out.append(dict(time=float(t[at]), fix=[float(rows["north"][at]), float(rows["east"][at])],
                        dead_reckoning=[float(rows["north"][at]) - error[0], float(rows["east"][at]) - error[1]],
                        error=float(math.hypot(*error)), estimate=[float(c["current_north_estimate"][k]),
                                                                   float(c["current_east_estimate"][k])],
                        true_mean_current=mean, underwater=float(t[at] - t[began])))
    return out


def arrivals(flown):
    """Each waypoint: when the controller counted it reached, and how close the true track came."""
    if flown.route is None:
        return []
    t, c = flown.rows["time"], flown.controller
    out = []
    for i, (north, east) in enumerate(flown.route.waypoints, start=1):
        reached = np.flatnonzero(c["waypoint_index"] > i)
        distance = np.hypot(flown.rows["north"] - north, flown.rows["east"] - east)
        out.append(dict(waypoint=i, north=north, east=east, reached_at=float(t[reached[0] - 1]) if len(reached) else None,
                        closest=float(np.min(distance)), closest_at=float(t[np.argmin(distance)])))
    return out


def modes(flown):
    """[(start, end, mode)] of the controller's modes."""
    t, m = flown.rows["time"], flown.controller["mode"]
    changes = [0] + [int(k) for k in np.flatnonzero(np.diff(m)) + 1] + [len(m) - 1]
    return [(float(t[a]), float(t[b]), MODE_NAMES.get(int(m[a]), str(m[a]))) for a, b in zip(changes, changes[1:]) if b > a]


def cross_track(flown):
    """The true track's distance from the line of the leg it is on (launch to waypoint 1, then waypoint to
    waypoint), at every row: nan where no waypoint is being steered to."""
    if flown.route is None:
        return np.full(len(flown.rows), np.nan)
    points = [flown.route.start, *flown.route.waypoints]
    index = flown.controller["waypoint_index"].astype(int)
    out = np.full(len(index), np.nan)
    for leg in range(1, len(points)):
        on = index == leg
        (n0, e0), (n1, e1) = points[leg - 1], points[leg]
        length = math.hypot(n1 - n0, e1 - e0)
        if not on.any() or length == 0:
            continue
        dn, de = flown.rows["north"][on] - n0, flown.rows["east"][on] - e0
        out[on] = np.abs(dn * (e1 - e0) - de * (n1 - n0)) / length
    return out


def summary(flown):
    rows, c = flown.rows, flown.controller
    t = rows["time"]
    distance = float(np.sum(np.hypot(np.diff(rows["north"]), np.diff(rows["east"]))))
    duration = float(t[-1] - t[0])
    return dict(
        system=str(system.SYSTEMS[flown.fmi].relative_to(REPO)), route=flown.route.source if flown.route else None,
        current=flown.currents.source, duration=duration, distance_over_ground=distance,
        mean_speed_over_ground=distance / duration if duration else 0.0,
        net_speed_over_ground=float(math.hypot(rows["north"][-1] - rows["north"][0], rows["east"][-1] - rows["east"][0])) / duration if duration else 0.0,
        yos=int(c["cycles_completed"][-1]), surfacings=int(c["surfacings"][-1]),
        waypoints=arrivals(flown), fixes=segments(flown),
        max_cross_track_after_first_fix=_after_first_fix(flown, cross_track(flown)),
        modes={name: float(sum(b - a for a, b, m in modes(flown) if m == name)) for name in MODE_NAMES.values()},
        wall_time=flown.wall_time, parameters=flown.bindings)


def _after_first_fix(flown, track):
    fixes = np.flatnonzero(np.diff(flown.controller["surfacings"]) > 0)
    if not len(fixes) or np.all(np.isnan(track[fixes[0]:])):
        return None
    return float(np.nanmax(track[fixes[0]:]))


# ---- writing it

def write(flown, folder):
    """track.csv, modes.csv, summary.json, map.png and the system flown (mission.ssp, its waypoints bound in)."""
    from .results import write_csv
    folder = Path(folder)
    rows, c = flown.rows, flown.controller
    dtype = [("time", float)] + [(n, float) for n in TRACK] + [(n, float) for n in RECORD]
    table = np.zeros(len(rows), dtype=dtype)
    table["time"] = rows["time"]
    for n in TRACK:
        table[n] = rows[n]
    for n in RECORD:
        table[n] = c[n]
    write_csv(folder / "track.csv", table, precision=12)
    with open(folder / "modes.csv", "w") as f:
        f.write("start,end,mode\n")
        for a, b, m in modes(flown):
            f.write(f"{a:g},{b:g},{m}\n")
    info = summary(flown)
    (folder / "summary.json").write_text(json.dumps(info, indent=2) + "\n")
    plot_map(flown, folder / "map.png")
    system.with_parameters(system.SYSTEMS[flown.fmi], flown.bindings, folder / "mission.ssp")
    return info


def plot_map(flown, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    rows = flown.rows
    fig, ax = plt.subplots(figsize=(9, 7), layout="constrained")
    ax.plot(rows["east"], rows["north"], color="tab:blue", lw=1, label="track over ground")
    ax.plot(flown.controller["dr_east"], flown.controller["dr_north"], color="tab:gray", lw=0.8, ls="--",
            label="dead reckoning")
    if flown.route is not None:
        points = np.array([flown.route.start, *flown.route.waypoints])
        ax.plot(points[:, 1], points[:, 0], color="k", lw=0.8, ls=":", label="route")
        ax.plot(points[0, 1], points[0, 0], "k^", ms=8, label="launch")
        for i, ((north, east), radius) in enumerate(zip(flown.route.waypoints, flown.route.radii), start=1):
            r = radius if radius is not None else flown.bindings["controller"].get(f"waypoint_radius_{i}", 30.0)
            ax.add_patch(plt.Circle((east, north), r, fill=False, color="tab:red", lw=0.8))
            ax.annotate(str(i), (east, north), color="tab:red", ha="center", va="center", fontsize=8)
    fixes = segments(flown)
    if fixes:
        fix = np.array([s["fix"] for s in fixes])
        dr = np.array([s["dead_reckoning"] for s in fixes])
        ax.plot(fix[:, 1], fix[:, 0], "o", color="tab:green", ms=5, label="GPS fix on surfacing")
        ax.plot(dr[:, 1], dr[:, 0], "x", color="tab:gray", ms=6, label="dead reckoning there")
        span = max(np.ptp(rows["east"]), np.ptp(rows["north"]), 1.0)
        scale = 0.08 * span / max(max(math.hypot(*s["true_mean_current"]) for s in fixes), 0.05)  # m per m/s
        for s in fixes:
            (n, e), (cn, ce), (tn, te) = s["fix"], s["estimate"], s["true_mean_current"]
            ax.annotate("", (e + scale * te, n + scale * tn), (e, n),
                        arrowprops=dict(arrowstyle="->", color="tab:blue", lw=1.2))
            ax.annotate("", (e + scale * ce, n + scale * cn), (e, n),
                        arrowprops=dict(arrowstyle="->", color="tab:orange", lw=1.2, ls="--"))
        ax.plot([], [], color="tab:blue", lw=1.2, label="current, true mean over the segment")
        ax.plot([], [], color="tab:orange", lw=1.2, ls="--", label="current, the fix's estimate")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(f"Mission: {flown.currents.source} current, {len(fixes)} surfacings")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path
