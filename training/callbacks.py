"""SB3 callbacks: reward-term logging and evaluation on the paper scenarios."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from pathlib import Path

import numpy as np
from stable_baselines3.common.callbacks import BaseCallback

from residual_gait.envs.residual_gait import REWARD_TERMS
from residual_gait.training.metrics import summarize
from residual_gait.training.policy import MODEL_FILE, VECNORMALIZE_FILE, Policy
from residual_gait.training.rollout import run_episodes


class RewardTermsCallback(BaseCallback):
    """Logs the mean of every ``reward_<name>`` info term, the ZMP error and episode ends to TensorBoard."""

    def _on_step(self) -> bool:
        for info, done in zip(self.locals["infos"], self.locals["dones"]):
            for name in REWARD_TERMS:
                self.logger.record_mean(f"reward/{name}", info[f"reward_{name}"])
            error = info.get("zmp_error", float("nan"))
            if np.isfinite(error):
                self.logger.record_mean("zmp/abs_error_cm", 100.0 * abs(error))
            if done:
                fell = info.get("termination_reason", "none") != "none"
                self.logger.record_mean("episode/fell", float(fell))
        return True


class WallTimeBudgetCallback(BaseCallback):
    """Stops training once the run has spent ``budget_s`` of wall time (``max_wall_time_s`` in the config).

    Args:
        budget_s: the run's wall-time budget [s], the time before this session included.
        spent_s: wall time the run had already spent before this session [s] (on ``--resume``).
    """

    def __init__(self, budget_s: float, spent_s: float = 0.0) -> None:
        super().__init__()
        self.budget_s = budget_s
        self.spent_s = spent_s
        self.stopped = False
        self._start = time.perf_counter()

    def _on_training_start(self) -> None:
        self._start = time.perf_counter()

    def _on_step(self) -> bool:
        self.stopped = self.spent_s + time.perf_counter() - self._start >= self.budget_s
        return not self.stopped


class PaperScenarioEvalCallback(BaseCallback):
    """At the start of a new run and every ``eval_freq`` timesteps, walks the paper scenarios deterministically and
    logs ZMP RMSE and fall rate (``history`` also records the wall time since the start and each scenario's RMSE).

    The best model so far (lowest mean ZMP RMSE among evaluations with no
    falls, else the lowest fall rate) is saved to ``best/`` with its
    VecNormalize statistics.

    Args:
        env_kwargs: the training env's arguments (scenario excluded).
        env_id: the training env's id.
        wall_time_offset: wall time the run had already spent before this session [s] (on ``--resume``), so that
            ``history``'s wall times continue the run's clock.
        scenarios: scenario names.
        eval_freq: timesteps between evaluations.
        episodes: episodes per scenario.
        best_dir: where the best model goes.
        on_evaluation: called with each ``history`` entry as it is recorded.
    """

    def __init__(
        self,
        env_kwargs: dict,
        scenarios: Sequence[str],
        eval_freq: int,
        episodes: int,
        best_dir: Path,
        env_id: str = "ResidualGait-v0",
        wall_time_offset: float = 0.0,
        on_evaluation: Callable[[dict], None] | None = None,
    ) -> None:
        super().__init__()
        self.env_kwargs = env_kwargs
        self.env_id = env_id
        self.wall_time_offset = wall_time_offset
        self.on_evaluation = on_evaluation
        self.scenarios = list(scenarios)
        self.eval_freq = eval_freq
        self.episodes = episodes
        self.best_dir = best_dir
        self.best_key: tuple[float, float] = (np.inf, np.inf)
        self.history: list[dict] = []
        self._last_eval = 0
        self._start = time.perf_counter()

    def _on_training_start(self) -> None:
        self._start = time.perf_counter()
        self._last_eval = self.num_timesteps
        if self.num_timesteps == 0:
            self.evaluate()  # the learning curve starts at the nominal gait

    def _on_step(self) -> bool:
        if self.num_timesteps - self._last_eval < self.eval_freq:
            return True
        self._last_eval = self.num_timesteps
        self.evaluate()
        return True

    def evaluate(self) -> dict:
        """Run the evaluation now, log it and keep the best model."""
        # VecNormalize.normalize_obs only reads the running statistics, so the training ones serve as they are.
        normalizer = self.model.get_vec_normalize_env()
        policy = Policy("residual", self.env_kwargs, self.env_id, model=self.model, normalizer=normalizer)
        results = {name: summarize(run_episodes(policy, name, self.episodes)) for name in self.scenarios}
        rmse = float(np.mean([r["zmp_rmse_cm"] for r in results.values()]))
        fall = float(np.mean([r["fall_rate"] for r in results.values()]))
        for name, r in results.items():
            self.logger.record(f"eval/{name}/zmp_rmse_cm", r["zmp_rmse_cm"])
        self.logger.record("eval/zmp_rmse_cm", rmse)
        self.logger.record("eval/fall_rate", fall)
        self.history.append({"timesteps": self.num_timesteps, "zmp_rmse_cm": rmse, "fall_rate": fall,
                             "wall_time_s": round(self.wall_time_offset + time.perf_counter() - self._start, 1),
                             "per_scenario_rmse_cm": {n: r["zmp_rmse_cm"] for n, r in results.items()}})  # fmt: skip
        key = (fall, rmse)
        if key < self.best_key:
            self.best_key = key
            self.best_dir.mkdir(parents=True, exist_ok=True)
            self.model.save(self.best_dir / MODEL_FILE)
            if normalizer is not None:
                normalizer.save(str(self.best_dir / VECNORMALIZE_FILE))
        if self.verbose:
            print(f"eval @ {self.num_timesteps}: ZMP RMSE {rmse:.2f} cm, fall rate {fall:.2f}")
        if self.on_evaluation is not None:
            self.on_evaluation(self.history[-1])
        return results
