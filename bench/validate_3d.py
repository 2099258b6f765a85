"""The FMU in three dimensions against a real Slocum: heading, roll and the track (issue 16's and 17's targets).

On amadeus-2014-204-05-000 (the README's sample recording, the shallow Slocum), or with --recording sebastian
on sebastian-2014-204-05-000 (a second shallow Slocum of the same deployment, its lateral fit started from the
vehicle file's values, which were fitted on amadeus: from the FMU's own lateral defaults its fit ends in a local
minimum and calibrate refuses it):

- the 2-D model: the recording without its fin, heading, roll and navigation (the FMU stays in its plane),
  first replay (the vehicle and the first guess from the whole recording, every glide) and calibrated on
  the first TRAIN s (the default fit set), predicting the glides after it;
- the 3-D model: the recording as it is (the fin less fin_offset, the heading and roll as the start), first
  replay the same way, and calibrated on the same TRAIN s (calibrate --lateral: the default longitudinal
  set, then DEFAULT_LATERAL), predicting the glides after it. The lateral fit starts from the FMU's own
  lateral defaults (K_MY, K_MR, K_MY_delta, K_MR_delta, K_delta, and K_MY_alpha, K_MR_alpha 0: a symmetric
  glider; fin_offset, roll_offset and attitude_misalignment 0), not from the
  vehicle file's fitted values, with K_R at the vehicle file's 0 (docs/real-gliders.md says why);
- the 3-D less the 2-D model's depth-rate and pitch RMS on the scored glides, with a 95 % interval from a
  moving-block bootstrap of the pair (is the 3-D model's longitudinal flight worse, or the same within what
  263 samples can tell?);
- the references for the heading rate on the scored glides: the recorded rate's RMS about its mean, and
  what a rate proportional to the fin leaves (rate = a (m_fin - b), a and b by least squares on the
  training glides, and, the best such a model can do, on the scored glides themselves);
- the surfacings: each segment's GPS fix against the glider's dead reckoning, the calibrated FMU without
  current and with the glider's own current estimate (m_water_vx/vy), the heading held to the record
  (harness.navigation).

Usage: python3 bench/validate_3d.py [--recording {amadeus,sebastian}] [--train SECONDS] [--output FILE.json]
Rates are 31 s smoothing of the unwrapped heading (harness.replay.heading_rate), as the targets say.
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

from harness.calibrate import DEFAULT_LATERAL, calibrate, training_masks  # noqa: E402
from harness.first_guess import first_guess  # noqa: E402
from harness.fmu import parameter_defaults  # noqa: E402
from harness.navigation import format_surfacings, surfacings  # noqa: E402
from harness.recordings import load_recording  # noqa: E402
from harness.replay import Replayer, glider, heading_rate, rms, scores  # noqa: E402
from harness.vehicles import load_vehicle  # noqa: E402

RECORDING = REPO / "recordings" / "amadeus-2014-204-05-000.[de]bd"
# name: (recording, its default training time (s), the lateral fit's start: the FMU's defaults or the vehicle file's)
CASES = {"amadeus": (RECORDING, 2000.0, "fmu"),
         "sebastian": (REPO / "recordings" / "sebastian-2014-204-05-000.[de]bd", 2010.0, "vehicle")}
VEHICLE = "shallow-slocum"
# the lateral fit's start: the FMU's defaults for these (modelDescription.xml), the offsets 0
FMU_DEFAULT_LATERAL = ("K_MY_delta", "K_MY", "K_MR", "K_MR_delta", "K_delta", "K_MY_alpha", "K_MR_alpha")


def fly(rec, params, **kw):
    replayer = Replayer()
    try:
        return replayer.fly(rec, params, **kw)
    finally:
        replayer.close()


def glides_row(rec, flown, mask=None):
    r = scores(rec, flown, mask)[-1]
    return dict(samples=r["samples"], depth_rate_cm_s=100 * r["depth_rate_rms"], pitch_deg=math.degrees(r["pitch_rms"]),
                heading_rate_deg_s=math.degrees(r["heading_rate_rms"]), roll_deg=math.degrees(r["roll_rms"]))


# The 3-D less the 2-D model's RMS on the scored glides, with a moving-block bootstrap of the pair: the two models'
# errors are resampled together, in blocks of BLOCK samples (about 45 s: an error lasts most of a glide's stretch,
# so single samples are not independent), BOOTSTRAP times with a fixed seed.
BLOCK, BOOTSTRAP = 10, 4000


def three_minus_two(rec, flown3, flown2, scored):
    """{quantity: (3-D RMS less 2-D RMS, its 2.5 and 97.5 percentiles)} for the depth rate (cm/s) and the pitch (deg)."""
    out = {}
    for name, recorded, key, scale in (("depth_rate_cm_s", rec.depth_rate(), "depth_rate", 100.0),
                                       ("pitch_deg", rec.pitch, "theta", math.degrees(1.0))):
        e3 = scale * (flown3[key] - recorded)[scored]
        e2 = scale * (flown2[key] - recorded)[scored]
        rng = np.random.default_rng(16)
        starts = rng.integers(0, len(e3) - BLOCK + 1, size=(BOOTSTRAP, len(e3) // BLOCK))
        index = (starts[:, :, None] + np.arange(BLOCK)).reshape(BOOTSTRAP, -1)
        spread = np.sqrt(np.mean(e3[index] ** 2, axis=1)) - np.sqrt(np.mean(e2[index] ** 2, axis=1))
        out[name] = (float(rms(e3) - rms(e2)), *(float(v) for v in np.percentile(spread, [2.5, 97.5])))
    return out


def fin_proportional(rec, train_mask, scored):
    """Heading rate = a (fin - b): the RMS it leaves on the scored glides, fitted on the training glides and on the
    scored ones themselves (deg/s)."""
    rate = heading_rate(rec.time, rec.heading)
    out = {}
    for label, where in (("fitted on the training glides", train_mask), ("fitted on the scored glides", scored)):
        A = np.column_stack([rec.fin[where], np.ones(int(where.sum()))])
        coef, *_ = np.linalg.lstsq(A, rate[where], rcond=None)
        predicted = coef[0] * rec.fin[scored] + coef[1]
        out[label] = math.degrees(rms(predicted - rate[scored]))
    return out


def fmu_defaults(names):
    defaults = parameter_defaults()
    return {n: defaults[n] for n in names}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--recording", choices=sorted(CASES), default="amadeus")
    parser.add_argument("--train", type=float, help="calibrate on 0..TRAIN s (default 2000 on amadeus, 2010 on "
                                                    "sebastian: its first half)")
    parser.add_argument("--output", type=Path, help="default out/validation-3d.json (out/validation-3d-sebastian.json)")
    args = parser.parse_args(argv)
    recording, default_train, lateral_start = CASES[args.recording]
    args.train = default_train if args.train is None else args.train
    if args.output is None:
        args.output = REPO / "out" / ("validation-3d.json" if args.recording == "amadeus"
                                      else f"validation-3d-{args.recording}.json")
    rec = load_recording(recording)
    vehicle = glider(base=load_vehicle(VEHICLE))
    train = (0.0, args.train)
    train_mask = rec.glides() & rec.window(*train)
    scored = rec.glides() & ~rec.window(*train)
    result = dict(recording=rec.name, vehicle=VEHICLE, train=list(train), notes=rec.notes)

    first = dict(vehicle, **first_guess([rec], vehicle)[0])
    flat = rec.in_the_plane()
    result["2-D first replay (all glides)"] = glides_row(flat, fly(flat, first))
    started = time.perf_counter()
    params2, _ = calibrate(flat, train=train, vehicle=vehicle)
    result["2-D calibrated, predicting"] = dict(glides_row(flat, fly(flat, params2), ~rec.window(*train)),
                                                seconds=time.perf_counter() - started)
    print("2-D:", result["2-D first replay (all glides)"], result["2-D calibrated, predicting"], flush=True)

    result["3-D first replay with the vehicle file (all glides)"] = glides_row(rec, fly(rec, first))
    fmu_start = dict(first, **fmu_defaults(FMU_DEFAULT_LATERAL), fin_offset=0.0, roll_offset=0.0,
                     attitude_misalignment=0.0)
    result["3-D first replay with the FMU's lateral defaults (all glides)"] = glides_row(rec, fly(rec, fmu_start))
    start = fmu_start if lateral_start == "fmu" else dict(first)
    result["lateral fit's start"] = "the FMU's lateral defaults" if lateral_start == "fmu" else "the vehicle file's"
    masks = training_masks([rec], train)
    start.update(first_guess([rec], vehicle, masks)[0])
    started = time.perf_counter()
    params3, report = calibrate(rec, train=train, params=start, vehicle=vehicle, lateral=True)
    flown = fly(rec, params3)
    result["3-D calibrated, predicting"] = dict(glides_row(rec, flown, ~rec.window(*train)),
                                                seconds=time.perf_counter() - started, flights=report["flights"])
    result["3-D calibrated, on the training glides"] = glides_row(rec, flown, rec.window(*train))
    result["3-D less 2-D, predicting (difference, 95 % block bootstrap)"] = three_minus_two(
        rec, flown, fly(flat, params2), scored)
    in_plane = fly(flat, params3)
    glides = rec.glides()
    result["3-D minus 2-D flight, the same parameters, all glides"] = dict(
        depth_rate_cm_s=100 * rms(flown["depth_rate"][glides] - in_plane["depth_rate"][glides]),
        pitch_deg=math.degrees(rms(flown["theta"][glides] - in_plane["theta"][glides])))
    result["lateral fit"] = {k: v for k, v in report["lateral"].items() if k in ("fitted", "held", "jacobian_condition",
                                                                                  "scaled_with_the_rudder")}
    result["longitudinal fit"] = {k: v["value"] for k, v in report["fitted"].items()}
    recorded = heading_rate(rec.time, rec.heading)[scored]
    result["recorded heading rate about its mean (deg/s)"] = math.degrees(rms(recorded - recorded.mean()))
    result["a rate proportional to the fin (deg/s)"] = fin_proportional(rec, train_mask, scored)
    print("3-D:", result["3-D calibrated, predicting"], flush=True)

    held = fly(rec, params3, hold_heading=True)
    rows = surfacings(rec, held)
    result["surfacings (heading held, calibrated)"] = rows
    result["surfacings (fin as recorded, calibrated)"] = surfacings(rec, flown)
    result["lateral defaults"] = list(DEFAULT_LATERAL)
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(json.dumps(result, indent=2, default=float) + "\n")
    for key, value in result.items():
        if not key.startswith("surfacings"):
            print(f"{key}: {value}")
    print("the heading held to the record:\n" + format_surfacings(rows))
    print("the fin as recorded:\n" + format_surfacings(result["surfacings (fin as recorded, calibrated)"]))
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
