"""pattern.replication and resgait replicate: the paper's comparison, kinematically."""

import json

import pytest

from residual_gait.pattern.models import MODEL_NAMES
from residual_gait.pattern.scenarios import PAPER_SCENARIOS, get_scenario
from residual_gait.training.cli import main
from residual_gait.training.replicate import SOLVER_WALKS


def test_scenario_windows():
    """The evaluation windows last one DS plus three steps: 2.8 s and 2.2 s."""
    assert get_scenario("paper-40-0.8").duration - get_scenario("paper-40-0.8").window_start == pytest.approx(2.8)
    assert get_scenario("paper-50-0.6").duration - get_scenario("paper-50-0.6").window_start == pytest.approx(2.2)
    with pytest.raises(ValueError, match="scenario"):
        get_scenario("paper-60-0.8")


def test_replicate_cli_json(tmp_path):
    """The CLI writes the documented JSON schema, figures, and the model ordering holds."""
    out = tmp_path / "fig"
    path = tmp_path / "r.json"
    assert main(["replicate", "--out", str(out), "--json", str(path)]) == 0
    data = json.loads(path.read_text())
    assert set(data["scenarios"]) == set(PAPER_SCENARIOS)
    for entry in data["scenarios"].values():
        for model in MODEL_NAMES:
            assert {"mse_cm2", "mse_ss_cm2", "mse_ds_cm2", "max_abs_err_cm"} <= set(entry[model])
            assert {"mse_cm2", "mse_ss_cm2", "mse_ds_cm2"} <= set(entry["paper"][model])
        mse = [entry[m]["mse_cm2"] for m in MODEL_NAMES]
        assert mse[0] > mse[1] > mse[2]
    assert len(list(out.glob("*.png"))) == 5
    # The correction's solvers on the paper's, the held-out, steady and fast walks: Newton passes never end further
    # from the design than the fixed-point ones (they stall on short single supports: 6.4 against 0.17 cm RMS).
    assert set(data["solvers"]) == set(SOLVER_WALKS)
    for name, entry in data["solvers"].items():
        assert entry["newton"]["mse_cm2"] <= entry["fixed_point"]["mse_cm2"], name
    assert data["solvers"]["steady-30-0.3"]["fixed_point"]["mse_cm2"] > 10 * data["solvers"]["steady-30-0.3"]["newton"][
        "mse_cm2"]
