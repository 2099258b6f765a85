"""The Windows DLLs: what they import and export, and the C drivers cross-compiled with mingw-w64 and run
against them under Wine: every conformance case passes, the controller's checks pass, and the paper's
saw-tooth flown by the DLL equals the Linux binary's."""

import json
import os
import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import numpy as np
import pytest

from conftest import FMI_HEADERS, REPO
from test_conformance import CASES
from test_fmi3 import CASES as FMI3_CASES

WIN_CC = "x86_64-w64-mingw32-gcc"
OBJDUMP = "x86_64-w64-mingw32-objdump"
GLIDER = REPO / "build" / "fmu"
CONTROLLER = REPO / "build" / "controller_fmu"
GLIDER3 = REPO / "build" / "fmi3" / "fmu"
CONTROLLER3 = REPO / "build" / "fmi3" / "controller_fmu"
# What every Windows process has: the kernel and the C runtime (msvcrt, or the UCRT's api sets).
SYSTEM_DLLS = re.compile(r"(kernel32|msvcrt|ucrtbase|api-ms-win-crt-[a-z0-9-]+)\.dll", re.IGNORECASE)


def find_wine():
    for candidate in (shutil.which("wine64"), "/usr/lib/wine/wine64", shutil.which("wine")):
        if candidate and os.access(candidate, os.X_OK):
            return candidate
    pytest.fail("no Wine: run ./setup.sh (it installs Debian's wine64)")


@pytest.fixture(scope="session")
def wine(tmp_path_factory):
    """A quiet Wine in its own prefix, booted once for the session; returns a runner of Windows programs."""
    executable = find_wine()
    prefix = tmp_path_factory.mktemp("wineprefix")
    env = {**os.environ, "WINEPREFIX": str(prefix), "WINEDEBUG": "-all",
           "WINEDLLOVERRIDES": "mscoree,mshtml="}  # no Mono or Gecko installer prompts
    subprocess.run([executable, "wineboot", "--init"], env=env, check=True, capture_output=True, timeout=300)

    def run(*command, timeout=600):
        return subprocess.run([executable, *map(str, command)], env=env, capture_output=True, text=True,
                              timeout=timeout)

    yield run
    wineserver = Path(executable).with_name("wineserver")
    subprocess.run([str(wineserver) if wineserver.exists() else "wineserver", "-k"], env=env, timeout=60)
    shutil.rmtree(prefix, ignore_errors=True)  # some 700 MB


def windows_path(path):
    return "Z:" + str(path).replace("/", "\\")


def cross_compile(source, sources_dir, output, extra=()):
    # C99 printf from mingw-w64 (the drivers print %zu and %.17g), linked statically with the rest.
    subprocess.run([WIN_CC, "-std=c99", "-O2", "-Wall", "-Wextra", "-Werror", "-D__USE_MINGW_ANSI_STDIO=1",
                    "-I", FMI_HEADERS, "-I", str(sources_dir), str(source), "-o", str(output), "-static", *extra],
                   check=True)
    return output


@pytest.fixture(scope="module")
def drivers(fmu, tmp_path_factory):
    folder = tmp_path_factory.mktemp("windows_drivers")
    return {
        "conformance": cross_compile(REPO / "tests/c/fmi_conformance.c", GLIDER / "sources", folder / "conformance.exe"),
        "controller": cross_compile(REPO / "tests/c/controller_check.c", CONTROLLER / "sources",
                                    folder / "controller_check.exe"),
        # clock_gettime comes from winpthread, linked statically into the driver (never into the FMU).
        "bench": cross_compile(REPO / "bench/c_driver.c", GLIDER / "sources", folder / "c_driver.exe", ["-lpthread"]),
        "fmi3": cross_compile(REPO / "tests/c/fmi3_conformance.c", GLIDER3 / "sources", folder / "fmi3_conformance.exe"),
    }


def pe_tables(dll):
    dump = subprocess.run([OBJDUMP, "-p", str(dll)], capture_output=True, text=True, check=True).stdout
    imports = re.findall(r"DLL Name: (\S+)", dump)
    exports_section = dump.split("[Ordinal/Name Pointer] Table")[1].split("\n\n")[0]
    exports = re.findall(r"^\s+\[\s*\d+\]\s+(\S+)$", exports_section, re.MULTILINE)
    return imports, exports


def linux_exports(library):
    symbols = subprocess.run(["nm", "-D", "--defined-only", str(library)], capture_output=True, text=True,
                             check=True).stdout
    return sorted(line.split()[-1] for line in symbols.splitlines() if line.split()[1] == "T")


@pytest.mark.parametrize("name", ["Glider", "BallastController"])
def test_every_fmu_carries_a_windows_dll_beside_the_linux_library(fmu, name):
    with zipfile.ZipFile(REPO / "build" / f"{name}.fmu") as z:
        names = set(z.namelist())
    assert f"binaries/linux64/{name}.so" in names and f"binaries/win64/{name}.dll" in names


