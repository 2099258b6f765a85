"""The harness never lies: each class of wrong answer, hang or traceback of issue 11, and the shared
mechanism that now prevents it (exact flights at any step, one validation layer, output folders
written whole or not at all, one error boundary, work limits)."""

import csv
import errno
import math
import subprocess
import sys

import numpy as np
import pytest

from conftest import REPO, harness, one_line_error
from harness import cli, fly, results as results_io, sweep
from harness.errors import FlightError, WorkLimitError
from harness.schedules import CsvSchedule, PaperSchedule

CONTROLLER = REPO / "build" / "BallastController.fmu"


def write_schedule(path, rows):
    path.write_text("time,ballast_mass\n" + "".join(f"{t!r},{m!r}\n" for t, m in rows))
    return path


# ---- 1. the flight does not depend on the communication step, for any schedule

@pytest.fixture(scope="module")
def fine_paper_csv(tmp_path_factory):
    """The paper schedule sampled every 0.01 s: 200 001 rows, most of them on straight lines."""
    paper = PaperSchedule()
    times = np.round(np.arange(200001) * 0.01, 2)
    return write_schedule(tmp_path_factory.mktemp("fine") / "fine.csv", [(float(t), paper(float(t))) for t in times])


def test_paper_and_csv_schedules_fly_the_same_at_every_step(fmu, fine_paper_csv):
    runs = {f"paper, {h:g} s": fly(PaperSchedule(), 2000, h, fmu=fmu) for h in (1.0, 20.0, 100.0)}
    runs["fine csv, 1 s"] = fly(CsvSchedule(fine_paper_csv), 2000, 1.0, fmu=fmu)
    runs["shipped csv, 20 s"] = fly(CsvSchedule(REPO / "harness/data/paper_schedule.csv"), 2000, 20.0, fmu=fmu)
    reference = runs["paper, 1 s"]
    at = np.arange(0, 2001, 100.0)
    for name, run in runs.items():
        rows = np.searchsorted(run["time"], at)
        ref = np.searchsorted(reference["time"], at)
        # the integrator's tolerance (1e-6) bounds the difference, not the step
        assert np.max(np.abs(run["x"][rows] - reference["x"][ref])) < 1e-4, name
        assert np.max(np.abs(run["z"][rows] - reference["z"][ref])) < 1e-4, name
        assert np.max(np.abs(run["theta"][rows] - reference["theta"][ref])) < 1e-5, name
        assert run["tank_mass"].min() >= 0.56 - 1e-9, name  # never below the schedule's minimum
        assert run["tank_mass"].max() <= 2.2 + 1e-9, name
        # the recorded command is the one flown: the schedule's value at that time
        paper = PaperSchedule()
        assert np.allclose(run["ballast_mass"], [paper(t) for t in run["time"]], atol=1e-12), name


def test_a_step_between_communication_points_is_flown_where_it_is(fmu, tmp_path):
    schedule = CsvSchedule(write_schedule(tmp_path / "s.csv", [(0.0, 2.2), (140.5, 2.2), (140.5, 0.56),
                                                                 (333.3, 0.56), (350.0, 1.5)]))
    coarse, fine = fly(schedule, 600, 10.0, fmu=fmu), fly(schedule, 600, 0.1, fmu=fmu)
    rows = np.searchsorted(fine["time"], coarse["time"])
    assert np.max(np.abs(coarse["z"] - fine["z"][rows])) < 1e-4
    assert np.max(np.abs(coarse["tank_mass"] - fine["tank_mass"][rows])) < 1e-5  # the tank is a state: tolerance


# ---- 2. commands the tank cannot hold are refused, not clamped

def test_commands_beyond_the_tank_are_refused_before_flying(fmu, tmp_path):
    run = harness("fly", "--param", "tank_capacity=1", "--output-dir", tmp_path / "out")
    one_line_error(run, 2, "ballast command 2.2 kg", "tank_capacity = 1 kg")
    assert not (tmp_path / "out").exists()
    with pytest.raises(FlightError, match="outside"):
        fly(lambda t, outputs: 3.0, 10, 1.0, fmu=fmu)  # a closed-loop schedule is checked at every step


