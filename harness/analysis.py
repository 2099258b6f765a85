"""Cut a flight into dives and climbs and summarize each against the steady glide.

The summary is made from the flight recorded every SUMMARY_STEP seconds, whatever the output step
(harness.engine's also_every): glides, depths and steady parts do not depend on --step."""

import math

import numpy as np

from .errors import HarnessError
from .fmu import DEFAULT_FMU, parameter_defaults
from .progress import each

# A glide shorter than this is the transition of an inflection, not a glide.
MIN_GLIDE_DURATION = 60.0  # s
# The steady part of a glide starts this long after the tank stops moving:
# the pitch and heave transients of Table 1's glider settle to 1e-4 within about 45 s.
SETTLE_TIME = 60.0  # s
TANK_AT_REST = 1e-6  # kg/s
SUMMARY_STEP = 1.0  # s: the grid the summary is made on, whatever the output step
# The outputs the summary reads (the summary grid records only these)
SUMMARY_OUTPUTS = ("x", "y", "z", "theta", "speed", "alpha", "glide_path_angle", "tank_mass", "tank_mass_rate",
                   "net_buoyancy")
TRIM_MASS_DECIMALS = 9  # kg: a tank at rest is its command to about 1e-12 kg; one trim per command
ANGLES = ("glide_path_angle", "theta", "alpha")


def glides(results):
    """[(kind, first index, last index)] of the runs of constant sign of the net buoyancy."""
    heavy = results["net_buoyancy"] < 0
    edges = np.flatnonzero(heavy[1:] != heavy[:-1]) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges - 1, [len(results) - 1]])
    return [("dive" if heavy[s] else "climb", int(s), int(e)) for s, e in zip(starts, ends)]


def steady_indices(results, first, last):
    """Indices of the steady part of a glide: the longest stretch in which the tank
    is at rest (the first of the longest), less its first SETTLE_TIME seconds."""
    t = results["time"][first:last + 1]
    at_rest = np.abs(results["tank_mass_rate"][first:last + 1]) <= TANK_AT_REST
    edges = np.diff(np.concatenate([[0], at_rest.astype(np.int8), [0]]))
    starts, stops = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)  # stops: one past the end
    if len(starts) == 0:
        return np.array([], dtype=int)
    best = int(np.argmax(stops - starts))
    keep = np.arange(starts[best], stops[best])
    keep = keep[t[keep] >= t[starts[best]] + SETTLE_TIME]
    return first + keep


def wrap_angle(angle):
    """The angle in [-pi, pi): pitch and glide-path angle are compared and printed modulo 2 pi."""
    return (np.asarray(angle) + np.pi) % (2 * np.pi) - np.pi if np.ndim(angle) else (angle + np.pi) % (2 * np.pi) - np.pi


def _angle_stats(values):
    """Statistics of an angle about its own (wrapped) mean, so that a glide across +-pi is not split."""
    centre = float(wrap_angle(values[0]))
    around = wrap_angle(np.asarray(values) - values[0]) + centre
    stats = _stats(around)
    shift = float(wrap_angle(stats["mean"])) - stats["mean"]
    return {k: (v + shift if k != "std" else v) for k, v in stats.items()}


def distance_over_ground(results, first, last):
    """The horizontal distance flown from sample first to last: in the vertical plane x's change (the 2-D
    model's, signed), out of it the length of the track over ground in (x, y), sampled as results is (x
    alone would count a turn's way back as negative)."""
    x = results["x"][first:last + 1]
    y = results["y"][first:last + 1] if "y" in results.dtype.names else None
    if y is None or np.all(y == y[0]):
        return float(x[-1] - x[0])
    return float(np.sum(np.hypot(np.diff(x), np.diff(y))))


def _stats(values):
    return dict(mean=float(np.mean(values)), std=float(np.std(values)),
                min=float(np.min(values)), max=float(np.max(values)))


def summarize_glides(results, params=None, fmu=DEFAULT_FMU, progress=False, scheduled=()):
    """One dict per dive and climb; `checked` glides are long enough to be judged. results: the flight on
    the summary grid. progress: a bar over the glides. scheduled: the steering inputs (rudder_angle,
    battery_roll) a schedule drives (compare_with_trim)."""
    p = parameter_defaults()
    p.update(params or {})
    t, z = results["time"], results["z"]
    summary = []
    found = glides(results)
    for kind, first, last in each(found, len(found), "summary", "glide", progress):
        entry = dict(kind=kind, start=float(t[first]), end=float(t[last]),
                     duration=float(t[last] - t[first]),
                     depth_change=float(z[last] - z[first]),
                     horizontal_distance=distance_over_ground(results, first, last),
                     checked=bool(t[last] - t[first] >= MIN_GLIDE_DURATION))
        steady = steady_indices(results, first, last)
        if len(steady) >= 2:
            entry["steady"] = dict(
                start=float(t[steady[0]]), end=float(t[steady[-1]]),
                # the mean of a tank at rest at its capacity may pass it by a rounding error
                ballast_mass=float(np.clip(np.mean(results["tank_mass"][steady]), 0.0, p["tank_capacity"])),
                speed=_stats(results["speed"][steady]),
                **{name: _angle_stats(results[name][steady]) for name in ANGLES})
        summary.append(entry)
    return compare_with_trim(summary, params, fmu, scheduled)


