"""Design sweeps: one closed-loop mission per sample of the parameters, here or on Dask.

The mission is the depth mission (the glider FMU and the harness's depth schedule), or a waypoint mission
of the mission system (WaypointMission: harness.mission's route, current and controller). A sample sets
FMU parameters (any of modelDescription.xml's) and mission options (the heavy and light water masses, the
target and near-surface depths); in a waypoint mission also the controller's parameters and the glider's
inputs the system leaves open (held, e.g. battery_position). Each mission's figures make one row of the
table; a sample whose mission fails is recorded with its error and the sweep goes on.
The samples depend only on the seed, and each mission is deterministic, so the same seed gives the
same table, serial or on any cluster. An interrupt (Ctrl-C, SIGTERM) keeps the missions done so far.

A local Dask cluster starts only when it pays: the first missions fly here, and the cluster takes the
rest only if they would take longer here than its start-up (CLUSTER_OVERHEAD) and their share of it.
"""

import csv
import itertools
import logging
import math
import os
import signal
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .errors import FlightError, HarnessError, UsageError
from .fmu import DEFAULT_FMU, REPO, model_description, parameter_defaults
from .output import write_error
from .schedules import HEAVY, LIGHT, DepthSchedule
from .validate import MAX_MISSIONS, check_command, check_work, number, parameter_bounds, parse_number  # noqa: F401

MISSION_OPTIONS = {"heavy": HEAVY, "light": LIGHT, "target_depth": 30.0, "surface_depth": 5.0}
# (min, max, unit) of the mission options; heavy and light are also checked against each sample's tank
MISSION_BOUNDS = {"heavy": (0.0, math.inf, "kg"), "light": (0.0, math.inf, "kg"),
                  "target_depth": (0.0, math.inf, "m"), "surface_depth": (0.0, math.inf, "m")}
FIGURES = ("mean_horizontal_speed", "mean_glide_path_angle", "distance_per_cycle", "pump_volume_per_km")
SIGNIFICANT = 12  # digits of a sample's values: the table shows exactly what was flown, 0.15 not 0.15000000000000002
STOP_CAP = 20000.0  # s: a mission that has not done its cycles by then fails
CONNECT_TIMEOUT = 10.0  # s: a scheduler that does not answer by then is not there
# s: what a local cluster of 2 workers costs before and after its missions: start 0.84 s, the workers' first
# mission 0.4 s more, close 0.40 s (measured on the 2-core machine, idle); twice that, for a busy machine
CLUSTER_OVERHEAD = 3.3
FLOWN_HERE_FIRST = 2  # missions flown here before deciding (the second one's time, imports done, is the estimate)
SWEEP_REMEDY = "fewer: a larger --step"


def cores():
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def check_workers(workers):
    """Workers beyond the cores add memory (each is a process with the FMU, numpy and scipy) and no speed."""
    if workers > cores():
        raise UsageError(f"--workers {workers} is more than the {cores()} cores this machine gives the harness: each "
                         f"worker flies one mission at a time, so more workers only add memory; give --workers "
                         f"{cores()} or fewer")


def check_scheduler_address(address):
    if not address.strip() or any(c.isspace() for c in address):
        raise UsageError(f"--scheduler {address!r}: give a scheduler's address, e.g. tcp://host:8786, or leave "
                         f"--scheduler out")


def check_mission_step(step):
    """A mission's step must divide its cap; its work is the grid and the summary's 1 s grid."""
    from .analysis import SUMMARY_STEP
    n = STOP_CAP / step
    points = n + 1 + (STOP_CAP / SUMMARY_STEP + 1 if step != SUMMARY_STEP else 0)
    check_work(points, None, remedy=SWEEP_REMEDY)
    if not math.isclose(round(n) * step, STOP_CAP, rel_tol=1e-9):
        raise UsageError(f"--step {number(step)} s does not divide a mission's {number(STOP_CAP)} s cap: choose a "
                         f"step that does (e.g. 0.5, 1, 2, 10)")


@dataclass(frozen=True)
class Range:
    name: str
    low: float
    high: float


