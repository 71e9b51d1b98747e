"""SB3's ``VecEnv`` interface over the native vector env (``residual_gait.envs.vector.ResidualGaitVectorEnv``).

``resgait train`` uses it with ``vec_env: batch``: the training envs step together in one ``mujoco.batch``, on all
cores. Seeds follow ``make_vec_env`` (env i gets ``seed + i``), and the per-env ``info`` dicts carry SB3's
``terminal_observation`` and ``TimeLimit.truncated``. Sub-env i is bitwise the single env, so a run on ``batch``
makes the same observations, rewards and model as the same run on ``dummy`` (tested).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import gymnasium as gym
import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices, VecEnvObs, VecEnvStepReturn

from residual_gait.envs.vector import ResidualGaitVectorEnv


class BatchVecEnv(VecEnv):
    """An SB3 ``VecEnv`` whose envs are the sub-envs of one :class:`ResidualGaitVectorEnv`.

    Args:
        vector_env: the native vector env (``gym.make_vec(id, num_envs, vectorization_mode="vector_entry_point")``).
    """

    def __init__(self, vector_env: ResidualGaitVectorEnv) -> None:
        self.vector_env = vector_env
        self._actions: np.ndarray | None = None
        super().__init__(vector_env.num_envs, vector_env.single_observation_space, vector_env.single_action_space)

    @classmethod
    def make(cls, env_id: str, n_envs: int, seed: int | None = None, **env_kwargs: Any) -> BatchVecEnv:
        """The registered ``env_id`` as ``n_envs`` batched envs, seeded as ``make_vec_env`` seeds them."""
        vector = gym.make_vec(env_id, num_envs=n_envs, vectorization_mode="vector_entry_point", **env_kwargs)
        venv = cls(vector)  # type: ignore[arg-type]
        if seed is not None:
            venv.seed(seed)
        return venv

    def reset(self) -> VecEnvObs:
        options = self._options[0]
        if any(o != options for o in self._options):
            raise ValueError("set_options: the batched envs take one set of reset options for all sub-envs")
        obs, infos = self.vector_env.reset(seed=list(self._seeds), options=options or None)
        self.reset_infos = self._info_dicts(infos)
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = actions

    def step_wait(self) -> VecEnvStepReturn:
        assert self._actions is not None, "step_async first"
        obs, rewards, terminated, truncated, infos = self.vector_env.step(self._actions)
        dones = terminated | truncated
        dicts = self._info_dicts(infos)
        ended = np.flatnonzero(dones)
        if ended.size:  # as DummyVecEnv: the ended episode's last info, and its reset's info in reset_infos
            final_infos = self._info_dicts(infos["final_info"])
            for i in ended:
                self.reset_infos[i] = dicts[i]
                dicts[i] = {**final_infos[i], "terminal_observation": infos["final_obs"][i],
                            "TimeLimit.truncated": bool(truncated[i] and not terminated[i])}  # fmt: skip
        return obs, rewards.astype(np.float32), dones, dicts

    def close(self) -> None:
        self.vector_env.close()

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [self._render_one(i) for i in range(self.num_envs)]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        return [getattr(self.vector_env.envs[i], attr_name) for i in self._get_indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        for i in self._get_indices(indices):
            setattr(self.vector_env.envs[i], attr_name, value)

    def env_method(self, method_name: str, *method_args: Any, indices: VecEnvIndices = None,
                   **method_kwargs: Any) -> list[Any]:  # fmt: skip
        return [getattr(self.vector_env.envs[i], method_name)(*method_args, **method_kwargs)
                for i in self._get_indices(indices)]  # fmt: skip

    def env_is_wrapped(self, wrapper_class: type[gym.Wrapper], indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._get_indices(indices)]  # the sub-envs are bare: TimeLimit is the vector env's

    def _render_one(self, i: int) -> np.ndarray | None:
        self.vector_env.render_env = i
        return self.vector_env.render()

    def _info_dicts(self, infos: dict[str, Any]) -> list[dict[str, Any]]:
        """Gymnasium's vector ``info`` (arrays with ``_key`` masks) as one dict per env, with Python values."""
        keys = [k for k in infos if not k.startswith("_") and k not in ("final_obs", "final_info")]
        everywhere = [k for k in keys if infos[f"_{k}"].all()]
        columns = [infos[k].tolist() for k in everywhere]  # one conversion per key, not per env and key
        dicts = [dict(zip(everywhere, row)) for row in zip(*columns)] if columns else [{} for _ in range(self.num_envs)]
        for key in keys:
            if key not in everywhere:
                for i in np.flatnonzero(infos[f"_{key}"]):
                    dicts[i][key] = infos[key][i]
        return dicts
