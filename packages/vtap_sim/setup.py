from setuptools import find_packages, setup

package_name = "vtap_sim"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml", "README.md"]),
    ],
    install_requires=["setuptools", "numpy"],
    zip_safe=True,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="The simulation node: one vtap_engine World built from a scenario, stepped in sim time, published.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "vtap_sim_node = vtap_sim.simulation_node:main",
        ],
    },
)
