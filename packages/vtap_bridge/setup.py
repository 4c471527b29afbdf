from setuptools import find_packages, setup

package_name = "vtap_bridge"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools", "foxglove-sdk"],
    zip_safe=True,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="Live dashboards: the vtap topics on the Foxglove WebSocket protocol (foxglove-sdk), CDR with "
                "ros2msg schemas, large topics rate-limited per client.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "foxglove_bridge_node = vtap_bridge.foxglove_bridge_node:main",
        ],
    },
)