def parse_range(text, defaults=None, bounds=None, what=None):
    """NAME=LOW:HIGH, or NAME=+-P% for P percent around the default (P a plain number, 0 or more). defaults,
    bounds ({name: (min, max, why)}) and what (the names, in words): the depth mission's unless given
    (WaypointMission.variables gives a waypoint mission's)."""
    defaults = defaults or {**parameter_defaults(), **MISSION_OPTIONS}
    name, sep, spec = text.partition("=")
    name = name.strip()
    if not sep or name not in defaults:
        raise UsageError(f"--vary expects NAME=LOW:HIGH or NAME=+-P% with NAME "
                         f"{what or 'a parameter or one of ' + ', '.join(MISSION_OPTIONS)}; got {text!r}")
    try:
        if spec.startswith("+-") and spec.endswith("%"):
            percent = spec[2:-1]
            if percent.strip()[:1] in ("+", "-"):
                raise ValueError
            fraction = parse_number(percent) / 100
            low, high = sorted((defaults[name] * (1 - fraction), defaults[name] * (1 + fraction)))
        else:
            low_text, colon, high_text = spec.partition(":")
            if not colon:
                raise ValueError
            low, high = parse_number(low_text), parse_number(high_text)
    except ValueError:
        raise UsageError(f"--vary {name}: {spec!r} is not LOW:HIGH or +-P% (plain numbers, P not signed)") from None
    if not (math.isfinite(low) and math.isfinite(high) and low <= high):
        raise UsageError(f"--vary {name}: need finite LOW <= HIGH, got {number(low)}, {number(high)}")
    if low == high and spec.startswith("+-"):
        raise UsageError(f"--vary {name}={spec}: {name}'s default is {defaults[name]:g}, so a percentage of it is no "
                         f"range; give LOW:HIGH")
    bounds = bounds or {**parameter_bounds(), **{k: (*v[:2], "a mission option") for k, v in MISSION_BOUNDS.items()}}
    bound_low, bound_high, why = bounds[name]
    if low < bound_low or high > bound_high:
        raise UsageError(f"--vary {name}: the range [{number(low)}, {number(high)}] leaves {name}'s range "
                         f"[{number(bound_low)}, {number(bound_high)}] ({why})")
    return Range(name, low, high)


def _round(value):
    return float(f"{value:.{SIGNIFICANT}g}")


def random_samples(ranges, n, seed):
    rng = np.random.default_rng(seed)
    return [{r.name: _round(rng.uniform(r.low, r.high)) for r in ranges} for _ in range(n)]


def grid_samples(ranges, points):
    axes = [np.linspace(r.low, r.high, points) if points > 1 else [0.5 * (r.low + r.high)] for r in ranges]
    return [{r.name: _round(v) for r, v in zip(ranges, values)} for values in itertools.product(*axes)]


class MissionFailed(FlightError):
    """A mission that flew but did not give the sweep's figures."""


