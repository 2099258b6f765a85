"""Recorded glider missions: Slocum dbd/ebd files (through dbdreader) or a CSV, checked and in SI units.

A CSV recording has the header `time,depth,pitch,ballast_pumped` and optionally `battery_position`,
`density`, `pressure`, `m_speed`, `heading`, `roll`, `fin` and `battery_roll`, in the units a Slocum
logs them: time s, depth m (down), pitch rad (nose up), ballast pumped cc (positive: water pushed out
or oil into the bladder, lighter), battery position inches (forward positive), in-situ density kg/m3,
pressure dbar (gauge; else from the depth), m_speed m/s (the glider's own speed estimate, for
comparison only), heading rad (compass, clockwise from north), roll rad (starboard wing down
positive), fin rad (the rudder, positive turns to starboard), battery_roll rad (positive puts the
starboard wing down). Every row must be complete, in plain decimal numbers (harness.validate's one
parser).

From Slocum files the same signals are m_depth, m_pitch, the pump's volume (m_ballast_pumped for
the shallow glider's piston, m_de_oil_vol for the deep glider's oil pump), m_battpos, m_speed,
m_heading, m_roll, m_fin and m_battroll (the signs of Slocum's set_heading behaviour: c_fin > 0 turns to
starboard, c_battroll > 0 puts the starboard wing down, c_roll > 0 banks right), and the CTD's
sci_water_cond, sci_water_temp and sci_water_pressure (ebd) give the in-situ density through TEOS-10
(gsw); the samples dbdreader reports without a value are dropped, the CTD's zeros (sensor off at the
surface) too. The glider's own navigation comes with them (Navigation): its dead reckoning m_lat,
m_lon, its GPS fixes m_gps_lat, m_gps_lon and the depth-averaged current it estimated at each
surfacing, m_water_vx (east) and m_water_vy (north), in metres north and east of its first fix. What a
recording lacks and the replay assumes instead (a battery held, uniform water, the rudder amidships) is
in Recording.notes, one line each.
"""

import contextlib
import glob
import io
import math
import os
from dataclasses import dataclass, field, fields, replace
from pathlib import Path

import numpy as np

from .errors import HarnessError, UsageError
from .validate import parse_number

INCH = 0.0254   # m
CC = 1e-6       # m3
DBAR = 1e4      # Pa
MAX_GAP = 300.0  # s: a longer gap in a recording is refused (nothing to fly the inputs through)
MIN_SAMPLES = 20
MAX_VERTICAL_SPEED = 1.5  # m/s: no buoyancy glider descends or climbs this fast on its glides
CSV_REQUIRED = ("time", "depth", "pitch", "ballast_pumped")
CSV_OPTIONAL = ("battery_position", "density", "pressure", "m_speed", "heading", "roll", "fin", "battery_roll")
# Slocum sensors and the units their sensor lists must give them
SLOCUM_REQUIRED = {"m_depth": "m", "m_pitch": "rad"}
SLOCUM_PUMPS = {"m_ballast_pumped": "cc", "m_de_oil_vol": "cc"}  # shallow piston, deep oil pump
SLOCUM_OPTIONAL = {"m_battpos": "in", "m_speed": "m/s"}
# the attitude and steering: the Recording's field, the Slocum sensor, the CSV column, the largest value in rad
# (beyond it the unit is degrees)
ANGLES = (("heading", "m_heading", "heading", 2 * math.pi + 0.01),
          ("roll", "m_roll", "roll", math.pi / 2 + 0.01),
          ("fin", "m_fin", "fin", 1.0),
          ("battery_roll", "m_battroll", "battery_roll", math.pi + 0.01))
CTD = ("sci_water_cond", "sci_water_temp", "sci_water_pressure")


class RecordingError(HarnessError, ValueError):
    """A recording that cannot be replayed; the message names the file and the problem."""


# WGS 84: the local flat frame of a recording's navigation, north and east of its first fix
WGS84_A = 6378137.0
WGS84_E2 = 6.69437999014e-3


