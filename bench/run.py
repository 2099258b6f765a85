"""Benchmark of the glider FMU: python bench/run.py [--quick]

Every figure comes from this one run, on this machine: a Markdown table on stdout and
bench/results.json. The mission is the paper's saw-tooth (harness/schedules.py) for one simulated
hour at a 1 s communication step and the default tolerance, unless a row says otherwise; the
saturating trapezoid (150 s holds, 30 s ramps the 0.05 kg/s pump cannot follow) is flown beside it
at the C level and in the work-precision table. Position errors are against references integrated
independently (scipy, DOP853 at 1e-12) piece by piece between the schedule's corners and the
pump's switching points (bench/scipy_baseline.py: fly_kinks_located). Model exchange in fmpy (and in
fmusim, when FMUSIM names a binary built elsewhere) against co-simulation, and its cost beside the
co-simulation's, come from bench/model_exchange.py. The 3-D FMU's manoeuvring hour (bench/c_driver.c
--manoeuvre on) is flown beside the paper's hour in the plane, and its work-precision measured against
the FMU's own flight at 1e-12.
"""

import argparse
import json
import os
import platform
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

REPO = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(REPO))
sys.path.insert(0, str(REPO / "bench"))

from harness import fly  # noqa: E402
from harness.schedules import PaperSchedule  # noqa: E402

SCHEDULES = {"paper": PaperSchedule(), "trapezoid": PaperSchedule(dive_hold=150, climb_hold=150, ramp=30)}

import scipy_baseline  # noqa: E402
import model_exchange  # noqa: E402

BUILD = REPO / "bench" / "build"
HOUR = 3600.0


def fmi_headers():
    import fmpy
    return str(Path(fmpy.__file__).parent / "c-code")


def compile_driver():
    BUILD.mkdir(parents=True, exist_ok=True)
    exe = BUILD / "c_driver"
    subprocess.run(["cc", "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-D_POSIX_C_SOURCE=200809L",
                    "-I", fmi_headers(), "-I", str(REPO / "build/fmu/sources"), str(REPO / "bench/c_driver.c"),
                    "-o", str(exe), "-ldl", "-lm"], check=True)
    return exe


def build_null_fmu():
    """The glider FMU with a doStep that only advances time: what fmpy's loop costs by itself."""
    folder = BUILD / "null_fmu"
    if folder.exists():
        shutil.rmtree(folder)
    shutil.copytree(REPO / "build/fmu", folder)
    sources = sorted(str(p) for p in (folder / "sources").glob("*.c"))
    subprocess.run(["cc", "-std=c99", "-O3", "-fPIC", "-shared", "-fvisibility=hidden", "-DGLIDER_BENCH_NULL_STEP",
                    "-I", fmi_headers(), "-I", str(folder / "sources"), *sources,
                    "-o", str(folder / "binaries/linux64/Glider.so"), "-lm"], check=True)
    return folder


def c_flight(driver, stop_time=HOUR, step=1.0, tolerance=0.0, repeat=5, trajectory=None, schedule="paper",
             manoeuvre=False):
    command = [str(driver), str(REPO / "build/fmu/binaries/linux64/Glider.so"), "--stop-time", repr(stop_time),
               "--step", repr(step), "--tolerance", repr(tolerance), "--repeat", str(repeat), "--schedule", schedule,
               "--manoeuvre", "on" if manoeuvre else "off"]
    if trajectory:
        command += ["--trajectory", str(trajectory)]
    return json.loads(subprocess.run(command, capture_output=True, text=True, check=True).stdout)


def read_trajectory(path, names=("x", "z")):
    data = np.genfromtxt(path, delimiter=",", names=True)
    return tuple(data[n] for n in names)


