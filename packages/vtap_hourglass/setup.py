from setuptools import find_packages, setup

package_name = "vtap_hourglass"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools", "numpy", "scipy", "matplotlib"],
    zip_safe=True,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="Hourglass flow: fill, open, discharge and turn over a glass of engine cones; mass flow rate, clog "
                "events, Beverloo fit and clogging probability (no ROS).",
    license="Apache-2.0",
)
