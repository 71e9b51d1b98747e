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
