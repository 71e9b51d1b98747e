"""envs.gains: the gains files that ``--stabilizer-gains`` and ``--stepping-gains`` read."""

import pytest

from residual_gait.envs import stabilizer, stepping
from residual_gait.envs.gains import read_gain_file


@pytest.mark.parametrize("module", [stabilizer, stepping])
def test_the_committed_files_read_as_their_committed_gains(module):
    """A committed gains file read as a gains file gives, per nominal, exactly the committed gains."""
    by_nominal = read_gain_file(module.GAINS_FILE, "gains")
    assert set(by_nominal) == {"none", "multibody"}
    for nominal, gains in by_nominal.items():
        committed = module.committed_gains(nominal)
        assert type(committed).from_mapping(gains, committed) == committed
        assert gains == {name: getattr(committed, name) for name in gains}


def test_bare_numbers_and_bad_documents(tmp_path):
    path = tmp_path / "gains.yaml"
    path.write_text("multibody:\n  dcm_gain: 4\n  cop_margin: {value: 0.0, unit: m}\n")
    assert read_gain_file(path, "stabilizer_gains") == {"multibody": {"dcm_gain": 4.0, "cop_margin": 0.0}}
    path.write_text("kajita2003:\n  dcm_gain: 4\n")
    with pytest.raises(ValueError, match="stabilizer_gains.*kajita2003.*valid nominals are none, multibody"):
        read_gain_file(path, "stabilizer_gains")
    path.write_text("- 1\n- 2\n")
    with pytest.raises(ValueError, match="stepping_gains.*not a mapping"):
        read_gain_file(path, "stepping_gains")
    with pytest.raises(FileNotFoundError):
        read_gain_file(tmp_path / "missing.yaml", "stepping_gains")
