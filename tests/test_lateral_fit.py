"""A lateral fit that ends farther from the record than no model at all is refused (kept only with
--allow-degenerate, which says so): it is a start far from the glider's, or a local minimum, not a result."""

import json

import pytest

from conftest import REPO, harness, one_line_error
from harness.fmu import parameter_defaults

SEBASTIAN = REPO / "recordings" / "sebastian-2014-204-05-000.[de]bd"
# the paper glider's lateral coefficients (the FMU's defaults), with a Slocum's fin and attitude sensor at 0
PAPER_LATERAL = ("K_MY_delta", "K_MY", "K_MR", "K_MR_delta", "K_delta", "K_MY_alpha", "K_MR_alpha")


def test_a_lateral_fit_farther_from_the_record_than_a_held_heading_is_refused(fmu, tmp_path):
    if not (REPO / "recordings" / "sebastian-2014-204-05-000.dbd").exists():
        pytest.fail("the second glider's recording is missing: run ./setup.sh (it fetches it through pip)")
    defaults = parameter_defaults()
    start = tmp_path / "paper-lateral.json"
    start.write_text(json.dumps(dict({n: defaults[n] for n in PAPER_LATERAL}, fin_offset=0.0, roll_offset=0.0,
                                     attitude_misalignment=0.0)))
    out = tmp_path / "fit.json"
    # the paper glider's lateral coefficients turn a Slocum at some 30 deg/s; the rudder's moment alone improves on
    # that but cannot bring it near the record, and nothing else in the fit says so (it ends determined)
    run = harness("calibrate", SEBASTIAN, "--fit", "K_MY_delta", "--train", "0:2010", "--params", start,
                  "--output", out, "--no-progress")
    one_line_error(run, 1, "the lateral fit: the data do not determine K_MY_delta: it ended farther from the record "
                           "than a glider that holds its heading (heading rate RMS", "deg/s against 0.727",
                   "--vehicle or --params")
    assert not out.exists()
