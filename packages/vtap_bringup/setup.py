from setuptools import find_packages, setup

package_name = "vtap_bringup"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="The vtap command line: start the node set, run and inspect experiments, check the installation.",
    license="Apache-2.0",
    entry_points={
        "console_scripts": [
            "vtap = vtap_bringup.cli:main",
        ],
    },
)