def north_east(lat, lon, lat0, lon0):
    """Metres north and east of (lat0, lon0) (degrees) in the local tangent plane there: the meridian's and
    the prime vertical's radii of curvature (WGS 84), exact to a part in 1e4 over the few km of a segment."""
    phi = math.radians(lat0)
    w = 1.0 - WGS84_E2 * math.sin(phi) ** 2
    meridian = WGS84_A * (1.0 - WGS84_E2) / w ** 1.5
    prime = WGS84_A / math.sqrt(w)
    dlon = (np.asarray(lon, dtype=float) - lon0 + 180.0) % 360.0 - 180.0
    return (meridian * np.radians(np.asarray(lat, dtype=float) - lat0), prime * math.cos(phi) * np.radians(dlon))


@dataclass
class Navigation:
    """What the glider knew of where it was, in metres north and east of its first GPS fix (origin, lat/lon),
    times in s since the recording's first sample: its dead reckoning (m_lat, m_lon), its GPS fixes
    (m_gps_lat, m_gps_lon) and the depth-averaged currents it estimated on surfacing (m_water_vx east,
    m_water_vy north, m/s; each at the time it was estimated, zeros before its first estimate dropped)."""
    origin: tuple
    dead_reckoning: np.ndarray  # (time, north, east) rows
    fixes: np.ndarray           # (time, north, east) rows
    currents: np.ndarray        # (time, north, east) rows, m/s

    def dives(self, depth_time, depth):
        """[(the last fix before a dive, the first fix after it)] as row indices into fixes: the segments the
        glider dead-reckoned from one fix to the next (a dive: deeper than 2 m between them)."""
        out = []
        t = self.fixes[:, 0]
        for k in range(len(t) - 1):
            between = (depth_time > t[k]) & (depth_time < t[k + 1])
            if between.any() and np.max(depth[between]) > 2.0:
                out.append((k, k + 1))
        return out


@dataclass
class Recording:
    source: str
    time: np.ndarray              # s since the first sample
    depth: np.ndarray             # m, down
    pitch: np.ndarray             # rad, nose up
    ballast_pumped: np.ndarray    # m3, positive: lighter
    battery_position: np.ndarray  # m, forward (zeros when not recorded: battery_recorded says)
    density: np.ndarray = None    # kg/m3 in situ, or None (the rho parameter is used)
    pressure: np.ndarray = None   # Pa (gauge), or None (from depth)
    speed: np.ndarray = None      # m/s, the glider's own estimate (Slocum m_speed; NaN where it has none), or None
    battery_recorded: bool = True
    vehicle: str = None           # the glider's name in the dbd headers (None for a CSV)
    notes: list = field(default_factory=list)  # what the recording lacks and what is assumed, one line each
    heading: np.ndarray = None    # rad, compass (clockwise from north) in [0, 2 pi), or None
    roll: np.ndarray = None       # rad, starboard wing down positive, or None
    fin: np.ndarray = None        # rad, the rudder (m_fin), positive turns to starboard, or None
    battery_roll: np.ndarray = None  # rad, the battery turned about the long axis, positive starboard down, or None
    navigation: Navigation = None  # the glider's own dead reckoning, fixes and current estimates, or None

    def depth_rate(self):
        """m/s, down positive: central differences of the recorded depth."""
        return np.gradient(self.depth, self.time)

    def glides(self):
        """Samples between 15 % and 85 % of the recording's depth range: the glides, not the turns."""
        low, high = self.depth.min(), self.depth.max()
        return (self.depth >= low + 0.15 * (high - low)) & (self.depth <= low + 0.85 * (high - low))

    def window(self, start, stop):
        return (self.time >= start) & (self.time <= stop)

    def part(self, keep, source=None):
        """The recording's samples where keep is true (every per-sample series sliced alike; the navigation as it
        is, on the same clock)."""
        n = len(self.time)
        sliced = {f.name: getattr(self, f.name)[keep] for f in fields(self)
                  if isinstance(getattr(self, f.name), np.ndarray) and len(getattr(self, f.name)) == n}
        return replace(self, **sliced, **({"source": source} if source is not None else {}))

    def in_the_plane(self):
        """The recording without its steering, attitude and navigation: the FMU flies it in the vertical plane
        (the rudder amidships, level, no current, the glider's asymmetry left out: harness.replay.in_the_plane),
        the 2-D model's flight."""
        return replace(self, fin=None, battery_roll=None, heading=None, roll=None, navigation=None)

    @property
    def name(self):
        return Path(str(self.source)).name


