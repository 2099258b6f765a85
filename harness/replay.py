"""Replay a recorded mission: the FMU flies the recorded pump, battery and fin from the recorded start.

The glider is described as pilots ballast it: its mass (m_h, plus neutral_mass of water in the tank
at zero pumped volume) and the density ballast_density in which it is neutral with the pump at
ballast_pumped; its displaced volume follows, v = (m_h + neutral_mass) / ballast_density - ballast_pumped
(displaced_volume). The recording then becomes the FMU's inputs (INPUTS, written out in `inputs`), the
one mapping of a recording onto the FMU:

- ballast_mass = neutral_mass - rho_in_situ * pumped volume (pumped out, or oil into the bladder,
  is lighter: the same buoyancy as that much water leaving the tank);
- battery_position = the battery's offset as recorded (m; 0 when the recording has none);
- density_offset = rho_in_situ (1 - hull_compressibility p) - rho, since rho v (1 - eps p) is the
  buoyancy of a hull compressed by the gauge pressure p (from the CTD, or rho g depth). Without a
  CTD record the water is uniform: rho at the surface, compressed as sea water is (water);
- rudder_angle = m_fin - fin_offset (the fin angle at which the glider holds its heading: a fin's zero
  that is not the hull's), where the recording has a fin; battery_roll = m_battroll where it has one;
- current_north, current_east = the depth-averaged current the glider estimated at the end of each
  segment between GPS fixes (m_water_vy, m_water_vx), over that segment: a uniform current changes
  nothing in the flight through the water (the FMU's water_north and water_east are the track without
  it), and north and east are the track over ground with it.

The flight starts from the recorded depth, pitch, heading and roll (heading0, roll0: the start frame's x
along the recorded heading). The attitude sensor's reading is the hull's through the sensor's mounting: its
roll less roll_offset (its reading with the glider level), its frame turned by attitude_misalignment about
the body's vertical axis (sensor_attitude; 0, the default, takes the reading as the hull's to the bit), so
that it reads part of the pitch as roll. The start and the scored roll are the hull's the reading means
(hull_attitude); the scored pitch is the recorded one (the mounting moves it by about misalignment
times sin(roll): small where the glider flies level, docs/real-gliders.md). Every input is linear between the recorded samples: the FMU gets the
value at each sample and the slope to the next one (harness.engine.Recording), and its communication
points are the recorded times. The recorded pump volume and battery position are the actuators' own
measurements, so the replay makes the model's actuators follow them (FOLLOW_ACTUATORS, whatever a
parameter file says) and puts the sea surface at z = 0, so that the glider floats between dives.
"""

import math
from pathlib import Path

import numpy as np

from . import navigation
from .engine import Controller, CoSimulation, Recording
from .errors import FlightError, UsageError
from .fmu import DEFAULT_FMU
from .params import REPLAY_PARAMETERS, fmu_params
from .vehicles import DEFAULT_VEHICLE, load_vehicle

# The documented start: the shallow Slocum of the sample recording (harness/data/vehicles/shallow-slocum.json).
VEHICLE = load_vehicle(DEFAULT_VEHICLE)
# What the replay sets whatever the parameters say: the actuators follow their recorded positions, the
# surface is at z = 0.
FOLLOW_ACTUATORS = dict(pump_rate=0.2, pump_time_constant=1.0, battery_speed=0.005, battery_time_constant=1.0,
                        battery_roll_speed=1.0, battery_roll_time_constant=1.0, surface_z=0.0)
# A recording without its steering and attitude (Recording.in_the_plane) is flown in the vertical plane: the
# glider's asymmetry (the lift's roll and yaw moments) is left out with the rest of the third dimension.
ASYMMETRY = dict(K_MR_alpha=0.0, K_MY_alpha=0.0)
SEA_WATER_COMPRESSIBILITY = 4.4e-10  # 1/Pa: (1/rho) d rho / dp of sea water (TEOS-10: 4.27e-10 to 4.47e-10 at 4 to 18 C)
TOLERANCE = 1e-8  # the FMU's integrator tolerance in a replay, unless the parameters give one
OUTPUTS = ("z", "theta", "z_rate", "x", "speed", "alpha", "heading", "yaw", "roll", "north", "east", "water_north",
           "water_east")