def test_sweep_samples_beyond_the_tank_fail_with_the_reason(fmu):
    rows = [sweep.run_sample(i, s) for i, s in enumerate([{"heavy": 3.0}, {"light": -0.5}])]
    assert [r["status"] for r in rows] == ["failed", "failed"]
    assert "ballast command 3 kg (heavy) is outside [0, tank_capacity = 2.5 kg]" in rows[0]["error"]
    assert "ballast command -0.5 kg (light)" in rows[1]["error"]


# ---- 3. trim: the physical root or none, masses the tank can hold, and its stability

def test_trim_finds_the_glide_the_fmu_settles_into(fmu):
    from harness.trim import linear_stability, steady_glide
    for params in ({"z_CB_h": 0.0}, {"z_CB_h": -0.1}):  # a vertical dive; a capsized glider flying inverted
        glide = steady_glide(2.2, params)
        flight = fly(lambda t, o: 2.2, 4000, 10.0, params, fmu)
        assert flight["speed"][-1] == pytest.approx(glide.speed, rel=1e-6)
        assert math.remainder(flight["theta"][-1] - glide.theta, 2 * math.pi) == pytest.approx(0, abs=1e-6)
        assert abs(glide.alpha) <= math.radians(20)
        assert linear_stability(glide, params, fmu).stable
    run = harness("trim", "--ballast-mass", 2.2, "--param", "z_CB_h=-0.1")
    assert run.returncode == 0 and "upside down" in run.stdout


def test_trim_says_when_a_glide_is_unstable_or_there_is_none(fmu):
    run = harness("trim", "--ballast-mass", 2.2, "--param", "K_M=-400", "--param", "z_CB_h=0.001",
                  "--param", "K_Q=0")
    assert run.returncode == 0 and run.stdout.startswith("UNSTABLE steady dive"), run.stdout
    one_line_error(harness("trim", "--ballast-mass", 2.2, "--param", "K_alpha=10"), 1, "no steady glide",
                   "20 deg")


@pytest.mark.parametrize("args,status,words", [
    (["--ballast-mass", -5], 2, ["ballast_mass -5 kg is outside [0, tank_capacity = 2.5 kg]"]),
    (["--ballast-mass", 3], 2, ["ballast_mass 3 kg is outside"]),
    (["--ballast-mass", 1, "--param", "tank_capacity=0"], 2, ["the FMU refuses the parameters",
                                                              "tank_capacity must be positive"]),
])
def test_trim_refuses_masses_the_tank_cannot_hold(fmu, args, status, words):
    one_line_error(harness("trim", *args), status, *words)


# ---- 4. angles modulo 2 pi

def test_a_start_one_turn_on_is_the_same_flight(fmu, tmp_path):
    run = harness("check", "--param", f"theta0={math.pi / 8 + 2 * math.pi!r}")
    assert run.returncode == 0, run.stdout
    run = harness("fly", "--param", "theta0=100", "--output-dir", tmp_path)
    angles = [float(v) for line in run.stdout.splitlines()[2:] for v in line.split()[7:] if "(" not in line]
    assert angles and all(abs(a) <= 180 for a in angles), run.stdout


# ---- 5. physically impossible parameters are refused with their bound

@pytest.mark.parametrize("args,words", [
    (["--param", "K_D0=-1"], ["K_D0=-1 is outside its range [0, inf]", "modelDescription.xml"]),
    (["--param", "K_D=-386"], ["K_D=-386 is outside its range [0, inf]"]),
    (["--param", "K_Q=-1"], ["K_Q=-1 is outside its range [0, inf]"]),
    (["--param", "m_h=1e-300"], ["m_h=1e-300 is outside its range [0.001, inf]"]),
    (["--param", "z0=-5"], ["z0=-5 is outside its range [0, inf]"]),
    (["--scenario", "depth", "--surface-depth", "-100"], ["surface depth -100 m is above the sea surface"]),
])
def test_impossible_parameters_are_refused_with_the_bound(fmu, tmp_path, args, words):
    one_line_error(harness("fly", *args, "--output-dir", tmp_path / "out"), 2, *words)
    assert not (tmp_path / "out").exists()


