"""Design sweeps on Dask: the same table as a serial run, failed samples recorded, not fatal."""

import csv
import subprocess
import sys

import pytest

from conftest import REPO
from harness import sweep


def test_twenty_samples_on_a_local_dask_cluster_give_the_serial_table(fmu):
    ranges = [sweep.parse_range("heavy=1.8:2.4"), sweep.parse_range("K_D=+-20%"), sweep.parse_range("z_CB_h=0.08:0.12")]
    samples = sweep.random_samples(ranges, 20, seed=7)
    assert samples == sweep.random_samples(ranges, 20, seed=7)  # the seed fixes the samples
    on_dask = sweep.run_sweep(samples, workers=2, progress=False)
    serial = sweep.run_sweep(samples, serial=True, progress=False)
    assert on_dask == serial
    assert [r["sample"] for r in on_dask] == list(range(20))
    assert all(r["status"] == "ok" for r in on_dask), [r["error"] for r in on_dask]
    for r in on_dask:
        assert 0.1 < r["mean_horizontal_speed"] < 1.0
        assert 0.05 < r["mean_glide_path_angle"] < 0.8
        assert r["distance_per_cycle"] > 50 and r["pump_volume_per_km"] > 0
    # heavier dives are faster: the trade-off the sweep is for
    fast = max(on_dask, key=lambda r: r["heavy"])
    slow = min(on_dask, key=lambda r: r["heavy"])
    assert fast["mean_horizontal_speed"] > slow["mean_horizontal_speed"]


def test_an_impossible_sample_is_recorded_as_failed_and_the_sweep_finishes(fmu, tmp_path):
    run = subprocess.run([sys.executable, "-m", "harness", "sweep", "--vary", "v=0:0.0274", "--grid", "3",
                          "--no-progress", "--output-dir", str(tmp_path)], cwd=REPO, capture_output=True, text=True,
                         timeout=300)
    assert run.returncode == 0, run.stderr
    assert "3 missions, 2 failed" in run.stdout
    with open(tmp_path / "sweep.csv") as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["failed", "failed", "ok"]
    assert "the volume v must be positive" in rows[0]["error"]  # refused by the FMU
    assert "cycles were not done" in rows[1]["error"]  # 9 litres: too heavy ever to climb
    assert rows[0]["mean_horizontal_speed"] == "nan"
    assert float(rows[2]["mean_horizontal_speed"]) > 0
    assert (tmp_path / "trade_offs.png").stat().st_size > 10000


@pytest.mark.parametrize("args,message", [
    (["--vary", "no_such=1:2"], "--vary expects NAME=LOW:HIGH"),
    (["--vary", "K_D=3:1"], "need finite LOW <= HIGH"),
    (["--vary", "K_D=fast"], "is not LOW:HIGH or +-P%"),
    ([], "sweep needs at least one --vary"),
])
def test_bad_sweeps_are_refused(fmu, tmp_path, args, message):
    run = subprocess.run([sys.executable, "-m", "harness", "sweep", *args, "--output-dir", str(tmp_path / "out")],
                         cwd=REPO, capture_output=True, text=True, timeout=60)
    assert run.returncode == 2 and message in run.stderr
    assert not (tmp_path / "out").exists()


def test_a_sweep_runs_on_an_existing_dask_cluster_by_its_address(fmu):
    import os
    from dask.distributed import LocalCluster
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), os.environ.get("PYTHONPATH")]))
    samples = sweep.random_samples([sweep.parse_range("light=0.4:0.8")], 4, seed=3)
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None,
                      silence_logs=40) as cluster:
        rows = sweep.run_sweep(samples, scheduler=cluster.scheduler_address, progress=False)
    assert rows == sweep.run_sweep(samples, serial=True, progress=False)
    assert all(r["status"] == "ok" for r in rows)
