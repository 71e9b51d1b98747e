"""Named layouts of the flat arrays that the env shares with its compiled kernels.

A compiled kernel reads and writes small float64 (or int64) arrays by index. Each array's layout is written once, as
named blocks in order, and the index constants the kernels use are derived from it, so a new entry is one line of
its layout and never a renumbering by hand.
"""

from __future__ import annotations

from collections.abc import Iterable


class Layout:
    """Named blocks laid end to end in a flat array.

    Args:
        blocks: ``(name, size)`` pairs in order; names are unique, sizes >= 1.
    """

    def __init__(self, blocks: Iterable[tuple[str, int]]) -> None:
        self.blocks: tuple[tuple[str, int], ...] = tuple(blocks)
        self.start: dict[str, int] = {}
        offset = 0
        for name, size in self.blocks:
            if name in self.start:
                raise ValueError(f"layout block {name!r} is named twice")
            if size < 1:
                raise ValueError(f"layout block {name!r} has size {size}; valid sizes are >= 1")
            self.start[name] = offset
            offset += size
        self.size = offset
        """Total number of entries."""
        self.slices: dict[str, slice] = {name: slice(self.start[name], self.start[name] + size)
                                         for name, size in self.blocks}  # fmt: skip

    def __getitem__(self, name: str) -> int:
        """The start index of block ``name``."""
        return self.start[name]

    @property
    def names(self) -> tuple[str, ...]:
        """The block names in order."""
        return tuple(name for name, _ in self.blocks)


def scalars(names: Iterable[str]) -> Layout:
    """A layout of one entry per name."""
    return Layout((name, 1) for name in names)


ADDRESSES = scalars(("root_x", "root_z", "root_pitch", "joint0", "soles", "robot_floor", "right_ankle_x",
                     "left_ankle_x", "com_x", "com_xd"))  # fmt: skip
"""The int64 ``addresses`` array of MuJoCo indices: qpos/qvel of the root (x, z, pitch) and of the first leg joint
(the six are contiguous), sensordata of the right sole's contact sensor (the left one follows it), of the
robot-floor contact counter, of the ankles' framepos x and of the whole-body CoM's position and velocity x."""
ROOT_X, ROOT_Z, ROOT_PITCH, JOINT0 = (ADDRESSES[n] for n in ("root_x", "root_z", "root_pitch", "joint0"))
SOLES, ROBOT_FLOOR = ADDRESSES["soles"], ADDRESSES["robot_floor"]
RIGHT_ANKLE_X, LEFT_ANKLE_X = ADDRESSES["right_ankle_x"], ADDRESSES["left_ankle_x"]
COM_X, COM_XD = ADDRESSES["com_x"], ADDRESSES["com_xd"]

STATE = Layout((("applied", 6), ("previous", 6), ("action", 6), ("zmp_error_recent", 1), ("step_residual", 2),
                ("schedule_drift", 1)))
"""The float64 ``state`` carried from step to step: the applied (filtered) action, the previous step's clipped action
(for the smoothness term), this step's clipped action, the exponential average of the ZMP error [m], and the step
residual in force (``task+step`` mode, landing and touchdown in action units; 0 when none acts), and the walk's drift
from its commanded schedule [m] (a stepping env's, ``residual_gait.envs.stepping.CommandedSchedule``; else 0)."""
APPLIED, PREVIOUS, ACTION, ZMP_ERROR_RECENT, STEP_RESIDUAL, SCHEDULE_DRIFT = (STATE[n] for n in STATE.names)