def load_recording(spec, cache_dir=None):
    """A Recording from a CSV file or a glob of dbd/ebd files; raises RecordingError (UsageError for a
    --cache-dir given with a CSV)."""
    spec = str(spec)
    if spec.lower().endswith(".csv"):
        if cache_dir is not None:
            raise UsageError(f"--cache-dir {cache_dir}: {spec} is a CSV recording, which needs no dbdreader cache "
                             f"files: drop --cache-dir")
        return check(read_csv(spec))
    if os.path.isdir(spec):
        raise RecordingError(f"{spec} is a folder: give a CSV file or a quoted glob of dbd/ebd files in it, "
                             f"e.g. '{os.path.join(spec, '*.[de]bd')}'")
    # A path that exists is itself, even with glob brackets in it (a folder named run[1]).
    files = [spec] if os.path.isfile(spec) else sorted(f for f in glob.glob(spec) if os.path.isfile(f))
    if not files:
        raise RecordingError(f"{spec}: no such file")
    return check(read_slocum(spec, files, cache_dir))


# ---- CSV

def read_csv(path):
    if not os.path.isfile(path):
        raise RecordingError(f"{path}: no such file")
    try:
        with open(path, encoding="utf-8-sig") as f:  # a byte-order mark is no part of the first name
            lines = f.read().splitlines()
    except OSError as error:
        raise RecordingError(f"{path}: cannot read it ({error.strerror})") from None
    except UnicodeDecodeError:
        raise RecordingError(f"{path}: not a text file (not UTF-8)") from None
    numbered = [(i + 1, line) for i, line in enumerate(lines) if line.strip()]
    if not numbered:
        raise RecordingError(f"{path}: the file is empty (a header {','.join(CSV_REQUIRED)} and rows expected)")
    header = [h.strip() for h in numbered[0][1].split(",")]
    known = CSV_REQUIRED + CSV_OPTIONAL
    for name in header:
        if header.count(name) > 1:
            raise RecordingError(f"{path}: the header names the column {name!r} twice")
        if name not in known:
            near = [k for k in known if k.lower() == name.lower()]
            hint = f" (did you mean {near[0]!r}? names are case-sensitive)" if near else ""
            raise RecordingError(f"{path}: column {name!r} is not a recording column{hint}; the columns are "
                                 f"{', '.join(known)}")
    missing = [c for c in CSV_REQUIRED if c not in header]
    if missing:
        raise RecordingError(f"{path}: lacks the column(s) {', '.join(missing)} (header: {','.join(header)})")
    rows = numbered[1:]
    if not rows:
        raise RecordingError(f"{path}: has a header but no rows of samples")
    table = np.empty((len(rows), len(header)))
    for k, (number, line) in enumerate(rows):
        cells = [c.strip() for c in line.split(",")]
        if len(cells) != len(header):
            raise RecordingError(f"{path}: row {number} has {len(cells)} values but the header names {len(header)} "
                                 f"columns")
        for j, cell in enumerate(cells):
            try:
                table[k, j] = parse_number(cell)
            except ValueError:
                raise RecordingError(f"{path}: row {number} has a value that is not a finite number "
                                     f"({header[j]} = {cell!r})") from None
    col = {name: table[:, header.index(name)] for name in header}
    battery = col.get("battery_position")
    check_units(path, col["pitch"], col["ballast_pumped"], battery, col.get("density"))
    angles = {field_name: col.get(column) for field_name, _, column, _ in ANGLES}
    check_angles(path, angles, "column")
    notes = []
    name = Path(path).name
    if battery is None:
        notes.append(f"{name} has no battery_position column: the battery is held at 0")
    if "density" not in col:
        notes.append(f"{name} has no density column: uniform water of the parameter rho")
    notes += steering_notes(name, angles, "column", {a[0]: a[2] for a in ANGLES})
    if "m_speed" in col and np.nanmax(np.abs(col["m_speed"])) > 3.0:
        raise RecordingError(f"{path}: m_speed reaches {np.max(np.abs(col['m_speed'])):.3g}: m/s expected")
    pressure = col["pressure"] * DBAR if "pressure" in col else None
    return Recording(path, col["time"] - col["time"][0], col["depth"], col["pitch"], col["ballast_pumped"] * CC,
                     (battery if battery is not None else np.zeros(len(rows))) * INCH, col.get("density"), pressure,
                     col.get("m_speed"), battery_recorded=battery is not None, notes=notes,
                     heading=None if angles["heading"] is None else np.mod(angles["heading"], 2 * math.pi), roll=angles["roll"],
                     fin=angles["fin"], battery_roll=angles["battery_roll"])


