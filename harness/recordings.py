"""Recorded glider missions: Slocum dbd/ebd files (through dbdreader) or a CSV, checked and in SI units.

A CSV recording has the header `time,depth,pitch,ballast_pumped,battery_position` and optionally
`density` and `pressure`, in the units a Slocum logs them: time s, depth m (down), pitch rad (nose
up), ballast pumped cc (positive: water pushed out, lighter), battery position inches (forward
positive), in-situ density kg/m3, pressure dbar (gauge; else from the depth). Every row must be
complete and finite.

From Slocum files the same signals are m_depth, m_pitch, m_ballast_pumped and m_battpos (dbd), and
the CTD's sci_water_cond, sci_water_temp and sci_water_pressure (ebd) give the in-situ density
through TEOS-10 (gsw); the samples dbdreader reports without a value are dropped, the CTD's
zeros (sensor off at the surface) too.
"""

import glob
import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from .errors import HarnessError

INCH = 0.0254   # m
CC = 1e-6       # m3
DBAR = 1e4      # Pa
MAX_GAP = 300.0  # s: a longer gap in a recording is refused (nothing to fly the inputs through)
MIN_SAMPLES = 20
SLOCUM_SENSORS = ("m_depth", "m_pitch", "m_ballast_pumped", "m_battpos")
CSV_COLUMNS = ("time", "depth", "pitch", "ballast_pumped", "battery_position")


class RecordingError(HarnessError, ValueError):
    """A recording that cannot be replayed; the message names the file and the problem."""


@dataclass
class Recording:
    source: str
    time: np.ndarray              # s since the first sample
    depth: np.ndarray             # m, down
    pitch: np.ndarray             # rad, nose up
    ballast_pumped: np.ndarray    # m3, positive: lighter
    battery_position: np.ndarray  # m, forward
    density: np.ndarray = None    # kg/m3 in situ, or None (the rho parameter is used)
    pressure: np.ndarray = None   # Pa (gauge), or None (from depth)

    def depth_rate(self):
        """m/s, down positive: central differences of the recorded depth."""
        return np.gradient(self.depth, self.time)

    def glides(self):
        """Samples between 15 % and 85 % of the recording's depth range: the glides, not the turns."""
        low, high = self.depth.min(), self.depth.max()
        return (self.depth >= low + 0.15 * (high - low)) & (self.depth <= low + 0.85 * (high - low))

    def window(self, start, stop):
        return (self.time >= start) & (self.time <= stop)


def load_recording(spec, cache_dir=None):
    """A Recording from a CSV file or a glob of dbd/ebd files; raises RecordingError."""
    spec = str(spec)
    if spec.lower().endswith(".csv"):
        return check(read_csv(spec))
    files = sorted(glob.glob(spec))
    if not files:
        raise RecordingError(f"{spec}: no such file")
    return check(read_slocum(spec, files, cache_dir))


def read_csv(path):
    if not os.path.isfile(path):
        raise RecordingError(f"{path}: no such file")
    try:
        with open(path) as f:
            header = [h.strip() for h in f.readline().split(",")]
        table = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except (OSError, ValueError, UnicodeDecodeError) as error:
        raise RecordingError(f"{path}: not a CSV table of numbers ({str(error).splitlines()[0]})") from None
    missing = [c for c in CSV_COLUMNS if c not in header]
    if missing:
        raise RecordingError(f"{path}: lacks the column(s) {', '.join(missing)} (header: {','.join(header)})")
    if table.shape[1] != len(header):
        raise RecordingError(f"{path}: {table.shape[1]} values per row but {len(header)} names in the header")
    bad = ~np.isfinite(table).all(axis=1)
    if bad.any():
        raise RecordingError(f"{path}: row {int(np.argmax(bad)) + 2} has a value that is not a finite number")
    col = {name: table[:, header.index(name)] for name in header}
    check_units(path, col["pitch"], col["ballast_pumped"], col["battery_position"], col.get("density"))
    pressure = col["pressure"] * DBAR if "pressure" in col else None
    return Recording(path, col["time"] - col["time"][0], col["depth"], col["pitch"], col["ballast_pumped"] * CC,
                     col["battery_position"] * INCH, col.get("density"), pressure)


