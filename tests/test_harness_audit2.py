"""The harness never lies, second audit (issue 21): each case that went wrong, and the shared mechanism that
now answers it (trim's roots and their stability, summaries from the flight, output folders that keep what
is the user's, one number parser, the FMU's verdict before flying, signals, Dask started when it pays)."""

import json
import math
import os
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

import numpy as np
import pytest

from conftest import REPO, harness, one_line_error
from harness import checks, cli, fly, results as results_io, sweep
from harness.output import MARKER, PARTIAL_MARKER
from harness.trim import steady_glide, trim
from harness.validate import number, parse_number


def constant(mass):
    return lambda t, outputs: mass


@pytest.fixture(scope="module")
def paper_folder(fmu, tmp_path_factory):
    out = tmp_path_factory.mktemp("paper") / "out"
    assert cli.main(["fly", "--output-dir", str(out), "--no-progress"]) == 0
    return out


# ---- 1-3. trim: every root with its stability, the water's density, linearized under water

def test_trim_answers_with_the_stable_upright_root_the_flight_settles_into(fmu):
    found = trim(1.0)
    kinds = sorted((g.upside_down, s.stable) for g, s in found.roots)
    assert kinds == [(False, True), (True, False)]  # upright and stable; upside down, unstable (and gentler)
    glide = found.glide
    assert not glide.upside_down and glide.alpha == pytest.approx(math.radians(-19.495), abs=1e-4)
    # flown at 1e-8, so that what is left is the settling, not the integrator's error (1.3e-6 rad at 1e-6)
    flight = fly(constant(1.0), 6000, 10.0, params={"tolerance": 1e-8}, fmu=fmu)
    assert flight["speed"][-1] == pytest.approx(glide.speed, rel=1e-6)  # 0.095185 m/s
    assert math.remainder(flight["theta"][-1] - glide.theta, 2 * math.pi) == pytest.approx(0, abs=1e-7)
    run = harness("trim", "--ballast-mass", 1.0)
    assert run.returncode == 0 and run.stdout.startswith("stable steady climb at ballast_mass = 1 kg:"), run.stdout
    assert "UNSTABLE climb, upside down" in run.stdout  # the other root, said with its stability


def test_a_heavy_battery_forward_checks_on_every_climb(fmu):
    run = harness("check", "--no-golden", "--param", "battery_mass=9", "--param", "battery_position=0.01",
                  "--stop-time", 1000)
    assert run.returncode == 0, run.stdout
    assert harness("trim", "--ballast-mass", 0.56, "--param", "battery_mass=9", "--param",
                   "battery_position=0.01").stdout.startswith("stable steady climb at")


def test_trim_flies_in_the_water_density_offsets(fmu):
    offset, denser = steady_glide(2.2, {"density_offset": 2.0}), steady_glide(2.2, {"rho": 1025.6})
    assert offset.speed == pytest.approx(denser.speed, rel=1e-12) and offset.speed != steady_glide(2.2).speed
    assert harness("check", "--param", "density_offset=2", "--stop-time", 1000, "--no-golden").returncode == 0


def test_trim_linearizes_a_glide_under_water_and_says_where(fmu):
    at_surface, deep = trim(1.2, {"surface_z": 0.0}), trim(1.2, {"surface_z": 0.0, "z0": 20.0})
    assert at_surface.depth == pytest.approx(0.2) and deep.depth == 20.0
    for (_, near), (_, far) in zip(at_surface.roots, deep.roots):
        assert np.allclose(near.eigenvalues, far.eigenvalues, atol=1e-8)  # not the waterline's
    assert "linearized at     z = 0.2 m, under water" in harness("trim", "--ballast-mass", 1.2, "--param",
                                                                   "surface_z=0").stdout


# ---- 5, 6. summaries from the flight, whatever --step; the golden result at common times

def test_the_summary_and_check_do_not_depend_on_the_step(fmu, paper_folder, tmp_path):
    coarse = tmp_path / "coarse"
    assert cli.main(["fly", "--step", "100", "--stop-time", "2000", "--output-dir", str(coarse), "--no-progress"]) == 0
    fine, summary = (json.loads((folder / "summary.json").read_text()) for folder in (paper_folder, coarse))
    assert [g["start"] for g in summary["glides"]] == [g["start"] for g in fine["glides"]]
    assert summary["glides"][0]["depth_change"] == pytest.approx(16.847, abs=1e-3)  # not 10.447, the 100 s grid's
    for a, b in zip(summary["glides"], fine["glides"]):
        assert a["depth_change"] == pytest.approx(b["depth_change"], abs=1e-6)
    assert summary["totals"]["min_depth"] == pytest.approx(fine["totals"]["min_depth"], abs=1e-6)
    run = harness("check", coarse, "--no-golden")
    assert run.returncode == 0 and "every 1 s; results.csv holds every 100 s" in run.stdout, run.stdout


