"""The paper's reported mean-square ZMP errors (Tables 2-5), read as cm^2.

Transcribed from Eslami et al. 2016, Tables 2-5. These are the paper's numbers, shown next
to ours; nothing in the project computes them.
"""

from __future__ import annotations

PAPER_MSE_CM2: dict[str, dict[str, dict[str, float]]] = {
    "paper-40-0.8": {
        "one_mass": {"mse_ss_cm2": 93.55, "mse_ds_cm2": 64.81, "mse_cm2": 89.89},
        "three_mass": {"mse_ss_cm2": 44.04, "mse_ds_cm2": 39.60, "mse_cm2": 43.38},
        "proposed": {"mse_ss_cm2": 35.39, "mse_ds_cm2": 36.63, "mse_cm2": 35.42},
    },
    "paper-40-0.6": {
        "one_mass": {"mse_ss_cm2": 110.66, "mse_ds_cm2": 56.33, "mse_cm2": 104.04},
        "three_mass": {"mse_ss_cm2": 59.77, "mse_ds_cm2": 32.26, "mse_cm2": 56.51},
        "proposed": {"mse_ss_cm2": 40.15, "mse_ds_cm2": 29.99, "mse_cm2": 39.49},
    },
    "paper-50-0.8": {
        "one_mass": {"mse_ss_cm2": 113.25, "mse_ds_cm2": 67.57, "mse_cm2": 107.56},
        "three_mass": {"mse_ss_cm2": 48.28, "mse_ds_cm2": 33.40, "mse_cm2": 46.39},
        "proposed": {"mse_ss_cm2": 34.49, "mse_ds_cm2": 30.17, "mse_cm2": 33.88},
    },
    "paper-50-0.6": {
        "one_mass": {"mse_ss_cm2": 140.50, "mse_ds_cm2": 59.31, "mse_cm2": 129.03},
        "three_mass": {"mse_ss_cm2": 78.27, "mse_ds_cm2": 26.33, "mse_cm2": 71.12},
        "proposed": {"mse_ss_cm2": 45.72, "mse_ds_cm2": 24.25, "mse_cm2": 43.16},
    },
}
