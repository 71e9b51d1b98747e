"""training.doc_tables: every table renders from the committed results, into a section its file has."""

import pytest

from residual_gait.training.doc_tables import merged_rows, replace_section, seeds_comparison_table, tables


def test_every_table_renders_into_its_section():
    for path, sections in tables().items():
        text = path.read_text()
        for name, body in sections.items():
            assert body.strip(), (path.name, name)
            assert replace_section(text, name, body).count(body) == 1, (path.name, name)


def test_merged_rows_adds_a_later_runs_rows_and_checks_the_shared_ones():
    first = {"settings": 1, "controllers": {"baseline": {"x": 1}, "v4": {"x": 2}}}
    later = {"settings": 1, "controllers": {"baseline": {"x": 1}, "v5": {"x": 3}}}
    assert merged_rows(first, later, "controllers", 1)["controllers"] == {"baseline": {"x": 1}, "v4": {"x": 2},
                                                                      "v5": {"x": 3}}  # fmt: skip
    assert "v5" not in first["controllers"]
    with pytest.raises(ValueError, match="baseline"):
        merged_rows(first, {**later, "controllers": {"baseline": {"x": 9}}}, "controllers", 1)
    last_bits = {**later, "controllers": {"baseline": {"x": 1 + 1e-12}}}
    assert merged_rows(first, last_bits, "controllers", 1)["controllers"]["baseline"] == {"x": 1}
    with pytest.raises(ValueError, match="settings"):
        merged_rows(first, {**later, "settings": 2}, "controllers", 1)
    evaluation = {"scenarios": {"walk": {"stepping": {"x": 1}}}}
    added = merged_rows(evaluation, {"scenarios": {"walk": {"stepping": {"x": 1}, "v5": {"x": 4}}}}, "scenarios", 2)
    assert added["scenarios"]["walk"] == {"stepping": {"x": 1}, "v5": {"x": 4}}
    with pytest.raises(ValueError, match="other"):
        merged_rows(evaluation, {"scenarios": {"other": {}}}, "scenarios", 2)


def test_seeds_comparison_table_leaves_out_the_skipped_scenarios():
    def report(rmse: float) -> dict:
        row = {"zmp_rmse_cm": {"mean": rmse, "min": rmse, "max": rmse}}
        return {"runs": {"a": {}}, "aggregate": {"paper-40-0.8": row, "random + DR": row}}

    table = seeds_comparison_table(report(3.0), report(2.7), "candidate", ("random + DR",))
    assert "paper-40-0.8" in table and "0.900" in table
    assert "random + DR" not in table
    assert "random + DR" in seeds_comparison_table(report(3.0), report(2.7), "candidate")


def test_speed_cells_table_marks_newly_tracked_cells_and_falls():
    """Cells up to the top speed in speed order, ``without -> with``; bold where the second run newly tracks under
    6 cm, falls in brackets, the last row ``speed_tracked_below`` of both."""
    from residual_gait.training.doc_tables import speed_cells_table

    def envelope(rmse_fast: float, falls: float, tracked: float) -> dict:
        grid = [{"step_length": 0.4, "single_support": 0.4, "commanded_speed": 0.8, "reachable": True,
                 "zmp_rmse_cm": rmse_fast, "fall_rate": falls},
                {"step_length": 0.3, "single_support": 0.9, "commanded_speed": 0.3, "reachable": True,
                 "zmp_rmse_cm": 2.5, "fall_rate": 0.0},
                {"step_length": 0.6, "single_support": 0.3, "commanded_speed": 1.5, "reachable": True,
                 "zmp_rmse_cm": 20.0, "fall_rate": 1.0}]  # fmt: skip
        controller = {"speed_grid": grid, "speed_tracked_below": tracked}
        return {"settings": {"episodes": 10}, "controllers": {"v4": controller}}

    table = speed_cells_table(envelope(7.28, 0.1, 0.67), envelope(5.79, 0.0, 0.8), ("v4",))
    lines = table.splitlines()
    assert lines[2].startswith("| 0.3 / 0.9 ") and lines[3].startswith("| 0.4 / 0.4 ")
    assert "7.28 (1) -> **5.79**" in lines[3]
    assert len(lines) == 5  # header, rule, two cells (the 1.5 m/s one is above the top speed), tracked below
    assert lines[-1].endswith("0.67 -> 0.80 |")
