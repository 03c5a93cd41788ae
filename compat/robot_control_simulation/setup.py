"""Installs the control_lib package (the course's helper library, ours) from src/ (catkin_python_setup)."""

from catkin_pkg.python_setup import generate_distutils_setup
from setuptools import setup

setup(**generate_distutils_setup(packages=["control_lib"], package_dir={"": "src"}))
