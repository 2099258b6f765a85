"""Our FMU against the field's tool, gliderflight's steady-state model, on a recorded Slocum mission.

Both are calibrated on the same training window and scored on the same samples (the glides: depth
between 15 % and 85 % of the recording's range), against the same depth rate (central differences
of the recorded depth). gliderflight (Merckelbach's SteadyStateCalibrate, fitting Cd0 and Vg as
its documentation does) takes the measured pitch as an input and predicts only the vertical speed;
the FMU flies the recorded pump and battery and predicts both depth rate and pitch.

Usage: python3 bench/validate.py [RECORDING] [--train-until S] [--output-dir DIR]
Writes DIR/validation.json and DIR/validation.png (defaults: out/validation/); the README's figure
is docs/validation.png, made with --output-dir docs.
"""

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))

from harness.calibrate import calibrate  # noqa: E402
from harness.recordings import CC, load_recording  # noqa: E402
from harness.replay import SLOCUM, Replayer, rms  # noqa: E402

AMADEUS = REPO / "recordings" / "amadeus-2014-204-05-000.[de]bd"


def gliderflight_depth_rate(rec, train_mask):
    """gliderflight's steady-state prediction of the depth rate (m/s, down), Cd0 and Vg fitted on train_mask."""
    import gliderflight
    model = gliderflight.SteadyStateCalibrate(rho0=float(np.mean(rec.density)))
    model.define(mg=SLOCUM["m_h"] + SLOCUM["neutral_mass"], Vg=SLOCUM["v"], Cd0=0.15)
    model.set_input_data(time=rec.time, pressure=rec.pressure / 1e5, pitch=rec.pitch,
                         buoyancy_change=rec.ballast_pumped / CC, density=rec.density,
                         dhdt=-rec.depth_rate())  # gliderflight's vertical speeds are positive up
    model.set_mask(~train_mask)  # its mask marks what the fit leaves out
    fitted = model.calibrate("Cd0", "Vg")
    model.define(**fitted)
    result = model.solve()
    return -np.asarray(result.w), {k: float(v) for k, v in fitted.items()}


def ours(rec, train_mask, train):
    started = time.perf_counter()
    params, report = calibrate(rec, train=train)
    seconds = time.perf_counter() - started
    replayer = Replayer()
    try:
        flown = replayer.fly(rec, params)
    finally:
        replayer.close()
    fitted = {name: row["value"] for name, row in report["fitted"].items()}
    return flown, fitted, seconds


def case(rec, train, scored_extra):
    glides = rec.glides()
    train_mask = glides & rec.window(*train)
    scored = glides & scored_extra
    flown, fitted, seconds = ours(rec, train_mask, train)
    gf_rate, gf_fitted = gliderflight_depth_rate(rec, train_mask)
    rate = rec.depth_rate()
    finite = scored & np.isfinite(gf_rate)
    return dict(
        train=list(train), samples=int(scored.sum()), gliderflight_samples=int(finite.sum()),
        fmu=dict(depth_rate_rms=rms(flown["depth_rate"][scored] - rate[scored]),
                 pitch_rms=rms(flown["theta"][scored] - rec.pitch[scored]), fitted=fitted,
                 calibration_seconds=seconds),
        gliderflight=dict(depth_rate_rms=rms(gf_rate[finite] - rate[finite]), fitted=gf_fitted),
    ), flown, gf_rate, scored


def plot(rec, flown, gf_rate, scored, train, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(2, 1, figsize=(11, 7), sharex=True, layout="constrained")
    t = rec.time
    masked = lambda a: np.where(scored, a, np.nan)  # noqa: E731
    ax = axes[0]
    ax.plot(t, 100 * rec.depth_rate(), ".", ms=2.5, color="0.35", label="recorded")
    ax.plot(t, 100 * masked(flown["depth_rate"]), "-", color="tab:blue", lw=1.2, label="glider FMU (replay)")
    ax.plot(t, 100 * masked(gf_rate), "-", color="tab:red", lw=1.0, label="gliderflight steady state")
    ax.set_ylabel("depth rate (cm/s, down)")
    ax = axes[1]
    ax.plot(t, np.degrees(rec.pitch), ".", ms=2.5, color="0.35", label="recorded")
    ax.plot(t, np.degrees(masked(flown["theta"])), "-", color="tab:blue", lw=1.2, label="glider FMU (replay)")
    ax.set_ylabel("pitch (deg)")
    ax.set_xlabel("time since the first sample (s)")
    for ax in axes:
        ax.axvspan(train[0], train[1], color="0.9", zorder=-1)
        ax.grid(True, alpha=0.3)
        ax.legend(loc="lower left", fontsize=8)
    axes[0].set_title(f"{Path(str(rec.source)).name}: calibrated on {train[0]:.0f}-{train[1]:.0f} s (grey), "
                      "scored on the glides")
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("recording", nargs="?", default=str(AMADEUS))
    parser.add_argument("--train-until", type=float, default=2000.0)
    parser.add_argument("--output-dir", type=Path, default=REPO / "out" / "validation")
    args = parser.parse_args(argv)
    rec = load_recording(args.recording)
    if rec.density is None or rec.pressure is None:
        raise SystemExit(f"{args.recording}: gliderflight needs the CTD's density and pressure")
    predict, flown, gf_rate, scored = case(rec, (0.0, args.train_until), rec.time > args.train_until)
    whole, _, _, _ = case(rec, (0.0, float(rec.time[-1])), np.ones_like(rec.time, dtype=bool))
    args.output_dir.mkdir(parents=True, exist_ok=True)
    plot(rec, flown, gf_rate, scored, (0.0, args.train_until), args.output_dir / "validation.png")
    results = dict(recording=str(args.recording), predict=predict, whole=whole)
    (args.output_dir / "validation.json").write_text(json.dumps(results, indent=2) + "\n")
    for label, c in (("calibrated on 0-%g s, scored after it" % args.train_until, predict),
                     ("calibrated and scored on the whole recording", whole)):
        print(f"{label} ({c['samples']} samples):")
        print(f"  glider FMU    depth rate RMS {100 * c['fmu']['depth_rate_rms']:.2f} cm/s, "
              f"pitch RMS {math.degrees(c['fmu']['pitch_rms']):.2f} deg "
              f"(calibration {c['fmu']['calibration_seconds']:.1f} s)")
        print(f"  gliderflight  depth rate RMS {100 * c['gliderflight']['depth_rate_rms']:.2f} cm/s "
              f"({c['gliderflight_samples']} samples; Cd0 {c['gliderflight']['fitted']['Cd0']:.4f}, "
              f"Vg {1000 * c['gliderflight']['fitted']['Vg']:.3f} L)")
    print(f"wrote {args.output_dir}/validation.json and validation.png")


if __name__ == "__main__":
    main()
