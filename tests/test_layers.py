"""The layers of the code, written once: which package may import which (any import, at the top of a module or
inside a function), and which modules may import rclpy. A module that imports a package above it, or a pure core
that imports rclpy, fails here with the file and the line."""
import ast
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"

# package -> the project packages it may import (besides itself); from the bottom up
LAYERS = {
    "swarm_core": set(),
    "swarm_ros_util": {"swarm_core"},
    "swarm_sim": {"swarm_core", "swarm_ros_util"},
    "oddrugs_planner": {"swarm_core", "swarm_ros_util"},
    "swarm_agent": {"swarm_core", "swarm_ros_util", "oddrugs_planner"},   # the agent node asks /plan_grasp
    "swarm_bags": {"swarm_core", "swarm_ros_util", "swarm_agent"},         # the recorder, bag reading (agent states)
    "swarm_view": {"swarm_core", "swarm_ros_util", "swarm_agent", "swarm_bags"},    # figures, Foxglove, replay
    "swarm_bringup": {"swarm_core", "swarm_ros_util", "swarm_sim", "oddrugs_planner", "swarm_agent", "swarm_bags",
                      "swarm_view"},                                       # launching a run
    "swarm_studies": {"swarm_core", "swarm_ros_util", "swarm_sim", "oddrugs_planner", "swarm_agent", "swarm_bags",
                      "swarm_view", "swarm_bringup"},                      # the sweeps, equilibria, the offline loop
}
# the modules that may import rclpy (ROS plumbing); every other module is pure
ROS_MODULES = {
    "swarm_ros_util/__init__.py", "swarm_sim/node.py", "swarm_agent/node.py", "oddrugs_planner/node.py",
    "oddrugs_planner/cli.py", "oddrugs_planner/client.py", "swarm_bringup/launch.py", "swarm_bringup/live.py",
    "swarm_bringup/graph.py", "swarm_bags/recorder.py", "swarm_view/replay.py", "swarm_view/foxglove_bridge.py",
    "swarm_studies/experiments.py", "swarm_bringup/demo.py",
}


def imports(path: Path):
    """(line, top-level package) of every absolute import in the file (relative ones stay in the package)."""
    tree = ast.parse(path.read_text(), str(path))
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for a in node.names:
                yield node.lineno, a.name.split(".")[0]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            yield node.lineno, node.module.split(".")[0]


def modules():
    return sorted(p for pkg in LAYERS for p in (SRC / pkg).rglob("*.py"))


@pytest.mark.parametrize("path", modules(), ids=lambda p: str(p.relative_to(SRC)))
def test_no_module_imports_a_package_above_it_and_pure_cores_stay_pure(path):
    rel = path.relative_to(SRC)
    pkg = rel.parts[0]
    bad = []
    for line, top in imports(path):
        if top in LAYERS and top != pkg and top not in LAYERS[pkg]:
            bad.append(f"{rel}:{line} imports {top} (above {pkg}; allowed: {sorted(LAYERS[pkg]) or 'none'})")
        if top == "rclpy" and rel.as_posix() not in ROS_MODULES:
            bad.append(f"{rel}:{line} imports rclpy in a pure module")
    assert not bad, "\n".join(bad)


def test_the_table_names_every_package_and_ros_module():
    found = {p.name for p in SRC.iterdir() if (p / "__init__.py").exists()}
    assert found - {"swarm_msgs_py", "tf2_msgs_py"} <= set(LAYERS), "a new package needs its row in LAYERS"
    for rel in ROS_MODULES:
        assert (SRC / rel).exists(), rel