def check_angles(source, angles, what):
    """Angles in radians: a heading beyond 2 pi, a roll beyond pi/2, a fin beyond 1 rad (57 deg: a Slocum's
    stops at 0.45) or a battery roll beyond pi is in degrees."""
    for field_name, sensor, column, largest in ANGLES:
        values = angles.get(field_name)
        if values is not None and len(values) and np.max(np.abs(values)) > largest:
            label = column if what == "column" else sensor
            raise RecordingError(f"{source}: {label} reaches {np.max(np.abs(values)):.3g}: radians expected, not "
                                 f"degrees")


def steering_notes(name, angles, what, labels):
    """What a recording without its steering or attitude records assumes, in one line."""
    kind = "column" if what == "column" else "record"
    steering = angles.get("fin") is None and angles.get("battery_roll") is None
    attitude = [a for a in ("heading", "roll") if angles.get(a) is None]
    missing = ([labels["fin"]] if steering else []) + [labels[a] for a in attitude]
    if not missing:
        return []
    assumed = (["the rudder is held at 0 (amidships)"] if steering else []) + (
        [f"the replay starts from {' and '.join(a + ' 0' for a in attitude)} and does not score "
         f"{'them' if len(attitude) > 1 else 'it'}"] if attitude else [])
    listed = missing[0] if len(missing) == 1 else ", ".join(missing[:-1]) + " or " + missing[-1]
    return [f"{name} has no {listed} {kind}{'s' if len(missing) > 1 else ''}: {'; '.join(assumed)}"]


def check_units(source, pitch, pumped_cc, battery_inch, density):
    """Sanity bounds that catch a column in the wrong units."""
    if len(pitch) and np.max(np.abs(pitch)) > math.pi / 2 + 0.01:
        raise RecordingError(f"{source}: pitch reaches {np.max(np.abs(pitch)):.3g}: radians expected, not degrees")
    if len(pumped_cc):
        largest = np.max(np.abs(pumped_cc))
        if largest < 1.0:
            raise RecordingError(f"{source}: ballast_pumped never exceeds {largest:.3g}: cc expected, not m3 or litres")
        if largest > 5000.0:
            raise RecordingError(f"{source}: ballast_pumped reaches {largest:.3g}: cc expected (no glider pump moves 5 L)")
    if battery_inch is not None and len(battery_inch) and np.max(np.abs(battery_inch)) > 10.0:
        raise RecordingError(f"{source}: battery_position reaches {np.max(np.abs(battery_inch)):.3g}: inches expected")
    if density is not None and len(density) and not (990.0 <= np.min(density) and np.max(density) <= 1100.0):
        raise RecordingError(f"{source}: density spans {np.min(density):.6g}..{np.max(density):.6g}: "
                             "kg/m3 of sea water expected")


# ---- Slocum files

def glider_name(header):
    """The glider's name in a dbd header: full_filename is NAME-YEAR-DAY-MISSION-SEGMENT."""
    full = header.get("full_filename") or ""
    parts = full.rsplit("-", 4)
    return parts[0] if len(parts) == 5 and parts[0] else None


@contextlib.contextmanager
def _quiet():
    """dbdreader prints some of its complaints; they become our one line instead."""
    with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
        yield


def _dbd_failure(spec, error, cache_dir):
    import dbdreader
    if isinstance(error, dbdreader.DbdError) and error.value == dbdreader.DBD_ERROR_CACHE_NOT_FOUND:
        missing = getattr(error.data, "missing_cache_files", None) or {}
        which = "; ".join(f"{cid}.cac for {', '.join(Path(f).name for f in files)}" for cid, files in missing.items())
        return RecordingError(f"{spec}: no cache file {which or '(unknown)'} in {cache_dir}: copy it there from the "
                              f"glider's cache, or give --cache-dir")
    if isinstance(error, dbdreader.DbdError) and error.value == dbdreader.DBD_ERROR_ALL_FILES_BANNED:
        return RecordingError(f"{spec}: dbdreader reads none of its files (not dbd files, or of an encoding it does "
                              f"not know)")
    text = " ".join(str(error).split())  # dbdreader's messages span lines
    return RecordingError(f"{spec}: dbdreader cannot read it ({text})")