def instructions(driver, schedule, manoeuvre=False):
    """Instructions of one 1 h flight at the C level (valgrind's callgrind): steadier than wall time
    on a shared machine. None without valgrind."""
    if not shutil.which("valgrind"):
        return None
    out = BUILD / f"callgrind.{schedule}{'.manoeuvre' if manoeuvre else ''}"
    subprocess.run(["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", str(driver),
                    str(REPO / "build/fmu/binaries/linux64/Glider.so"), "--repeat", "1", "--schedule", schedule,
                    "--manoeuvre", "on" if manoeuvre else "off"], check=True, capture_output=True)
    for line in out.read_text().splitlines():
        if line.startswith(("summary:", "totals:")):
            return int(line.split()[1])
    return None


def reference(schedule_name, stop_time=HOUR, rtol=1e-12):
    schedule = SCHEDULES[schedule_name]
    _, y = scipy_baseline.fly_kinks_located(schedule, stop_time, [t for t, _ in schedule.corners(stop_time)],
                                            rtol=rtol, atol=rtol)
    return y[:, 0], y[:, 1]


def best_time(function, repeat):
    best, result = np.inf, None
    for _ in range(repeat):
        start = time.perf_counter()
        result = function()
        best = min(best, time.perf_counter() - start)
    return best, result


def position_error(x, z, x_ref, z_ref):
    return float(max(np.max(np.abs(x - x_ref)), np.max(np.abs(z - z_ref))))


