"""The KL anchor (config section ``anchor``): a warm-started PPO run kept near the policy it started as.

A warm start (``init_from``, :mod:`residual_gait.training.warm_start`) begins as a trained run. Fine-tuning it on
harder episodes (pushes, the realism preset) moves the actions it already knew, and with them its clean tracking.
The anchor adds to PPO's loss, on every minibatch,

    kl_coef * mean over the minibatch of KL( pi_0(. | o) || pi(. | o) ) over the anchored action rows,

where ``pi_0`` is the policy right after the warm start (frozen) and the anchored rows are the source's actions
(the task residual when v1 starts a ``task+step`` run). The step rows' own outputs and std are not in the term, but
the hidden layers they share with the task rows are. For the diagonal Gaussians of PPO the KL of one row is
``log(s/s0) + (s0^2 + (m - m0)^2) / (2 s^2) - 1/2``, so the anchor holds both the mean and the std. The direction is
the teacher-to-student one of policy distillation (Rusu et al., "Policy distillation", ICLR 2016) and of the
behaviour-cloning phase of phasic policy gradient (Cobbe et al., 2021), with the warm start as the teacher. In this
direction a larger std ``s`` softens the mean term, so watch the task rows' std (TensorBoard ``train/std``).
Without ``normalize.keep_source_statistics`` the anchor holds the network on inputs whose normalisation drifts, not
the source's actions on the raw observation.

:class:`AnchoredPPO` is SB3's PPO with that term: while its ``train()`` runs, the policy's ``evaluate_actions``
computes the anchor on the minibatch's observations and the optimizer's ``zero_grad`` back-propagates it, so that
PPO's own ``loss.backward()`` adds its gradient on top and the step, with gradient clipping, sees the sum. Its
saved ``model.zip`` is a plain PPO model (the frozen reference is saved beside it, :data:`REFERENCE_FILE`).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import torch
from stable_baselines3 import PPO

REFERENCE_FILE = "anchor_reference.pt"
"""The frozen reference policy's ``state_dict``, in the run directory (``--resume`` reloads it)."""


class AnchoredPPO(PPO):
    """PPO plus ``kl_coef`` times the KL from a frozen reference policy on the first ``rows`` actions.

    Call :meth:`set_anchor` before ``learn``; without it, it trains as PPO.
    """

    anchor_coef: float = 0.0
    anchor_rows: int = 0
    reference: Any = None

    def set_anchor(self, kl_coef: float, rows: int, reference_state: dict[str, torch.Tensor] | None = None) -> None:
        """Anchor the first ``rows`` actions with weight ``kl_coef`` to the current policy (frozen here), or to the
        policy whose ``state_dict`` is ``reference_state``.

        Raises:
            ValueError: ``kl_coef`` < 0, or ``rows`` outside [1, the number of actions].
        """
        n_actions = int(self.action_space.shape[0])  # type: ignore[index]
        if not kl_coef >= 0:
            raise ValueError(f"anchor.kl_coef={kl_coef!r}; valid range is >= 0")
        if not 1 <= rows <= n_actions:
            raise ValueError(f"anchor rows={rows}; valid range is [1, {n_actions}] (the policy's actions)")
        reference = policy_copy(self.policy)
        if reference_state is not None:
            reference.load_state_dict(reference_state)
        reference.set_training_mode(False)
        for p in reference.parameters():
            p.requires_grad_(False)
        self.anchor_coef, self.anchor_rows, self.reference = float(kl_coef), int(rows), reference

    def anchor_kl(self, obs: torch.Tensor) -> torch.Tensor:
        """Mean over ``obs`` (normalised observations) of the anchored rows' summed KL(reference || policy)."""
        rows = slice(0, self.anchor_rows)
        policy: Any = self.policy.get_distribution(obs).distribution  # a torch Normal (a Box action)
        with torch.no_grad():
            reference: Any = self.reference.get_distribution(obs).distribution
        p0 = torch.distributions.Normal(reference.loc[:, rows], reference.scale[:, rows])
        p = torch.distributions.Normal(policy.loc[:, rows], policy.scale[:, rows])
        return torch.distributions.kl_divergence(p0, p).sum(dim=1).mean()

    def train(self) -> None:
        if self.reference is None or self.anchor_coef == 0:
            super().train()
            return
        kls: list[float] = []
        with self._anchored(kls):
            super().train()
        self.logger.record("train/anchor_kl", sum(kls) / max(len(kls), 1))

    @contextlib.contextmanager
    def _anchored(self, kls: list[float]) -> Iterator[None]:
        """While PPO's ``train()`` runs: each minibatch's anchor loss joins its gradient (see the module)."""
        policy, optimizer = self.policy, self.policy.optimizer
        pending: list[torch.Tensor] = []

        def evaluate_actions(obs: torch.Tensor, actions: torch.Tensor) -> Any:
            pending[:] = [self.anchor_kl(obs)]  # this minibatch's, applied by the zero_grad just before its step
            return type(policy).evaluate_actions(policy, obs, actions)

        def zero_grad(set_to_none: bool = True) -> None:
            type(optimizer).zero_grad(optimizer, set_to_none=set_to_none)
            for kl in pending:
                kls.append(float(kl.detach()))
                (self.anchor_coef * kl).backward()
            pending.clear()

        policy.evaluate_actions, optimizer.zero_grad = evaluate_actions, zero_grad  # type: ignore[method-assign,assignment]
        try:
            yield
        finally:
            del policy.evaluate_actions, optimizer.zero_grad

    def _excluded_save_params(self) -> list[str]:
        return [*super()._excluded_save_params(), "reference", "anchor_coef", "anchor_rows"]

    def save_reference(self, run: Path) -> None:
        """Write the frozen reference and the anchored rows to ``run`` / :data:`REFERENCE_FILE`."""
        torch.save({"rows": self.anchor_rows, "state": self.reference.state_dict()}, run / REFERENCE_FILE)

    def load_reference(self, run: Path, kl_coef: float) -> None:
        """Anchor to the reference that ``run`` saved (``--resume``)."""
        saved = torch.load(run / REFERENCE_FILE, map_location="cpu", weights_only=True)
        self.set_anchor(kl_coef, int(saved["rows"]), saved["state"])


def policy_copy(policy: Any) -> Any:
    """A new SB3 policy with ``policy``'s constructor arguments and weights (``copy.deepcopy`` fails on a policy
    whose last distribution holds a graph)."""
    new = type(policy)(**policy._get_constructor_parameters()).to(policy.device)
    new.load_state_dict(policy.state_dict())
    return new
