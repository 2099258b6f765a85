"""The harness end to end through its command line, and each check failing when it should."""

import json

import numpy as np
import pytest

from conftest import REPO, harness, one_line_error
from harness import results as results_io
from harness.cli import GOLDEN

PLOTS = ["fig2a_ballast_mass.png", "fig2b_sawtooth.png", "fig3a_x.png", "fig3b_z.png", "fig4_pitch.png",
         "speed.png", "angle_of_attack.png"]


def write_schedule(path, rows):
    path.write_text("time,ballast_mass\n" + "".join(f"{t},{m}\n" for t, m in rows))
    return path


@pytest.fixture(scope="module")
def paper_flight(fmu, tmp_path_factory):
    out = tmp_path_factory.mktemp("paper")
    run = harness("fly", "--output-dir", out)
    assert run.returncode == 0, run.stderr
    return out, run


def test_fly_paper_writes_results_summary_and_plots(paper_flight):
    out, run = paper_flight
    data = results_io.read_csv(out / "results.csv")
    for column in ("time", "ballast_mass", "x", "z", "theta", "U", "W", "Q", "speed", "alpha",
                   "glide_path_angle", "tank_mass", "x_CB_tank", "net_buoyancy"):
        assert column in data.dtype.names
    assert len(data) == 2001 and data["time"][-1] == 2000
    summary = json.loads((out / "summary.json").read_text())
    assert summary["flight"]["scenario"] == "paper"
    kinds = [g["kind"] for g in summary["glides"] if g["checked"]]
    assert kinds == ["dive", "climb"] * 4
    for glide in summary["glides"]:
        if glide["checked"]:
            assert abs(glide["trim_difference"]["speed"]) < 1e-6
    for name in PLOTS:
        png = out / name
        assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 10000, name
    assert "wrote" in run.stdout and "dive" in run.stdout


def test_check_passes_on_the_paper_flight_and_compares_the_golden_result(paper_flight):
    out, _ = paper_flight
    run = harness("check", out)
    assert run.returncode == 0, run.stdout
    assert "PASS  matches the golden result" in run.stdout
    assert "8 passed, 0 failed" in run.stdout


def test_fly_and_check_the_closed_loop_depth_mission(fmu, tmp_path):
    run = harness("fly", "--scenario", "depth", "--target-depth", 25, "--surface-depth", 5, "--cycles", 2,
                  "--output-dir", tmp_path)
    assert run.returncode == 0, run.stderr
    data = results_io.read_csv(tmp_path / "results.csv")
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["flight"]["mission_complete"] is True
    # The loop closed: every inflection to light happened at or below the target depth,
    # every one to heavy at or above the surface depth.
    command = data["ballast_mass"]
    to_light = np.flatnonzero((command[1:] < 1) & (command[:-1] > 2)) + 1
    to_heavy = np.flatnonzero((command[1:] > 2) & (command[:-1] < 1)) + 1
    assert len(to_light) == 2 and len(to_heavy) == 1
    assert np.all(data["z"][to_light] >= 25) and np.all(data["z"][to_light - 1] < 25)
    assert np.all(data["z"][to_heavy] <= 5)
    assert data["z"][-1] <= 5  # the mission ends at the end of the last climb
    check = harness("check", tmp_path)
    assert check.returncode == 0, check.stdout
    assert "no golden comparison" in check.stdout


def test_check_fails_on_a_constant_ballast(fmu, tmp_path):
    schedule = write_schedule(tmp_path / "constant.csv", [(0, 2.2), (1000, 2.2)])
    run = harness("check", "--schedule-csv", schedule)
    assert run.returncode == 1
    assert "FAIL  has dives and climbs: 1 dives and 0 climbs" in run.stdout


def test_check_fails_on_a_schedule_that_never_inflects(fmu, tmp_path):
    # The water changes, but the glider never turns light: it only ever dives.
    schedule = write_schedule(tmp_path / "heavy.csv", [(0, 2.2), (200, 2.2), (250, 1.4), (500, 1.4), (550, 2.2),
                                                       (1000, 2.2)])
    run = harness("check", "--schedule-csv", schedule)
    assert run.returncode == 1
    assert "FAIL  has dives and climbs" in run.stdout


def test_check_fails_on_a_perturbed_golden_file(paper_flight, tmp_path):
    out, _ = paper_flight
    golden = results_io.read_csv(GOLDEN)
    golden["z"][1000] += 0.01  # one sample, one centimetre
    perturbed = tmp_path / "golden.csv"
    results_io.write_csv(perturbed, golden)
    run = harness("check", out, "--golden", perturbed)
    assert run.returncode == 1
    assert "FAIL  matches the golden result: z off by 0.01" in run.stdout


def test_check_fails_when_a_model_parameter_has_its_sign_flipped(fmu):
    run = harness("check", "--param", "K_alpha=-440.99")  # lift pointing the wrong way
    assert run.returncode == 1
    assert "FAIL  x never decreases" in run.stdout
    assert "FAIL  steady glides match trim" in run.stdout


