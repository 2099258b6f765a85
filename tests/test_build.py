"""The FMU builds, validates, simulates, and its source FMU rebuilds to the same trajectory."""

import shutil
import subprocess
import zipfile

import numpy as np
from fmpy import extract, simulate_fmu
from fmpy.build import build_platform_binary
from fmpy.validation import validate_fmu

from conftest import FMI_HEADERS, REPO

STEP_SCHEDULE = np.array([(0.0, 2.2), (300.0, 2.2), (300.0, 0.56), (600.0, 0.56)],
                         dtype=[("time", float), ("ballast_mass", float)])


def test_fmu_contents(fmu):
    names = set(zipfile.ZipFile(fmu).namelist())
    assert "modelDescription.xml" in names
    assert "binaries/linux64/Glider.so" in names
    for source in ("glider_physics.c", "ode.c", "glider_model.c", "fmi2_layer.c", "model_variables.h"):
        assert f"sources/{source}" in names


def test_fmpy_validation_finds_no_problem(fmu):
    assert validate_fmu(str(fmu)) == []
    cli = subprocess.run(["fmpy", "validate", str(fmu)], capture_output=True, text=True)
    assert cli.returncode == 0 and "No problems found" in cli.stdout


def test_binary_links_libm_and_exports_only_fmi2(fmu, tmp_path):
    """No symbol may be left for the host process to provide (a C host need not link libm)."""
    so = f"{extract(str(fmu), str(tmp_path))}/binaries/linux64/Glider.so"
    needed = subprocess.run(["readelf", "-d", so], capture_output=True, text=True, check=True).stdout
    assert "libm.so" in needed
    exported = subprocess.run(["nm", "-D", "--defined-only", so], capture_output=True, text=True, check=True).stdout
    symbols = {line.split()[-1] for line in exported.splitlines() if line.strip()}
    assert all(s.startswith("fmi2") for s in symbols), symbols - {s for s in symbols if s.startswith("fmi2")}


def test_fmpy_simulate_with_shipped_input_csv(fmu, tmp_path):
    out = tmp_path / "paper.csv"
    cli = subprocess.run(["fmpy", "simulate", str(fmu), "--input-file", str(REPO / "harness/data/paper_schedule.csv"),
                          "--output-interval", "1", "--output-file", str(out)], capture_output=True, text=True)
    assert cli.returncode == 0, cli.stderr
    result = np.genfromtxt(out, delimiter=",", names=True)
    assert result["time"][-1] == 2000
    assert result["x"][-1] > 400          # it flies forward ...
    assert result["z"].max() > 10         # ... and dives


def test_source_fmu_rebuilds_to_the_same_trajectory(fmu, tmp_path):
    packaged = simulate_fmu(str(fmu), stop_time=600, output_interval=1, input=STEP_SCHEDULE)
    unzipped = tmp_path / "rebuilt"
    extract(str(fmu), str(unzipped))
    shutil.rmtree(unzipped / "binaries")
    (tmp_path / "cmake").mkdir()
    build_platform_binary(str(unzipped), build_dir=str(tmp_path / "cmake"))
    assert (unzipped / "binaries" / "linux64" / "Glider.so").exists()
    rebuilt = simulate_fmu(str(unzipped), stop_time=600, output_interval=1, input=STEP_SCHEDULE)
    for name in ("x", "z", "theta", "U", "W", "Q", "tank_mass"):
        np.testing.assert_allclose(rebuilt[name], packaged[name], rtol=1e-9, atol=1e-9, err_msg=name)


def test_plain_c_host_loads_and_flies(fmu, tmp_path):
    """A C program linked against nothing but libc and libdl dlopens the FMU and flies it."""
    so = f"{extract(str(fmu), str(tmp_path / 'fmu'))}/binaries/linux64/Glider.so"
    host = tmp_path / "host"
    generated = REPO / "build" / "fmu" / "sources"
    subprocess.run(["cc", "-std=c99", "-Wall", "-Werror", "-I", FMI_HEADERS, "-I", str(generated), str(REPO / "tests/c/host_smoke.c"), "-o", str(host), "-ldl"], check=True)
    run = subprocess.run([str(host), so], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "flew 600 s" in run.stdout
