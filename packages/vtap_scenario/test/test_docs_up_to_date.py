"""docs/scenario-schema.md is generated from the schema; it must match what the code generates now."""
from pathlib import Path

from vtap_scenario.docs import generate_markdown

REPO = Path(__file__).resolve().parents[3]


def test_committed_schema_page_is_up_to_date():
    page = (REPO / "docs" / "scenario-schema.md").read_text()
    assert page == generate_markdown(), (
        "docs/scenario-schema.md is stale: run `.venv/bin/python -m vtap_scenario.docs > docs/scenario-schema.md`")


def test_page_lists_every_section_and_preset():
    page = generate_markdown()
    for needle in ("`fill.mass_kg`", "`tap.schedule`", "`measurement.wall_exclusion_m`", "`time_step.dt_s`",
                   "`outputs.particle_publish_period_s`", "`materials.<name>.rolling_friction`", "`multimodal`",
                   "`usp616_method1_high_drop`", "`paper_3mm_4hz`", "`contact_model`"):
        assert needle in page
