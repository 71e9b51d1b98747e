"""The installed package: one import root that a user's own folders cannot hide, and a wheel that ships what it needs.

These run the README's own snippet in fresh interpreters, from folders a user might have.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DECOY = "raise ImportError('the user\\'s own {name} package was imported instead of residual_gait.{name}')\n"


def readme_snippet() -> str:
    """The first Python block of the README's section "Using the environment"."""
    section = ROOT.joinpath("README.md").read_text().split("## Using the environment", 1)[1]
    match = re.search(r"```python\n(.*?)```", section, re.DOTALL)
    assert match, "the README's 'Using the environment' section has no python block"
    return match.group(1)


def make_decoys(folder: Path) -> None:
    """Packages ``envs``, ``pattern`` and ``training`` in ``folder`` that fail loudly when imported."""
    for name in ("envs", "pattern", "training"):
        (folder / name).mkdir(parents=True)
        (folder / name / "__init__.py").write_text(DECOY.format(name=name))


def run_python(code: str, cwd: Path, extra_path: Path | None = None) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    if extra_path is not None:
        env["PYTHONPATH"] = str(extra_path)
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True,
                          timeout=300, check=False)  # fmt: skip


def test_readme_snippet_runs_beside_the_users_own_envs_pattern_training(tmp_path):
    """From a project folder with its own envs/, pattern/ and training/, the README's snippet makes, resets and steps
    the env (the user's folder is first on sys.path, as in a notebook or `python -m`)."""
    make_decoys(tmp_path)
    result = run_python(readme_snippet() + "\nprint('stepped', env.spec.id)", tmp_path)
    assert result.returncode == 0, result.stderr
    assert "stepped ResidualGait-v" in result.stdout


def test_an_envs_package_on_the_path_does_not_break_it(tmp_path):
    """A package named envs installed on the path (here a decoy on PYTHONPATH) leaves the env ids working."""
    site = tmp_path / "site"
    make_decoys(site)
    code = ("import gymnasium as gym\n"
            "env = gym.make('residual_gait.envs:ResidualGait-v1')\n"
            "env.reset(seed=0); env.step(env.action_space.sample()); print('ok')\n")  # fmt: skip
    result = run_python(code, tmp_path, extra_path=site)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().endswith("ok")


def test_subprocess_workers_make_the_env_by_module_id(tmp_path):
    """Gymnasium's async vector env with spawned workers (fresh interpreters) makes the env from the module:id form."""
    make_decoys(tmp_path)
    code = ("import gymnasium as gym\n"
            "envs = gym.make_vec('residual_gait.envs:ResidualGait-v1', num_envs=2, vectorization_mode='async',\n"
            "                    vector_kwargs={'context': 'spawn'})\n"
            "obs, _ = envs.reset(seed=0); envs.step(envs.action_space.sample()); envs.close()\n"
            "print(obs.shape)\n")  # fmt: skip
    result = run_python(code, tmp_path)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip().endswith("(2, 55)")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(out),
                    str(ROOT)], check=True, capture_output=True, timeout=300)  # fmt: skip
    (path,) = out.glob("residual_gait-*.whl")
    return path


def test_the_wheel_ships_the_package_and_policies_not_the_results(wheel):
    """The wheel holds residual_gait/{envs,pattern,training} with the model files, configs and shipped policies, and
    neither training/results nor top-level envs/, pattern/ or training/."""
    names = zipfile.ZipFile(wheel).namelist()
    for required in ("residual_gait/envs/assets/biped.xml", "residual_gait/envs/assets/stabilizer_kajita.yaml",
                     "residual_gait/training/configs/ppo_residual_v1.yaml",
                     "residual_gait/training/pretrained/ppo_residual_v1/model.zip",
                     "residual_gait/training/pretrained/ppo_residual_v1/vecnormalize.pkl",
                     "residual_gait/training/pretrained/ppo_residual_v1/config.yaml",
                     "residual_gait/pattern/generator.py"):  # fmt: skip
        assert required in names, required
    assert not [n for n in names if "/results/" in n or n.endswith((".png", ".gif"))]
    assert not [n for n in names if n.split("/")[0] in ("envs", "pattern", "training")]


def test_resgait_runs_from_the_installed_wheel(wheel, tmp_path):
    """Installed from the wheel alone, resgait evaluates the shipped v1 policy by name."""
    target = tmp_path / "site"
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "-q", "--target", str(target), str(wheel)],
                   check=True, capture_output=True, timeout=300)  # fmt: skip
    code = ("import sys, residual_gait.training.cli as cli\n"
            f"assert cli.__file__.startswith({str(target)!r}), cli.__file__\n"
            "sys.exit(cli.main(['evaluate', '--policy', 'ppo_residual_v1', '--scenarios', 'paper-40-0.8',\n"
            "                   '--episodes', '1']))\n")  # fmt: skip
    result = run_python(code, tmp_path, extra_path=target)
    assert result.returncode == 0, result.stderr
    assert "residual" in result.stdout