HEADING_SMOOTHING = 31.0  # s: heading rates are central differences of the unwrapped heading averaged over this
# name: (lower, upper, unit, what is expected) of the replay's own parameters
REPLAY_BOUNDS = {
    "neutral_mass": (0.0, math.inf, "kg", "a mass of water in the tank"),
    "ballast_density": (990.0, 1100.0, "kg/m3", "the density of the water the glider was trimmed in"),
    "ballast_pumped": (-0.005, 0.005, "m3", "a pump volume in m3 (250 cc is 0.00025)"),
    "hull_compressibility": (0.0, 1e-8, "1/Pa", "a relative volume change per Pa (sea water's is about 4.4e-10; "
                                                "per dbar would be 1e4 times larger)"),
    "fin_offset": (-0.2, 0.2, "rad", "the fin angle at which the glider holds its heading (0.2 rad is 11 deg)"),
    "roll_offset": (-0.2, 0.2, "rad", "the attitude sensor's roll with the glider level (0.2 rad is 11 deg)"),
    "attitude_misalignment": (-0.2, 0.2, "rad", "the attitude sensor's frame turned about the hull's vertical axis "
                                                "(0.2 rad is 11 deg)"),
}


def displaced_volume(p):
    """v of a glider neutral at ballast_density with the pump at ballast_pumped (at the surface)."""
    return (p["m_h"] + p["neutral_mass"]) / p["ballast_density"] - p["ballast_pumped"]


def ballast_density_of(p):
    """The ballast density that a displaced volume v stands for (the inverse of displaced_volume)."""
    return (p["m_h"] + p["neutral_mass"]) / (p["v"] + p["ballast_pumped"])


def glider(given=None, base=None, source="the parameters"):
    """The parameters of a glider as pilots describe it: base (default: the shallow Slocum) with `given` over
    it, without v (which follows from the ballasting: with_volume). A parameter set that gives v without
    a ballast_density (a parameter file from before ballast_density) has its v turned into the ballast
    density it stands for; one that gives both must agree. UsageError otherwise, or for a replay parameter
    out of its range."""
    base = VEHICLE if base is None else base
    given = dict(given or {})
    v = given.pop("v", None)
    if v is not None and "ballast_density" not in given:
        given["ballast_density"] = ballast_density_of(dict(base, **given, v=v))
    p = {k: value for k, value in dict(base, **given).items() if k != "v"}
    check_replay_parameters(p, source)
    if v is not None and not math.isclose(v, displaced_volume(p), rel_tol=1e-9):
        raise UsageError(f"{source}: v = {v:.6g} m3 and ballast_density = {p['ballast_density']:.6g} kg/m3 "
                         f"disagree (m_h + neutral_mass = {p['m_h'] + p['neutral_mass']:.6g} kg is neutral there "
                         f"with v = {displaced_volume(p):.6g} m3): give one of them")
    return p


def with_volume(p):
    """The glider p with its displaced volume v, as the FMU takes it."""
    return dict(p, v=displaced_volume(p))


def check_replay_parameters(p, source="the parameters"):
    for name, (low, high, unit, expected) in REPLAY_BOUNDS.items():
        value = p[name]
        if not (math.isfinite(value) and low <= value <= high):
            raise UsageError(f"{source}: {name} = {value:g} {unit} is outside [{low:g}, {high:g}] {unit}: "
                             f"{expected} expected")


def flown_parameters(p):
    """The FMU's start values of a replay of glider p (the actuators following their record)."""
    return dict(fmu_params(with_volume(dict({"tolerance": TOLERANCE}, **p))), **FOLLOW_ACTUATORS)


