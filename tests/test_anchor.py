"""The KL anchor (training/anchor.py): PPO's loss plus the KL to the frozen warm start on the source's actions."""

from __future__ import annotations

import copy
import json
import zipfile
from unittest import mock

import numpy as np
import pytest
import torch
import yaml
from stable_baselines3 import PPO
from test_warm_start import V2_CONFIG

from residual_gait.training.anchor import REFERENCE_FILE, AnchoredPPO, policy_copy
from residual_gait.training.config import validate_config
from residual_gait.training.policy import PRETRAINED
from residual_gait.training.train import make_envs, make_model, train
from residual_gait.training.warm_start import warm_start

SOURCE = PRETRAINED / "ppo_residual_v1"
CONFIG = {**V2_CONFIG, "env_id": "ResidualGait-v3", "seed": 4, "total_timesteps": 256,
          "ppo": {"n_steps": 128, "batch_size": 64, "n_epochs": 2}, "anchor": {"kl_coef": 2.0}}  # fmt: skip
"""v1 warm-started into task+step (test_warm_start's config) on v3, with an anchor."""


@pytest.fixture(scope="module")
def anchored():
    validate_config(CONFIG)
    venv = make_envs(CONFIG)
    model = make_model(CONFIG, venv, None)
    assert isinstance(model, AnchoredPPO)
    rows = warm_start(model, venv, CONFIG, SOURCE, rollout_steps=8)
    model.set_anchor(2.0, rows)
    yield model
    venv.close()


def _observations(model, n=32):
    return torch.as_tensor(np.random.default_rng(1).normal(size=(n, model.observation_space.shape[0])),
                           dtype=torch.float32)  # fmt: skip


def _perturbed(model):
    """A copy of ``model`` whose policy has moved away from its reference (the anchor's gradient is not zero)."""
    moved = copy.copy(model)
    moved.policy = policy_copy(model.policy)
    moved.policy.optimizer = torch.optim.Adam(moved.policy.parameters())
    with torch.no_grad():
        for p in moved.policy.mlp_extractor.policy_net.parameters():
            p.add_(0.05 * torch.randn_like(p))
        moved.policy.log_std.add_(0.1)
    return moved


def test_anchors_the_source_actions_only(anchored):
    """v1 has 6 actions: the task rows are anchored, the two step rows of task+step are free."""
    assert anchored.anchor_rows == 6 and anchored.policy.log_std.shape[0] == 8


def test_kl_is_zero_at_the_reference_and_positive_away(anchored):
    obs = _observations(anchored)
    assert float(anchored.anchor_kl(obs).detach()) == pytest.approx(0.0, abs=1e-7)
    assert float(_perturbed(anchored).anchor_kl(obs).detach()) > 1e-3


def test_kl_matches_the_gaussian_formula(anchored):
    """One row's KL(N(m0, s0) || N(m, s)) = log(s/s0) + (s0^2 + (m - m0)^2) / (2 s^2) - 1/2, summed over rows."""
    moved, obs = _perturbed(anchored), _observations(anchored)
    with torch.no_grad():
        p = moved.policy.get_distribution(obs).distribution
        p0 = moved.reference.get_distribution(obs).distribution
        m, s, m0, s0 = p.loc[:, :6], p.scale[:, :6], p0.loc[:, :6], p0.scale[:, :6]
        expected = (torch.log(s / s0) + (s0**2 + (m - m0) ** 2) / (2 * s**2) - 0.5).sum(dim=1).mean()
        assert float(moved.anchor_kl(obs).detach()) == pytest.approx(float(expected), rel=1e-5)


