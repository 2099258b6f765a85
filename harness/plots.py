"""The figures of Section 4 of the paper, plus speed and angle of attack; for a flight that leaves the vertical
plane, its track seen from above and its roll and heading."""

import textwrap
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .analysis import wrap_angle  # noqa: E402
from .progress import bar  # noqa: E402

PLOTS = 7  # the figures make_plots writes for a flight in the vertical plane
PLOTS_3D = 2  # and the more for one that leaves it: the track from above, roll and heading
# Points per curve: a figure 880 pixels wide (its axes about 700) shows no more than a low and a high per
# pixel column. A longer curve keeps, of each of MAX_POINTS / 2 runs of samples, the lowest and the highest
# (in order): its envelope and every extreme, in a fraction of the memory and time (the plots of a
# 1 000 000-step flight took 500 MB more, 180 MB with this).
MAX_POINTS = 4_000


def thin(x, y):
    """The samples of the curve (x, y) a plot needs: all of a short one, the envelope of a long one."""
    n = len(y)
    if n <= MAX_POINTS:
        return x, y
    runs = MAX_POINTS // 2
    size = -(-n // runs)
    padded = np.concatenate([np.asarray(y), np.full(runs * size - n, np.asarray(y)[-1])]).reshape(runs, size)
    offsets = np.arange(runs) * size
    keep = np.unique(np.minimum(np.concatenate([offsets + padded.argmin(axis=1), offsets + padded.argmax(axis=1),
                                                [0, n - 1]]), n - 1))
    return np.asarray(x)[keep], np.asarray(y)[keep]


def _figure(title):
    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    ax.set_title("\n".join(textwrap.wrap(title, 95)))  # a long list of changed parameters wraps, not cut off
    ax.grid(True, alpha=0.3)
    return fig, ax


def _save_figure(fig, path):
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _surface(ax, depth):
    """The sea surface (z = 0), where the flight reaches it (the model has none: above it is not a real flight)."""
    if np.min(depth) <= 0:
        ax.axhline(0, color="tab:blue", lw=1, ls=":")
        ax.annotate("sea surface z = 0", (0.01, 0), xycoords=("axes fraction", "data"), color="tab:blue",
                    va="bottom", fontsize=8)


def _legend(fig, ax):
    """Legends beside the axes, never over the curves."""
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)


def left_the_plane(results):
    """Whether the flight left its vertical plane: moved off the start frame's x axis (a turn, a cross current)
    or rolled. In the plane the FMU's lateral outputs are exactly 0."""
    names = results.dtype.names
    return any(name in names and np.any(results[name] != 0) for name in ("y", "roll"))


def make_plots(results, out_dir, label="", progress=False):
    """Write the PNGs into out_dir; returns their paths. label names the flight (scenario, changed parameters).
    progress: a bar over the plots."""
    three_d = left_the_plane(results)
    with bar(PLOTS + PLOTS_3D * three_d, "plots", "plot", progress) as counter:
        paths = _make_plots(results, Path(out_dir), label, counter)
        if three_d:
            paths += _track_plots(results, Path(out_dir), label, counter)
        return paths


def _every(n):
    """Indices of a long parametric curve (the track) a plot needs: every sample up to MAX_POINTS, else evenly
    spaced ones and the last (a track is smooth on the scale of a pixel: no extreme to keep)."""
    if n <= MAX_POINTS:
        return np.arange(n)
    return np.unique(np.concatenate([np.linspace(0, n - 1, MAX_POINTS).astype(int), [n - 1]]))


def _broken_at_wraps(t, heading):
    """The compass heading (deg) with a gap where it wraps through north, not a line across the plot."""
    wraps = np.flatnonzero(np.abs(np.diff(heading)) > 180) + 1
    return np.insert(np.asarray(t, dtype=float), wraps, np.nan), np.insert(np.asarray(heading, dtype=float), wraps, np.nan)