def machine():
    model = "unknown"
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    compiler = subprocess.run(["cc", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    return dict(cpu=model, cores=os.cpu_count(), python=platform.python_version(), compiler=compiler,
                system=platform.platform())


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--quick", action="store_true", help="fewer repeats and a shorter scaling run (for a smoke test)")
    args = parser.parse_args()
    repeat = 2 if args.quick else 7
    subprocess.run(["bash", str(REPO / "build.sh")], check=True, capture_output=True)
    driver = compile_driver()
    null_fmu = build_null_fmu()
    schedule = PaperSchedule()
    results = dict(machine=machine(), mission="paper saw-tooth, 1 simulated hour, 1 s communication step, "
                                              "default tolerance unless stated")

    # 1. C level, both schedules
    c_level = {}
    for name in SCHEDULES:
        c = c_flight(driver, repeat=repeat * 3, schedule=name)
        c["simulated_seconds_per_wall_second"] = HOUR / c["wall_time"]
        c["ns_per_evaluation"] = 1e9 * c["wall_time"] / c["rhs_evaluations"]
        c["instructions"] = instructions(driver, name)
        c_level[name] = c
    # ... and again with another core busy (a process that only spins), as on a shared machine
    burner = subprocess.Popen([sys.executable, "-c", "while True: pass"])
    try:
        time.sleep(0.2)
        for name in SCHEDULES:
            busy = c_flight(driver, repeat=repeat * 3, schedule=name)
            c_level[name]["busy_wall_time"] = busy["wall_time"]
            c_level[name]["busy_simulated_seconds_per_wall_second"] = HOUR / busy["wall_time"]
    finally:
        burner.kill()
        burner.wait()
    results["c_level"] = c_level
    c = c_level["paper"]

    # 1b. the third dimension: the paper's hour in the plane (the row above) against the manoeuvring hour
    # (the paper schedule with the rudder at +10 deg on the dives and -10 deg on the climbs, the battery
    # rolled to +-0.2 rad with them, both ramping with the ballast, a 0.2 m/s current across the start
    # heading: bench/c_driver.c --manoeuvre on), flown alternately so that a busy spell of the machine
    # hits both
    plane_best, manoeuvre_best, manoeuvre = np.inf, np.inf, None
    for _ in range(3):
        plane_best = min(plane_best, c_flight(driver, repeat=repeat * 3)["wall_time"])
        manoeuvre = c_flight(driver, repeat=repeat, manoeuvre=True)
        manoeuvre_best = min(manoeuvre_best, manoeuvre["wall_time"])
    manoeuvre["wall_time"] = manoeuvre_best
    manoeuvre["simulated_seconds_per_wall_second"] = HOUR / manoeuvre_best
    manoeuvre["instructions"] = instructions(driver, "paper", manoeuvre=True)
    results["three_d"] = dict(
        plane=dict(wall_time=plane_best, simulated_seconds_per_wall_second=HOUR / plane_best,
                   instructions=c["instructions"], integrator_steps=c["integrator_steps"],
                   stiff_steps=c["stiff_steps"], rhs_evaluations=c["rhs_evaluations"]),
        manoeuvre=manoeuvre,
        wall_time_ratio=manoeuvre_best / plane_best,
        instruction_ratio=(manoeuvre["instructions"] / c["instructions"]
                           if manoeuvre["instructions"] and c["instructions"] else None),
        readme_2d=dict(instructions=19.9e6, simulated_seconds_per_wall_second=2.24e6))

    # 1c. the manoeuvring hour's work-precision: no independent reference integrates the 3-D model, so
    # against the FMU's own flight at 1e-12 (checked against its 1e-11 flight), in x, y and z
    path = BUILD / "trajectory.csv"
    manoeuvre_ref = {}
    for tolerance in (1e-12, 1e-11):
        c_flight(driver, tolerance=tolerance, repeat=1, trajectory=path, manoeuvre=True)
        manoeuvre_ref[tolerance] = np.column_stack(read_trajectory(path, ("x", "y", "z")))
    manoeuvre_rows = []
    for tolerance in [10.0 ** -k for k in range(4, 11)]:
        run = c_flight(driver, tolerance=tolerance, repeat=repeat, trajectory=path, manoeuvre=True)
        track = np.column_stack(read_trajectory(path, ("x", "y", "z")))
        manoeuvre_rows.append(dict(tolerance=tolerance, max_position_error=float(np.max(np.abs(track - manoeuvre_ref[1e-12]))),
                                   wall_time=run["wall_time"], rhs_evaluations=run["rhs_evaluations"],
                                   integrator_steps=run["integrator_steps"], stiff_steps=run["stiff_steps"]))
    results["three_d"]["work_precision"] = manoeuvre_rows
    results["three_d"]["reference_accuracy"] = float(np.max(np.abs(manoeuvre_ref[1e-11] - manoeuvre_ref[1e-12])))

    # 2. fmpy level: the harness's loop (every output read at every step), real and null FMU
    fmpy_rows = []
    for step in (0.1, 1.0, 10.0):
        # real and null flights alternate, so that a busy spell on the machine hits both alike
        real, null, flight = np.inf, np.inf, None
        for _ in range(max(1, repeat - 2)):
            seconds, flight = best_time(lambda: fly(schedule, HOUR, step), 1)
            real = min(real, seconds)
            null = min(null, best_time(lambda: fly(schedule, HOUR, step, fmu=null_fmu), 1)[0])
        c_step = c_flight(driver, step=step, repeat=repeat)
        fmpy_rows.append(dict(step=step, fmpy_wall_time=real, null_fmu_wall_time=null,
                              fmu_share=max(0.0, (real - null) / real), c_level_wall_time=c_step["wall_time"],
                              x_end=float(flight["x"][-1]), z_end=float(flight["z"][-1])))
    results["fmpy_level"] = fmpy_rows
    fmpy_1s = next(r for r in fmpy_rows if r["step"] == 1.0)

    # 4. work-precision (C level) of both schedules against their independent references
    refs, reference_accuracy = {}, {}
    for name in SCHEDULES:
        refs[name] = reference(name)
        x_check, z_check = reference(name, rtol=1e-11)
        reference_accuracy[name] = position_error(x_check, z_check, *refs[name])  # 1e-11 against 1e-12
    results["reference_accuracy"] = reference_accuracy
    x_ref, z_ref = refs["paper"]
    work_precision = []
    for tolerance in [10.0 ** -k for k in range(4, 13)]:
        row = dict(tolerance=tolerance)
        for name in SCHEDULES:
            path = BUILD / "trajectory.csv"
            run = c_flight(driver, tolerance=tolerance, repeat=repeat, trajectory=path, schedule=name)
            x, z = read_trajectory(path)
            row[name] = dict(max_position_error=position_error(x, z, *refs[name]),
                             error_over_1000_s=position_error(x[:1001], z[:1001], refs[name][0][:1001],
                                                              refs[name][1][:1001]),
                             wall_time=run["wall_time"], rhs_evaluations=run["rhs_evaluations"])
        work_precision.append(row)
    results["work_precision"] = work_precision
    from harness.fmu import parameter_defaults
    default_tolerance = parameter_defaults()["tolerance"]
    default_row = min(work_precision, key=lambda w: abs(np.log(w["tolerance"] / default_tolerance)))
    default = default_row["paper"]

    # 3. SciPy baseline at equal accuracy: the loosest rtol whose error is no larger than ours
    baseline = []
    t_out = np.arange(0.0, HOUR + 0.5, 1.0)
    for method in ("DOP853", "RK45"):
        chosen = None
        for rtol in [10.0 ** -(k / 2) for k in range(8, 25)]:
            seconds, sol = best_time(lambda: scipy_baseline.fly(schedule, HOUR, method=method, rtol=rtol,
                                                                atol=rtol, output_step=1.0), 1)
            error = position_error(sol.y[0], sol.y[1], x_ref, z_ref)
            chosen = dict(method=method, rtol=rtol, max_position_error=error, wall_time=seconds, rhs_evaluations=int(sol.nfev))
            if error <= default["max_position_error"]:
                break
        seconds, _ = best_time(lambda: scipy_baseline.fly(schedule, HOUR, method=method, rtol=chosen["rtol"],
                                                          atol=chosen["rtol"], output_step=1.0), max(1, repeat // 3))
        chosen["wall_time"] = seconds
        chosen["ratio_to_fmpy_1s"] = seconds / fmpy_1s["fmpy_wall_time"]
        chosen["equal_accuracy"] = chosen["max_position_error"] <= default["max_position_error"]
        baseline.append(chosen)
    assert len(t_out) == len(x_ref)
    results["scipy_baseline"] = baseline

    # 5. scaling: separate processes, so that the peak memory is each mission's own
    scaling = []
    for hours in ((1, 10) if args.quick else (1, 10, 100)):
        run = c_flight(driver, stop_time=hours * HOUR, repeat=1 if hours > 1 else repeat)
        scaling.append(dict(hours=hours, wall_time=run["wall_time"], max_rss_kib=run["max_rss_kib"],
                            wall_time_per_hour=run["wall_time"] / hours))
    results["scaling"] = scaling

    # 6. model exchange in fmpy (and fmusim, given FMUSIM) against co-simulation: accuracy and cost
    results["model_exchange"] = model_exchange.measure(os.environ.get("FMUSIM"), quick=args.quick)
    me_fmpy = [a for a in results["model_exchange"]["accuracy"] if a["master"] == "fmpy"]

    results["targets"] = dict(
        **{"c_level_1.2e6_simulated_seconds_per_second_paper":
           c_level["paper"]["simulated_seconds_per_wall_second"] >= 1.2e6,
           "c_level_1.2e6_simulated_seconds_per_second_trapezoid":
           c_level["trapezoid"]["simulated_seconds_per_wall_second"] >= 1.2e6,
           "c_level_1.2e6_simulated_seconds_per_second_both_with_another_core_busy":
           all(c_level[n]["busy_simulated_seconds_per_wall_second"] >= 1.2e6 for n in SCHEDULES)},
        trapezoid_error_over_1000_s_below_1e_6_m=default_row["trapezoid"]["error_over_1000_s"] <= 1e-6,
        fmu_at_most_a_quarter_of_fmpy_run_at_1s=fmpy_1s["fmu_share"] <= 0.25,
        fmpy_20x_faster_than_scipy=all(b["ratio_to_fmpy_1s"] >= 20 for b in baseline),
        default_tolerance_error_below_1e_6_m=default["max_position_error"] < 1e-6,
        manoeuvring_hour_at_most_twice_the_plane_hour=results["three_d"]["wall_time_ratio"] <= 2.0 and
        (results["three_d"]["instruction_ratio"] or 0.0) <= 2.0,
        manoeuvring_hour_above_1e6_simulated_seconds_per_second=
        results["three_d"]["manoeuvre"]["simulated_seconds_per_wall_second"] >= 1e6,
        manoeuvring_hour_error_below_1e_6_m_at_the_default_tolerance=min(
            results["three_d"]["work_precision"],
            key=lambda w: abs(np.log(w["tolerance"] / default_tolerance)))["max_position_error"] < 1e-6,
        model_exchange_in_fmpy_within_10_rtol_distance_on_every_mission_fmi_2_and_3=all(
            a["error"] is not None and a["error"] <= a["target"] for a in me_fmpy),
    )
    (REPO / "bench" / "results.json").write_text(json.dumps(results, indent=2) + "\n")
    print(markdown(results))


def markdown(r):
    m, cl = r["machine"], r["c_level"]
    lines = [f"Measured on {m['cpu']} ({m['cores']} cores), {m['compiler']}, Python {m['python']}.", "",
             "| C level (FMI 2.0 API, no Python), 1 h | paper saw-tooth | saturating trapezoid |", "|---|---|---|"]

    def row(label, fmt):
        lines.append(f"| {label} | " + " | ".join(fmt(cl[n]) for n in ("paper", "trapezoid")) + " |")

    row("wall time for 1 h", lambda c: f"{c['wall_time'] * 1e3:.2f} ms")
    row("simulated seconds per wall second", lambda c: f"{c['simulated_seconds_per_wall_second']:.3g}")
    row("the same with another core busy", lambda c: f"{c['busy_simulated_seconds_per_wall_second']:.3g}")
    row("instructions (callgrind)", lambda c: f"{c['instructions'] / 1e6:.1f} M" if c["instructions"] else "n/a")
    row("integrator steps (of them Rosenbrock)", lambda c: f"{c['integrator_steps']:.0f} ({c['stiff_steps']:.0f})")
    row("right-hand-side evaluations", lambda c: f"{c['rhs_evaluations']:.0f}")
    row("ns per evaluation (whole run / evaluations)", lambda c: f"{c['ns_per_evaluation']:.0f}")
    t3 = r["three_d"]
    lines += ["", "| C level, 1 h, 3-D FMU | the paper's hour in the plane | manoeuvring hour | ratio | 2-D FMU (README) |",
              "|---|---|---|---|---|"]
    p3, m3 = t3["plane"], t3["manoeuvre"]
    million = lambda v: f"{v / 1e6:.1f} M" if v else "n/a"
    lines.append(f"| wall time | {p3['wall_time'] * 1e3:.2f} ms | {m3['wall_time'] * 1e3:.2f} ms "
                 f"| {t3['wall_time_ratio']:.2f} | |")
    lines.append(f"| simulated seconds per wall second | {p3['simulated_seconds_per_wall_second']:.3g} "
                 f"| {m3['simulated_seconds_per_wall_second']:.3g} | | {t3['readme_2d']['simulated_seconds_per_wall_second']:.3g} |")
    ratio = f"{t3['instruction_ratio']:.2f}" if t3["instruction_ratio"] else "n/a"
    lines.append(f"| instructions (callgrind) | {million(p3['instructions'])} | {million(m3['instructions'])} | {ratio} "
                 f"| {million(t3['readme_2d']['instructions'])} |")
    lines.append(f"| integrator steps (of them Rosenbrock) | {p3['integrator_steps']:.0f} ({p3['stiff_steps']:.0f}) "
                 f"| {m3['integrator_steps']:.0f} ({m3['stiff_steps']:.0f}) | | 3164 (441) |")
    lines.append(f"| right-hand-side evaluations | {p3['rhs_evaluations']:.0f} | {m3['rhs_evaluations']:.0f} | | 19241 |")
    lines += ["", f"The manoeuvring hour's position error (x, y, z) against the FMU's own flight at 1e-12 (which its 1e-11 "
                  f"flight agrees with to {t3['reference_accuracy']:.1e} m):", "",
              "| tolerance | error | error ÷ tolerance | integrator steps (of them Rosenbrock) | evaluations | wall time |",
              "|---|---|---|---|---|---|"]
    for w in t3["work_precision"]:
        lines.append(f"| {w['tolerance']:.0e} | {w['max_position_error']:.2e} m | {w['max_position_error'] / w['tolerance']:.2f} "
                     f"| {w['integrator_steps']:.0f} ({w['stiff_steps']:.0f}) | {w['rhs_evaluations']:.0f} | {w['wall_time'] * 1e3:.2f} ms |")
    lines += ["", "| communication step | fmpy run (harness loop) | same loop, null FMU | FMU's share | C level |",
              "|---|---|---|---|---|"]
    for row_ in r["fmpy_level"]:
        lines.append(f"| {row_['step']:g} s | {row_['fmpy_wall_time'] * 1e3:.1f} ms | {row_['null_fmu_wall_time'] * 1e3:.1f} ms "
                     f"| {row_['fmu_share']:.1%} | {row_['c_level_wall_time'] * 1e3:.2f} ms |")
    lines += ["", "| SciPy baseline (numpy + solve_ivp) | rtol = atol | position error | evaluations | wall time | ÷ fmpy run at 1 s |",
              "|---|---|---|---|---|---|"]
    for b in r["scipy_baseline"]:
        lines.append(f"| {b['method']} | {b['rtol']:.1e} | {b['max_position_error']:.2e} m | {b['rhs_evaluations']} "
                     f"| {b['wall_time']:.2f} s | {b['ratio_to_fmpy_1s']:.0f}× |")
    acc = r["reference_accuracy"]
    lines += ["", f"Position errors over 1 h (and, for the trapezoid, its first 1000 s) against the references "
                  f"(which agree with their own 1e-11 runs to {acc['paper']:.1e} m and {acc['trapezoid']:.1e} m):", "",
              "| tolerance | paper: error | evaluations | wall time | trapezoid: error | over 1000 s | evaluations | wall time |",
              "|---|---|---|---|---|---|---|---|"]
    for w in r["work_precision"]:
        p, t = w["paper"], w["trapezoid"]
        lines.append(f"| {w['tolerance']:.0e} | {p['max_position_error']:.2e} m | {p['rhs_evaluations']:.0f} "
                     f"| {p['wall_time'] * 1e3:.2f} ms | {t['max_position_error']:.2e} m | {t['error_over_1000_s']:.2e} m "
                     f"| {t['rhs_evaluations']:.0f} | {t['wall_time'] * 1e3:.2f} ms |")
    lines += ["", "| mission | C-level wall time | per simulated hour | peak memory |", "|---|---|---|---|"]
    for s in r["scaling"]:
        lines.append(f"| {s['hours']} h | {s['wall_time'] * 1e3:.1f} ms | {s['wall_time_per_hour'] * 1e3:.2f} ms "
                     f"| {s['max_rss_kib'] / 1024:.1f} MiB |")
    lines += ["", model_exchange.markdown(r["model_exchange"])]
    lines += ["", "| target | met |", "|---|---|"]
    for name, met in r["targets"].items():
        lines.append(f"| {name.replace('_', ' ')} | {'yes' if met else 'no'} |")
    return "\n".join(lines)


if __name__ == "__main__":
    main()