def water(rec, params):
    """In-situ density (kg/m3) and gauge pressure (Pa) at the recorded samples: the CTD's, or without one,
    water of density rho at the surface compressed as sea water is, and the pressure of its column."""
    pressure = rec.pressure
    if pressure is None:
        pressure = (rec.density if rec.density is not None else params["rho"]) * params["g"] * np.maximum(rec.depth, 0.0)
    if rec.density is not None:
        return rec.density, pressure
    return params["rho"] * (1.0 + SEA_WATER_COMPRESSIBILITY * pressure), pressure


def inputs(rec, params):
    """The FMU's inputs at the recorded times (the mapping of a recording onto the FMU): ballast_mass,
    battery_position, density_offset always; rudder_angle and battery_roll where the recording has them;
    current_north and current_east where the glider estimated the current (segment_currents)."""
    rho = params["rho"]
    density, pressure = water(rec, params)
    u = dict(ballast_mass=params["neutral_mass"] - density * rec.ballast_pumped,
             battery_position=rec.battery_position,
             density_offset=density * (1.0 - params["hull_compressibility"] * pressure) - rho)
    if rec.fin is not None:
        u["rudder_angle"] = rec.fin - params["fin_offset"]
    if rec.battery_roll is not None:
        u["battery_roll"] = rec.battery_roll
    currents = segment_currents(rec)
    if currents is not None:
        u["current_north"], u["current_east"] = currents
    return u


def segment_currents(rec):
    """(north, east) at the recorded times: over each segment between GPS fixes that holds a dive, the
    depth-averaged current the glider estimated on its first fix after it (its m_water_vy, m_water_vx),
    held from the segment's start to the next segment's (the first one's from the recording's start);
    None when it estimated none."""
    nav = rec.navigation
    if nav is None or not len(nav.currents):
        return None
    north, east = np.zeros(len(rec.time)), np.zeros(len(rec.time))
    found = False
    dives = nav.dives(rec.time, rec.depth)
    for k, (before, after) in enumerate(dives):
        t_fix = nav.fixes[after, 0]
        later = nav.currents[nav.currents[:, 0] >= t_fix - 1e-6]
        if not len(later) or (k + 1 < len(dives) and later[0, 0] > nav.fixes[dives[k + 1][0], 0]):
            continue
        since = rec.time >= (nav.fixes[before, 0] if k else -math.inf)
        north[since], east[since] = later[0, 1], later[0, 2]
        found = True
    return (north, east) if found else None


def steering_limits(params, u):
    """rudder_limit and battery_roll_limit that hold the recorded fin (less fin_offset) and battery roll: they
    are the actuators' own measurements, which the replay follows as it follows the pump and the battery."""
    return {limit: max(params[limit], float(np.max(np.abs(u[name]))) * (1.0 + 1e-9))
            for name, limit in (("rudder_angle", "rudder_limit"), ("battery_roll", "battery_roll_limit")) if name in u}


def sensor_attitude(roll, pitch, misalignment):
    """(roll, pitch) that an attitude sensor reads on a hull at roll and pitch (Fossen's ZYX Euler angles, the
    FMU's: R = Rz(yaw) Ry(pitch) Rx(roll)) when the sensor's frame is the hull's turned by `misalignment`
    (rad) about the body's vertical axis e3: the frame R Rz(misalignment), whose third row is the hull's
    (-sin pitch, cos pitch sin roll, cos pitch cos roll) times Rz(misalignment). Exact; to first order in the
    misalignment the roll reads roll + misalignment tan(pitch) (for a small attitude roll cos(misalignment) +
    pitch sin(misalignment)). Its inverse is the same with -misalignment (R = R_sensor Rz(-misalignment)); 0
    returns the arguments as they are."""
    if misalignment == 0.0:
        return roll, pitch
    c, s = math.cos(misalignment), math.sin(misalignment)
    sin_pitch, cos_pitch = np.sin(pitch), np.cos(pitch)
    sideways = cos_pitch * np.sin(roll)
    return (np.arctan2(sin_pitch * s + sideways * c, cos_pitch * np.cos(roll)),
            np.arcsin(np.clip(sin_pitch * c - sideways * s, -1.0, 1.0)))


