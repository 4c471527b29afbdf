from setuptools import find_packages, setup

package_name = "vtap_tapper"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools", "numpy"],
    zip_safe=True,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="The virtual tapper: tap-machine kinematics, the tap program, the RunTaps node.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "vtap_tapper_node = vtap_tapper.tapper_node:main",
        ],
    },
)
