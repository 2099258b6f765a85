"""The harness's regression checks: is what came out a glider flying?"""

from dataclasses import dataclass

import numpy as np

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


def check_flight(results, glides, golden=None):
    """Every check on one flight; golden is a structured array or None."""
    checked = [g for g in glides if g["checked"]]
    dives = [g for g in checked if g["kind"] == "dive"]
    climbs = [g for g in checked if g["kind"] == "climb"]
    out = [Check("has dives and climbs", bool(dives and climbs),
                 f"{len(dives)} dives and {len(climbs)} climbs of at least a minute")]

    dx = np.diff(results["x"])
    worst = float(dx.min()) if len(dx) else 0.0
    out.append(Check("x never decreases", worst >= -1e-9, f"smallest step in x: {worst:.3g} m"))

    wrong = [f"{g['kind']} at {g['start']:.0f} s changed depth by {g['depth_change']:+.3f} m" for g in checked
             if (g["kind"] == "dive") != (g["depth_change"] > 0)]
    out.append(Check("dives descend and climbs ascend", not wrong and bool(checked),
                     "; ".join(wrong) or f"{len(checked)} glides go the right way"))

    steady = [g for g in checked if "steady" in g and "speed" in g.get("trim", {})]
    out.append(Check("glides reach a steady part", len(steady) == len(checked) and bool(checked),
                     f"{len(steady)} of {len(checked)} glides have a steady part with a trim to compare"))

    wrong = []
    for g in steady:
        predicted = g["trim"]["theta"]
        if abs(predicted) < PITCH_SIGN_MARGIN:
            continue
        th = g["steady"]["theta"]
        ok = th["max"] < 0 if predicted < 0 else th["min"] > 0
        if not ok:
            wrong.append(f"{g['kind']} at {g['start']:.0f} s: pitch {th['min']:+.4f}..{th['max']:+.4f} rad, "
                         f"trim {predicted:+.4f} rad")
    out.append(Check("pitch has the sign trim predicts", not wrong, "; ".join(wrong) or "all steady glides"))

    wrong = []
    for g in steady:
        s = g["steady"]["speed"]
        spread = (s["max"] - s["min"]) / s["mean"]
        if not spread < SPEED_SPREAD:
            wrong.append(f"{g['kind']} at {g['start']:.0f} s: spread {spread:.2%}")
    out.append(Check(f"steady speed constant within {SPEED_SPREAD:.1%}", not wrong, "; ".join(wrong) or "all steady glides"))

    wrong = []
    for g in steady:
        d, trim = g["trim_difference"], g["trim"]
        if not (abs(d["speed"]) < TRIM_SPEED * trim["speed"] and abs(d["glide_path_angle"]) < TRIM_ANGLE
                and abs(d["theta"]) < TRIM_ANGLE):
            wrong.append(f"{g['kind']} at {g['start']:.0f} s: speed {d['speed']:+.2e} m/s, "
                         f"glide path {d['glide_path_angle']:+.2e} rad, pitch {d['theta']:+.2e} rad off trim")
    out.append(Check("steady glides match trim", not wrong and bool(steady),
                     "; ".join(wrong) or f"within {TRIM_SPEED:.0e} relative in speed and {TRIM_ANGLE:.0e} rad"))

    if golden is not None:
        out.append(check_golden(results, golden))
    return out


def check_golden(results, golden):
    if results["time"][-1] < golden["time"][-1] - 1e-9:
        return Check("matches the golden result", False,
                     f"the flight ends at {results['time'][-1]} s, the golden result at {golden['time'][-1]} s")
    worst = []
    for name, tolerance in GOLDEN_TOLERANCE.items():
        values = np.interp(golden["time"], results["time"], results[name])
        error = float(np.max(np.abs(values - golden[name])))
        if not error <= tolerance:
            worst.append(f"{name} off by {error:.3g} (tolerance {tolerance:g})")
    return Check("matches the golden result", not worst,
                 "; ".join(worst) or f"{len(golden)} samples within tolerance")


def report(checks):
    lines = [f"{'PASS' if c.passed else 'FAIL'}  {c.name}: {c.detail}" for c in checks]
    failed = sum(not c.passed for c in checks)
    lines.append(f"{len(checks) - failed} passed, {failed} failed")
    return "\n".join(lines)
