"""training.doc_tables: every table renders from the committed results, into a section its file has."""

from residual_gait.training.doc_tables import replace_section, tables


def test_every_table_renders_into_its_section():
    for path, sections in tables().items():
        text = path.read_text()
        for name, body in sections.items():
            assert body.strip(), (path.name, name)
            assert replace_section(text, name, body).count(body) == 1, (path.name, name)