@pytest.mark.parametrize("args,message", [
    (["--param", "no_such_parameter=1"], "unknown parameter 'no_such_parameter'"),
    (["--param", "K_D0=fast"], "--param K_D0: 'fast' is not a number"),
    (["--param", "K_D0=nan"], "must be finite"),
    (["--param", "K_D0"], "--param expects NAME=VALUE"),
    (["--stop-time", "-5"], "argument --stop-time: expected a positive number, got '-5'"),
    (["--stop-time", "10.5"], "is not a whole number of --step"),
    (["--step", "0"], "argument --step: expected a positive number, got '0'"),
    (["--schedule-csv", "missing.csv"], "cannot read the schedule missing.csv"),
])
def test_bad_command_lines_are_refused_before_anything_runs(fmu, tmp_path, args, message):
    out = tmp_path / "out"
    run = harness("fly", *args, "--output-dir", out)
    assert run.returncode == 2
    assert message in run.stderr
    assert not out.exists()


def test_a_schedule_with_nan_is_refused(fmu, tmp_path):
    schedule = tmp_path / "nan.csv"
    schedule.write_text("time,ballast_mass\n0,2.2\n100,nan\n")
    out = tmp_path / "out"
    run = harness("fly", "--schedule-csv", schedule, "--output-dir", out)
    assert run.returncode == 2
    assert "row 3: time and ballast_mass must be finite" in run.stderr
    assert not out.exists()


def test_a_flight_the_fmu_refuses_writes_nothing(fmu, tmp_path):
    out = tmp_path / "out"
    run = harness("fly", "--param", "v=0", "--output-dir", out)  # within its bounds, refused by the FMU before flying
    assert run.returncode == 2
    assert "harness fly: the FMU refuses the parameters (--param): the volume v must be positive" in run.stderr
    assert not out.exists()


def test_trim_prints_the_steady_glide(fmu):
    run = harness("trim", "--ballast-mass", 2.2)
    assert run.returncode == 0
    assert "stable steady dive at ballast_mass = 2.2 kg" in run.stdout
    assert "speed             0.452989 m/s" in run.stdout
    assert harness("trim", "--ballast-mass", 0.56).stdout.startswith("stable steady climb")
    neutral = harness("trim", "--ballast-mass", 0.0274 * 1023.6 - 26.9)
    assert neutral.returncode == 1 and "neutrally buoyant" in neutral.stderr


def test_help_states_the_paper_schedule():
    run = harness("fly", "--help")
    assert run.returncode == 0
    assert "hold 2.2 kg for 140 s, ramp to 0.56 kg in 50 s, hold 260 s" in run.stdout


def test_shipped_input_csv_is_the_paper_schedule(tmp_path):
    from harness.schedules import CsvSchedule, PaperSchedule
    shipped = CsvSchedule(REPO / "harness/data/paper_schedule.csv")
    paper = PaperSchedule()
    for t in np.arange(0, 2000.5, 0.5):
        assert shipped(t) == pytest.approx(paper(t), abs=1e-12), t


def test_csv_schedule_steps_and_holds(tmp_path):
    from harness.schedules import CsvSchedule
    schedule = CsvSchedule(write_schedule(tmp_path / "s.csv", [(0, 1.0), (10, 1.0), (10, 2.0), (20, 0.5)]))
    assert schedule(-1) == 1.0 and schedule(5) == 1.0
    assert schedule(10) == 2.0  # two rows at one time: a step, the later row wins
    assert schedule(15) == pytest.approx(1.25)
    assert schedule(99) == 0.5


def test_a_usage_error_names_the_command_as_every_refusal_does(fmu):
    """argparse's refusals began with the interpreter's invocation (python -m harness mission: ...), the
    harness's own with the command (harness mission: ...); both name the command now."""
    for args, own in ((["mission", "--lookahead", "x"], "harness mission: argument --lookahead"),
                      (["fly", "--stop-time", "-1"], "harness fly: argument --stop-time")):
        run = harness(*args)
        assert run.returncode == 2 and run.stderr.startswith(own), run.stderr


def test_an_option_of_one_value_given_twice_is_refused(fmu):
    """argparse keeps the last of a repeated option without a word (trim --ballast-mass 2.2 --ballast-mass 1.0
    trimmed 1 kg; found by fuzzing); the harness refuses it, as it refuses --param NAME given twice. Options that
    gather (--param, --vary) still repeat."""
    for args in (["trim", "--ballast-mass", "2.2", "--ballast-mass", "1.0"], ["fly", "--rudder", "10", "--rudder", "12"],
                 ["fly", "--dive-hold", "10", "--dive-hold", "20"]):
        one_line_error(harness(*args), 2, f"argument {args[3]}: given twice: give it once")
    run = harness("trim", "--ballast-mass", "2.2", "--param", "K_D0=8", "--param", "K_D=20")
    assert run.returncode == 0, run.stderr