def hull_attitude(rec, params):
    """(roll, pitch) of the hull that the recorded attitude means: m_roll less roll_offset (the sensor's roll
    reading with the glider level) and m_pitch, turned back through the sensor's attitude_misalignment
    (sensor_attitude's inverse); (None, the recorded pitch) without a roll record."""
    if rec.roll is None:
        return None, rec.pitch
    return sensor_attitude(rec.roll - params["roll_offset"], rec.pitch, -params["attitude_misalignment"])


def recorded_roll(rec, params):
    """The glider's roll as recorded (hull_attitude's); None without a roll record."""
    return hull_attitude(rec, params)[0]


def start_attitude(rec, params):
    """heading0, theta0 and roll0: the recorded heading and the hull's pitch and roll (hull_attitude) at the
    first sample (heading and roll 0 where not recorded)."""
    roll, pitch = hull_attitude(rec, params)
    return dict(heading0=float(rec.heading[0]) if rec.heading is not None else 0.0, theta0=float(pitch[0]),
                roll0=float(roll[0]) if roll is not None else 0.0)


def heading_rate(time, angle):
    """rad/s: central differences of the unwrapped angle averaged over HEADING_SMOOTHING seconds (the samples
    within half of it either side), the one operator for the recorded and the simulated heading."""
    time = np.asarray(time, dtype=float)
    unwrapped = np.unwrap(np.asarray(angle, dtype=float))
    lo = np.searchsorted(time, time - 0.5 * HEADING_SMOOTHING, side="left")
    hi = np.searchsorted(time, time + 0.5 * HEADING_SMOOTHING, side="right")
    sums = np.concatenate([[0.0], np.cumsum(unwrapped - unwrapped[0])])
    smooth = (sums[hi] - sums[lo]) / (hi - lo) + unwrapped[0]
    return np.gradient(smooth, time)


def in_the_plane(rec):
    """A recording with no steering or attitude record, which the FMU flies in the vertical plane."""
    return rec.fin is None and rec.battery_roll is None and rec.heading is None and rec.roll is None


def check_tank(rec, params, u=None):
    """The tank must hold what the recording pumps: the FMU would clamp the command and fly something else."""
    u = inputs(rec, params) if u is None else u
    low, high, capacity = float(np.min(u["ballast_mass"])), float(np.max(u["ballast_mass"])), params["tank_capacity"]
    if low < 0.0 or high > capacity:
        raise UsageError(f"{rec.name} pumps {1e6 * rec.ballast_pumped.min():.0f}..{1e6 * rec.ballast_pumped.max():.0f}"
                         f" cc: with neutral_mass = {params['neutral_mass']:g} kg the tank would hold "
                         f"{low:.4g}..{high:.4g} kg, outside [0, tank_capacity = {capacity:g} kg] (give a "
                         f"neutral_mass and tank_capacity that hold the pump's stroke)")


