"""Print the newest SIMD family this CPU has, as a value for numpy's ``NPY_DISABLE_CPU_FEATURES``.

``make test`` runs the ``float_paths`` tests a second time with these turned off, so that numpy takes older code
paths whose results differ in the last bits, as they do on a machine with another CPU: a test whose tolerance is
too tight for another CPU fails here too. Prints nothing when the CPU has neither family (the second pass then
repeats the first).

Run as ``python tests/newest_simd.py``.
"""

from __future__ import annotations

from numpy._core._multiarray_umath import __cpu_features__ as CPU_FEATURES

AVX512 = [name for name in CPU_FEATURES if name.startswith("AVX512")] + ["X86_V4"]
AVX2 = ["AVX2", "FMA3", "X86_V3"]
"""x86-64's two newest families in numpy's names; Arm's are left alone (none of this project's machines)."""


def newest_family() -> list[str]:
    """The features of the newest family the CPU has and numpy dispatches to (not its baseline)."""
    for family in (AVX512, AVX2):
        present = [name for name in family if CPU_FEATURES.get(name)]
        if present:
            return present
    return []


if __name__ == "__main__":
    print(" ".join(newest_family()))