def _end_tag_missing(files):
    """The files that do not end with the dinkum binary format's end-of-file tag 'X' (truncated, likely)."""
    cut = []
    for f in files:
        try:
            with open(f, "rb") as handle:
                handle.seek(-1, os.SEEK_END)
                if handle.read(1) != b"X":
                    cut.append(Path(f).name)
        except OSError:
            cut.append(Path(f).name)
    return cut


def read_slocum(spec, files, cache_dir):
    import dbdreader
    cache_dir = str(cache_dir or os.path.join(os.path.dirname(files[0]) or ".", "cac"))
    if not os.path.isdir(cache_dir):
        raise RecordingError(f"{spec}: no cache folder {cache_dir} (dbdreader needs the .cac files; --cache-dir)")
    empty = [Path(f).name for f in files if os.path.getsize(f) == 0]
    if empty:
        raise RecordingError(f"{spec}: {', '.join(empty)} is empty (0 bytes)")
    try:
        with _quiet():
            dbd = dbdreader.MultiDBD(filenames=files, cacheDir=cache_dir)
    except Exception as error:  # dbdreader raises its DbdError and plain exceptions for unreadable files
        raise _dbd_failure(spec, error, cache_dir) from None
    try:
        with _quiet():
            return _read_multidbd(spec, files, dbd)
    except RecordingError:
        raise
    except Exception as error:
        raise _dbd_failure(spec, error, cache_dir) from None
    finally:
        dbd.close()


def _count(dbd, name):
    """Samples of a sensor that has them, and whether it moves."""
    try:
        t, v = dbd.get(name)
    except Exception:  # dbdreader: no data for it in these files
        return 0, 0.0
    v = np.asarray(v, dtype=float)
    v = v[np.isfinite(v)]
    return len(v), float(np.ptp(v)) if len(v) else 0.0


