"""Fixtures of the vtap_report tests: synthetic experiments written by independent writers (rosbags, mcap)."""
import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))

import synthetic_bag  # noqa: E402


@pytest.fixture(scope="session")
def rosbags_bag(tmp_path_factory) -> pathlib.Path:
    """A rosbag2 bag directory (metadata.yaml + .mcap) written by rosbags, two species, no scenario inside."""
    return synthetic_bag.write_bag(tmp_path_factory.mktemp("bags") / "synthetic_bag")


@pytest.fixture(scope="session")
def mcap_file(tmp_path_factory) -> pathlib.Path:
    """One .mcap written by the mcap writer (ros2 profile, 4 kB zstd chunks) with the scenario as metadata."""
    return synthetic_bag.write_mcap(tmp_path_factory.mktemp("mcap") / "synthetic.mcap")
