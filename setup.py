"""Installs the ur10_catch Python package from src/, for both ways it is built.

- catkin (``catkin_python_setup()`` in CMakeLists.txt): catkin_pkg reads the version from package.xml (catkin
  requires it here); the package goes to the devel or install space.
- pip without ROS (``pip install .``): pyproject.toml's [project] holds the metadata, the dependencies and the
  entry points; this file adds only the packages and their data.
"""

import setuptools

LAYOUT = {"packages": setuptools.find_packages("src"), "package_dir": {"": "src"},
          "package_data": {"ur10_catch.course": ["urscript.lark"], "ur10_catch.data": ["*.urdf", "*.npz"]}}   # grammar, UR10, policy
# setuptools 61 and later take the metadata from pyproject.toml and warn about any given here too; older ones
# (Debian 11's 52) know only what setup() is given.
READS_PYPROJECT = int(setuptools.__version__.split(".")[0]) >= 61

try:
    from catkin_pkg.python_setup import generate_distutils_setup
except ImportError:   # no ROS: pip's build, from pyproject.toml
    setuptools.setup(**LAYOUT)
else:
    catkin = generate_distutils_setup(**LAYOUT)
    setuptools.setup(**({k: catkin[k] for k in ("name", "version", *LAYOUT)} if READS_PYPROJECT else catkin))
