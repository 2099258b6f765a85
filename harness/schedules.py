"""Ballast schedules: functions schedule(t, outputs) -> commanded water mass in kg."""

import csv
import math
from dataclasses import dataclass

import numpy as np

from .errors import WorkLimitError
from .validate import parse_number

HEAVY = 2.2  # kg, Section 4
LIGHT = 0.56  # kg, Section 4


@dataclass(frozen=True)
class PaperSchedule:
    """Section 4's open-loop saw-tooth: hold heavy, ramp to light, hold light, ramp to heavy.

    fly() puts communication points on its corners (breakpoints) and passes each ramp's slope
    (rate) with fmi2SetRealInputDerivatives, so the flight does not depend on the communication step.

    The paper gives the two masses and the start; the hold and ramp times are
    ours (see the README): the dive hold is shorter than the climb hold because
    the heavy glider sinks faster than the light one rises, so that each cycle
    returns near its starting depth.
    """
    heavy: float = HEAVY
    light: float = LIGHT
    dive_hold: float = 140.0
    climb_hold: float = 260.0
    ramp: float = 50.0

    @property
    def period(self):
        return self.dive_hold + self.climb_hold + 2 * self.ramp

    def __call__(self, t, outputs=None):
        phase = math.fmod(t, self.period)
        if phase < 0:
            phase += self.period
        if phase < self.dive_hold:
            return self.heavy
        phase -= self.dive_hold
        if phase < self.ramp:
            return self.heavy + (self.light - self.heavy) * phase / self.ramp
        phase -= self.ramp
        if phase < self.climb_hold:
            return self.light
        phase -= self.climb_hold
        return self.light + (self.heavy - self.light) * phase / self.ramp

    def rate(self, t):
        """d(command)/dt from t on (the slope of the ramp t is on), for fmi2SetRealInputDerivatives."""
        phase = math.fmod(t, self.period)
        if phase < 0:
            phase += self.period
        if self.dive_hold <= phase < self.dive_hold + self.ramp:
            return (self.light - self.heavy) / self.ramp
        if phase >= self.dive_hold + self.ramp + self.climb_hold:
            return (self.heavy - self.light) / self.ramp
        return 0.0

    def breakpoints(self, start, stop, limit=math.inf):
        """The times in [start, stop] where the command or its slope changes."""
        offsets = (0.0, self.dive_hold, self.dive_hold + self.ramp, self.dive_hold + self.ramp + self.climb_hold)
        if (stop - start) / self.period * len(offsets) > limit:
            raise WorkLimitError(f"the paper schedule has more than {limit:,} corners before {stop:g} s")
        k = math.floor(start / self.period)
        times = []
        while k * self.period <= stop:
            times.extend(t for t in (k * self.period + o for o in offsets) if start <= t <= stop)
            k += 1
        return sorted(set(times))

    def describe(self):
        return dict(kind="paper", heavy=self.heavy, light=self.light, dive_hold=self.dive_hold,
                    climb_hold=self.climb_hold, ramp=self.ramp, period=self.period)

    def corners(self, stop_time):
        """(time, mass) at every corner of the schedule up to stop_time, for a CSV input."""
        points = []
        t = 0.0
        while t <= stop_time + 1e-9:
            for offset in (0.0, self.dive_hold, self.dive_hold + self.ramp,
                           self.dive_hold + self.ramp + self.climb_hold):
                if t + offset <= stop_time + 1e-9:
                    points.append((t + offset, self(t + offset)))
            t += self.period
        points.append((stop_time, self(stop_time)))
        return sorted(set(points))


class DepthSchedule:
    """Closed loop, as a real glider flies: dive heavy to target_depth, pump to light,
    climb to surface_depth, pump to heavy, for `cycles` dive-climb cycles.

    It reads the FMU's depth output z at each communication point, so it is
    stateful: use a fresh instance for each flight.
    """

    def __init__(self, target_depth=30.0, surface_depth=5.0, cycles=3, heavy=HEAVY, light=LIGHT):
        if not (surface_depth >= 0):
            raise ValueError(f"surface depth {surface_depth:g} m is above the sea surface (depth 0): the climb "
                             f"must turn at a depth of 0 m or more")
        if not (target_depth > surface_depth):
            raise ValueError(f"target depth {target_depth:g} m must be deeper than the surface depth {surface_depth:g} m")
        if int(cycles) != cycles or cycles < 1:
            raise ValueError(f"cycles must be a positive whole number (got {cycles})")
        if not (heavy > light):
            raise ValueError(f"the heavy mass {heavy:g} kg must exceed the light mass {light:g} kg (--heavy, --light)")
        self.target_depth = float(target_depth)
        self.surface_depth = float(surface_depth)
        self.cycles = int(cycles)
        self.heavy = float(heavy)
        self.light = float(light)
        self.diving = True
        self.completed = 0

    @property
    def finished(self):
        return self.completed >= self.cycles

    def __call__(self, t, outputs):
        z = outputs.get("z", 0.0)
        if self.diving and z >= self.target_depth:
            self.diving = False
        elif not self.diving and z <= self.surface_depth and not self.finished:
            self.completed += 1
            self.diving = not self.finished
        return self.heavy if self.diving else self.light

    def done(self, t, outputs):
        return self.finished

    def describe(self):
        return dict(kind="depth", target_depth=self.target_depth, surface_depth=self.surface_depth,
                    cycles=self.cycles, heavy=self.heavy, light=self.light)