def _read_multidbd(spec, files, dbd):
    import dbdreader
    headers = [d.headerInfo for kind in ("eng", "sci") for d in dbd.dbds.get(kind, [])]
    gliders = sorted({n for n in (glider_name(h) for h in headers) if n})
    if len(gliders) > 1:
        raise RecordingError(f"{spec}: holds the files of {len(gliders)} gliders ({', '.join(gliders)}): give one "
                             f"glider's files")
    names = set(dbd.parameterNames["eng"]) | set(dbd.parameterNames["sci"])
    units = dict(dbd.parameterUnits) if isinstance(getattr(dbd, "parameterUnits", None), dict) else {}
    missing = [s for s in SLOCUM_REQUIRED if s not in names or _count(dbd, s)[0] < MIN_SAMPLES]
    pumps = {p: _count(dbd, p) for p in SLOCUM_PUMPS if p in names}
    moving = [p for p, (n, spread) in pumps.items() if n >= MIN_SAMPLES and spread > 1.0]
    if not moving and not any(n for n, _ in pumps.values()):
        missing.append(" or ".join(SLOCUM_PUMPS))
    if missing:
        raise RecordingError(f"{spec}: lacks the sensor(s) {', '.join(missing)}")
    if not moving:  # recorded, but too little of it, or a pump that never moves: nothing to replay
        found = "; ".join(f"{p} has {n} samples spanning {spread:g} {SLOCUM_PUMPS[p]}" for p, (n, spread) in pumps.items()
                          if n)
        raise RecordingError(f"{spec}: its pump record does not move ({found}; a replay needs at least {MIN_SAMPLES} "
                             f"samples spanning more than 1 cc)")
    pump = max(moving, key=lambda p: pumps[p])
    notes = []
    battery = "m_battpos" in names and _count(dbd, "m_battpos")[0] >= MIN_SAMPLES
    if not battery:
        notes.append(f"{Path(spec).name} has no m_battpos record: the battery is held at 0")
    expected = dict(SLOCUM_REQUIRED, **{pump: "cc"}, **({"m_battpos": "in"} if battery else {}))
    for sensor, unit in expected.items():
        if units.get(sensor, unit) != unit:
            raise RecordingError(f"{spec}: {sensor} is logged in {units[sensor]!r}, not {unit!r}: the harness "
                                 f"reads {unit}")
    sensors = ["m_depth", "m_pitch", pump] + (["m_battpos"] if battery else [])
    t, depth, pitch, pumped, *rest = (np.asarray(a, dtype=float) for a in dbd.get_sync(*sensors))
    battery_in = rest[0] if battery else np.zeros_like(t)
    keep = np.isfinite(t + depth + pitch + pumped + battery_in)
    t, depth, pitch, pumped, battery_in = (a[keep] for a in (t, depth, pitch, pumped, battery_in))
    _check_damage(spec, files, t, depth, pitch, pumped, battery_in)
    for cut in _end_tag_missing(files):
        notes.append(f"{cut} lacks the end-of-file tag: truncated? (its samples are read as far as they go)")
    speed = None
    if "m_speed" in names and _count(dbd, "m_speed")[0] >= MIN_SAMPLES:
        ts, vs = (np.asarray(a, dtype=float) for a in dbd.get("m_speed"))
        ok = np.isfinite(vs)
        ts, vs = ts[ok], vs[ok]
        speed = np.interp(t, ts, vs)
        nearest = np.abs(ts[np.clip(np.searchsorted(ts, t), 0, len(ts) - 1)] - t)
        speed[nearest > 2 * np.median(np.diff(t))] = np.nan  # only where the glider logged it
    angles = {}
    for field_name, sensor, _, _ in ANGLES:
        if sensor in names and _count(dbd, sensor)[0] >= MIN_SAMPLES:
            if units.get(sensor, "rad") != "rad":
                raise RecordingError(f"{spec}: {sensor} is logged in {units[sensor]!r}, not 'rad': the harness reads "
                                     f"rad")
            angles[field_name] = _on_time_base(dbd, sensor, t, unwrap=field_name == "heading")
    _check_angle_damage(spec, files, angles)
    notes += steering_notes(Path(spec).name, angles, "sensor", {a[0]: a[1] for a in ANGLES})
    navigation = _navigation(dbd, names, t[0]) if len(t) else None
    density = pressure = None
    if CTD_present(dbd, names):
        try:
            density, pressure = _in_situ_density(dbd, t)
        except dbdreader.DbdError:
            density = pressure = None
    if density is None:
        if not dbd.dbds.get("sci"):
            notes.append(f"{Path(spec).name}: no science file (.ebd) beside it, so no CTD: uniform water of the "
                         f"parameter rho")
        else:
            notes.append(f"{Path(spec).name}: no usable CTD record (too few samples): uniform water of the parameter "
                         f"rho")
    elif not (990.0 <= np.min(density) and np.max(density) <= 1100.0):
        raise RecordingError(f"{spec}: the files are damaged: the CTD gives a density of {np.min(density):.6g}.."
                             f"{np.max(density):.6g} kg/m3")
    return Recording(spec, t - t[0] if len(t) else t, depth, pitch, pumped * CC, battery_in * INCH, density,
                     pressure, speed, battery_recorded=battery, vehicle=gliders[0] if gliders else None, notes=notes,
                     navigation=navigation, **angles)


def _on_time_base(dbd, sensor, t, unwrap=False):
    """A sensor's samples on the time base t, linear between them (a heading through its unwrapped angle,
    wrapped again into [0, 2 pi))."""
    ts, vs = (np.asarray(a, dtype=float) for a in dbd.get(sensor))
    ok = np.isfinite(ts + vs)
    ts, vs = ts[ok], vs[ok]
    if unwrap:
        return np.mod(np.interp(t, ts, np.unwrap(vs)), 2 * math.pi)
    return np.interp(t, ts, vs)


