"""Test-wide settings: headless rendering."""

import os

os.environ.setdefault("MUJOCO_GL", "egl")
