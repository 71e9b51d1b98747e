"""pattern imports with numpy alone: mujoco, gymnasium and torch blocked."""

import subprocess
import sys

BLOCK = """
import sys
class Blocker:
    def find_spec(self, name, path=None, target=None):
        if name.split('.')[0] in {'mujoco', 'gymnasium', 'torch', 'stable_baselines3', 'matplotlib'}:
            raise ImportError('blocked: ' + name)
        return None
sys.meta_path.insert(0, Blocker())
import residual_gait.pattern, residual_gait.pattern.replication, residual_gait.pattern.multibody_zmp
import residual_gait.pattern.horizon, residual_gait.pattern.leg_dynamics
print('ok')
"""


def test_pattern_imports_without_simulators():
    """Importing every pattern module works when the simulation and learning libraries are blocked."""
    result = subprocess.run([sys.executable, "-c", BLOCK], capture_output=True, text=True, check=False)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "ok"