def test_gradient_is_the_sum_of_ppo_loss_and_anchor(anchored):
    """Inside ``train()``, PPO's own steps (evaluate_actions, zero_grad, backward) give the gradient of its loss
    plus kl_coef times the anchor."""
    moved, obs = _perturbed(anchored), _observations(anchored)
    actions = torch.zeros((obs.shape[0], 8))
    params = list(moved.policy.parameters())

    def ppo_loss(values, log_prob):  # any loss of what evaluate_actions returns
        return values.pow(2).mean() - log_prob.mean()

    kls: list[float] = []
    with moved._anchored(kls):
        values, log_prob, _ = moved.policy.evaluate_actions(obs, actions)
        moved.policy.optimizer.zero_grad()
        ppo_loss(values, log_prob).backward()
        got = [p.grad.clone() if p.grad is not None else torch.zeros_like(p) for p in params]
    assert "evaluate_actions" not in vars(moved.policy)  # the hooks are gone after train()
    assert kls == [pytest.approx(float(moved.anchor_kl(obs).detach()))]

    moved.policy.optimizer.zero_grad()
    values, log_prob, _ = moved.policy.evaluate_actions(obs, actions)
    (ppo_loss(values, log_prob) + 2.0 * moved.anchor_kl(obs)).backward()
    for p, g in zip(params, got, strict=True):
        expected = p.grad if p.grad is not None else torch.zeros_like(p)
        torch.testing.assert_close(g, expected, rtol=1e-5, atol=1e-7)
    moved.policy.optimizer.zero_grad()
    (2.0 * moved.anchor_kl(obs)).backward()
    assert max(float(p.grad.abs().max()) for p in params if p.grad is not None) > 1e-3  # the anchor's own part


def _moved_model(kl_coef):
    """A fresh anchored model whose policy was moved away from its reference (the same move for every coef)."""
    config = {**CONFIG, "ppo": {**CONFIG["ppo"], "learning_rate": 1e-3}}
    venv = make_envs(config)
    model = make_model(config, venv, None)
    model.set_anchor(kl_coef, 6)
    torch.manual_seed(0)
    with torch.no_grad():
        model.policy.action_net.weight.add_(0.02 * torch.randn_like(model.policy.action_net.weight))
    return model, venv


def test_learn_pulls_the_anchored_rows_back():
    """Through SB3's own learn() and train(): from the same moved policy, one update with the anchor ends nearer
    the reference than one without, and TensorBoard gets train/anchor_kl."""
    after = {}
    for coef in (0.0, 50.0):
        model, venv = _moved_model(coef)
        obs = _observations(model)
        before = float(model.anchor_kl(obs).detach())
        model.learn(256)
        after[coef] = float(model.anchor_kl(obs).detach())
        if coef:
            with mock.patch.object(model.logger, "record", wraps=model.logger.record) as record:
                model.train()  # once more, on the same rollout
            assert "train/anchor_kl" in [call.args[0] for call in record.call_args_list]
        venv.close()
    assert after[50.0] < 0.85 * min(before, after[0.0])  # 2.40 against 3.10 and 3.25 nats when written


def test_config_checks():
    with pytest.raises(ValueError, match="anchor.kl_coef"):
        validate_config({**CONFIG, "anchor": {"kl_coef": -1.0}})
    with pytest.raises(ValueError, match="anchor: unknown keys"):
        validate_config({**CONFIG, "anchor": {"weight": 1.0}})
    with pytest.raises(ValueError, match="init_from is not"):
        validate_config({**CONFIG, "init_from": None})


def test_train_and_resume(tmp_path):
    """An anchored run saves a plain PPO model and its reference, logs the anchor's KL, and resumes."""
    path = tmp_path / "config.yaml"
    path.write_text(yaml.safe_dump(CONFIG))
    run = train(str(path), out=str(tmp_path / "run"), progress_bar=False, verbose=0)
    assert (run / REFERENCE_FILE).is_file()
    with zipfile.ZipFile(run / "model.zip") as z:
        data = json.loads(z.read("data"))
    assert not {"reference", "anchor_coef", "anchor_rows"} & set(data)  # a plain PPO model
    PPO.load(str(run / "model.zip"), device="cpu")
    train(resume=str(run), timesteps=256, progress_bar=False, verbose=0)
    (run / REFERENCE_FILE).unlink()
    with pytest.raises(ValueError, match=REFERENCE_FILE):
        train(resume=str(run), timesteps=256, progress_bar=False, verbose=0)