def run_sample(index, sample, cycles=2, step=1.0, stop_cap=STOP_CAP, fmu=str(DEFAULT_FMU), waypoints=None):
    """Fly one mission (the depth mission, or the WaypointMission `waypoints`); a row of figures, or the error
    that stopped it (in the sweep's words)."""
    if waypoints is not None:
        return waypoints.run(index, sample, step)
    from .analysis import SUMMARY_STEP, mission_totals, summarize_glides
    from .simulate import fly
    from .trim import water_density
    params = {k: v for k, v in sample.items() if k not in MISSION_OPTIONS}
    mission = {**MISSION_OPTIONS, **{k: v for k, v in sample.items() if k in MISSION_OPTIONS}}
    warnings = []
    row = {"sample": index, **sample}
    p = {**parameter_defaults(), **params}
    try:
        for name in ("heavy", "light"):
            check_command(mission[name], p["tank_capacity"], f" ({name})",
                          remedy=f"vary {name} within the tank, or tank_capacity too")
        schedule = DepthSchedule(mission["target_depth"], mission["surface_depth"], cycles,
                                 mission["heavy"], mission["light"])
        every = None if step == SUMMARY_STEP else SUMMARY_STEP
        flown = fly(schedule, stop_cap, step, params, fmu, stop_when=schedule.done, summary_every=every,
                    on_warning=lambda text: warnings.append(text))
        data = flown[1] if every else flown
        if not schedule.finished:
            raise MissionFailed(f"the {cycles} cycles were not done by {number(stop_cap)} s "
                                f"({schedule.completed} done)")
        totals = mission_totals(data)
        glides = [g for g in summarize_glides(data, params, fmu) if g["checked"] and "steady" in g]
        if not glides:
            raise MissionFailed("no glide reached a steady part")
        distance_km = totals["horizontal_distance"] / 1000.0
        if not distance_km > 0:
            raise MissionFailed(f"it flew {number(totals['horizontal_distance'])} m: no distance to pump per km over")
        pumped_litres = totals["pumped_water_mass"] / water_density(p) * 1000.0  # the tank takes in the sea water
        row.update(status="ok", error="",
                   mean_horizontal_speed=totals["mean_horizontal_speed"],
                   mean_glide_path_angle=float(np.mean([abs(g["steady"]["glide_path_angle"]["mean"]) for g in glides])),
                   distance_per_cycle=totals["horizontal_distance"] / cycles,
                   pump_volume_per_km=pumped_litres / distance_km)
        if warnings:
            raise MissionFailed(f"the FMU warned: {warnings[0]}")
    except Exception as error:  # noqa: BLE001 (a failed sample is data, not the end of the sweep)
        failed(row, error, FIGURES)
    return row


def failed(row, error, figures):
    """A sample's row for the error that stopped its mission: the harness's own words, or a bug named as
    main() names one; its figures nan."""
    text = str(error) if isinstance(error, HarnessError) else f"internal error: {type(error).__name__}: {error}"
    row.update(status="failed", error=text.replace("\n", " "), **{name: math.nan for name in figures})
    return row


# ---- a waypoint mission of the mission system as the sweep's mission

# the sweep's mission options, as the controller names them
CONTROLLER_OPTIONS = {"heavy": "heavy_mass", "light": "light_mass", "target_depth": "target_depth",
                      "surface_depth": "surface_depth"}


ROUTE_GLIDER = ("x0", "y0", "heading0")  # the glider's launch, which the route sets


def _route_parameter(name):
    """The controller's parameters that the route file and the mission set (not a sample's)."""
    return name.startswith("waypoint_") or name == "cycles"