def compare_with_trim(summary, params=None, fmu=DEFAULT_FMU, scheduled=()):
    """Add to every glide with a steady part the trim at its ballast mass (harness.trim.steady_state: the glide
    the glider settles into, or the steady spiral at the rudder and battery roll held among params) and the
    differences; a glide without a trim gets the reason. With steering inputs `scheduled` (they may change
    within a steady part) no steady motion is claimed."""
    from .trim import steady_state
    p = parameter_defaults()
    p.update(params or {})
    for entry in summary:
        entry.pop("trim", None)
        entry.pop("trim_difference", None)
        if "steady" not in entry:
            continue
        steady = entry["steady"]
        if scheduled:
            entry["trim"] = dict(error=f"{' and '.join(scheduled)} scheduled: no steady motion to compare")
            continue
        mass = min(round(steady["ballast_mass"], TRIM_MASS_DECIMALS), p["tank_capacity"])
        try:
            trim = steady_state(mass, params, fmu)
        except HarnessError as error:
            entry["trim"] = dict(error=str(error))
            continue
        entry["trim"] = trim.as_dict()
        entry["trim_difference"] = {
            name: float(wrap_angle(steady[name]["mean"] - getattr(trim, name))) if name != "speed"
            else steady[name]["mean"] - getattr(trim, name)
            for name in ("speed", *ANGLES)}
    return summary


def mission_totals(results):
    t, z = results["time"], results["z"]
    pumped = float(np.sum(np.abs(np.diff(results["tank_mass"]))))
    distance = distance_over_ground(results, 0, len(t) - 1)
    duration = float(t[-1] - t[0])
    return dict(duration=duration, horizontal_distance=distance,
                max_depth=float(np.max(z)), min_depth=float(np.min(z)),
                mean_horizontal_speed=distance / duration if duration > 0 else 0.0,
                pumped_water_mass=pumped)


# ---- a summary read back from summary.json (check DIR): every field checked before it is used

GLIDE_NUMBERS = ("start", "end", "duration", "depth_change", "horizontal_distance")
TOTALS = ("duration", "horizontal_distance", "max_depth", "min_depth", "mean_horizontal_speed", "pumped_water_mass")
STATS = ("mean", "std", "min", "max")


def _finite(value):
    return isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value)


def read_summary(summary):
    """(totals, glides) of a summary as fly wrote it, or ValueError naming the first field that is not."""
    if not isinstance(summary, dict):
        raise ValueError("it is not a JSON object")
    totals, glides_ = summary.get("totals"), summary.get("glides")
    if not isinstance(totals, dict) or not all(_finite(totals.get(k)) for k in TOTALS):
        raise ValueError(f"its totals are not {', '.join(TOTALS)} as numbers")
    if not isinstance(glides_, list):
        raise ValueError("its glides are not a list")
    out = []
    for i, g in enumerate(glides_):
        where = f"glide {i}"
        if not isinstance(g, dict) or g.get("kind") not in ("dive", "climb") or not isinstance(g.get("checked"), bool):
            raise ValueError(f"{where} has no kind (dive or climb) and checked (true or false)")
        if not all(_finite(g.get(k)) for k in GLIDE_NUMBERS):
            raise ValueError(f"{where} lacks one of {', '.join(GLIDE_NUMBERS)} as a number")
        entry = {k: g[k] for k in ("kind", "checked", *GLIDE_NUMBERS)}
        if "steady" in g:
            s = g["steady"]
            ok = (isinstance(s, dict) and all(_finite(s.get(k)) for k in ("start", "end", "ballast_mass"))
                  and all(isinstance(s.get(n), dict) and all(_finite(s[n].get(k)) for k in STATS)
                          for n in ("speed", *ANGLES)))
            if not ok:
                raise ValueError(f"{where}'s steady part lacks start, end, ballast_mass or the statistics "
                                 f"({', '.join(STATS)}) of speed, {', '.join(ANGLES)}")
            entry["steady"] = {k: s[k] for k in ("start", "end", "ballast_mass")}
            entry["steady"].update({n: {k: float(s[n][k]) for k in STATS} for n in ("speed", *ANGLES)})
        out.append(entry)
    return {k: float(totals[k]) for k in TOTALS}, out
