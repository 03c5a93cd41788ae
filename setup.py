"""Installs the ur10_catch Python package from src/ (called by catkin_python_setup)."""

from setuptools import setup
from catkin_pkg.python_setup import generate_distutils_setup

setup(**generate_distutils_setup(packages=["ur10_catch", "ur10_catch.ros", "ur10_catch.strategies"],
                                 package_dir={"": "src"},
                                 package_data={"ur10_catch": ["urscript.lark"]}))  # the URScript grammar
