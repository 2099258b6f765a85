"""Cut a flight into dives and climbs and summarize each against the steady glide."""

import numpy as np

from .errors import HarnessError
from .fmu import parameter_defaults
from .trim import steady_glide

# A glide shorter than this is the transition of an inflection, not a glide.
MIN_GLIDE_DURATION = 60.0  # s
# The steady part of a glide starts this long after the tank stops moving:
# the pitch and heave transients of Table 1's glider settle to 1e-4 within about 45 s.
SETTLE_TIME = 60.0  # s
TANK_AT_REST = 1e-6  # kg/s


def glides(results):
    """[(kind, first index, last index)] of the runs of constant sign of the net buoyancy."""
    heavy = results["net_buoyancy"] < 0
    edges = np.flatnonzero(heavy[1:] != heavy[:-1]) + 1
    starts = np.concatenate([[0], edges])
    ends = np.concatenate([edges - 1, [len(results) - 1]])
    return [("dive" if heavy[s] else "climb", int(s), int(e)) for s, e in zip(starts, ends)]


def steady_indices(results, first, last):
    """Indices of the steady part of a glide: the longest stretch in which the tank
    is at rest, less its first SETTLE_TIME seconds."""
    t = results["time"][first:last + 1]
    at_rest = np.abs(results["tank_mass_rate"][first:last + 1]) <= TANK_AT_REST
    best = (0, -1)
    start = None
    for i, rest in enumerate(np.append(at_rest, False)):
        if rest and start is None:
            start = i
        elif not rest and start is not None:
            if i - start > best[1] - best[0] + 1:
                best = (start, i - 1)
            start = None
    if best[1] < best[0]:
        return np.array([], dtype=int)
    keep = np.arange(best[0], best[1] + 1)
    keep = keep[t[keep] >= t[best[0]] + SETTLE_TIME]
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


def _stats(values):
    return dict(mean=float(np.mean(values)), std=float(np.std(values)),
                min=float(np.min(values)), max=float(np.max(values)))


def summarize_glides(results, params=None):
    """One dict per dive and climb; `checked` glides are long enough to be judged."""
    p = parameter_defaults()
    p.update(params or {})
    summary = []
    for kind, first, last in glides(results):
        t, x, z = results["time"], results["x"], results["z"]
        entry = dict(kind=kind, start=float(t[first]), end=float(t[last]),
                     duration=float(t[last] - t[first]),
                     depth_change=float(z[last] - z[first]),
                     horizontal_distance=float(x[last] - x[first]),
                     checked=bool(t[last] - t[first] >= MIN_GLIDE_DURATION))
        steady = steady_indices(results, first, last)
        if len(steady) >= 2:
            entry["steady"] = dict(
                start=float(t[steady[0]]), end=float(t[steady[-1]]),
                # the mean of a tank at rest at its capacity may pass it by a rounding error
                ballast_mass=float(np.clip(np.mean(results["tank_mass"][steady]), 0.0, p["tank_capacity"])),
                speed=_stats(results["speed"][steady]),
                glide_path_angle=_angle_stats(results["glide_path_angle"][steady]),
                theta=_angle_stats(results["theta"][steady]),
                alpha=_angle_stats(results["alpha"][steady]))
            try:
                trim = steady_glide(entry["steady"]["ballast_mass"], params)
                entry["trim"] = trim.as_dict()
                entry["trim_difference"] = {
                    name: float(wrap_angle(entry["steady"][name]["mean"] - getattr(trim, name))) if name != "speed"
                    else entry["steady"][name]["mean"] - getattr(trim, name)
                    for name in ("speed", "glide_path_angle", "theta", "alpha")}
            except HarnessError as error:
                entry["trim"] = dict(error=str(error))
        summary.append(entry)
    return summary


def mission_totals(results):
    t, x, z = results["time"], results["x"], results["z"]
    pumped = float(np.sum(np.abs(np.diff(results["tank_mass"]))))
    distance = float(x[-1] - x[0])
    return dict(duration=float(t[-1] - t[0]), horizontal_distance=distance,
                max_depth=float(np.max(z)), min_depth=float(np.min(z)),
                mean_horizontal_speed=distance / float(t[-1] - t[0]),
                pumped_water_mass=pumped)
