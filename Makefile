# Quick start: `make demo` (the main job) and `make test` (the whole suite). Both set up .venv when needed.
SHELL := /bin/bash
VENV  := .venv
VPY   := $(VENV)/bin/python
PIP   := $(VPY) -m pip --disable-pip-version-check -q
MSGS  := src/swarm_msgs_py
TF2   := src/tf2_msgs_py
MSGS_SRC := $(wildcard $(MSGS)/msg/*.msg $(MSGS)/srv/*.srv) $(MSGS)/CMakeLists.txt $(MSGS)/package.xml $(MSGS)/pyproject.toml \
            $(wildcard $(TF2)/msg/*.msg) $(TF2)/CMakeLists.txt $(TF2)/package.xml $(TF2)/pyproject.toml
STAMP_BASE := $(VENV)/.stamp-base
STAMP_MSGS := $(VENV)/.stamp-msgs
STAMP_PROJ := $(VENV)/.stamp-project
PYTEST_ARGS ?=

.PHONY: install demo lint test test-fast config fuzz bench bench-sim bench-planner experiments experiments-quick equilibria clean distclean

install: $(STAMP_PROJ)

# 1. the venv with the pinned ROS 2 Jazzy wheels and what rosidl needs to build our interfaces
$(STAMP_BASE): requirements/ros.txt requirements/msgs-build.txt
	@py=$$(scripts/find_python.sh) || exit 1; \
	if [ ! -x $(VPY) ]; then echo "creating $(VENV) with $$py"; "$$py" -m venv $(VENV) || { echo "error: '$$py -m venv' failed (on Debian/Ubuntu: apt install python3-venv)"; exit 1; }; fi
	@echo "installing the ROS 2 Jazzy wheels (pinned in requirements/ros.txt)"
	$(PIP) install -r requirements/ros.txt -r requirements/msgs-build.txt
	@touch $@

# 2. swarm_msgs and tf2_msgs (no wheel exists), built by rosidl only when an interface file, its build files or the ROS pins changed
$(STAMP_MSGS): $(STAMP_BASE) $(MSGS_SRC)
	@scripts/check_toolchain.sh
	@echo "building the swarm_msgs and tf2_msgs interfaces with rosidl (about two minutes)"
	$(PIP) install --no-build-isolation --force-reinstall --no-deps ./$(MSGS) ./$(TF2)
	@$(VPY) -c "import swarm_msgs.msg, swarm_msgs.srv, tf2_msgs.msg" && touch $@

# 3. the project itself (editable) and its test tools
$(STAMP_PROJ): $(STAMP_MSGS) pyproject.toml
	$(PIP) install -e '.[test]'
	@touch $@

demo: install
	$(VENV)/bin/swarm-demo

# ruff (pinned in the test extra; rules in pyproject.toml) before the suite
lint: install
	$(VENV)/bin/ruff check src tests scripts examples

test: lint
	$(VPY) -m pytest $(PYTEST_ARGS)

# the installed parameter files (config/agent.yaml, sim.yaml), written from the parameter tables
config: install
	$(VPY) -m swarm_bringup.parameters

test-fast: lint
	SWARM_TEST_NO_DDS=1 $(VPY) -m pytest -m "not slow and not ros" $(PYTEST_ARGS)

bench: bench-planner bench-sim

bench-sim: install
	$(VPY) scripts/bench_sim.py --markdown

bench-planner: install
	$(VPY) scripts/bench_planner.py

experiments-quick: install
	$(VENV)/bin/swarm-experiments --quick

experiments: install
	$(VENV)/bin/swarm-experiments

# where the paper's dispersion (Eq. 1) can settle on each preset, for several b/a (about 2 min)
equilibria: install
	$(VENV)/bin/swarm-equilibria --ratios 0 0.1 0.5 2 10 --starts 100 --out docs/results/equilibria.md --plot docs/results/equilibria.png

clean:
	rm -rf build .pytest_cache .hypothesis $(MSGS)/build
	find . -name __pycache__ -prune -exec rm -rf {} +

distclean: clean
	rm -rf $(VENV)

# generated user cases (tests/scenarios.py) checked by invariants: N seeds; pytest lists the failing ones by seed;
# AS=METHOD runs every case with that method instead of the one it drew (make's own default AS, the assembler
# "as", is dropped: without it every case failed "AS=as: not a method")
N ?= 100
ifeq ($(origin AS),default)
AS :=
endif
fuzz: install
	SWARM_FUZZ_CASES=$(N) SWARM_FUZZ_AS=$(AS) $(VPY) -m pytest -q -rf tests/test_generated_cases.py -k fuzz $(PYTEST_ARGS)