@dataclass
class WaypointMission:
    """The mission every sample flies: the mission system (systems/mission.ssp, or its FMI 3.0 twin) along
    `route` in `current`, to the last waypoint's surfacing or stop_time (harness.mission.fly). A sample's
    heavy, light, target_depth and surface_depth and the controller's parameters go to the controller
    (over `controller`, the guidance every sample shares); any other name to the glider: its parameters and
    the inputs the system leaves open, held at the value (battery_position, density_offset, ...).
    Figures: the waypoints reached and the time to each (nan if not reached), the distance and mean speed
    over ground, the water pumped (L, the energy proxy), the yos and the largest distance off the leg's line
    after the first fix. A mission that flies to its end is 'ok' however far it got (its figures say); one
    that cannot be flown (the FMU refuses or warns, a command beyond the tank, a glider that sinks deeper
    than any ocean) is 'failed'."""
    route: object
    current: object = None
    stop_time: float = None
    yos_per_segment: int = 1
    surface_interval: float = None
    controller: dict = field(default_factory=dict)
    fmi: int = 2

    def figures(self):
        return ("waypoints_reached", *(f"time_to_waypoint_{i}" for i in range(1, len(self.route.waypoints) + 1)),
                "distance_over_ground", "mean_speed_over_ground", "pumped_volume", "yos", "max_cross_track")

    def variables(self):
        """(defaults, bounds, what) of the names a sample may set: the system's values as its parameter set
        binds them over the modelDescription.xml starts, and their min and max."""
        from . import mission, system
        ssp = system.SYSTEMS[self.fmi]
        bound = system.parameters(ssp)
        driven = {c.endConnector for c in system._read(ssp).system.connections if c.endElement == system.FLOWN}
        driven |= set(mission.uniform(0.0, 0.0).names)  # the harness's current source
        glider_md = model_description()
        held = {v.name: float(v.start) for v in glider_md.modelVariables
                if v.causality == "input" and v.derivative is None and v.name not in driven}
        glider_bounds = {k: v for k, v in parameter_bounds(glider_md).items() if k not in driven and k not in ROUTE_GLIDER}
        controller = {name: v for name, v in mission.controller_variables().items() if v.causality == "parameter"
                      and not _route_parameter(name) and name not in CONTROLLER_OPTIONS.values()}
        glider = {k: v for k, v in {**parameter_defaults(), **held, **bound.get(system.FLOWN, {})}.items()
                  if k in glider_bounds}
        defaults = {**glider,
                    **{k: float(v.start) for k, v in controller.items()},
                    **{k: v for k, v in bound.get(system.CONTROLLER, {}).items() if k in controller},
                    **{k: bound.get(system.CONTROLLER, {}).get(c, MISSION_OPTIONS[k]) for k, c in CONTROLLER_OPTIONS.items()},
                    "yos_per_segment": float(self.yos_per_segment),
                    **({} if self.surface_interval is None else {"surface_interval": self.surface_interval}),
                    **self.controller}
        bounds = {**glider_bounds,
                  **{k: (float(v.min) if v.min is not None else -math.inf, float(v.max) if v.max is not None else math.inf,
                         "the controller's modelDescription.xml") for k, v in controller.items()},
                  **{k: (*v[:2], "a mission option") for k, v in MISSION_BOUNDS.items()}}
        what = (f"a glider parameter or held input (not the launch: {', '.join(ROUTE_GLIDER)}), a controller parameter "
                f"(not the route's waypoint_* or cycles) or one of {', '.join(MISSION_OPTIONS)}")
        return defaults, bounds, what

    def check_step(self, step):
        """A mission's work: its communication points to the stop time."""
        from . import mission
        check_work((self.stop_time or mission.STOP_CAP) / step + 1, None, remedy="fewer: a larger --step or a shorter "
                                                                                  "--stop-time")

    def run(self, index, sample, step=1.0):
        """Fly one sample's mission: its row of figures, or the error that stopped it."""
        from . import mission
        from .trim import water_density
        figures = self.figures()
        row = {"sample": index, **sample}
        controller, glider = dict(self.controller), {}
        names = set(mission.controller_parameters())
        for name, value in sample.items():
            if name in CONTROLLER_OPTIONS:
                controller[CONTROLLER_OPTIONS[name]] = value
            elif name in names:
                controller[name] = value
            else:
                glider[name] = value
        warnings = []
        try:
            p = {**parameter_defaults(), **glider}
            for option, name in (("heavy", "heavy_mass"), ("light", "light_mass")):
                if name in controller:
                    check_command(controller[name], p["tank_capacity"], f" ({option})",
                                  remedy=f"vary {option} within the tank, or tank_capacity too")
            flown = mission.fly(self.route, self.current, stop_time=self.stop_time, step=step, fmi=self.fmi,
                                yos_per_segment=self.yos_per_segment, surface_interval=self.surface_interval,
                                controller=controller, glider=glider, on_warning=warnings.append)
            rows = flown.rows
            info = mission.summary(flown)
            reached = [w["reached_at"] for w in info["waypoints"]]
            row.update(status="ok", error="", waypoints_reached=sum(t is not None for t in reached),
                       **{f"time_to_waypoint_{i}": math.nan if t is None else t - float(rows["time"][0])
                          for i, t in enumerate(reached, start=1)},
                       distance_over_ground=info["distance_over_ground"],
                       mean_speed_over_ground=info["mean_speed_over_ground"],
                       pumped_volume=float(np.sum(np.abs(np.diff(rows["tank_mass"])))) / water_density(p) * 1000.0,
                       yos=info["yos"],
                       max_cross_track=math.nan if info["max_cross_track_after_first_fix"] is None
                       else info["max_cross_track_after_first_fix"])
            if warnings:
                raise MissionFailed(f"the FMU warned: {warnings[0]}")
        except Exception as error:  # noqa: BLE001 (a failed sample is data, not the end of the sweep)
            failed(row, error, figures)
        return row