class Replayer:
    """One FMU instance that flies recordings again and again (reset in between: fast)."""

    def __init__(self, fmu=DEFAULT_FMU):
        self.instance = CoSimulation(fmu, "replay", "the FMU stopped the replay")

    def close(self):
        self.instance.close()

    def fly(self, rec, params, hold_heading=False):
        """{the OUTPUTS, depth_rate, heading_rate and the inputs} at the recorded times, flown from the recorded
        start with the glider `params` (over the shallow Slocum). hold_heading: the rudder is the recorded fin
        corrected by a heading follower (HeadingFollower), so that the glider flies the recorded heading (the
        flight through the water the model's, the heading the glider's: the track against its navigation). A
        flight in which the FMU warns (a clamped command) is refused: FlightError."""
        p = glider(params)
        u = inputs(rec, p)
        check_tank(rec, p, u)
        limits = steering_limits(p, u)
        start = dict(flown_parameters(p), **limits, x0=0.0, z0=float(rec.depth[0]),
                     U0=0.0, W0=0.0, Q0=0.0, **start_attitude(rec, p))
        if in_the_plane(rec):
            start.update(ASYMMETRY)
        sources = [Recording(rec.time, u)]
        if hold_heading:
            if rec.heading is None or "rudder_angle" not in u:
                raise UsageError(f"{rec.name}: holding the recorded heading needs its heading and fin records")
            follower = HeadingFollower(rec.time, rec.heading, u["rudder_angle"], limits["rudder_limit"])
            sources = [Recording(rec.time, {k: v for k, v in u.items() if k != "rudder_angle"}), follower]
        warned = []
        rows = self.instance.fly(sources, times=rec.time, start_values=start, outputs=OUTPUTS, on_warning=warned.append)
        if warned:
            more = f" (and {len(warned) - 1} more)" if len(warned) > 1 else ""
            raise FlightError(f"the FMU warned in the replay of {rec.name}: {warned[0]}{more}; that flight is not "
                              f"the recorded one")
        flown = {name: rows[name] for name in OUTPUTS}
        flown["depth_rate"] = np.gradient(flown["z"], rec.time)  # the operator the recording's depth rate gets
        flown["heading_rate"] = heading_rate(rec.time, flown["yaw"])  # and its heading rate
        flown.update(u)
        if hold_heading:
            flown["rudder_angle"] = rows["rudder_angle"]
        flown["roll_recorded"] = recorded_roll(rec, p)
        flown["track"] = navigation.track(rec, flown)
        return flown


class HeadingFollower(Controller):
    """The rudder of a replay that holds the recorded heading: the recorded fin (less fin_offset) plus
    GAIN times the heading error (recorded less flown, wrapped into [-pi, pi)), within the rudder's limit,
    held over each step (Slocum's autopilot's proportional gain, u_hd_fin_ap_gain = 1.5)."""
    GAIN = 1.5

    def __init__(self, times, heading, rudder, limit):
        self.times, self.heading, self.rudder, self.limit = times, np.unwrap(heading), rudder, limit
        super().__init__("rudder_angle", self.command)

    def command(self, t, outputs):
        wanted = float(np.interp(t, self.times, self.heading))
        error = math.remainder(wanted - outputs["heading"], 2 * math.pi)
        fin = float(np.interp(t, self.times, self.rudder))
        return min(max(fin + self.GAIN * error, -self.limit), self.limit)


def rms(a):
    return float(np.sqrt(np.mean(np.square(a)))) if len(a) else float("nan")


def scores(rec, flown, mask=None):
    """RMS of depth rate (m/s), pitch (rad), heading rate (rad/s) and roll (rad) over the glides (and mask), per
    dive/climb and in all; the heading rate's and the roll's NaN where the recording has no heading or roll."""
    glides = rec.glides() if mask is None else rec.glides() & mask
    rate = rec.depth_rate()
    turning = heading_rate(rec.time, rec.heading) if rec.heading is not None else None
    diving = rate > 0
    rows = []
    for label, where in (("dives", glides & diving), ("climbs", glides & ~diving), ("glides", glides)):
        rows.append(dict(samples=int(where.sum()), label=label,
                         depth_rate_rms=rms(flown["depth_rate"][where] - rate[where]),
                         pitch_rms=rms(flown["theta"][where] - rec.pitch[where]),
                         heading_rate_rms=(rms(flown["heading_rate"][where] - turning[where]) if turning is not None
                                           else math.nan),
                         roll_rms=(rms(flown["roll"][where] - flown["roll_recorded"][where])
                                   if flown["roll_recorded"] is not None else math.nan)))
    return rows


def format_scores(rows):
    lateral = any(math.isfinite(r["heading_rate_rms"]) or math.isfinite(r["roll_rms"]) for r in rows)
    lines = [f"{'':8s} {'samples':>7s} {'depth rate RMS':>15s} {'pitch RMS':>10s}"
             + (f" {'heading rate RMS':>17s} {'roll RMS':>9s}" if lateral else "")]
    for r in rows:
        lines.append(f"{r['label']:8s} {r['samples']:7d} {100 * r['depth_rate_rms']:11.2f} cm/s "
                     f"{math.degrees(r['pitch_rms']):6.2f} deg"
                     + (f" {math.degrees(r['heading_rate_rms']):11.3f} deg/s {math.degrees(r['roll_rms']):5.2f} deg"
                        if lateral else ""))
    return "\n".join(lines)


