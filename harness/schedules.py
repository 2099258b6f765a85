"""Ballast schedules: functions schedule(t, outputs) -> commanded water mass in kg."""

import csv
import math
from dataclasses import dataclass

import numpy as np

HEAVY = 2.2  # kg, Section 4
LIGHT = 0.56  # kg, Section 4


@dataclass(frozen=True)
class PaperSchedule:
    """Section 4's open-loop saw-tooth: hold heavy, ramp to light, hold light, ramp to heavy.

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