@dataclass
class Plan:
    """Where the missions fly: here, then (if it pays) on a cluster."""
    where: str = "flown here, one after another"


def free_cores():
    """The cores not busy with other work: this process's cores less the load average beyond this process's own."""
    try:
        busy = max(0.0, os.getloadavg()[0] - 1.0)
    except OSError:
        busy = 0.0
    return max(1.0, cores() - busy)


def run_sweep(samples, scheduler=None, workers=None, serial=False, progress=True, rows=None, plan=None, **mission):
    """Rows in sample order. serial: in this process; a scheduler address: on that Dask cluster; workers: on a
    local cluster of that many; else here, unless a local cluster pays for its start-up (a few missions fly here
    first, to time one). Finished rows are appended to `rows` as they come, so that a caller that is interrupted
    still has them; plan.where says where they flew."""
    from .progress import bar
    rows = [] if rows is None else rows
    plan = plan if plan is not None else Plan()
    if scheduler is not None:
        probe_scheduler(scheduler)  # before the bar: a scheduler that is not there is one line
    with bar(len(samples), "missions", "mission", progress) as counter:
        todo = list(enumerate(samples))
        if scheduler is not None:
            plan.where = f"flown on the Dask cluster of the scheduler at {scheduler}"
        elif workers is not None and not serial:
            workers = min(workers, len(todo))
            plan.where = f"flown on a local Dask cluster of {workers} workers"
        else:
            here = len(todo) if serial else min(FLOWN_HERE_FIRST, len(todo))
            took = 0.0
            for i, sample in todo[:here]:
                started = time.perf_counter()
                rows.append(run_sample(i, sample, **mission))
                took = time.perf_counter() - started
                counter.update()
            todo = todo[here:]
            plan.where = "flown here, one after another"
            if not todo:
                return sorted(rows, key=lambda r: r["sample"])
            workers = min(cores(), len(todo))
            parallel = min(workers, free_cores())
            serial_time = len(todo) * took
            if parallel < 1.5 or serial_time * (1 - 1 / parallel) <= CLUSTER_OVERHEAD:
                for i, sample in todo:
                    rows.append(run_sample(i, sample, **mission))
                    counter.update()
                plan.where += (f" (a local Dask cluster would not pay for its start-up: about {CLUSTER_OVERHEAD:g} s, "
                               f"against {serial_time:.1f} s of missions on {parallel:.1f} free cores)")
                return sorted(rows, key=lambda r: r["sample"])
            plan.where = f"flown on a local Dask cluster of {workers} workers ({here} here first, to time one)"
        _run_on_dask(todo, scheduler, workers, rows, counter, mission)
    return sorted(rows, key=lambda r: r["sample"])


def _quiet_dask():
    """Dask's own logs (heartbeats, closed comms while a cluster shuts down) are not the harness's output."""
    for name in ("distributed", "tornado", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL)


