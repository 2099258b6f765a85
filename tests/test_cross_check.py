"""The FMI cross-check tree that build.sh writes with tools/cross_check.py: fmpy's validator accepts it,
it holds every file for both interfaces and platforms, its reference is a real flight of the FMU, and
the validator is not a rubber stamp."""

import shutil
import subprocess
import sys

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.cross_check import validate_result
from fmpy.cross_check.validate_vendor_repo import validate_repo
from fmpy.util import read_csv

from conftest import REPO

TREE = REPO / "build" / "cross-check"
# fmpy 0.3.32's cross-check module imports from a namespace SciPy has deprecated: not ours to fix.
pytestmark = pytest.mark.filterwarnings("ignore:Please import:DeprecationWarning")


def entry(interface, platform="linux64"):
    version = read_model_description(str(REPO / "build/Glider.fmu")).generationTool.split(" ", 1)[1]
    return TREE / "fmus" / "2.0" / interface / platform / "GliderFMU" / version / "Glider"


def test_fmpys_cross_check_validator_accepts_the_tree(fmu):
    assert validate_repo(str(TREE)) == (4, 0, [])


@pytest.mark.parametrize("interface", ["cs", "me"])
@pytest.mark.parametrize("platform", ["linux64", "win64"])
def test_every_entry_holds_the_fmu_its_input_reference_options_and_readme(fmu, interface, platform):
    folder = entry(interface, platform)
    assert sorted(p.name for p in folder.iterdir()) == sorted(
        ["Glider.fmu", "Glider_in.csv", "Glider_ref.csv", "Glider_ref.opt", "README.md"])
    assert (folder / "Glider.fmu").read_bytes() == (REPO / "build/Glider.fmu").read_bytes()
    assert (folder / "Glider_ref.csv").read_text().startswith('"time","x","z","theta","speed","tank_mass"\n')
    assert f"{platform} entry" in (folder / "README.md").read_text()


@pytest.mark.parametrize("interface, fmi_type", [("cs", "CoSimulation"), ("me", "ModelExchange")])
def test_the_reference_is_a_flight_of_the_fmu(fmu, interface, fmi_type):
    folder = entry(interface)
    reference = read_csv(folder / "Glider_ref.csv")
    flown = simulate_fmu(str(folder / "Glider.fmu"), fmi_type=fmi_type, stop_time=2000, output_interval=1,
                         step_size=1 if interface == "cs" else None, relative_tolerance=1e-6,
                         input=read_csv(folder / "Glider_in.csv"), output=list(reference.dtype.names[1:]))
    flown = flown[np.append(np.diff(flown["time"]) > 0, True)]  # after each input event
    assert len(reference) == 2001 and np.ptp(reference["z"]) > 20
    for name in reference.dtype.names:
        np.testing.assert_array_equal(reference[name], flown[name], err_msg=name)


def test_the_two_interfaces_references_agree_within_the_cross_check_band(fmu):
    cs, me = read_csv(entry("cs") / "Glider_ref.csv"), read_csv(entry("me") / "Glider_ref.csv")
    assert validate_result(result=me, reference=cs, t_start=0, t_stop=2000) is None
    np.testing.assert_array_equal(me["time"], cs["time"])
    for name in ("x", "z"):
        assert np.max(np.abs(me[name] - cs[name])) < 1e-4, name  # CVODE at rtol 1e-6 against our integrator


def test_the_script_alone_writes_the_same_tree_and_the_validator_catches_a_broken_one(fmu, tmp_path):
    subprocess.run([sys.executable, str(REPO / "tools/cross_check.py"), "--out", str(tmp_path / "xc")], check=True,
                   capture_output=True)
    copy = tmp_path / "xc" / entry("cs").relative_to(TREE)
    assert (copy / "Glider_ref.csv").read_bytes() == (entry("cs") / "Glider_ref.csv").read_bytes()
    assert validate_repo(str(tmp_path / "xc")) == (4, 0, [])
    reference = copy / "Glider_ref.csv"
    reference.write_text(reference.read_text().replace('"z"', '"depth"', 1))
    shutil.rmtree(tmp_path / "xc" / "fmus" / "2.0" / "me")
    count, _, problems = validate_repo(str(tmp_path / "xc"))
    assert count == 2 and len(problems) == 1 and "'depth' does not exist" in problems[0]