def read_slocum(spec, files, cache_dir):
    import dbdreader
    import gsw
    cache_dir = cache_dir or os.path.join(os.path.dirname(files[0]), "cac")
    if not os.path.isdir(cache_dir):
        raise RecordingError(f"{spec}: no cache folder {cache_dir} (dbdreader needs the .cac files; --cache-dir)")
    try:
        dbd = dbdreader.MultiDBD(filenames=files, cacheDir=cache_dir)
    except Exception as error:  # dbdreader raises its DbdError and plain exceptions for unreadable files
        raise RecordingError(f"{spec}: dbdreader cannot read it ({error})") from None
    try:
        names = set(dbd.parameterNames["eng"]) | set(dbd.parameterNames["sci"])
        missing = [s for s in SLOCUM_SENSORS if s not in names]
        if missing:
            raise RecordingError(f"{spec}: lacks the sensor(s) {', '.join(missing)}")
        t, depth, pitch, pumped, battery = dbd.get_sync(*SLOCUM_SENSORS)
        density = pressure = None
        if {"sci_water_cond", "sci_water_temp", "sci_water_pressure"} <= names:
            tc, C, T, P, lat, lon = dbd.get_CTD_sync("m_lat", "m_lon")
            ok = (C > 0) & (P > 0) & np.isfinite(C + T + P + lat + lon)
            if ok.sum() >= MIN_SAMPLES:
                p_dbar = P[ok] * 10.0  # bar
                SA = gsw.SA_from_SP(gsw.SP_from_C(C[ok] * 10.0, T[ok], p_dbar), p_dbar, lon[ok], lat[ok])
                rho = gsw.rho(SA, gsw.CT_from_t(SA, T[ok], p_dbar), p_dbar)
                density = np.interp(t, tc[ok], rho)
                pressure = np.interp(t, tc[ok], p_dbar * DBAR)
    except RecordingError:
        raise
    except Exception as error:
        raise RecordingError(f"{spec}: dbdreader cannot read it ({error})") from None
    finally:
        dbd.close()
    keep = np.isfinite(t + depth + pitch + pumped + battery)
    t, depth, pitch, pumped, battery = (a[keep] for a in (t, depth, pitch, pumped, battery))
    if density is not None:
        density, pressure = density[keep], pressure[keep]
    check_units(spec, pitch, pumped, battery, density)
    return Recording(spec, t - t[0] if len(t) else t, depth, pitch, pumped * CC, battery * INCH, density, pressure)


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
    if len(battery_inch) and np.max(np.abs(battery_inch)) > 10.0:
        raise RecordingError(f"{source}: battery_position reaches {np.max(np.abs(battery_inch)):.3g}: inches expected")
    if density is not None and len(density) and not (990.0 <= np.min(density) and np.max(density) <= 1100.0):
        raise RecordingError(f"{source}: density spans {np.min(density):.6g}..{np.max(density):.6g}: "
                             "kg/m3 of sea water expected")


def check(rec):
    """Refuse what cannot be replayed: too short, time not increasing, gaps, no dives."""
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
    return rec


def write_csv(path, rec):
    """A recording as the CSV this module reads (Slocum units)."""
    columns = [rec.time, rec.depth, rec.pitch, rec.ballast_pumped / CC, rec.battery_position / INCH]
    header = list(CSV_COLUMNS)
    if rec.density is not None:
        columns.append(rec.density)
        header.append("density")
    if rec.pressure is not None:
        columns.append(rec.pressure / DBAR)
        header.append("pressure")
    np.savetxt(Path(path), np.column_stack(columns), delimiter=",", header=",".join(header), comments="",
               fmt="%.17g")
