"""The measuring instruments behind tools/*.py: one module per measurement, each with its ``main(argv)``.

Not part of the installed package: they import ``ur10_catch`` (the checkout's src/, or what is installed),
and nothing in src/ imports them. The commands are tools/speed.py (its subcommands), tools/scaling.py,
tools/targets.py, tools/lookahead.py and tools/rviz_picture.py; tools/README.md lists them.
"""

# The package before numpy, as in the nodes, the bench and the tests: importing ur10_catch first sets BLAS to one
# thread and numpy's CPU dispatch (ur10_catch/__init__.py), so a tool's figures are the product's own numbers.
import ur10_catch  # noqa: F401, E402