def test_the_summary_grid_does_not_change_a_closed_loop_flight(fmu):
    from harness.schedules import DepthSchedule
    runs = []
    for every in (None, 1.0):
        mission = DepthSchedule(25, 5, 1)
        runs.append(fly(mission, 20000, 10.0, fmu=fmu, stop_when=mission.done, summary_every=every))
    alone, (rows, flown) = runs
    assert np.array_equal(alone["ballast_mass"], rows["ballast_mass"])  # the controller sampled at 10 s in both
    assert np.max(np.abs(alone["z"] - rows["z"])) < 1e-6
    assert np.all(np.diff(flown["time"])[:-1] == 1.0) and flown["time"][-1] == rows["time"][-1]


def test_the_golden_comparison_is_at_the_times_both_hold(fmu, tmp_path):
    out = tmp_path / "seven"
    assert cli.main(["fly", "--step", "7", "--stop-time", "2002", "--output-dir", str(out), "--no-progress"]) == 0
    run = harness("check", out, "--golden", "tests/data/golden_paper.csv")
    assert run.returncode == 0 and "PASS  matches the golden result: 286 samples" in run.stdout, run.stdout
    golden = results_io.read_csv(cli.GOLDEN)
    golden["z"][700] += 0.01  # a time both hold
    golden["x"][701] += 0.01  # a time the 7 s results do not hold: not compared, not interpolated
    perturbed = tmp_path / "golden.csv"
    results_io.write_csv(perturbed, golden)
    run = harness("check", out, "--golden", perturbed)
    assert run.returncode == 1 and "FAIL  matches the golden result: z off by 0.01" in run.stdout
    assert "x off" not in run.stdout
    golden["time"] += 0.5  # no time in common
    results_io.write_csv(perturbed, golden)
    one_line_error(harness("check", out, "--golden", perturbed), 2, "have 0 in common")


# ---- 7, 9, 10, 11. output folders: through links, never the user's files, mount points, signals

def test_an_output_folder_behind_a_link_is_written_through_it(fmu, tmp_path):
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "real")
    for _ in range(2):  # new, then replaced
        assert cli.main(["fly", "--stop-time", "100", "--output-dir", str(tmp_path / "link"), "--no-progress"]) == 0
    assert (tmp_path / "link").is_symlink() and (tmp_path / "real" / "results.csv").is_file()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link", "real"]


@pytest.mark.parametrize("damage,words", [
    (lambda folder: (folder / MARKER).unlink(), "holds files the harness did not write (angle_of_attack.png"),
    (lambda folder: (folder / "notes.txt").write_text("mine"), "holds files the harness did not write (notes.txt)"),
    (lambda folder: (folder / "summary.json").write_text("{}"), "changed since the harness wrote them (summary.json)"),
])
def test_a_folder_with_files_of_the_users_is_not_replaced(fmu, paper_folder, tmp_path, damage, words):
    folder = tmp_path / "out"
    shutil.copytree(paper_folder, folder)  # as written: the same sizes and times
    damage(folder)
    before = {p.name: p.read_bytes() for p in folder.iterdir()}
    one_line_error(harness("fly", "--stop-time", 10, "--output-dir", folder), 2, words)
    assert {p.name: p.read_bytes() for p in folder.iterdir()} == before


def test_a_users_results_csv_alone_is_not_replaced(fmu, tmp_path):
    (tmp_path / "results.csv").write_text("my own\n")
    one_line_error(harness("fly", "--stop-time", 10, "--output-dir", tmp_path), 2,
                   "holds files the harness did not write (results.csv)")
    assert (tmp_path / "results.csv").read_text() == "my own\n"


def test_a_mount_point_is_refused_before_flying(fmu, tmp_path, monkeypatch, capsys):
    target = tmp_path / "mounted"
    target.mkdir()
    real = os.path.ismount
    monkeypatch.setattr(os.path, "ismount", lambda path: str(path) == str(target) or real(path))
    monkeypatch.setattr(cli, "fly", lambda *a, **k: pytest.fail("flew before checking the place"))
    assert cli.main(["fly", "--output-dir", str(target)]) == 2
    assert "is a mount point" in capsys.readouterr().err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mounted"]  # no .old-, no .partial-


