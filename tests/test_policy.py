"""training.policy: what evaluation keeps of a training config's env keywords."""

from residual_gait.training.policy import evaluation_kwargs


def test_evaluation_leaves_out_the_scenario_start_and_random_pushes():
    kwargs = {"scenario": "random-envelope", "start": "random", "push_impulse": [10, 50], "push_probability": 0.003,
              "zmp_sigma": 0.06, "push_duration": 0.1}  # fmt: skip
    assert evaluation_kwargs(kwargs) == {"zmp_sigma": 0.06, "push_duration": 0.1}
