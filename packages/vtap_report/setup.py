from setuptools import find_packages, setup

package_name = "vtap_report"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools", "numpy", "mcap", "mcap-ros2-support", "rerun-sdk", "matplotlib", "scipy"],
    zip_safe=True,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="Replay and reports: rosbag2 MCAP bags to rerun recordings, tap curves with compaction-law fits, "
                "PNG plots and Markdown/HTML summaries.",
    license="Apache-2.0",
)
