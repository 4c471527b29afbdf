from setuptools import find_packages, setup

package_name = "vtap_recorder"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml", "README.md"]),
    ],
    install_requires=["setuptools", "mcap", "zstandard", "pyyaml"],
    zip_safe=True,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="Records vtap experiments as rosbag2 bags (metadata.yaml + MCAP) and plays them back onto ROS topics.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "vtap_recorder_node = vtap_recorder.recorder_node:main",
            "vtap_player_node = vtap_recorder.player_node:main",
        ],
    },
)