# replay.csv: (column, its values from the recording and the flight; None leaves the column out). A new
# input or output is a new row here.
TABLE = (
    ("time", lambda rec, f: rec.time),
    ("depth_recorded", lambda rec, f: rec.depth),
    ("depth", lambda rec, f: f["z"]),
    ("pitch_recorded", lambda rec, f: rec.pitch),
    ("pitch", lambda rec, f: f["theta"]),
    ("depth_rate_recorded", lambda rec, f: rec.depth_rate()),
    ("depth_rate", lambda rec, f: f["depth_rate"]),
    ("heading_recorded", lambda rec, f: rec.heading),
    ("heading", lambda rec, f: f["heading"]),
    ("heading_rate_recorded", lambda rec, f: heading_rate(rec.time, rec.heading) if rec.heading is not None else None),
    ("heading_rate", lambda rec, f: f["heading_rate"]),
    ("roll_recorded", lambda rec, f: f["roll_recorded"]),
    ("roll", lambda rec, f: f["roll"]),
    ("x", lambda rec, f: f["x"]),
    ("speed", lambda rec, f: f["speed"]),
    ("alpha", lambda rec, f: f["alpha"]),
    ("m_speed", lambda rec, f: rec.speed),
    ("north", lambda rec, f: f["track"]["north"]),
    ("east", lambda rec, f: f["track"]["east"]),
    ("north_through_water", lambda rec, f: f["track"]["water_north"] if "current_north" in f else None),
    ("east_through_water", lambda rec, f: f["track"]["water_east"] if "current_north" in f else None),
    ("north_heading_held", lambda rec, f: f["held"]["track"]["north"] if "held" in f else None),
    ("east_heading_held", lambda rec, f: f["held"]["track"]["east"] if "held" in f else None),
    ("north_heading_held_through_water", lambda rec, f: f["held"]["track"]["water_north"]
     if "held" in f and "current_north" in f else None),
    ("east_heading_held_through_water", lambda rec, f: f["held"]["track"]["water_east"]
     if "held" in f and "current_north" in f else None),
    ("rudder_angle_heading_held", lambda rec, f: f["held"]["rudder_angle"] if "held" in f else None),
    ("dead_reckoning_north", lambda rec, f: f["track"].get("dead_reckoning_north")),
    ("dead_reckoning_east", lambda rec, f: f["track"].get("dead_reckoning_east")),
    ("ballast_mass", lambda rec, f: f["ballast_mass"]),
    ("battery_position", lambda rec, f: f["battery_position"]),
    ("density_offset", lambda rec, f: f["density_offset"]),
    ("rudder_angle", lambda rec, f: f.get("rudder_angle")),
    ("battery_roll", lambda rec, f: f.get("battery_roll")),
    ("current_north", lambda rec, f: f.get("current_north")),
    ("current_east", lambda rec, f: f.get("current_east")),
    ("scored", lambda rec, f: rec.glides().astype(float)),
)


def table(rec, flown):
    names, columns = [], []
    for name, values in TABLE:
        column = values(rec, flown)
        if column is not None:
            names.append(name)
            columns.append(column)
    return names, np.column_stack(columns)


