"""Design sweeps: one closed-loop depth mission per sample of the parameters, on Dask.

A sample sets FMU parameters (any of modelDescription.xml's) and mission options (the heavy and
light water masses, the target and near-surface depths). Each mission's summary figures make one
row of the table; a sample whose mission fails is recorded with its error and the sweep goes on.
The samples depend only on the seed, and each mission is deterministic, so the same seed gives the
same table, serial or on any cluster. An interrupt (Ctrl-C) keeps the missions done so far.
"""

import csv
import itertools
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .analysis import mission_totals, summarize_glides
from .errors import HarnessError, UsageError
from .fmu import DEFAULT_FMU, REPO, model_description, parameter_defaults
from .output import write_error
from .schedules import HEAVY, LIGHT, DepthSchedule
from .simulate import fly
from .validate import check_command, parameter_bounds

MISSION_OPTIONS = {"heavy": HEAVY, "light": LIGHT, "target_depth": 30.0, "surface_depth": 5.0}
# (min, max, unit) of the mission options; heavy and light are also checked against each sample's tank
MISSION_BOUNDS = {"heavy": (0.0, math.inf, "kg"), "light": (0.0, math.inf, "kg"),
                  "target_depth": (0.0, math.inf, "m"), "surface_depth": (0.0, math.inf, "m")}
FIGURES = ("mean_horizontal_speed", "mean_glide_path_angle", "distance_per_cycle", "pump_volume_per_km")
MAX_MISSIONS = 10_000  # a sweep of more missions is refused unless --max-missions says otherwise
SIGNIFICANT = 12  # digits of a sample's values: the table shows exactly what was flown, 0.15 not 0.15000000000000002


@dataclass(frozen=True)
class Range:
    name: str
    low: float
    high: float


def parse_range(text, defaults=None):
    """NAME=LOW:HIGH, or NAME=+-P% for P percent around the default."""
    defaults = defaults or {**parameter_defaults(), **MISSION_OPTIONS}
    name, sep, spec = text.partition("=")
    name = name.strip()
    if not sep or name not in defaults:
        raise UsageError(f"--vary expects NAME=LOW:HIGH or NAME=+-P% with NAME a parameter or one of "
                         f"{', '.join(MISSION_OPTIONS)}; got {text!r}")
    try:
        if spec.startswith("+-") and spec.endswith("%"):
            fraction = float(spec[2:-1]) / 100
            low, high = sorted((defaults[name] * (1 - fraction), defaults[name] * (1 + fraction)))
        else:
            low_text, colon, high_text = spec.partition(":")
            if not colon:
                raise ValueError
            low, high = float(low_text), float(high_text)
    except ValueError:
        raise UsageError(f"--vary {name}: {spec!r} is not LOW:HIGH or +-P%") from None
    if not (math.isfinite(low) and math.isfinite(high) and low <= high):
        raise UsageError(f"--vary {name}: need finite LOW <= HIGH, got {low}, {high}")
    if low == high and spec.startswith("+-"):
        raise UsageError(f"--vary {name}={spec}: {name}'s default is {defaults[name]:g}, so a percentage of it is no "
                         f"range; give LOW:HIGH")
    bound_low, bound_high, why = {**parameter_bounds(), **{k: (*v[:2], "a mission option")
                                                           for k, v in MISSION_BOUNDS.items()}}[name]
    if low < bound_low or high > bound_high:
        raise UsageError(f"--vary {name}: the range [{low:g}, {high:g}] leaves {name}'s range "
                         f"[{bound_low:g}, {bound_high:g}] ({why})")
    return Range(name, low, high)


def _round(value):
    return float(f"{value:.{SIGNIFICANT}g}")


def random_samples(ranges, n, seed):
    rng = np.random.default_rng(seed)
    return [{r.name: _round(rng.uniform(r.low, r.high)) for r in ranges} for _ in range(n)]


def grid_samples(ranges, points):
    axes = [np.linspace(r.low, r.high, points) if points > 1 else [0.5 * (r.low + r.high)] for r in ranges]
    return [{r.name: _round(v) for r, v in zip(ranges, values)} for values in itertools.product(*axes)]


def run_sample(index, sample, cycles=2, step=1.0, stop_cap=20000.0, fmu=str(DEFAULT_FMU)):
    """Fly one depth mission; a row of figures, or the error that stopped it."""
    params = {k: v for k, v in sample.items() if k not in MISSION_OPTIONS}
    mission = {**MISSION_OPTIONS, **{k: v for k, v in sample.items() if k in MISSION_OPTIONS}}
    warnings = []
    row = {"sample": index, **sample}
    p = {**parameter_defaults(), **params}
    try:
        for name in ("heavy", "light"):
            check_command(mission[name], p["tank_capacity"], f" ({name})")
        schedule = DepthSchedule(mission["target_depth"], mission["surface_depth"], cycles,
                                 mission["heavy"], mission["light"])
        data = fly(schedule, stop_cap, step, params, fmu, stop_when=schedule.done,
                   on_warning=lambda text: warnings.append(text))
        if not schedule.finished:
            raise RuntimeError(f"the {cycles} cycles were not done by {stop_cap:g} s")
        totals = mission_totals(data)
        glides = [g for g in summarize_glides(data, params) if g["checked"] and "steady" in g]
        if not glides:
            raise RuntimeError("no glide reached a steady part")
        distance_km = totals["horizontal_distance"] / 1000.0
        pumped_litres = totals["pumped_water_mass"] / p["rho"] * 1000.0  # the tank takes in the sea water
        row.update(status="ok", error="",
                   mean_horizontal_speed=totals["mean_horizontal_speed"],
                   mean_glide_path_angle=float(np.mean([abs(g["steady"]["glide_path_angle"]["mean"]) for g in glides])),
                   distance_per_cycle=totals["horizontal_distance"] / cycles,
                   pump_volume_per_km=pumped_litres / distance_km if distance_km > 0 else math.inf)
        if warnings:
            raise RuntimeError(f"the FMU warned: {warnings[0]}")
    except Exception as error:  # a failed sample is data, not the end of the sweep
        kind = "" if isinstance(error, HarnessError) else f"{type(error).__name__}: "
        row.update(status="failed", error=f"{kind}{error}".replace("\n", " "),
                   **{name: math.nan for name in FIGURES})
    return row


