"""The figures of Section 4 of the paper, plus speed and angle of attack."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def _figure(title):
    fig, ax = plt.subplots(figsize=(8, 4.5), layout="constrained")
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    return fig, ax


def _save(fig, path):
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def make_plots(results, out_dir, label=""):
    """Write the PNGs into out_dir; returns their paths."""
    out = Path(out_dir)
    t = results["time"]
    suffix = f" ({label})" if label else ""
    paths = []

    fig, ax = _figure("Fig. 2a: water mass in the ballast tank" + suffix)
    ax.plot(t, results["ballast_mass"], "--", label="commanded")
    ax.plot(t, results["tank_mass"], label="in the tank")
    ax.set(xlabel="time t [s]", ylabel="water mass [kg]")
    ax.legend()
    paths.append(_save(fig, out / "fig2a_ballast_mass.png"))

    fig, ax = _figure("Fig. 2b: saw-tooth trajectory of the CB" + suffix)
    ax.plot(results["x"], results["z"])
    ax.invert_yaxis()  # depth downwards
    ax.set(xlabel="horizontal distance x [m]", ylabel="depth z [m]")
    paths.append(_save(fig, out / "fig2b_sawtooth.png"))

    fig, ax = _figure("Fig. 3a: horizontal distance" + suffix)
    ax.plot(t, results["x"])
    ax.set(xlabel="time t [s]", ylabel="x [m]")
    paths.append(_save(fig, out / "fig3a_x.png"))

    fig, ax = _figure("Fig. 3b: depth" + suffix)
    ax.plot(t, results["z"])
    ax.invert_yaxis()
    ax.set(xlabel="time t [s]", ylabel="depth z [m]")
    paths.append(_save(fig, out / "fig3b_z.png"))

    fig, ax = _figure("Fig. 4: pitch angle" + suffix)
    ax.plot(t, np.degrees(results["theta"]))
    ax.axhline(0, color="k", lw=0.5)
    ax.set(xlabel="time t [s]", ylabel="pitch θ [deg], nose up positive")
    paths.append(_save(fig, out / "fig4_pitch.png"))

    fig, ax = _figure("Speed through the water" + suffix)
    ax.plot(t, results["speed"])
    ax.set(xlabel="time t [s]", ylabel="speed V₀ [m/s]")
    paths.append(_save(fig, out / "speed.png"))

    fig, ax = _figure("Angle of attack and glide-path angle" + suffix)
    ax.plot(t, np.degrees(results["alpha"]), label="angle of attack α")
    ax.plot(t, np.degrees(results["glide_path_angle"]), label="glide-path angle θ − α")
    ax.axhline(0, color="k", lw=0.5)
    ax.set(xlabel="time t [s]", ylabel="angle [deg]")
    ax.legend()
    paths.append(_save(fig, out / "angle_of_attack.png"))
    return paths