def probe_scheduler(address, timeout=None):
    """The identity of the Dask scheduler at address, or HarnessError within timeout s (default CONNECT_TIMEOUT;
    something else listening there, e.g. a web server, would otherwise keep Dask's client waiting for minutes)."""
    import asyncio
    from distributed.comm import connect
    timeout = CONNECT_TIMEOUT if timeout is None else timeout

    async def identity():
        comm = await connect(address, timeout=timeout)
        try:
            await comm.write({"op": "identity", "reply": True})
            return await comm.read()
        finally:
            comm.abort()
    try:
        answer = asyncio.run(asyncio.wait_for(identity(), timeout))
    except (asyncio.TimeoutError, OSError, ValueError, TypeError) as error:
        why = f" ({error})" if str(error) else ": no answer"
        raise HarnessError(f"cannot reach the Dask scheduler at {address} within {timeout:g} s{why}; start it, or "
                           f"leave out --scheduler (the missions fly here, or on a local cluster)") from None
    except Exception as error:  # noqa: BLE001 (Dask's comm errors: the other end is no scheduler)
        raise HarnessError(f"{address} does not answer as a Dask scheduler ({type(error).__name__}): give a "
                           f"scheduler's address, or leave out --scheduler") from None
    if not isinstance(answer, dict) or answer.get("type") != "Scheduler":
        raise HarnessError(f"{address} does not answer as a Dask scheduler: give a scheduler's address, or leave "
                           f"out --scheduler")
    if not answer.get("n_workers"):
        raise HarnessError(f"the Dask scheduler at {address} has no workers: start some (dask worker {address}), or "
                           f"leave out --scheduler")
    return answer


def _run_on_dask(todo, scheduler, workers, rows, counter, mission):
    _quiet_dask()
    from dask.distributed import Client, as_completed
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")]))
    cluster = client = None
    futures = []
    try:
        if scheduler is not None:
            client = Client(scheduler, timeout=f"{CONNECT_TIMEOUT}s")
        else:
            cluster = _quiet_cluster(workers)
            client = Client(cluster, timeout=f"{CONNECT_TIMEOUT}s")
    except (OSError, TimeoutError, ValueError) as error:
        _close(client, cluster)
        where = f"the Dask scheduler at {scheduler}" if scheduler else "a local Dask cluster"
        raise HarnessError(f"cannot reach {where} within {CONNECT_TIMEOUT:g} s: {error}".rstrip(": ")
                           + ("; start it, or leave out --scheduler" if scheduler else "; try --serial")) from None
    except BaseException:
        _close(client, cluster)
        raise
    try:
        futures = client.map(run_sample, [i for i, _ in todo], [s for _, s in todo], pure=False, **mission)
        index = {future.key: (i, sample) for future, (i, sample) in zip(futures, todo)}
        for future in as_completed(futures):
            try:
                rows.append(future.result())
            except Exception as error:  # noqa: BLE001 (the worker flying it died: KilledWorker, CommClosedError)
                i, sample = index[future.key]
                rows.append({"sample": i, **sample, "status": "failed", **{name: math.nan for name in figures_of(mission)},
                             "error": f"the Dask worker flying it stopped ({type(error).__name__}: {error})"})
            counter.update()
    finally:
        _close(client, cluster, futures)


def _quiet_cluster(workers):
    """A local cluster whose worker processes write nothing to the terminal: they start with /dev/null as their
    stderr, so that a Ctrl-C (which the terminal sends to every process of the group) or a missed heartbeat
    prints no tracebacks of theirs. A mission's own failure comes back through its future, and this process
    alone says what happened."""
    from dask.distributed import LocalCluster
    from distributed.deploy.spec import SpecCluster
    sys.stderr.flush()
    saved, quiet = os.dup(2), os.open(os.devnull, os.O_WRONLY)
    os.dup2(quiet, 2)
    before = set(SpecCluster._instances)
    try:
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                            silence_logs=logging.CRITICAL)
    except BaseException:  # interrupted while it starts: stop what has started, and leave Dask's atexit nothing
        for half_started in set(SpecCluster._instances) - before:
            _close(None, half_started)
            half_started.shutdown_on_close = False
        raise
    finally:
        os.dup2(saved, 2)
        os.close(saved)
        os.close(quiet)


def _close(client, cluster, futures=()):
    """Close the client and the local cluster, quietly, also when interrupted (the missions still running are
    cancelled; their rows are 'not run')."""
    import threading
    main = threading.current_thread() is threading.main_thread()  # where signal handlers can be set
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if main else None  # a second Ctrl-C must not break it
    try:
        if client is not None:
            try:
                if futures:
                    client.cancel(list(futures))
                client.close(timeout=CONNECT_TIMEOUT)
            except Exception:  # noqa: BLE001 (a cluster that is going away)
                pass
        if cluster is not None:
            try:
                cluster.close(timeout=CONNECT_TIMEOUT)
            except Exception:  # noqa: BLE001
                pass
    finally:
        if main:
            signal.signal(signal.SIGINT, previous)


