# ur10_catch: every target does its own set-up, idempotently, on a fresh Debian 11, 12 or 13 machine.
#   make demo   set up, then run the simulation and the controller headless for a few throws
#   make test   set up, then lint and run every test (pytest on the core, rostest on the nodes)
#   make bench  set up, then benchmark the strategies and write docs/benchmarks.md
SHELL := /bin/bash
.DEFAULT_GOAL := help

BUILD := $(CURDIR)/build
VENV := $(BUILD)/venv
PY := $(VENV)/bin/python
WS := $(BUILD)/ws
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)
SEED ?= 7
THROWS ?= 3
STRATEGY ?= greedy

# RViz loads its icons through Qt's SVG image plugin, which it does not pull in: Qt 5 on Debian 11 and 12, Qt 6
# on 13.
DEBIAN_CODENAME := $(shell . /etc/os-release 2>/dev/null && echo $$VERSION_CODENAME)
RVIZ_SVG := $(if $(filter bullseye bookworm,$(DEBIAN_CODENAME)),libqt5svg5,qt6-svg-plugins)
# The numerical stack is the distribution's own, as on the course's Noetic machines: course code run with python3
# in a sourced shell gets Debian's numpy, which the venv below does not shadow (README, "Install").
DIST_PYTHON := python3-numpy python3-scipy python3-matplotlib python3-pil
APT_PACKAGES := ros-core ros-environment catkin cmake gcc g++ python3-dev python3-venv \
	python3-rospy python3-roslaunch python3-rostest python3-rosservice python3-rostopic \
	python3-rosnode python3-rosmsg python3-std-msgs python3-geometry-msgs python3-sensor-msgs \
	python3-std-srvs python3-genmsg python3-genpy python3-catkin-pkg rospack-tools \
	libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev libstd-srvs-dev ros-std-msgs ros-geometry-msgs \
	rosbash ros-robot-state-publisher tf-tools libtf-dev python3-tf python3-tf2-ros python3-tf2-msgs iproute2 \
	python3-rosbag python3-visualization-msgs python3-yaml rviz $(RVIZ_SVG) xvfb x11-apps imagemagick \
	$(DIST_PYTHON)
APT_PACKAGES += python3-tk python3-pil.imagetk
# The grader (docs/grading.md): each submission in a bubblewrap sandbox on a libfaketime clock.
APT_PACKAGES += bubblewrap faketime x11-utils
# The ROS environment for a command: the workspace overlay (whose env hook adds the venv), and the master,
# roslaunch and every node on loopback only, whatever the shell's environment says (docs/network.md, "Loopback by default").
# Opened deliberately from the command line only: make demo ROS_IP=192.168.1.10 ROS_MASTER_URI=http://...
ROS_IP := 127.0.0.1
ROS_MASTER_URI := http://127.0.0.1:11311
# roscpp nodes bind their XML-RPC server to every interface; on loopback the launch files preload a shim
# (native/loopback_bind.c) into them that binds 127.0.0.1 instead.
LOOPBACK_PRELOAD := $(if $(filter 127.%,$(ROS_IP)),$(WS)/devel/lib/libur10_catch_loopback.so)
ROSENV := source $(WS)/devel/setup.bash && export ROS_HOME=$(BUILD)/ros_home ROS_IP=$(ROS_IP) \
	ROS_HOSTNAME=$(ROS_IP) ROS_MASTER_URI=$(ROS_MASTER_URI) UR10_CATCH_LOOPBACK_PRELOAD=$(LOOPBACK_PRELOAD) &&

.PHONY: help setup apt venv workspace demo test lint unit rostest test-compat bench train clean

help:
	@echo "make demo | make test | make bench | make setup | make test-compat | make train | make clean"

setup: $(BUILD)/.apt.stamp $(BUILD)/.venv.stamp $(BUILD)/.ws.stamp

apt: $(BUILD)/.apt.stamp
$(BUILD)/.apt.stamp: Makefile
	@mkdir -p $(BUILD)
	@ok=$$(dpkg-query -W -f='$${Status}\n' $(APT_PACKAGES) 2>/dev/null | grep -c 'install ok installed'); \
	if [ "$$ok" = "$(words $(APT_PACKAGES))" ]; then echo "ROS 1 packages: installed"; else \
	  $(SUDO) apt-get update && DEBIAN_FRONTEND=noninteractive \
	  $(SUDO) apt-get install -y --no-install-recommends $(APT_PACKAGES); fi
	@touch $@