def run_sweep(samples, scheduler=None, workers=2, serial=False, progress=True, rows=None, **mission):
    """Rows in sample order. serial: in this process; else on Dask (a local cluster unless a
    scheduler address is given). Finished rows are appended to `rows` as they come, so that a
    caller that is interrupted still has them."""
    rows = [] if rows is None else rows
    if serial:
        for i, s in enumerate(_progress(samples, progress, len(samples))):
            rows.append(run_sample(i, s, **mission))
        return sorted(rows, key=lambda r: r["sample"])
    from dask.distributed import Client, LocalCluster, as_completed
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")]))
    cluster = None
    try:
        if scheduler is None:
            cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                   dashboard_address=None, silence_logs=40)
        client = Client(scheduler or cluster, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as error:
        if cluster is not None:
            cluster.close()
        where = f"the Dask scheduler at {scheduler}" if scheduler else "a local Dask cluster"
        raise HarnessError(f"cannot reach {where} within {CONNECT_TIMEOUT}: {error}".rstrip(": ")
                           + ("; start it, or leave out --scheduler for a local cluster" if scheduler else
                              "; try --serial")) from None
    try:
        futures = client.map(run_sample, range(len(samples)), samples, pure=False, **mission)
        for future in _progress(as_completed(futures), progress, len(futures)):
            rows.append(future.result())
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    return sorted(rows, key=lambda r: r["sample"])


CONNECT_TIMEOUT = "10s"


def _progress(iterable, enabled, total):
    if not enabled:
        return iterable
    from tqdm import tqdm
    return tqdm(iterable, total=total, desc="missions", unit="mission")


def write_table(path, rows, names):
    columns = ["sample", *names, *FIGURES, "status", "error"]
    with open(path, "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=columns)
        writer.writeheader()
        for row in rows:
            writer.writerow({k: (repr(v) if isinstance(v, float) else v) for k, v in row.items() if k in columns})


def _label(name):
    """An axis label with the unit: modelDescription.xml's for a parameter, the mission's own otherwise."""
    units = {v.name: v.unit for v in model_description().modelVariables}
    unit = units.get(name) or MISSION_BOUNDS.get(name, (0, 0, None))[2]
    return f"{name} [{unit}]" if unit else name


def plot_trade_offs(path, rows, names):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [r for r in rows if r["status"] == "ok"]
    fig, axes = plt.subplots(len(names), 2, figsize=(10, 3.2 * len(names)), squeeze=False, layout="constrained")
    for row_axes, name in zip(axes, names):
        x = [r[name] for r in ok]
        row_axes[0].scatter(x, [r["mean_horizontal_speed"] for r in ok], s=14)
        row_axes[0].set(xlabel=_label(name), ylabel="mean horizontal speed [m/s]")
        row_axes[1].scatter(x, [r["pump_volume_per_km"] for r in ok], s=14, color="tab:orange")
        row_axes[1].set(xlabel=_label(name), ylabel="pumped water [L/km]")
        for ax in row_axes:
            ax.grid(True, alpha=0.3)
    fig.suptitle(f"Trade-offs over {len(ok)} depth missions ({len(rows) - len(ok)} failed or not run)")
    fig.savefig(path, dpi=110)
    plt.close(fig)


@dataclass
class SweepResult:
    rows: list
    interrupted: bool


def sweep_to_folder(out_dir, ranges, samples, target=None, **kwargs):
    """Fly the sweep and write sweep.csv and trade_offs.png into out_dir. Interrupted (Ctrl-C), it
    writes the missions done so far, the others marked 'not run'."""
    rows = []
    interrupted = False
    try:
        rows = run_sweep(samples, rows=rows, **kwargs)
    except KeyboardInterrupt:
        interrupted = True
        done = {r["sample"] for r in rows}
        rows = sorted(rows + [{"sample": i, **s, "status": "not run", "error": "interrupted",
                               **{name: math.nan for name in FIGURES}}
                              for i, s in enumerate(samples) if i not in done], key=lambda r: r["sample"])
    out = Path(out_dir)
    names = [r.name for r in ranges]
    try:
        write_table(out / "sweep.csv", rows, names)
        plot_trade_offs(out / "trade_offs.png", rows, names)
    except OSError as error:
        raise write_error(target or out, error) from None
    return SweepResult(rows, interrupted)