def test_sigterm_cleans_up_as_ctrl_c_does(fmu, tmp_path):
    out = tmp_path / "out"
    process = subprocess.Popen([sys.executable, "-m", "harness", "fly", "--stop-time", "1000000", "--no-progress",
                                "--output-dir", str(out)], cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                               text=True)
    deadline = time.time() + 60
    while not list(tmp_path.glob(".out.partial-*")) and time.time() < deadline:
        time.sleep(0.05)
    time.sleep(0.5)  # flying
    process.send_signal(signal.SIGTERM)
    stdout, stderr = process.communicate(timeout=60)
    assert process.returncode == 143 and stderr == "harness fly: terminated (SIGTERM); nothing was written\n"
    assert list(tmp_path.iterdir()) == []


def test_a_signal_between_the_renames_of_a_commit_waits_for_the_second(fmu, paper_folder, tmp_path, monkeypatch,
                                                                        capsys):
    out = tmp_path / "out"
    shutil.copytree(paper_folder, out)
    real = os.rename
    renames = []

    def interrupted_rename(source, target):
        real(source, target)
        renames.append(target)
        if len(renames) == 1:  # the old folder moved aside, the new one not yet in place
            os.kill(os.getpid(), signal.SIGINT)
    monkeypatch.setattr(os, "rename", interrupted_rename)
    assert cli.main(["fly", "--stop-time", "100", "--output-dir", str(out), "--no-progress"]) == 130
    assert f"interrupted; {out} was written whole before" in capsys.readouterr().err
    assert len(results_io.read_csv(out / "results.csv")) == 101  # the new folder, in place
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


def test_partial_folders_of_killed_runs_are_removed_and_no_others(fmu, tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True, text=True)
    folders = {}
    for name, owner in (("dead", int(dead.stdout)), ("alive", os.getpid()), ("foreign", None)):
        folders[name] = tmp_path / f".out.partial-{name}"
        folders[name].mkdir()
        if owner is not None:
            (folders[name] / PARTIAL_MARKER).write_text(json.dumps({"pid": owner, "host": socket.gethostname()}))
    assert cli.main(["fly", "--stop-time", "10", "--output-dir", str(tmp_path / "out"), "--no-progress"]) == 0
    assert not folders["dead"].exists() and folders["alive"].exists() and folders["foreign"].exists()


# ---- 12, 18, 31. Dask: schedulers that do not answer, quiet interrupts, a cluster only when it pays

def test_a_scheduler_address_where_something_else_listens_fails_within_the_limit(fmu, tmp_path, monkeypatch, capsys):
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen()
    accepted = []
    threading.Thread(target=lambda: accepted.append(server.accept()), daemon=True).start()  # accepts, never answers
    monkeypatch.setattr(sweep, "CONNECT_TIMEOUT", 1.0)
    status = []
    address = f"tcp://127.0.0.1:{server.getsockname()[1]}"
    runner = threading.Thread(target=lambda: status.append(cli.main(
        ["sweep", "--vary", "heavy=2:2.2", "--samples", "1", "--scheduler", address, "--output-dir",
         str(tmp_path / "out")])), daemon=True)
    runner.start()
    runner.join(30)
    server.close()
    assert status == [1], "the sweep waited on a scheduler that never answers"
    err = capsys.readouterr().err
    assert f"cannot reach the Dask scheduler at {address} within 1 s" in err and len(err.splitlines()) == 1
    assert not (tmp_path / "out").exists()


