"""envs.layout and the kernels' array layouts: named blocks, no overlaps, sizes, and codes in the env's order."""

import numpy as np
import pytest

from residual_gait.envs import layout, observation, rewards, step_kernels
from residual_gait.envs.layout import Layout
from residual_gait.envs.residual_gait import REWARD_TERMS, TERMINATION_REASONS, ResidualGaitEnv, env_keywords

LAYOUTS = {"addresses": layout.ADDRESSES, "state": layout.STATE, "params": step_kernels.PARAMS,
           "out": step_kernels.OUT, "reward params": rewards.PARAMS, "reward terms": rewards.TERMS,
           "observation": observation.OBS}  # fmt: skip


@pytest.mark.parametrize("name", LAYOUTS)
def test_blocks_tile_the_array(name):
    """Each layout's blocks cover 0 .. size - 1 once each, in order."""
    lay = LAYOUTS[name]
    covered = np.concatenate([np.arange(lay.size)[block] for block in lay.slices.values()])
    np.testing.assert_array_equal(covered, np.arange(lay.size))
    assert lay.size == sum(size for _, size in lay.blocks)


def test_bad_layouts_are_refused():
    """A repeated name or an empty block is a clear error."""
    with pytest.raises(ValueError, match="twice"):
        Layout((("a", 1), ("a", 2)))
    with pytest.raises(ValueError, match="size 0"):
        Layout((("a", 0),))


def test_kernel_sizes_and_codes():
    """The derived sizes match the layouts, the reward terms sit after the reward, and the fall codes index
    TERMINATION_REASONS."""
    k = step_kernels
    assert (k.N_PARAMS, k.N_ADDRESSES, k.N_STATE, k.N_OUT) == (k.PARAMS.size, layout.ADDRESSES.size,
                                                               layout.STATE.size, k.OUT.size)  # fmt: skip
    assert k.PARAMS.slices["feedforward"] == slice(k.FEEDFORWARD, k.FEEDFORWARD + 6)
    assert [k.OUT[f"reward_{t}"] for t in REWARD_TERMS] == list(range(k.REWARD + 1, k.REWARD + 1 + len(REWARD_TERMS)))
    codes = (k.FALL_NONE, k.FALL_HEIGHT, k.FALL_PITCH, k.FALL_BODY_CONTACT)
    assert [TERMINATION_REASONS[c] for c in codes] == ["none", "torso_height", "torso_pitch", "body_contact"]
    assert rewards.TERMS.names == REWARD_TERMS


def test_every_reward_term_and_keyword_is_documented():
    """The class docstring gives each term's formula and lists each reward keyword with its default."""
    doc = ResidualGaitEnv.__doc__
    rewards_section = doc.split("## Rewards")[1].split("## Starting State")[0]
    assert rewards_section.split("\n")[1].strip() == "``reward = " + " + ".join(REWARD_TERMS) + "`` with"
    for term in REWARD_TERMS:
        assert f"* ``{term} = " in rewards_section, term
    arguments = doc.split("## Arguments")[1]
    for name, (default, _, _) in rewards.REWARD_PARAMETERS.items():
        rows = [line.strip() for line in arguments.splitlines() if line.strip().startswith("|")]
        row = next((r for r in rows if name in [n.strip() for n in r.split("|")[1].split(",")]), None)
        assert row is not None, name
        names = [n.strip() for n in row.split("|")[1].split(",")]
        defaults = [float(v) for v in row.split("|")[2].split(",")]
        assert defaults[names.index(name)] == default, name
    assert set(rewards.REWARD_PARAMETERS) <= env_keywords()


def test_unknown_reward_keyword_names_the_valid_ones():
    """A misspelt reward keyword fails before any simulation, naming the reward's keywords."""
    with pytest.raises(ValueError, match="zmp_wieght.*zmp_weight"):
        ResidualGaitEnv(zmp_wieght=2.0)
