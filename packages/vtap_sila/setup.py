from setuptools import find_packages, setup

package_name = "vtap_sila"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={"vtap_sila.generated.tappeddensitytester": ["*.sila.xml", "*.proto"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
        ("share/" + package_name + "/feature", ["feature/TappedDensityTester.sila.xml"]),
    ],
    install_requires=["setuptools", "sila2"],
    zip_safe=False,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="The virtual tester as a SiLA 2 instrument: feature TappedDensityTester (RunTapTest, CancelTapTest, "
                "TesterState, LastReport) over the node set's public ROS interfaces.",
    license="Apache-2.0",
)
