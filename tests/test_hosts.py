"""What hosts show: fmpy's validation, the stamped modelDescription.xml, documentation/index.html generated from
modelDescription.xml and the README, model.png, and builds of one commit that are the same bytes."""

import datetime
import hashlib
import html
import os
import re
import shutil
import subprocess
import zipfile

import pytest
from fmpy import read_model_description
from fmpy.validation import validate_fmu
from matplotlib.image import imread

from conftest import REPO

FMUS = {"Glider": REPO / "modelDescription.xml", "BallastController": REPO / "fmu_src/controller/modelDescription.xml"}
SECTION = {"Glider": "The model, and every choice the paper left open", "BallastController": "The glider in a system of FMUs"}


def packaged(name, member):
    with zipfile.ZipFile(REPO / "build" / f"{name}.fmu") as z:
        return z.read(member)


def git(*args):
    return subprocess.run(["git", *args], cwd=REPO, capture_output=True, text=True, check=True).stdout.strip()


@pytest.mark.parametrize("name", FMUS)
def test_fmpy_validates_every_fmu(fmu, name):
    assert validate_fmu(str(REPO / "build" / f"{name}.fmu")) == []


@pytest.mark.parametrize("name", FMUS)
def test_the_packaged_description_is_the_source_stamped_with_tool_version_and_commit_time(fmu, name):
    text = packaged(name, "modelDescription.xml").decode()
    epoch = int(os.environ.get("SOURCE_DATE_EPOCH") or git("log", "-1", "--format=%ct"))
    when = datetime.datetime.fromtimestamp(epoch, datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    assert f'generationTool="GliderFMU {git("describe", "--always", "--dirty")}"' in text
    assert f'generationDateAndTime="{when}"' in text
    unstamped = re.sub(r'\s+generation(Tool|DateAndTime)="[^"]*"', "", text)
    assert unstamped == re.sub(r'\s+generationTool="[^"]*"', "", FMUS[name].read_text())


@pytest.mark.parametrize("name", FMUS)
def test_the_documentation_lists_every_variable_with_unit_and_default_and_the_readme_section(fmu, name):
    page = packaged(name, "documentation/index.html").decode()
    rows = {re.search(r"<code>(.*?)</code>", row).group(1): re.findall(r"<td>(.*?)</td>", row)
            for row in re.findall(r"<tr><td>.*?</tr>", page)}
    model = read_model_description(str(FMUS[name]))
    assert sorted(rows) == sorted(v.name for v in model.modelVariables)
    for v in model.modelVariables:
        _, causality, variability, unit, default, description = rows[v.name]
        assert (causality, variability, html.unescape(unit)) == (v.causality, v.variability, v.unit or ""), v.name
        assert default == ("" if v.start is None else str(v.start)) and html.unescape(description) == v.description
    assert f">{html.escape(SECTION[name])}</h2>" in page
    assert 'src="../model.png"' in page


def test_the_glider_documentation_gives_the_pump_and_tolerance_conventions(fmu):
    page = html.unescape(packaged("Glider", "documentation/index.html").decode())
    assert "pump_rate = 0.05 kg/s" in page and "Capacity and pump" in page
    assert "Error scale" in page and "tolerance" in page and "Rosenbrock" in page


@pytest.mark.parametrize("name", FMUS)
def test_model_png_is_a_picture_at_the_fmu_root(fmu, tmp_path, name):
    (tmp_path / "model.png").write_bytes(packaged(name, "model.png"))
    picture = imread(tmp_path / "model.png")
    assert picture.shape[:2] == (360, 600) and picture.std() > 0.05  # a drawing, not a blank


def test_two_builds_of_one_commit_are_the_same_bytes(fmu, tmp_path):
    """A second build, in another checkout of this one's commit and working tree (beside, not over, the build
    that the other tests read), is the same bytes."""
    def git(*args, where=REPO):
        return subprocess.run(["git", "-C", str(where), *args], check=True, capture_output=True, text=True).stdout

    def digests(root):
        return {p.relative_to(root).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
                for p in sorted((root / "build").glob("**/*.fmu"))}

    copy = tmp_path / "checkout"
    git("clone", "--quiet", "--shared", "--no-checkout", str(REPO), str(copy))
    git("checkout", "--quiet", "--detach", git("rev-parse", "HEAD").strip(), where=copy)
    # the working tree as it is here (staged or not, and new files): a build of uncommitted work too
    changed = git("diff", "--name-only", "-z", "HEAD") + git("ls-files", "--others", "--exclude-standard", "-z")
    for name in filter(None, changed.split("\0")):
        if (REPO / name).is_file():
            (copy / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(REPO / name, copy / name)
        elif (copy / name).exists():
            (copy / name).unlink()
    subprocess.run(["bash", str(copy / "build.sh")], check=True, cwd=copy, capture_output=True)
    ours = digests(REPO)
    assert digests(copy) == ours
    assert {"build/Glider.fmu", "build/BallastController.fmu", "build/fmi3/Glider.fmu",
            "build/fmi3/BallastController.fmu"} <= set(ours)  # and the cross-check tree's copies


def test_the_glider_documentation_tells_model_exchange_users_to_take_an_implicit_solver(fmu):
    page = html.unescape(packaged("Glider", "documentation/index.html").decode())
    assert "implicit" in page and "Forward Euler is stable only below" in page