def test_a_sweep_interrupted_before_any_mission_writes_nothing(fmu, tmp_path, monkeypatch, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(sweep, "run_sample", interrupted)
    assert cli.main(["sweep", "--vary", "heavy=2:2.2", "--samples", "4", "--output-dir", str(tmp_path / "out")]) == 130
    assert capsys.readouterr().err.strip().endswith("interrupted; nothing was written")
    assert list(tmp_path.iterdir()) == []


def test_a_cluster_starts_only_when_the_missions_pay_for_it(fmu, monkeypatch):
    used = []
    monkeypatch.setattr(sweep, "_run_on_dask", lambda todo, scheduler, workers, rows, counter, mission:
                        used.append((len(todo), workers)))
    monkeypatch.setattr(sweep, "free_cores", lambda: 2.0)
    monkeypatch.setattr(sweep, "cores", lambda: 2)
    samples = [{"heavy": 2.0 + 0.01 * i} for i in range(4)]
    plan = sweep.Plan()
    rows = sweep.run_sweep(samples, progress=False, plan=plan, cycles=1)
    assert used == [] and len(rows) == 4 and plan.where.startswith("flown here, one after another")
    monkeypatch.setattr(sweep, "CLUSTER_OVERHEAD", 0.0)  # a cluster that costs nothing always pays
    sweep.run_sweep(samples, progress=False, plan=plan, cycles=1)
    assert used == [(2, 2)] and "local Dask cluster of 2 workers (2 here first" in plan.where


def test_more_workers_than_cores_are_refused(fmu, tmp_path):
    one_line_error(harness("sweep", "--vary", "heavy=2:2.2", "--workers", sweep.cores() + 1, "--output-dir",
                           tmp_path / "out"), 2, f"more than the {sweep.cores()} cores")


def test_ctrl_c_of_a_sweep_on_a_local_cluster_is_one_line(fmu, tmp_path):
    out = tmp_path / "out"
    # a terminal's Ctrl-C goes to the whole process group, workers included; SIGINT at its default, as in a shell
    process = subprocess.Popen([sys.executable, "-m", "harness", "sweep", "--vary", "heavy=2:2.2", "--samples", "400",
                                "--cycles", "4", "--workers", "2", "--no-progress", "--output-dir", str(out)],
                               cwd=REPO, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                               start_new_session=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    time.sleep(8)
    os.killpg(process.pid, signal.SIGINT)
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == 130, stderr
    assert len(stderr.splitlines()) == 1 and "Traceback" not in stderr, stderr
    assert stderr.startswith("interrupted: ") or stderr.endswith("interrupted; nothing was written\n")


# ---- 13, 14, 16, 17. no tracebacks: overflows, damaged folders, FMUs without a binary, Ctrl-C while starting

@pytest.mark.parametrize("args,env,words", [
    (["--stop-time", "1e308", "--step", "1e-10"], {}, ["infinitely many communication steps"]),
    ([], {"HARNESS_MAX_STEPS": "inf"}, ["HARNESS_MAX_STEPS='inf' is not a positive whole number"]),
    ([], {"GLIDER_FMU": ""}, ["GLIDER_FMU is set but empty"]),
])
def test_overflows_and_empty_settings_are_one_line(fmu, tmp_path, args, env, words):
    one_line_error(harness("fly", *args, "--output-dir", tmp_path / "out", env={**os.environ, **env}), 2, *words)


def test_an_fmu_without_a_binary_for_this_machine_says_what_it_is(fmu, tmp_path):
    import zipfile
    stripped = tmp_path / "windows-only.fmu"
    with zipfile.ZipFile(fmu) as source, zipfile.ZipFile(stripped, "w") as target:
        for item in source.infolist():
            if not item.filename.startswith("binaries/linux64/"):
                target.writestr(item, source.read(item))
    one_line_error(harness("fly", "--fmu", stripped, "--output-dir", tmp_path / "out"), 2,
                   "is an FMI 2.0 FMU (Glider) with binaries for win64 only", "give --fmu build/Glider.fmu")


@pytest.mark.parametrize("damage,words", [
    (("results.csv", "rows:2"), ["results.csv has 1 row(s)"]),
    (("results.csv", b""), ["results.csv is empty"]),
    (("results.csv", "rows:3"), ["they are not one flight"]),
    (("summary.json", {"K_D0": "abc"}), ["params K_D0 are not numbers"]),
    (("summary.json", [1, 2]), ["does not describe a flight"]),
    (("summary.json", "glides"), ["is not a summary fly wrote: glide 0"]),
])
def test_a_damaged_results_folder_is_named(paper_folder, tmp_path, damage, words):
    folder = tmp_path / "copy"
    shutil.copytree(paper_folder, folder)
    name, content = damage
    if isinstance(content, str) and content.startswith("rows:"):
        lines = (paper_folder / name).read_text().splitlines(keepends=True)
        content = "".join(lines[:int(content[5:])]).encode()
    elif not isinstance(content, bytes):
        summary = json.loads((paper_folder / name).read_text())
        if content == "glides":
            summary["glides"][0]["steady"]["speed"] = "fast"
        else:
            summary["flight"]["params"] = content
        content = json.dumps(summary).encode()
    (folder / name).write_bytes(content)
    one_line_error(harness("check", folder), 2, *words)


def test_check_of_a_folder_that_does_not_exist_says_so(tmp_path):
    one_line_error(harness("check", tmp_path / "nonexistent"), 2, "nonexistent does not exist")


HOOK = """
import builtins, importlib, sys
target = sys.argv.pop()  # the module whose import a Ctrl-C interrupts
real_import, real_import_module = builtins.__import__, importlib.import_module
def hook(name, *args, **kwargs):
    if name.split(".")[0] == target:
        raise KeyboardInterrupt
    return real_import(name, *args, **kwargs)
def module_hook(name, *args, **kwargs):
    if name == target:
        raise KeyboardInterrupt
    return real_import_module(name, *args, **kwargs)
builtins.__import__, importlib.import_module = hook, module_hook
sys.argv[0] = "harness"
import runpy
runpy.run_module("harness", run_name="__main__", alter_sys=True)
"""


@pytest.mark.parametrize("module,message", [
    ("numpy", "harness: interrupted while starting; nothing was written"),  # while harness.cli loads
    ("harness.replay_cli", "harness: interrupted; nothing was written"),  # while the parser is built
    ("fmpy", "harness fly: interrupted; nothing was written"),  # while the flight's modules load
])
def test_ctrl_c_while_the_harness_starts_is_one_line(tmp_path, module, message):
    run = subprocess.run([sys.executable, "-c", HOOK, "fly", "--output-dir", str(tmp_path / "out"), module],
                         cwd=REPO, capture_output=True, text=True, timeout=60)
    assert run.returncode == 130 and run.stderr == message + "\n", run.stderr
    assert not (tmp_path / "out").exists()


def test_help_loads_no_numerical_library():
    run = subprocess.run([sys.executable, "-c", "import sys; from harness import cli; cli.build_parser(); "
                          "print(sorted({m.split('.')[0] for m in sys.modules} & {'scipy', 'fmpy', 'matplotlib', "
                          "'dask', 'distributed', 'tqdm'}))"], cwd=REPO, capture_output=True, text=True, timeout=60)
    assert run.stdout.strip() == "[]", run.stdout + run.stderr


# ---- 19-25. nonsense refused: a schedule in milliseconds, numbers, bounds, options that do nothing

def test_a_schedule_in_milliseconds_is_refused_with_the_unit(fmu, tmp_path):
    schedule = tmp_path / "ms.csv"
    schedule.write_text("time,ballast_mass\n0,2.2\n140000,2.2\n190000,0.56\n300000,0.56\n")
    one_line_error(harness("fly", "--schedule-csv", schedule, "--no-progress", "--output-dir", tmp_path / "out"), 1,
                   "deeper than any ocean (11 km)", "times in seconds? In milliseconds")
    assert not (tmp_path / "out").exists()


def test_only_plain_decimal_numbers_are_numbers(fmu, tmp_path):
    for text in ("1_000e-3", "١٠٠", "0x10", "inf", "nan", "1e999", "", "+-1"):
        with pytest.raises(ValueError):
            parse_number(text)
    assert [parse_number(t) for t in ("12", "-0.5", "1e-3", ".5", "5.", " 7 ")] == [12, -0.5, 1e-3, 0.5, 5, 7]
    schedule = tmp_path / "underscore.csv"
    schedule.write_text("time,ballast_mass\n0,1_000e-3\n100,1\n")
    for args in (["--schedule-csv", schedule], ["--step", "1_0"], ["--stop-time", "١٠٠"]):
        run = harness("fly", *args, "--output-dir", tmp_path / "out")
        assert run.returncode == 2 and "Traceback" not in run.stderr, run.stderr
    one_line_error(harness("sweep", "--vary", "K_D0=0:١", "--output-dir", tmp_path / "out"), 2, "is not LOW:HIGH")


@pytest.mark.parametrize("args,words", [
    (["--param", "battery_position=1e3"], ["battery_position=1000 is outside its range [-0.5, 0.5]"]),
    (["--param", "density_offset=-1023"], ["density_offset=-1023 is outside its range [-250, 250]"]),
    (["--dive-hold", "1e308", "--climb-hold", "1e308"], ["finite period", "= inf s"]),
    (["--stop", "100"], ["unrecognized arguments: --stop 100"]),
    (["--params", "DUPLICATE"], ["K_D0 is given more than once"]),
    (["--scenario", "depth", "--step", "7"], ["the depth mission's cap of 20000 s (--stop-time's default) is not a "
                                              "whole number of --step 7 s"]),
    (["--schedule-csv", "UNEVEN"], ["last row, at 100.5 s (--stop-time's default) is not a whole number"]),
    (["--schedule-csv", "EMPTY", "--param", "tank_capacity=0"], ["the FMU refuses the parameters",
                                                                 "tank_capacity must be positive"]),
])
def test_nonsense_is_refused_before_flying(fmu, tmp_path, args, words):
    files = {"DUPLICATE": ('{"K_D0": 7, "K_D0": 8}', "p.json"), "UNEVEN": ("time,ballast_mass\n0,2.2\n100.5,2.2\n",
                                                                            "u.csv"),
             "EMPTY": ("time,ballast_mass\n0,0\n100,0\n", "e.csv")}
    for i, a in enumerate(args):
        if a in files:
            (tmp_path / files[a][1]).write_text(files[a][0])
            args[i] = tmp_path / files[a][1]
    one_line_error(harness("fly", *args, "--output-dir", tmp_path / "out"), 2, *words)
    assert not (tmp_path / "out").exists()


def test_param_and_params_take_the_same_names(fmu, tmp_path):
    params = tmp_path / "battery.json"
    params.write_text('{"battery_position": 0.01, "battery_mass": 9}')
    via_file = harness("trim", "--ballast-mass", 2.2, "--params", params)
    via_options = harness("trim", "--ballast-mass", 2.2, "--param", "battery_position=0.01", "--param", "battery_mass=9")
    assert via_file.returncode == 0 and via_file.stdout == via_options.stdout


@pytest.mark.parametrize("args,words", [
    (["--vary", "K_D0=+--20%"], ["'+--20%' is not LOW:HIGH or +-P%"]),
    (["--vary", "heavy=2:2.2", "--scheduler", ""], ["--scheduler '': give a scheduler's address"]),
])
def test_sweep_nonsense_is_refused(fmu, tmp_path, args, words):
    one_line_error(harness("sweep", *args, "--output-dir", tmp_path / "out"), 2, *words)


def test_numbers_in_messages_read_back_as_given(fmu):
    assert [number(v) for v in (2.5000001, -0.0, 3.0, 1e-300, 2.2)] == ["2.5000001", "0", "3", "1e-300", "2.2"]
    one_line_error(harness("trim", "--ballast-mass", "2.5000001"), 2, "ballast_mass 2.5000001 kg is outside [0, "
                                                                      "tank_capacity = 2.5 kg]")
    assert harness("trim", "--ballast-mass", "-0.0").stdout.startswith("stable steady climb at ballast_mass = 0 kg:")


def test_a_failed_check_says_what_it_found():
    glides = [dict(kind="dive", start=0.0, checked=True, depth_change=5.0), dict(kind="climb", start=300.0,
                                                                                 checked=True, depth_change=-5.0)]
    flight = np.zeros(3, dtype=[("x", float), ("time", float)])
    found = {c.name: c for c in checks.check_flight(flight, glides)}
    assert not found["steady glides match trim"].passed
    assert found["steady glides match trim"].detail == "no steady glide to judge"  # not the bound it would pass
    assert found["glides reach a steady part"].detail.endswith("dive at 0 s: no steady part; climb at 300 s: no "
                                                               "steady part")


# ---- 29, 30. sweep failures in the sweep's words; every long phase shows progress; one trim per command

def test_sweep_failures_name_no_option_sweep_lacks_and_no_python_class(fmu):
    rows = [sweep.run_sample(0, {"heavy": 3.0}), sweep.run_sample(1, {"target_depth": 30000.0}, stop_cap=200.0)]
    assert [r["status"] for r in rows] == ["failed", "failed"]
    assert "--param" not in rows[0]["error"] and "vary heavy" in rows[0]["error"], rows[0]["error"]
    assert rows[1]["error"] == "the 2 cycles were not done by 200 s (0 done)"


def test_every_phase_of_a_long_flight_shows_progress_and_trims_once_per_command(fmu, tmp_path, monkeypatch, capsys):
    from harness import simulate, trim as trim_module
    monkeypatch.setattr(simulate, "PROGRESS_MIN_STEPS", 100)
    linearized = []
    real = trim_module.linear_stability
    monkeypatch.setattr(trim_module, "linear_stability", lambda *a, **k: linearized.append(a[0]) or real(*a, **k))
    trim_module._trim.cache_clear()
    assert cli.main(["fly", "--stop-time", "4000", "--output-dir", str(tmp_path / "out")]) == 0
    err = capsys.readouterr().err
    for phase in ("flight", "summary", "results.csv", "plots"):
        assert f"{phase}:" in err, phase
    assert len(linearized) == 2  # 8 dives and 8 climbs: one root at each of 2.2 and 0.56 kg, linearized once
