from setuptools import find_packages, setup

package_name = "vtap_ros_util"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    package_data={package_name: ["fastdds_service_profile.xml"]},
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools"],
    zip_safe=True,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="ROS plumbing the vtap nodes share: parameter descriptors with ranges, a node process, init to end, "
                "the Fast DDS profile of its services.",
    license="Apache-2.0",
)