def test_bounds_come_from_model_description():
    from fmpy import read_model_description
    from harness.validate import parameter_bounds
    md = read_model_description(str(REPO / "modelDescription.xml"))
    bounds = parameter_bounds(md)
    for v in md.modelVariables:
        if v.causality == "parameter" and v.min is not None:
            assert bounds[v.name][0] >= float(v.min)
    assert bounds["K_D0"][0] == 0 and bounds["K_D"][0] == 0 and bounds["m_h"][0] == 1e-3


# ---- 6. the sweep's figures use the swept parameters

def test_pumped_volume_uses_the_swept_density(fmu):
    from harness.analysis import mission_totals
    from harness.schedules import DepthSchedule
    row = sweep.run_sample(0, {"rho": 1030.0}, cycles=1)
    schedule = DepthSchedule(30, 5, 1)
    data = fly(schedule, 20000, 1.0, {"rho": 1030.0}, fmu, stop_when=schedule.done)
    totals = mission_totals(data)
    litres_per_km = totals["pumped_water_mass"] / 1030.0 * 1000 / (totals["horizontal_distance"] / 1000)
    assert row["status"] == "ok" and row["pump_volume_per_km"] == pytest.approx(litres_per_km, rel=1e-12)


# ---- 7, 10. sweep options are validated; a sweep with nothing to show fails

@pytest.mark.parametrize("args,words", [
    (["--workers", "0"], ["--workers", "positive whole number"]),
    (["--workers", "-2"], ["--workers"]),
    (["--step", "0"], ["--step", "positive number"]),
    (["--step", "-1"], ["--step"]),
    (["--cycles", "0"], ["--cycles"]),
    (["--cycles", "-3"], ["--cycles"]),
    (["--seed", "-1"], ["--seed", "non-negative"]),
    (["--grid", "101", "--vary", "K_D=300:400", "--vary", "heavy=2:2.2"], ["10,201 missions, more than the limit",
                                                                         "--max-missions"]),
    (["--vary", "K_D=+-200%"], ["K_D's range [0, inf]"]),
    (["--vary", "x_CB_h=+-20%"], ["x_CB_h's default is 0", "LOW:HIGH"]),
    (["--serial", "--workers", "3"], ["--workers do nothing"]),
    (["--step", "0.3"], ["does not divide a mission's 20000 s cap"]),
    (["--serial", "--output-dir", "README.md"], ["README.md: is a file"]),  # refused before any mission flies
])
def test_bad_sweep_options_are_usage_errors(fmu, tmp_path, args, words):
    vary = [] if "--vary" in args else ["--vary", "heavy=2:2.2"]
    out = [] if "--output-dir" in args else ["--output-dir", tmp_path / "out"]
    run = harness("sweep", *vary, *args, *out, timeout=60)
    one_line_error(run, 2, *words)
    assert not (tmp_path / "out").exists()


def test_a_sweep_whose_missions_all_fail_exits_1(fmu, tmp_path):
    run = harness("sweep", "--vary", "v=0:0", "--grid", "1", "--serial", "--no-progress", "--output-dir", tmp_path)
    assert run.returncode == 1 and "every mission failed" in run.stderr
    assert (tmp_path / "sweep.csv").exists()


def test_an_unreachable_scheduler_is_one_line(fmu, tmp_path):
    run = harness("sweep", "--vary", "heavy=2:2.2", "--samples", "1", "--scheduler", "tcp://127.0.0.1:1",
                  "--output-dir", tmp_path / "out", timeout=120)
    one_line_error(run, 1, "cannot reach the Dask scheduler at tcp://127.0.0.1:1", "leave out --scheduler")
    assert not (tmp_path / "out").exists()


