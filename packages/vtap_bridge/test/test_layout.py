"""The Foxglove layout in msgs_config/ names only topics the bridge offers, and message paths parse."""
import pathlib

import pytest

from vtap_bridge import layout
from vtap_bridge.foxglove_bridge_node import DEFAULT_TOPICS

LAYOUT = pathlib.Path(__file__).resolve().parents[3] / "msgs_config" / "foxglove" / "vtap_layout.json"


def test_every_topic_of_the_layout_is_one_the_bridge_offers():
    names = layout.topics(layout.load(LAYOUT))
    assert {"/vtap/particles", "/vtap/packing_metrics", "/vtap/tap_report"} <= set(names)
    assert set(names) <= set(DEFAULT_TOPICS), set(names) - set(DEFAULT_TOPICS)


def test_message_paths_split_into_topic_and_fields():
    assert layout.split_path("/vtap/run_taps/_action/feedback.feedback.tap_index") == (
        "/vtap/run_taps/_action/feedback", ["feedback", "tap_index"])
    assert layout.split_path("/diagnostics.status[:]{name==\"x\"}.message") == ("/diagnostics", ["status", "message"])
    with pytest.raises(ValueError, match="not a message path"):
        layout.split_path("kinetic_energy_j")


def test_the_layout_plots_density_per_tap_and_kinetic_energy():
    paths = layout.message_paths(layout.load(LAYOUT))
    assert any(p.endswith(".apparent_density_kgpm3") for p in paths)
    assert any(p.endswith(".kinetic_energy_j") for p in paths)