def _track_plots(results, out, label, counter):
    t = results["time"]
    suffix = f" ({label})" if label else ""
    paths = []
    keep = _every(len(t))
    fig, ax = _figure("Track seen from above, over ground" + suffix)
    ax.plot(results["east"][keep], results["north"][keep], label="track of the CB")
    ax.plot(results["east"][0], results["north"][0], "o", color="tab:green", label=f"start, {t[0]:g} s")
    ax.plot(results["east"][-1], results["north"][-1], "s", color="tab:red", label=f"end, {t[-1]:g} s")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set(xlabel="east [m]", ylabel="north [m]")
    _legend(fig, ax)
    paths.append(_save_figure(fig, out / "track.png"))
    counter.update()

    fig, ax = _figure("Roll and heading" + suffix)
    ax.plot(*thin(t, np.degrees(results["roll"])), label="roll φ (starboard down)")
    ax.set(xlabel="time t [s]", ylabel="roll [deg]")
    right = ax.twinx()
    right.plot(*_broken_at_wraps(*thin(t, np.degrees(results["heading"]))), color="tab:orange", label="heading (compass)")
    right.set(ylabel="heading [deg]", ylim=(0, 360))
    lines = ax.get_lines() + right.get_lines()
    ax.legend(lines, [line.get_label() for line in lines], loc="upper left", bbox_to_anchor=(1.1, 1.0), borderaxespad=0)
    paths.append(_save_figure(fig, out / "roll_heading.png"))
    counter.update()
    return paths


def _make_plots(results, out, label, counter):
    t = results["time"]
    suffix = f" ({label})" if label else ""
    paths = []

    def _save(fig, path):
        _save_figure(fig, path)
        counter.update()
        return path

    fig, ax = _figure("Fig. 2a: water mass in the ballast tank" + suffix)
    ax.plot(*thin(t, results["ballast_mass"]), "--", label="commanded")
    ax.plot(*thin(t, results["tank_mass"]), label="in the tank")
    ax.set(xlabel="time t [s]", ylabel="water mass [kg]")
    _legend(fig, ax)
    paths.append(_save(fig, out / "fig2a_ballast_mass.png"))

    # (file, title, x, y, x label, y label, depth downwards)
    single_curves = [
        ("fig2b_sawtooth.png", "Fig. 2b: saw-tooth trajectory of the CB", results["x"], results["z"],
         "horizontal distance x [m]", "depth z [m]", True),
        ("fig3a_x.png", "Fig. 3a: horizontal distance", t, results["x"], "time t [s]", "x [m]", False),
        ("fig3b_z.png", "Fig. 3b: depth", t, results["z"], "time t [s]", "depth z [m]", True),
        ("fig4_pitch.png", "Fig. 4: pitch angle", t, np.degrees(wrap_angle(results["theta"])), "time t [s]",
         "pitch θ [deg], nose up positive", False),
        ("speed.png", "Speed through the water", t, results["speed"], "time t [s]", "speed V₀ [m/s]", False),
    ]
    for name, title, x, y, xlabel, ylabel, depth_down in single_curves:
        fig, ax = _figure(title + suffix)
        ax.plot(*thin(x, y))
        if depth_down:
            _surface(ax, y)
            ax.invert_yaxis()
        ax.set(xlabel=xlabel, ylabel=ylabel)
        paths.append(_save(fig, out / name))

    fig, ax = _figure("Angle of attack and glide-path angle" + suffix)
    ax.plot(*thin(t, np.degrees(wrap_angle(results["alpha"]))), label="angle of attack α")
    ax.plot(*thin(t, np.degrees(wrap_angle(results["glide_path_angle"]))), label="glide-path angle θ − α")
    ax.axhline(0, color="k", lw=0.5)
    ax.set(xlabel="time t [s]", ylabel="angle [deg]")
    _legend(fig, ax)
    paths.append(_save(fig, out / "angle_of_attack.png"))
    return paths