class PiecewiseLinear:
    """One input linear between (time, value) rows, held before the first and after the last; two rows at
    one time make a step. Flown exactly (its corners communication points, its slopes the input's rate)."""

    def __init__(self, times, values, label):
        self.times = np.asarray(times, dtype=float)
        self.values = np.asarray(values, dtype=float)
        self.label = label  # names the schedule in messages

    def __call__(self, t, outputs=None):
        # times[i-1] <= t < times[i]; at a repeated time this takes the later row.
        i = int(np.searchsorted(self.times, t, side="right"))
        if i == 0:
            return float(self.values[0])
        if i == len(self.times):
            return float(self.values[-1])
        t0, t1 = self.times[i - 1], self.times[i]
        m0, m1 = self.values[i - 1], self.values[i]
        return float(m0 + (m1 - m0) * (t - t0) / (t1 - t0))

    def rate(self, t):
        """d(command)/dt from t on: the slope of the row pair t is between, 0 outside."""
        i = int(np.searchsorted(self.times, t, side="right"))
        if i == 0 or i == len(self.times):
            return 0.0
        return float((self.values[i] - self.values[i - 1]) / (self.times[i] - self.times[i - 1]))

    def breakpoints(self, start, stop, limit=math.inf):
        """The row times in [start, stop] where the command or its slope changes (rows on a straight
        line between their neighbours are no corner)."""
        t, m = self.times, self.values
        keep = np.zeros(len(t), dtype=bool)
        keep[[0, -1]] = True
        if len(t) > 2:
            with np.errstate(divide="ignore", invalid="ignore"):
                dt_left, dt_right = t[1:-1] - t[:-2], t[2:] - t[1:-1]
                on_line = m[:-2] + (m[2:] - m[:-2]) * dt_left / (t[2:] - t[:-2])
            steps = (dt_left == 0) | (dt_right == 0)
            keep[1:-1] = steps | ~(np.abs(m[1:-1] - on_line) <= 1e-12 * max(1.0, float(np.max(np.abs(m)))))
        times = np.unique(t[keep & (t >= start) & (t <= stop)])
        if len(times) > limit:
            raise WorkLimitError(f"the schedule {self.label} has {len(times):,} corners, more than the limit of {limit:,}")
        return times.tolist()


class CsvSchedule(PiecewiseLinear):
    """A user's schedule: rows of (time, ballast_mass), linear in between, held after the last row; two rows
    with the same time make a step. Optional further columns steer: rudder_angle and battery_roll (rad, the
    FMU's inputs in its units, as results.csv writes them), each flown the same way (`inputs`: {name:
    PiecewiseLinear}). limits: {column: largest magnitude} (the FMU's rudder_limit and battery_roll_limit),
    beyond which the FMU would clamp the command and fly something else: such a row is refused.
    """
    STEERING = ("rudder_angle", "battery_roll")

    def __init__(self, path, capacity=None, limits=None):
        self.path = str(path)
        try:  # utf-8-sig: a spreadsheet's byte-order mark is not part of the header
            with open(path, newline="", encoding="utf-8-sig") as f:
                rows = [row for row in csv.reader(f) if row and not row[0].lstrip().startswith("#")]
        except OSError as error:
            raise ValueError(f"cannot read the schedule {path}: {error.strerror}") from None
        except (UnicodeDecodeError, csv.Error) as error:
            raise ValueError(f"{path} is not a CSV text file (UTF-8) with the header 'time,ballast_mass': {error}") from None
        header = [c.strip() for c in rows[0]] if rows else []
        steering = header[2:]
        if (header[:2] != ["time", "ballast_mass"] or any(c not in self.STEERING for c in steering)
                or len(set(steering)) != len(steering)):
            raise ValueError(f"{path}: the first line must be the header 'time,ballast_mass', optionally followed by "
                             f"{' and '.join(self.STEERING)} (rad), each once")
        limits = limits or {}
        columns = [[] for _ in header]
        for number, row in enumerate(rows[1:], start=2):
            if len(row) != len(header):
                raise ValueError(f"{path}, row {number}: expected {len(header)} columns, got {len(row)}")
            try:
                values = [parse_number(cell) for cell in row]
            except ValueError as error:
                raise ValueError(f"{path}, row {number}: {', '.join(header[:-1])} and {header[-1]} must be finite numbers in plain "
                                 f"decimal form ({error})") from None
            t, m = values[0], values[1]
            if m < 0 or (capacity is not None and m > capacity):
                raise ValueError(f"{path}, row {number}: ballast_mass {m} kg is outside [0, {capacity}] kg")
            for name, value in zip(steering, values[2:]):
                limit = limits.get(name, math.inf)
                if not abs(value) <= limit:
                    raise ValueError(f"{path}, row {number}: {name} {value} rad is beyond +-{limit} rad (the FMU's "
                                     f"{name.replace('_angle', '')}_limit, where it would clamp the command and fly "
                                     f"something else)")
            if columns[0] and t < columns[0][-1]:
                raise ValueError(f"{path}, row {number}: time {t} goes backwards")
            for column, value in zip(columns, values):
                column.append(value)
        if not columns[0]:
            raise ValueError(f"{path}: no rows after the header")
        super().__init__(columns[0], columns[1], self.path)
        self.masses = self.values
        self.inputs = {name: PiecewiseLinear(columns[0], column, f"{self.path} ({name})")
                       for name, column in zip(steering, columns[2:])}

    def describe(self):
        described = dict(kind="csv", path=self.path, rows=len(self.times))
        if self.inputs:
            described["inputs"] = sorted(self.inputs)
        return described