def _check_angle_damage(spec, files, angles):
    for field_name, low, high in (("heading", -0.01, 2 * math.pi + 0.01), ("roll", -math.pi, math.pi),
                                  ("fin", -math.pi / 2, math.pi / 2), ("battery_roll", -math.pi, math.pi)):
        values = angles.get(field_name)
        if values is not None and len(values) and not (low <= np.min(values) and np.max(values) <= high):
            sensor = next(a[1] for a in ANGLES if a[0] == field_name)
            worst = np.min(values) if np.min(values) < low else np.max(values)
            cut = _end_tag_missing(files)
            why = f"; {', '.join(cut)} lacks the end-of-file tag (truncated?)" if cut else ""
            raise RecordingError(f"{spec}: the file is damaged: {sensor} reaches {worst:.3g} rad, which no glider "
                                 f"logs{why}")


def _positions(dbd, names, lat_name, lon_name):
    """(time, lat, lon) of the samples where both are logged and are positions (|lat| < 90, |lon| <= 180)."""
    if lat_name not in names or lon_name not in names:
        return np.empty((0, 3))
    try:
        t, lat, lon = (np.asarray(a, dtype=float) for a in dbd.get_sync(lat_name, lon_name))
    except Exception:  # dbdreader: no samples of them in these files
        return np.empty((0, 3))
    ok = np.isfinite(t + lat + lon) & (np.abs(lat) < 90.0) & (np.abs(lon) <= 180.0)
    return np.column_stack([t[ok], lat[ok], lon[ok]])


def _navigation(dbd, names, t0):
    """The glider's own navigation (Navigation), times from t0; None without GPS fixes."""
    fixes = _positions(dbd, names, "m_gps_lat", "m_gps_lon")
    if not len(fixes):
        return None
    lat0, lon0 = float(fixes[0, 1]), float(fixes[0, 2])

    def local(rows):
        north, east = north_east(rows[:, 1], rows[:, 2], lat0, lon0)
        return np.column_stack([rows[:, 0] - t0, north, east])
    # the dead reckoning begins at the first fix: before it m_lat and m_lon hold a stale position
    reckoned = _positions(dbd, names, "m_lat", "m_lon")
    reckoned = reckoned[reckoned[:, 0] >= fixes[0, 0]]
    currents = np.empty((0, 3))
    if "m_water_vx" in names and "m_water_vy" in names:
        try:
            tc, vx, vy = (np.asarray(a, dtype=float) for a in dbd.get_sync("m_water_vx", "m_water_vy"))
            ok = np.isfinite(tc + vx + vy) & ((vx != 0.0) | (vy != 0.0))  # 0, 0: no estimate yet
            currents = np.column_stack([tc[ok] - t0, vy[ok], vx[ok]])
        except Exception:  # no samples in these files
            pass
    return Navigation((lat0, lon0), local(reckoned), local(fixes), currents)


def CTD_present(dbd, names):
    return set(CTD) <= names and bool(dbd.dbds.get("sci")) and all(_count(dbd, s)[0] >= MIN_SAMPLES for s in CTD)


def _in_situ_density(dbd, t):
    """The CTD's in-situ density (TEOS-10) and pressure (Pa) at the times t; the CTD's zeros dropped."""
    import gsw
    tc, C, T, P, lat, lon = dbd.get_CTD_sync("m_lat", "m_lon")
    ok = (C > 0) & (P > 0) & np.isfinite(C + T + P + lat + lon)
    if ok.sum() < MIN_SAMPLES:
        return None, None
    p_dbar = P[ok] * 10.0  # bar
    SA = gsw.SA_from_SP(gsw.SP_from_C(C[ok] * 10.0, T[ok], p_dbar), p_dbar, lon[ok], lat[ok])
    rho = gsw.rho(SA, gsw.CT_from_t(SA, T[ok], p_dbar), p_dbar)
    return np.interp(t, tc[ok], rho), np.interp(t, tc[ok], p_dbar * DBAR)