@pytest.mark.parametrize("stage, name", [(GLIDER, "Glider"), (CONTROLLER, "BallastController")])
def test_the_dll_imports_only_windows_system_dlls_and_exports_what_the_linux_library_does(fmu, stage, name):
    imports, exports = pe_tables(stage / "binaries" / "win64" / f"{name}.dll")
    assert imports and all(SYSTEM_DLLS.fullmatch(dll) for dll in imports), imports  # no libgcc, no winpthread
    assert exports and all(symbol.startswith("fmi2") for symbol in exports), exports
    assert sorted(exports) == linux_exports(stage / "binaries" / "linux64" / f"{name}.so")


@pytest.mark.parametrize("stage, name", [(GLIDER3, "Glider"), (CONTROLLER3, "BallastController")])
def test_the_fmi3_dll_imports_only_windows_system_dlls_and_exports_what_the_linux_library_does(fmu, stage, name):
    imports, exports = pe_tables(stage / "binaries" / "x86_64-windows" / f"{name}.dll")
    assert imports and all(SYSTEM_DLLS.fullmatch(dll) for dll in imports), imports
    assert exports and all(symbol.startswith("fmi3") for symbol in exports), exports
    assert sorted(exports) == linux_exports(stage / "binaries" / "x86_64-linux" / f"{name}.so")


def test_the_fmi3_conformance_driver_passes_every_case_under_wine(wine, drivers):
    result = wine(drivers["fmi3"], windows_path(GLIDER3 / "binaries/x86_64-windows/Glider.dll"),
                  windows_path(GLIDER / "binaries/win64/Glider.dll"))
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    for case in FMI3_CASES:
        assert f"PASS {case}\n" in result.stdout, case
    assert f"{len(FMI3_CASES)} passed, 0 failed" in result.stdout


def test_the_conformance_driver_passes_every_case_under_wine(wine, drivers):
    result = wine(drivers["conformance"], windows_path(GLIDER / "binaries/win64/Glider.dll"))
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    for case in CASES:
        assert f"PASS {case}\n" in result.stdout, case
    assert f"{len(CASES)} passed, 0 failed" in result.stdout


def test_the_controller_checks_pass_under_wine(wine, drivers):
    result = wine(drivers["controller"], windows_path(CONTROLLER / "binaries/win64/BallastController.dll"))
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    assert "1 passed, 0 failed" in result.stdout


@pytest.mark.parametrize("manoeuvre", ["off", "on"])
def test_the_dll_flies_the_linux_binarys_saw_tooth_under_wine(wine, drivers, tmp_path, manoeuvre):
    """In the plane, and out of it (bench/c_driver.c's manoeuvre: the rudder, the battery roll and a cross current):
    the same track to 1e-9 m (the C runtimes' atan, hypot, pow, sin and cos differ by an ulp or so: 2e-12 m and
    7.6e-12 m measured), and out of the plane the same integrator steps and evaluations."""
    linux_driver = tmp_path / "c_driver"
    subprocess.run(["cc", "-std=c99", "-O2", "-D_POSIX_C_SOURCE=200809L", "-I", FMI_HEADERS, "-I",
                    str(GLIDER / "sources"), str(REPO / "bench/c_driver.c"), "-o", str(linux_driver), "-ldl", "-lm"],
                   check=True)
    flight = ["--stop-time", "2000", "--repeat", "1", "--manoeuvre", manoeuvre, "--trajectory"]
    on_linux = subprocess.run([str(linux_driver), GLIDER / "binaries/linux64/Glider.so", *flight, tmp_path / "linux.csv"],
                              check=True, capture_output=True, text=True)
    result = wine(drivers["bench"], windows_path(GLIDER / "binaries/win64/Glider.dll"), *flight,
                  windows_path(tmp_path / "windows.csv"))
    assert result.returncode == 0, result.stdout + result.stderr
    if manoeuvre == "on":
        counts = ("integrator_steps", "rhs_evaluations", "stiff_steps")
        here, there = json.loads(on_linux.stdout), json.loads(result.stdout)
        assert [here[c] for c in counts] == [there[c] for c in counts], (here, there)
    linux = np.loadtxt(tmp_path / "linux.csv", delimiter=",", skiprows=1)
    windows = np.loadtxt(tmp_path / "windows.csv", delimiter=",", skiprows=1)
    assert linux.shape == windows.shape == (2001, 4)  # time, x, y, z
    assert np.ptp(linux[:, 3]) > 20  # a real saw-tooth: four dives and climbs of tens of metres
    assert (np.ptp(linux[:, 2]) > 100) == (manoeuvre == "on")  # out of the plane: carried across its heading
    np.testing.assert_array_equal(windows[:, 0], linux[:, 0])
    np.testing.assert_allclose(windows[:, 1:], linux[:, 1:], rtol=0, atol=1e-9)


def test_build_without_the_cross_compiler_names_setup_sh_in_one_line(fmu):
    result = subprocess.run(["bash", str(REPO / "build.sh")], cwd=REPO, capture_output=True, text=True,
                            env={**os.environ, "WIN_CC": "no-such-mingw-gcc"})
    assert result.returncode == 1 and result.stdout == ""
    assert len(result.stderr.splitlines()) == 1 and "run ./setup.sh" in result.stderr