def plot(rec, flown, path, title):
    """Depth, pitch, depth rate, heading and roll, recorded and simulated, on one time axis; the tracks seen
    from above beside them."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig = plt.figure(figsize=(15, 10), layout="constrained")
    grid = fig.add_gridspec(5, 2, width_ratios=(1.9, 1.0))
    axes = [fig.add_subplot(grid[0, 0])]
    axes += [fig.add_subplot(grid[k, 0], sharex=axes[0]) for k in range(1, 5)]
    t = rec.time
    scored = rec.glides()
    degrees = 180 / math.pi
    heading = (lambda a: np.degrees(np.mod(a, 2 * math.pi)))  # noqa: E731
    panels = ((rec.depth, flown["z"], "depth (m)", 1.0),
              (rec.pitch, flown["theta"], "pitch (deg)", degrees),
              (rec.depth_rate(), flown["depth_rate"], "depth rate (cm/s, down)", 100.0),
              (rec.heading, flown["heading"], "heading (deg)", None),
              (flown["roll_recorded"], flown["roll"], "roll (deg, starboard down)", degrees))
    for ax, (recorded, simulated, label, k) in zip(axes, panels):
        scale = heading if k is None else (lambda a, k=k: k * a)
        if recorded is not None:
            ax.plot(t, scale(recorded), ".", ms=2.5, color="0.3", label="recorded")
        style = dict(ls="none", marker=".", ms=1.5) if k is None else dict(ls="-")
        ax.plot(t, np.where(scored, scale(simulated), np.nan), lw=1.2, color="tab:blue", label="FMU (scored)", **style)
        ax.plot(t, np.where(scored, np.nan, scale(simulated)), lw=0.8, color="tab:orange",
                label="FMU (turns, surface: not scored)", **style)
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
        if recorded is None:
            ax.annotate("not recorded", (0.01, 0.9), xycoords="axes fraction", fontsize=8, color="0.3")
    axes[3].set_ylim(0, 360)
    axes[0].invert_yaxis()
    axes[0].legend(loc="lower right", fontsize=8)
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    axes[-1].set_xlabel("time since the first sample (s)")
    axes[0].set_title(title, loc="left")
    track = fig.add_subplot(grid[:, 1])
    navigation.plot_map(track, rec, flown)
    track.set_title("the track seen from above")
    fig.savefig(path, dpi=100)
    plt.close(fig)


def replay_to_folder(rec, params, out_dir, fmu=DEFAULT_FMU, title=None):
    """Fly the recording and write replay.csv, rms.csv and replay.png into the folder out_dir (the command
    line hands it a temporary folder that replaces its target only when every file is written); returns
    (the RMS rows, the surfacings: navigation.surfacings)."""
    replayer = Replayer(fmu)
    try:
        flown = replayer.fly(rec, params)
        if rec.navigation is not None and rec.heading is not None and rec.fin is not None:
            flown["held"] = replayer.fly(rec, params, hold_heading=True)
    finally:
        replayer.close()
    rows = scores(rec, flown)
    names, data = table(rec, flown)

    def write_table(path):
        np.savetxt(path, data, delimiter=",", header=",".join(names), comments="", fmt="%.10g")

    def write_scores(path):
        with open(path, "w") as f:
            f.write("glides,samples,depth_rate_rms_m_per_s,pitch_rms_rad,heading_rate_rms_rad_per_s,roll_rms_rad\n")
            for r in rows:
                f.write(f"{r['label']},{r['samples']},{r['depth_rate_rms']:.6g},{r['pitch_rms']:.6g},"
                        f"{r['heading_rate_rms']:.6g},{r['roll_rms']:.6g}\n")

    out_dir = Path(out_dir)
    write_table(out_dir / "replay.csv")
    write_scores(out_dir / "rms.csv")
    glides = rows[-1]
    lateral = (f", heading rate {math.degrees(glides['heading_rate_rms']):.2f} deg/s, roll "
               f"{math.degrees(glides['roll_rms']):.2f} deg" if math.isfinite(glides["heading_rate_rms"]) else "")
    plot(rec, flown, out_dir / "replay.png",
         f"replay of {rec.name}{': ' + title if title else ''}\n(glides, RMS: depth rate "
         f"{100 * glides['depth_rate_rms']:.2f} cm/s, pitch {math.degrees(glides['pitch_rms']):.2f} deg{lateral})")
    return rows, navigation.surfacings(rec, flown.get("held", flown))
