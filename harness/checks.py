"""The harness's regression checks: is what came out a glider flying?"""

from dataclasses import dataclass

import numpy as np

from .errors import UsageError

# Bounds, stated once (the README quotes them).
SPEED_SPREAD = 0.001       # (max - min) / mean of the speed in a steady part
TRIM_SPEED = 1e-3          # relative difference of the steady speed from trim
TRIM_ANGLE = 1e-3          # rad, steady glide-path angle and pitch from trim
PITCH_SIGN_MARGIN = 1e-3   # rad: trim pitches smaller than this predict no sign
GOLDEN_TOLERANCE = {       # absolute, per column, against tests/data/golden_paper.csv
    "x": 1e-4, "z": 1e-4, "theta": 1e-6, "speed": 1e-6, "alpha": 1e-6, "tank_mass": 1e-6,
}


@dataclass
class Check:
    name: str
    passed: bool
    detail: str


def _glide(g):
    return f"{g['kind']} at {g['start']:.0f} s"


def _in_plane(results):
    names = results.dtype.names
    return all(name not in names or not np.any(results[name]) for name in ("y", "roll"))


def _forward(results):
    """The glider flies forwards. In the plane: x never decreases. Out of it (a turn has x decrease, as it
    should): the horizontal velocity through the water along the heading, U cos(theta) + (V sin(roll) +
    W cos(roll)) sin(theta) in the body's velocities, is never negative at a sample (in the plane that is
    x's rate)."""
    if _in_plane(results):
        dx = np.diff(results["x"])
        worst = float(dx.min()) if len(dx) else 0.0
        return Check("x never decreases", worst >= -1e-9, f"smallest step in x: {worst:.3g} m")
    theta, roll = results["theta"], results["roll"]
    ahead = results["U"] * np.cos(theta) + (results["V"] * np.sin(roll) + results["W"] * np.cos(roll)) * np.sin(theta)
    worst = float(ahead.min())
    return Check("flies forwards through the water", worst >= -1e-9,
                 f"out of the plane; smallest horizontal speed along the heading: {worst:.3g} m/s")


def check_flight(results, glides, golden=None):
    """Every check on one flight; golden is a structured array or None. A failed check's detail says what
    was found."""
    checked = [g for g in glides if g["checked"]]
    dives = [g for g in checked if g["kind"] == "dive"]
    climbs = [g for g in checked if g["kind"] == "climb"]
    out = [Check("has dives and climbs", bool(dives and climbs),
                 f"{len(dives)} dives and {len(climbs)} climbs of at least a minute")]

    out.append(_forward(results))

    wrong = [f"{_glide(g)} changed depth by {g['depth_change']:+.3f} m" for g in checked
             if (g["kind"] == "dive") != (g["depth_change"] > 0)]
    out.append(Check("dives descend and climbs ascend", not wrong and bool(checked),
                     "; ".join(wrong) or (f"{len(checked)} glides go the right way" if checked else
                                          "no glide of a minute or more to judge")))

    steady = [g for g in checked if "steady" in g and "speed" in g.get("trim", {})]
    missing = [f"{_glide(g)}: " + ("no steady part" if "steady" not in g else
                                   f"no trim ({g.get('trim', {}).get('error', 'none')})")
               for g in checked if g not in steady]
    out.append(Check("glides reach a steady part", not missing and bool(checked),
                     f"{len(steady)} of {len(checked)} glides have a steady part with a trim to compare"
                     + (f"; {'; '.join(missing[:3])}" + (" ..." if len(missing) > 3 else "") if missing else "")))

    none = "no steady glide to judge"
    wrong = []
    for g in steady:
        predicted = g["trim"]["theta"]
        if abs(predicted) < PITCH_SIGN_MARGIN:
            continue
        th = g["steady"]["theta"]
        ok = th["max"] < 0 if predicted < 0 else th["min"] > 0
        if not ok:
            wrong.append(f"{_glide(g)}: pitch {th['min']:+.4f}..{th['max']:+.4f} rad, trim {predicted:+.4f} rad")
    out.append(Check("pitch has the sign trim predicts", not wrong,
                     "; ".join(wrong) or ("all steady glides" if steady else none)))

    wrong = []
    for g in steady:
        s = g["steady"]["speed"]
        spread = (s["max"] - s["min"]) / s["mean"]
        if not spread < SPEED_SPREAD:
            wrong.append(f"{_glide(g)}: spread {spread:.2%}")
    out.append(Check(f"steady speed constant within {SPEED_SPREAD:.1%}", not wrong,
                     "; ".join(wrong) or ("all steady glides" if steady else none)))

    wrong = []
    for g in steady:
        d, trim = g["trim_difference"], g["trim"]
        if not (abs(d["speed"]) < TRIM_SPEED * trim["speed"] and abs(d["glide_path_angle"]) < TRIM_ANGLE
                and abs(d["theta"]) < TRIM_ANGLE):
            wrong.append(f"{_glide(g)}: speed {d['speed']:+.2e} m/s, glide path {d['glide_path_angle']:+.2e} rad, "
                         f"pitch {d['theta']:+.2e} rad off trim")
    bound = f"within {TRIM_SPEED:.0e} relative in speed and {TRIM_ANGLE:.0e} rad"
    out.append(Check("steady glides match trim", not wrong and bool(steady),
                     f"{len(wrong)} of {len(steady)} not {bound}: " + "; ".join(wrong) if wrong else
                     f"{len(steady)} steady glides {bound}" if steady else none))

    if golden is not None:
        out.append(check_golden(results, golden))
    return out


def common_times(results, golden, tolerance=1e-9):
    """Indices (in results, in golden) of the times both tables hold, to within tolerance s."""
    t, g = results["time"], golden["time"]
    first = np.minimum(np.searchsorted(t, g - tolerance), len(t) - 1)  # the first time at or after g - tolerance
    same = np.abs(t[first] - g) <= tolerance
    return first[same], np.flatnonzero(same)


def check_golden(results, golden):
    """The golden comparison at the times both tables hold (no interpolation between samples); UsageError
    when they share fewer than two."""
    if results["time"][-1] < golden["time"][-1] - 1e-9:
        return Check("matches the golden result", False,
                     f"the flight ends at {results['time'][-1]} s, the golden result at {golden['time'][-1]} s")
    ours, theirs = common_times(results, golden)
    if len(ours) < 2:
        raise UsageError(f"the flight's times and the golden result's have {len(ours)} in common (the results are "
                         f"every {results['time'][1] - results['time'][0]:g} s, the golden result every "
                         f"{golden['time'][1] - golden['time'][0]:g} s): compare a flight recorded on the golden "
                         f"result's grid (its --step)")
    worst = []
    for name, tolerance in GOLDEN_TOLERANCE.items():
        error = float(np.max(np.abs(results[name][ours] - golden[name][theirs])))
        if not error <= tolerance:
            worst.append(f"{name} off by {error:.3g} (tolerance {tolerance:g})")
    at = (f" (at the {len(ours)} of its {len(golden)} times that the results hold too)" if len(ours) < len(golden)
          else "")
    return Check("matches the golden result", not worst,
                 "; ".join(worst) + at if worst else f"{len(ours)} samples within tolerance{at}")


def report(checks):
    lines = [f"{'PASS' if c.passed else 'FAIL'}  {c.name}: {c.detail}" for c in checks]
    failed = sum(not c.passed for c in checks)
    lines.append(f"{len(checks) - failed} passed, {failed} failed")
    return "\n".join(lines)
