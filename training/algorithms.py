"""The RL algorithms ``resgait train`` runs: Stable-Baselines3's PPO and SAC, sb3-contrib's TQC and CrossQ.

A config names one with ``algo`` (default ``ppo``) and gives its keyword arguments in the section of that name
(``ppo:``, ``sac:``, ``tqc:``, ``crossq:``). The ``policy`` section (network, activation, initial log std, the gain
of the action-mean layer) applies to all of them, so every algorithm starts from the nominal gait.
"""

from __future__ import annotations

from typing import Any

import torch
from stable_baselines3.common.base_class import BaseAlgorithm

ALGORITHMS = ("ppo", "sac", "tqc", "crossq")
"""The values of the config key ``algo``."""
NOT_CONFIGURABLE = {"policy", "env", "seed", "device", "tensorboard_log", "policy_kwargs", "verbose",
                    "_init_setup_model"}  # fmt: skip
"""Keyword arguments that ``resgait train`` sets itself, not the config's algorithm section."""


def algorithm_class(name: str) -> type[BaseAlgorithm]:
    """The SB3 class of ``name`` (one of :data:`ALGORITHMS`)."""
    if name == "ppo":
        from stable_baselines3 import PPO

        return PPO
    if name == "sac":
        from stable_baselines3 import SAC

        return SAC
    if name == "tqc":
        from sb3_contrib import TQC

        return TQC
    if name == "crossq":
        from sb3_contrib import CrossQ

        return CrossQ
    raise ValueError(f"algo={name!r} is unknown; valid values are {', '.join(ALGORITHMS)}")


def configurable(name: str) -> set[str]:
    """The keyword arguments the config's section ``name`` may set."""
    import inspect

    return set(inspect.signature(algorithm_class(name).__init__).parameters) - NOT_CONFIGURABLE - {"self"}


def start_at_nominal(model: BaseAlgorithm, gain: float, log_std: float) -> None:
    """Re-initialise the action-mean layer orthogonally with ``gain`` and zero bias (residual RL practice), so that
    the first actions are near 0: the nominal gait. An off-policy actor's state-dependent log std starts at
    ``log_std`` too (PPO's is a parameter that its ``log_std_init`` already sets)."""
    layer = action_mean_layer(model)
    torch.nn.init.orthogonal_(layer.weight, gain=gain)
    torch.nn.init.zeros_(layer.bias)
    actor = getattr(model.policy, "actor", None)
    if actor is not None and isinstance(getattr(actor, "log_std", None), torch.nn.Linear):
        torch.nn.init.orthogonal_(actor.log_std.weight, gain=gain)
        torch.nn.init.constant_(actor.log_std.bias, log_std)


def action_mean_layer(model: BaseAlgorithm) -> torch.nn.Linear:
    """The policy's last layer, the one that outputs the mean action: PPO's ``action_net``, the actors' ``mu``."""
    policy: Any = model.policy
    layer = policy.action_net if hasattr(policy, "action_net") else policy.actor.mu
    assert isinstance(layer, torch.nn.Linear)
    return layer