venv: $(BUILD)/.venv.stamp
# Made anew whenever requirements.txt changes, so nothing an older list installed is left to shadow Debian's
# packages. pip is held to the distribution's numpy, scipy, matplotlib and pillow (the constraints file): a pin
# that needs a newer one fails here rather than installing a second numpy over Debian's.
$(BUILD)/.venv.stamp: requirements.txt $(BUILD)/.apt.stamp
	rm -rf $(VENV) && /usr/bin/python3 -m venv --system-site-packages $(VENV)
	$(PY) -c "from importlib.metadata import version as v; print(*(f'{p}=={v(p)}' for p in \
	  ('numpy', 'scipy', 'matplotlib', 'Pillow')), sep='\n')" > $(BUILD)/dist-python.txt
	$(PY) -m pip install --disable-pip-version-check -q -r requirements.txt -c $(BUILD)/dist-python.txt
	$(PY) -c "import site, pathlib; pathlib.Path(site.getsitepackages()[0], 'ur10_catch_src.pth').write_text('$(CURDIR)/src\n')"
	@touch $@

workspace: $(BUILD)/.ws.stamp
$(BUILD)/.ws.stamp: $(BUILD)/.venv.stamp CMakeLists.txt package.xml setup.py $(wildcard msg/*.msg srv/*.srv env-hooks/* native/*) \
		$(wildcard compat/*/package.xml compat/*/CMakeLists.txt compat/*/setup.py compat/*/srv/*.srv compat/*/msg/*.msg) \
		compat/link-into-workspace.sh
	@# The package in the workspace links to each top-level entry of the repository but build/ itself
	@# (a link to the whole root would make roslaunch's file search walk build/ws/... forever); each
	@# package under compat/ (the course's robot_control_simulation, the UR driver's message types where
	@# the machine lacks them) is linked beside it (docs/driver.md, "Message types").
	[ ! -L $(WS)/src/ur10_catch ] || rm $(WS)/src/ur10_catch
	mkdir -p $(WS)/src/ur10_catch
	for f in $(filter-out build compat,$(wildcard *)); do ln -sfn $(CURDIR)/$$f $(WS)/src/ur10_catch/$$f; done
	compat/link-into-workspace.sh $(WS)/src
	cd $(WS) && catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 -DUR10_CATCH_VENV=$(VENV) > $(BUILD)/catkin_make.log 2>&1 \
	  || { tail -40 $(BUILD)/catkin_make.log; exit 1; }
	@touch $@

# The launcher is roslaunch with an exit status: the controller's (docs/ros.md, "Exit status, bad arguments, faults").
demo: setup
	$(ROSENV) $(PY) -m ur10_catch.ros.launcher --until catch_controller ur10_catch catch.launch required:=false \
	  throws:=$(THROWS) seed:=$(SEED) strategy:=$(STRATEGY)

test: setup lint unit rostest

lint: $(BUILD)/.venv.stamp
	$(VENV)/bin/ruff check src scripts tests examples tools

unit: $(BUILD)/.venv.stamp
	$(PY) -m pytest -q tests

# Without --text rostest's exit code says whether the tests passed; the logs go to build/.
rostest: setup
	$(ROSENV) tests/rostest_all.sh $(BUILD)

# The core's pytest suite on the oldest versions supported, ROS Noetic's (Ubuntu 20.04's): Python 3.8 and
# requirements-compat.txt's pins (numpy 1.17.4, scipy 1.3.3, pybullet 3.2.5, lark 1.1.0, ...) in
# build/venv-compat, without ROS (the tests that need rospy, gymnasium or ray skip, saying why; those that build
# an install space or a pip venv from the checkout, and those of what make setup adds, are make test's). Not part
# of make test. The interpreter:
# PY38=..., else pyenv's 3.8 (pyenv prefix 3.8), else python3.8 on PATH.
VENV_COMPAT := $(BUILD)/venv-compat
test-compat: $(BUILD)/.venv-compat.stamp
	$(VENV_COMPAT)/bin/python -m pytest -q -rs -m "not install and not setup" tests

$(BUILD)/.venv-compat.stamp: requirements-compat.txt
	@mkdir -p $(BUILD)
	@[ -x $(VENV_COMPAT)/bin/python ] || { \
	  for py in "$(PY38)" "$$(pyenv prefix 3.8 2>/dev/null | head -1)/bin/python" "$$(command -v python3.8)" \
	    $${PYENV_ROOT:-$$HOME/.pyenv}/versions/3.8*/bin/python; do \
	    [ -x "$$py" ] && "$$py" -c 'import sys; assert sys.version_info[:2] == (3, 8)' 2>/dev/null && break; py=; done; \
	  [ -n "$$py" ] || { echo "make test-compat needs a Python 3.8: 'pyenv install 3.8' (https://github.com/pyenv/pyenv)," \
	    "or Ubuntu 20.04's python3.8 and python3.8-venv, or PY38=/path/to/python3.8" >&2; exit 1; }; \
	  echo "$$py -m venv $(VENV_COMPAT)"; "$$py" -m venv $(VENV_COMPAT); }
	$(VENV_COMPAT)/bin/python -m pip install --disable-pip-version-check -q --only-binary=:all: -r requirements-compat.txt
	$(VENV_COMPAT)/bin/python -c "import site, pathlib; pathlib.Path(site.getsitepackages()[0], 'ur10_catch_src.pth').write_text('$(CURDIR)/src\n')"
	@touch $@

