"""The replayed track against the glider's own navigation: its dead reckoning and its GPS fixes.

A replay flies from the recording's first sample at the start frame's origin; the glider's navigation
(harness.recordings.Navigation) is in metres north and east of its first GPS fix. The simulated track
is put where the glider's dead reckoning starts each segment: at the last GPS fix before a dive. From
there three positions are compared with the first GPS fix after it, at that fix's time:

- the glider's own dead reckoning, where it surfaced (its last dead-reckoned position before the fix);
- the FMU's track through the water (water_north, water_east: no current);
- the FMU's track over ground with the depth-averaged current the glider estimated from this very fix
  (m_water_vx, m_water_vy, the replay's current inputs).

The glider's estimate is its dead reckoning's miss divided by the time under water, so a track that
flew as the glider reckoned would land on the fix with it by construction; what the comparison tests
is the flight through the water (speed, heading, side-slip) against the glider's own reckoning of it.
"""

import math

import numpy as np


def track(rec, flown):
    """The simulated track in the navigation's frame (north and east of the first fix), shifted so that it is
    at the last fix before the first dive then; the glider's dead reckoning on the recorded times (NaN
    outside its samples' span). Without navigation the FMU's own north and east."""
    out = dict(north=flown["north"], east=flown["east"], water_north=flown["water_north"],
               water_east=flown["water_east"])
    nav = rec.navigation
    if nav is None:
        return out
    dives = nav.dives(rec.time, rec.depth)
    t0, n0, e0 = nav.fixes[dives[0][0]] if dives else nav.fixes[0]
    for name, origin in (("north", n0), ("east", e0)):
        for key in (name, f"water_{name}"):
            out[key] = flown[key] - np.interp(t0, rec.time, flown[key]) + origin
    dr = nav.dead_reckoning
    if len(dr) >= 2:
        inside = (rec.time >= dr[0, 0]) & (rec.time <= dr[-1, 0])
        for column, name in ((1, "dead_reckoning_north"), (2, "dead_reckoning_east")):
            out[name] = np.where(inside, np.interp(rec.time, dr[:, 0], dr[:, column]), np.nan)
    return out


def surfacings(rec, flown):
    """One dict per segment (a dive between two GPS fixes): its times, the fix, and the dead reckoning's,
    the track through the water's and the track over ground's position at the fix (each segment from its own
    starting fix, as the glider reckons), with their distances from the fix (m)."""
    nav = rec.navigation
    if nav is None:
        return []
    out = []
    for before, after in nav.dives(rec.time, rec.depth):
        (t0, n0, e0), (t1, n1, e1) = nav.fixes[before], nav.fixes[after]
        row = dict(start=float(t0), fix_time=float(t1), fix=[float(n1), float(e1)], underwater=float(t1 - t0))
        dr = nav.dead_reckoning
        reckoned = dr[(dr[:, 0] > t0) & (dr[:, 0] < t1)]
        if len(reckoned):
            row["dead_reckoning"] = [float(reckoned[-1, 1]), float(reckoned[-1, 2])]
            row["dead_reckoning_time"] = float(reckoned[-1, 0])
        for key, (north, east) in (("through_water", ("water_north", "water_east")), ("over_ground", ("north", "east"))):
            if key == "over_ground" and "current_north" not in flown:
                continue
            row[key] = [float(n0 + np.interp(t1, rec.time, flown[north]) - np.interp(t0, rec.time, flown[north])),
                        float(e0 + np.interp(t1, rec.time, flown[east]) - np.interp(t0, rec.time, flown[east]))]
        if "current_north" in flown:
            row["current"] = [float(np.interp(t1, rec.time, flown["current_north"])),
                              float(np.interp(t1, rec.time, flown["current_east"]))]
        for key in ("dead_reckoning", "through_water", "over_ground"):
            if key in row:
                row[f"{key}_error"] = float(math.hypot(row[key][0] - n1, row[key][1] - e1))
        out.append(row)
    return out


def format_surfacings(rows):
    lines = []
    for r in rows:
        parts = [f"{label} {r[key + '_error']:.0f} m" for key, label in
                 (("dead_reckoning", "the glider's dead reckoning"), ("through_water", "the FMU without current"),
                  ("over_ground", "the FMU with the glider's current estimate")) if key + "_error" in r]
        current = (f" (current {r['current'][0]:+.3f} N, {r['current'][1]:+.3f} E m/s)" if "current" in r else "")
        lines.append(f"surfacing at {r['fix_time']:.0f} s after {r['underwater']:.0f} s: from the GPS fix, "
                     + ", ".join(parts) + current)
    return "\n".join(lines)


def plot_map(ax, rec, flown):
    """The tracks seen from above, east to the right, north up, on the axes ax: the replay's, the replay's with
    the heading held to the record (flown["held"]) over ground and through the water, the glider's dead
    reckoning and its fixes."""
    nav = rec.navigation
    current = "current_north" in flown
    t = flown["track"]
    ax.plot(t["east"], t["north"], "-", color="tab:blue", lw=0.8, alpha=0.6,
            label="FMU, the fin as recorded" + (" (over ground)" if current else ""))
    held = flown.get("held")
    if held is not None:
        h = held["track"]
        ax.plot(h["east"], h["north"], "-", color="tab:red", lw=1.3,
                label="FMU, heading held to the record" + (", the glider's current" if current else ""))
        if current:
            ax.plot(h["water_east"], h["water_north"], "--", color="tab:red", lw=1.0,
                    label="FMU, heading held, through the water")
    if nav is not None:
        if len(nav.dead_reckoning):
            dr = nav.dead_reckoning
            ax.plot(dr[:, 2], dr[:, 1], "-", color="0.35", lw=1.0, label="the glider's dead reckoning")
        ax.plot(nav.fixes[:, 2], nav.fixes[:, 1], "o", color="tab:green", ms=3.5, label="GPS fixes")
        for r in surfacings(rec, held if held is not None else flown):
            ax.plot(r["fix"][1], r["fix"][0], "o", color="tab:green", ms=7, mfc="none")
            if "dead_reckoning" in r:
                ax.plot(r["dead_reckoning"][1], r["dead_reckoning"][0], "x", color="0.2", ms=8)
            for key, color in (("through_water", "tab:red"), ("over_ground", "tab:red")):
                if key in r:
                    ax.plot(r[key][1], r[key][0], "s" if key == "over_ground" else "D", color=color, ms=5,
                            mfc="none" if key == "through_water" else color)
    ax.plot(t["east"][0], t["north"][0], "k^", ms=6, label="start")
    ax.set_xlabel("east (m)" + (" of the first fix" if nav is not None else ""))
    ax.set_ylabel("north (m)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")
