from setuptools import find_packages, setup

package_name = "vtap_sweep"

setup(
    name=package_name,
    version="0.1.0",
    packages=find_packages(exclude=["test"]),
    data_files=[
        ("share/ament_index/resource_index/packages", ["resource/" + package_name]),
        ("share/" + package_name, ["package.xml"]),
    ],
    install_requires=["setuptools", "numpy", "pyyaml", "dask", "distributed", "pyarrow", "matplotlib"],
    zip_safe=True,
    maintainer="vtap developers",
    maintainer_email="vtap@example.org",
    description="Experiment sweeps (blends, seeds, tap intensity) run as independent headless tap tests on Dask "
                "distributed, resumable, collected into one tidy table with plots.",
    license="Apache-2.0",
)
