"""The shipped folders travel in the wheel as package data (cookbot/_shipped/, found by cookbot.assets);
everything else about the package is in pyproject.toml."""

from setuptools import find_packages, setup

SHIPPED = {"cookbot._shipped.sim": "sim", "cookbot._shipped.weights": "weights",
           "cookbot._shipped.recipes": "recipes"}

setup(
    packages=find_packages(include=["cookbot", "cookbot.*"]) + list(SHIPPED),
    package_dir=SHIPPED,
    package_data={
        "cookbot._shipped.sim": ["pr2.urdf", "ros2_robot.yaml"],
        # The upstream interface files `cookbot ros2 setup` builds.
        "cookbot.hal.ros2": ["interfaces/README.md", "interfaces/*/LICENSE", "interfaces/*/*/*.msg",
                             "interfaces/*/*/*.srv", "interfaces/*/*/*.action"],
        "cookbot._shipped.weights": ["*.yaml", "*.json", "*.pt", "prompts/*.yaml"],
        "cookbot._shipped.recipes": ["*.yaml"],
    },
)
