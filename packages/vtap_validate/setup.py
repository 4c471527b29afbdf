from setuptools import find_packages, setup

package_name = "vtap_validate"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools", "numpy", "matplotlib", "scipy"],
    zip_safe=True,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="Scientific validation of vtap: a registry of checks comparing headless runs of the validation "
                "scenarios with published results (wall effect, random close packing, compaction laws, flowability, "
                "the paper's Table 3-1), with plots and docs/validation.md.",
    license="Apache-2.0",
)