def figures_of(mission):
    """The figures of the sweep's mission ({option: value} as run_sample takes them)."""
    waypoints = mission.get("waypoints")
    return FIGURES if waypoints is None else waypoints.figures()


def write_table(path, rows, names, figures=FIGURES):
    columns = ["sample", *names, *figures, "status", "error"]
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items() if k in columns})


def _label(name):
    """An axis label with the unit: modelDescription.xml's (the glider's, or the controller's) for a parameter,
    the mission's own otherwise."""
    from .mission import controller_variables
    units = {**{n: v.unit for n, v in controller_variables().items()},
             **{v.name: v.unit for v in model_description().modelVariables}}
    unit = units.get(name) or MISSION_BOUNDS.get(name, (0, 0, None))[2]
    return f"{name} [{unit}]" if unit else name


def plot_trade_offs(path, rows, names, figures=FIGURES):
    """Against each varied name: the depth missions' mean horizontal speed and pumped water per km; the
    waypoint missions' time to the last waypoint (or, if no sample reached it, the waypoints reached) and
    pumped water."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [r for r in rows if r["status"] == "ok"]
    if figures == FIGURES:
        plotted = [("mean_horizontal_speed", "mean horizontal speed [m/s]"), ("pump_volume_per_km", "pumped water [L/km]")]
        kind = "depth missions"
    else:
        last = [f for f in figures if f.startswith("time_to_waypoint_")][-1]
        reached = any(math.isfinite(r[last]) for r in ok)
        plotted = [(last, f"time to waypoint {last.rsplit('_', 1)[1]} [s]") if reached else
                   ("waypoints_reached", "waypoints reached"), ("pumped_volume", "pumped water [L]")]
        kind = "waypoint missions"
    fig, axes = plt.subplots(len(names), 2, figsize=(10, 3.2 * len(names)), squeeze=False, layout="constrained")
    for row_axes, name in zip(axes, names):
        x = [r[name] for r in ok]
        for ax, (figure, label), color in zip(row_axes, plotted, ("tab:blue", "tab:orange")):
            ax.scatter(x, [r[figure] for r in ok], s=14, color=color)
            ax.set(xlabel=_label(name), ylabel=label)
            ax.grid(True, alpha=0.3)
    fig.suptitle(f"Trade-offs over {len(ok)} {kind} ({len(rows) - len(ok)} failed or not run)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


@dataclass
class SweepResult:
    rows: list
    interrupted: BaseException = None  # the KeyboardInterrupt (or cli.Terminated) that stopped it
    where: str = ""


def sweep_to_folder(out_dir, ranges, samples, target=None, **kwargs):
    """Fly the sweep and write sweep.csv and trade_offs.png into out_dir. Interrupted (Ctrl-C, SIGTERM) after
    some missions, it writes those, the others marked 'not run'; interrupted before any, it writes nothing."""
    rows = []
    plan = Plan()
    interrupted = None
    figures = figures_of(kwargs)
    try:
        rows = run_sweep(samples, rows=rows, plan=plan, **kwargs)
    except KeyboardInterrupt as error:
        if not rows:
            raise
        interrupted = error
        done = {r["sample"] for r in rows}
        rows = sorted(rows + [{"sample": i, **s, "status": "not run", "error": "interrupted",
                               **{name: math.nan for name in figures}}
                              for i, s in enumerate(samples) if i not in done], key=lambda r: r["sample"])
    out = Path(out_dir)
    names = [r.name for r in ranges]
    try:
        write_table(out / "sweep.csv", rows, names, figures)
        plot_trade_offs(out / "trade_offs.png", rows, names, figures)
    except OSError as error:
        raise write_error(target or out, error) from None
    return SweepResult(rows, interrupted, plan.where)