def _check_damage(spec, files, t, depth, pitch, pumped_cc, battery_in):
    """A Slocum sensor logs in the units its sensor list declares, so a value no glider can have is not a unit
    mistake: the file is damaged (truncated, or overwritten)."""
    found = None
    if len(t) and not (6e8 < np.min(t) and np.max(t) < 4.2e9):
        found = f"a time stamp of {np.min(t) if np.min(t) <= 6e8 else np.max(t):.6g} s (not in 1989..2103)"
    elif len(t) > 1 and np.any(np.diff(t) <= 0):
        i = int(np.argmax(np.diff(t) <= 0))
        found = f"time goes backwards at sample {i + 2} of {len(t)}"
    else:
        for name, values, low, high, unit in (("m_depth", depth, -10.0, 11000.0, "m"),
                                              ("m_pitch", pitch, -math.pi / 2 - 0.01, math.pi / 2 + 0.01, "rad"),
                                              ("the pump's volume", pumped_cc, -5000.0, 5000.0, "cc"),
                                              ("m_battpos", battery_in, -10.0, 10.0, "in")):
            if len(values) and not (low <= np.min(values) and np.max(values) <= high):
                worst = np.min(values) if np.min(values) < low else np.max(values)
                found = f"{name} reaches {worst:.3g} {unit}, which no glider logs"
                break
    if found:
        cut = _end_tag_missing(files)
        why = f"; {', '.join(cut)} lacks the end-of-file tag (truncated?)" if cut else ""
        raise RecordingError(f"{spec}: the file is damaged: {found}{why}")


# ---- every recording

def check(rec):
    """Refuse what cannot be replayed: too short, time not increasing, gaps, no dives, depth or pressure in
    the wrong units."""
    name = rec.source
    if len(rec.time) < MIN_SAMPLES:
        raise RecordingError(f"{name}: {len(rec.time)} complete samples; at least {MIN_SAMPLES} are needed")
    step = np.diff(rec.time)
    if np.any(step <= 0):
        i = int(np.argmax(step <= 0))
        raise RecordingError(f"{name}: time goes backwards or repeats at sample {i + 2} of {len(rec.time)} "
                             f"({rec.time[i + 1]:.6g} s after {rec.time[i]:.6g} s)")
    if np.max(step) > MAX_GAP:
        i = int(np.argmax(step))
        raise RecordingError(f"{name}: a gap of {step[i]:.0f} s after {rec.time[i]:.0f} s "
                             f"(at most {MAX_GAP:.0f} s can be flown through)")
    if not (-5.0 <= rec.depth.min() and rec.depth.max() <= 11000.0):
        raise RecordingError(f"{name}: depth spans {rec.depth.min():.6g}..{rec.depth.max():.6g}: metres down expected")
    if np.ptp(rec.depth) < 2.0:
        raise RecordingError(f"{name}: the depth spans {np.ptp(rec.depth):.3g} m: no dives to replay")
    rate = np.median(np.abs(rec.depth_rate()[rec.glides()]))
    if rate > MAX_VERTICAL_SPEED:
        raise RecordingError(f"{name}: the depth changes by {rate:.3g} m/s (median on the glides), faster than any "
                             f"glider: depth in m and time in s expected (cm? minutes?)")
    if rec.pressure is not None:
        deep = rec.depth > 1.0
        if deep.sum() >= MIN_SAMPLES:
            per_metre = float(np.median(rec.pressure[deep] / DBAR / rec.depth[deep]))
            if not 0.8 < per_metre < 1.25:  # sea water: 1.00 to 1.03 dbar per metre
                units = {"bar": 0.1, "Pa": 1e4, "kPa": 10.0, "mbar or hPa": 100.0, "psi": 1.45, "MPa": 0.01}
                guess = (f", not {min(units, key=lambda u: abs(math.log(per_metre / units[u])))}" if per_metre > 0
                         else "")
                raise RecordingError(f"{name}: pressure reads {per_metre:.3g} per metre of depth: dbar expected "
                                     f"(about 1 per metre){guess}")
    return rec


def write_csv(path, rec):
    """A recording as the CSV this module reads (Slocum units)."""
    columns = [rec.time, rec.depth, rec.pitch, rec.ballast_pumped / CC]
    header = list(CSV_REQUIRED)
    if rec.battery_recorded:
        columns.append(rec.battery_position / INCH)
        header.append("battery_position")
    if rec.density is not None:
        columns.append(rec.density)
        header.append("density")
    if rec.pressure is not None:
        columns.append(rec.pressure / DBAR)
        header.append("pressure")
    for field_name, _, column, _ in ANGLES:
        if getattr(rec, field_name) is not None:
            columns.append(getattr(rec, field_name))
            header.append(column)
    np.savetxt(Path(path), np.column_stack(columns), delimiter=",", header=",".join(header), comments="",
               fmt="%.17g")