def test_an_interrupted_sweep_keeps_the_missions_done(fmu, tmp_path, monkeypatch, capsys):
    real = sweep.run_sample

    def interrupted_at_the_third(index, sample, **kwargs):
        if index == 2:
            raise KeyboardInterrupt
        return real(index, sample, **kwargs)
    monkeypatch.setattr(sweep, "run_sample", interrupted_at_the_third)
    status = cli.main(["sweep", "--vary", "heavy=2:2.2", "--grid", "4", "--serial", "--no-progress", "--cycles", "1",
                       "--output-dir", str(tmp_path / "out")])
    assert status == 130 and "interrupted: 2 of 4 missions done" in capsys.readouterr().err
    with open(tmp_path / "out" / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["ok", "ok", "not run", "not run"]
    assert [r["heavy"] for r in rows] == ["2.0", "2.06666666667", "2.13333333333", "2.2"]  # no binary noise


# ---- 8, 9. output folders whole or not at all; work within stated limits; no tracebacks

@pytest.mark.parametrize("where,words", [
    ("README.md", ["is a file, not a folder"]),
    ("README.md/sub", ["cannot write there"]),
    ("harness/data", ["holds files the harness did not write"]),
    ("", ["must name a folder"]),
])
def test_output_folders_that_cannot_be_written_are_refused_before_flying(fmu, where, words):
    before = sorted(p.name for p in (REPO / "harness/data").iterdir())
    one_line_error(harness("fly", "--output-dir", where), 2, *words)
    assert sorted(p.name for p in (REPO / "harness/data").iterdir()) == before
    assert not list(REPO.glob(".*.partial-*"))


@pytest.mark.parametrize("failure", ["plots", "disk full"])
def test_a_failed_write_leaves_the_old_folder_as_it_was(fmu, tmp_path, monkeypatch, capsys, failure):
    out = tmp_path / "out"
    assert cli.main(["fly", "--output-dir", str(out), "--stop-time", "600"]) == 0
    before = {p.name: p.read_bytes() for p in out.iterdir()}
    from harness import plots

    def broken(*args, **kwargs):
        (args[1] / "fig2a_ballast_mass.png").write_bytes(b"half")
        raise OSError(errno.ENOSPC, "No space left on device")
    if failure == "plots":
        monkeypatch.setattr(plots, "make_plots", broken)
    else:
        def full(*args, **kwargs):
            raise OSError(errno.ENOSPC, "No space left on device")
        monkeypatch.setattr(results_io.np, "savetxt", full)
    capsys.readouterr()
    assert cli.main(["fly", "--output-dir", str(out), "--param", "K_D0=8"]) == 1
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "No space left on device" in err and "as it was" in err
    assert {p.name: p.read_bytes() for p in out.iterdir()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]  # no temporary folder left behind


@pytest.fixture
def small_filesystems(tmp_path):
    """A full and a read-only file system (tmpfs), where this machine lets us mount them."""
    import os
    full, read_only = tmp_path / "full", tmp_path / "ro"
    full.mkdir(), read_only.mkdir()
    mounted = []
    for folder, options in ((full, "size=256k"), (read_only, "ro,size=64k")):
        if os.geteuid() != 0 or subprocess.run(["mount", "-t", "tmpfs", "-o", options, "tmpfs", str(folder)],
                                               capture_output=True).returncode != 0:
            break
        mounted.append(folder)
    try:
        if len(mounted) < 2:
            pytest.skip("cannot mount a tmpfs here (needs root)")
        yield full, read_only
    finally:
        for folder in mounted:
            subprocess.run(["umount", str(folder)], check=True)


def test_a_full_or_read_only_file_system_is_one_line_and_leaves_nothing(fmu, small_filesystems):
    full, read_only = small_filesystems
    one_line_error(harness("fly", "--output-dir", full / "out"), 1, f"could not write {full / 'out'}",
                   "No space left on device", "as it was")
    assert list(full.iterdir()) == []
    one_line_error(harness("fly", "--output-dir", read_only / "out"), 2, "Read-only file system")


@pytest.mark.parametrize("args,words", [
    (["--stop-time", "1e12"], ["limit of 2,000,000", "--max-steps", "HARNESS_MAX_STEPS"]),
    (["--step", "1e-9"], ["limit of 2,000,000"]),
    (["--fmu", "README.md"], ["README.md is not an FMU"]),
    (["--fmu", CONTROLLER], ["has no input 'ballast_mass'", "its inputs: depth"]),
])
def test_work_beyond_the_limits_and_wrong_fmus_are_refused(fmu, tmp_path, args, words):
    one_line_error(harness("fly", *args, "--output-dir", tmp_path / "out", timeout=60), 2, *words)
    assert not (tmp_path / "out").exists()


def test_limits_can_be_lifted_and_long_flights_show_progress(fmu, monkeypatch, capsys):
    with pytest.raises(WorkLimitError, match="--max-steps"):
        fly(PaperSchedule(), 2000, 1.0, fmu=fmu, max_steps=1000)
    monkeypatch.setenv("HARNESS_MAX_STEPS", "100")
    with pytest.raises(WorkLimitError, match="limit of 100"):
        fly(PaperSchedule(), 200, 1.0, fmu=fmu)
    monkeypatch.setenv("HARNESS_MAX_STEPS", "3000")
    from harness import simulate
    monkeypatch.setattr(simulate, "PROGRESS_MIN_STEPS", 100)
    fly(PaperSchedule(), 2000, 1.0, fmu=fmu, progress=True)
    assert "flight" in capsys.readouterr().err


def test_a_closed_pipe_is_no_traceback(fmu, tmp_path):
    run = subprocess.run(f"{sys.executable} -m harness fly --output-dir {tmp_path / 'out'} | head -1", shell=True,
                         cwd=REPO, capture_output=True, text=True, timeout=300)
    assert run.stdout.startswith("flew 2000 s") and "Traceback" not in run.stderr and "Error" not in run.stderr
    assert (tmp_path / "out" / "results.csv").exists()


# ---- 11, 12. files that are not what they should be are named

@pytest.fixture(scope="module")
def results_folder(fmu, tmp_path_factory):
    out = tmp_path_factory.mktemp("flight")
    assert harness("fly", "--output-dir", out, "--stop-time", "1000").returncode == 0
    return out


def test_schedule_files_are_read_as_users_write_them(fmu, tmp_path):
    bom = tmp_path / "bom.csv"
    bom.write_bytes(b"\xef\xbb\xbftime,ballast_mass\r\n0,2.2\r\n100,2.2\r\n")  # a spreadsheet's UTF-8 CSV
    assert harness("fly", "--schedule-csv", bom, "--output-dir", tmp_path / "out").returncode == 0
    one_row = write_schedule(tmp_path / "one.csv", [(0.0, 2.2)])
    one_line_error(harness("fly", "--schedule-csv", one_row, "--output-dir", tmp_path / "x"), 2,
                   "one.csv: the schedule ends at 0 s", "give --stop-time")
    binary = tmp_path / "binary.csv"
    binary.write_bytes((REPO / "build/Glider.fmu").read_bytes()[:400])
    one_line_error(harness("fly", "--schedule-csv", binary, "--output-dir", tmp_path / "x"), 2,
                   "binary.csv is not a CSV text file")


@pytest.mark.parametrize("damage,words", [
    (("summary.json", b'{"flight": '), ["summary.json is not valid JSON"]),
    (("summary.json", b'[1, 2]'), ["summary.json does not describe a flight"]),
    (("results.csv", None), ["results.csv is not a complete results table"]),
])
def test_damaged_results_are_named(results_folder, tmp_path, damage, words):
    import shutil
    folder = tmp_path / "copy"
    shutil.copytree(results_folder, folder)
    name, content = damage
    if content is None:  # truncated in the middle of a row
        content = (results_folder / name).read_bytes()[:50000]
    (folder / name).write_bytes(content)
    one_line_error(harness("check", folder), 2, *words)


def test_a_golden_file_that_is_not_one_is_named(fmu):
    one_line_error(harness("check", "--golden", "harness/data/paper_schedule.csv"), 2,
                   "paper_schedule.csv is not a golden results table", "no column(s) x, z")


# ---- 13, 14. options that would do nothing are refused; the terminal says what happened

@pytest.mark.parametrize("args,words", [
    (["check", "RESULTS", "--step", "5"], ["--step does nothing"]),
    (["check", "RESULTS", "--param", "K_D0=8"], ["--param does nothing"]),
    (["fly", "--scenario", "depth", "--dive-hold", "100"], ["--dive-hold belongs to the paper scenario"]),
    (["fly", "--target-depth", "40"], ["--target-depth belongs to the depth scenario"]),
    (["check", "--golden", "tests/data/golden_paper.csv", "--no-golden"], ["not allowed with"]),
])
def test_options_that_do_nothing_are_refused(results_folder, args, words):
    args = [str(results_folder) if a == "RESULTS" else a for a in args]
    one_line_error(harness(*args), 2, *words)


def test_an_unfinished_depth_mission_says_so_and_check_says_it_read(fmu, results_folder, tmp_path):
    run = harness("fly", "--scenario", "depth", "--stop-time", "300", "--output-dir", tmp_path)
    assert run.returncode == 0 and "did not complete its 3 cycles by 300 s" in run.stderr
    run = harness("check", results_folder)
    assert run.stdout.startswith(f"read {results_folder}: 1000 s")


# ---- 15. what plots and tables say

def test_plot_titles_name_the_changed_parameters_and_grids_have_no_binary_noise():
    assert cli.flight_label(dict(scenario="paper", params={"K_D0": 8.0})) == "paper schedule; K_D0 = 8"
    assert cli.flight_label(dict(scenario="depth", params={})) == "depth schedule; Table 1 parameters"
    values = [s["K_D"] for s in sweep.grid_samples([sweep.Range("K_D", 0.1, 0.2)], 3)]
    assert [repr(v) for v in values] == ["0.1", "0.15", "0.2"]
    assert sweep._label("K_D") == "K_D [kg/(m.rad2)]" and sweep._label("heavy") == "heavy [kg]"


# ---- the error boundary and folder guarantee are inherited by registered subcommands

def test_a_registered_subcommand_inherits_the_boundary_and_the_folder_guarantee(tmp_path, capsys):
    from harness.errors import FlightError as Failure

    def run(args):
        (args.output / "table.csv").write_text("partial")
        if args.fail:
            raise Failure("it went wrong")
        return 0
    cli.register(cli.Subcommand("selftest", "test only", lambda p: p.add_argument("--fail", action="store_true"),
                                run, output=lambda args: tmp_path / "default"))
    try:
        out = tmp_path / "out"
        assert cli.main(["selftest", "--output-dir", str(out), "--fail"]) == 1
        assert capsys.readouterr().err == "harness selftest: it went wrong\n"
        assert not out.exists()
        assert cli.main(["selftest"]) == 0 and (tmp_path / "default" / "table.csv").read_text() == "partial"
    finally:
        cli.SUBCOMMANDS.pop("selftest")


def test_warnings_the_fmu_logs_reach_the_caller(fmu, monkeypatch):
    # The harness refuses what the FMU would clamp; bypass that refusal to see the FMU's own warning arrive.
    from harness import simulate
    monkeypatch.setattr(simulate, "_command", lambda schedule, t, outputs, capacity: float(schedule(t, outputs)))
    said = []
    fly(lambda t, outputs: 3.0, 5, 1.0, fmu=fmu, on_warning=said.append)
    assert said and "ballast_mass 3 kg is outside [0, tank_capacity = 2.5 kg]; clamped" in said[0]
    with pytest.warns(simulate.FMUWarning, match="clamped"):
        fly(lambda t, outputs: 3.0, 5, 1.0, fmu=fmu)


def test_an_interrupted_flight_writes_nothing(fmu, tmp_path, monkeypatch, capsys):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt
    monkeypatch.setattr(cli, "fly", interrupted)
    assert cli.main(["fly", "--output-dir", str(tmp_path / "out")]) == 130
    assert capsys.readouterr().err == "harness fly: interrupted; nothing was written\n"
    assert list(tmp_path.iterdir()) == []