# The default suite (200 throws, seed 2026) for every strategy in each cell of the sweep: both profiles
# (exact, coursework) x three sensor noise levels (none, 0.005 m / 0.5 deg, 0.01 m / 1 deg); a second
# suite (seed 7, exact, no noise), the report with its plots and a recording, the first 10 throws again
# through the real nodes (--ros), every record in build/bench.json.
BENCH_ARGS ?=
bench: setup
	$(PY) -m ur10_catch.bench --sweep profile=exact,coursework noise=0:0,0.005:0.5,0.01:1 --also-seed 7 --report docs/ \
	  --record docs/img/throw.gif --ros --ros-setup $(WS)/devel/setup.bash --json build/bench.json $(BENCH_ARGS)

# The learned strategy's policy (docs/learned.md), not part of make test: PPO in build/venv-train
# (requirements-train.txt: Stable-Baselines3 and torch's CPU build) for TRAIN_STEPS env steps (seeded: the same
# run again; TRAIN_MINUTES of wall time stops it sooner on a slow machine), the best held-out policy shipped as src/ur10_catch/data/learned_policy.npz, its curve in docs/img/learned_curve.png
# and build/train/learned/; then the shipped file, run by numpy, on 1,000 unseen throws of each profile beside
# greedy and model (build/train/evaluation.json).
VENV_TRAIN := $(BUILD)/venv-train
TRAIN_STEPS ?= 1000000
TRAIN_MINUTES ?= 55
EVAL_ARGS := --throws 1000 --seed 31 --max-moves 100 --no-progress
train: $(BUILD)/.venv-train.stamp
	$(VENV_TRAIN)/bin/python tools/train_learned.py --steps $(TRAIN_STEPS) --minutes $(TRAIN_MINUTES) --out $(BUILD)/train/learned \
	  --ship src/ur10_catch/data/learned_policy.npz --plot docs/img/learned_curve.png
	$(PY) -m ur10_catch.bench --strategies learned,greedy,model --profile coursework --also-profile exact $(EVAL_ARGS) \
	  --json $(BUILD)/train/evaluation.json

$(BUILD)/.venv-train.stamp: requirements.txt requirements-train.txt $(BUILD)/.venv.stamp
	rm -rf $(VENV_TRAIN) && /usr/bin/python3 -m venv --system-site-packages $(VENV_TRAIN)
	$(VENV_TRAIN)/bin/python -m pip install --disable-pip-version-check -q -r requirements.txt -r requirements-train.txt \
	  -c $(BUILD)/dist-python.txt
	$(VENV_TRAIN)/bin/python -c "import site, pathlib; pathlib.Path(site.getsitepackages()[0], 'ur10_catch_src.pth').write_text('$(CURDIR)/src\n')"
	@touch $@

clean:
	rm -rf $(BUILD)
