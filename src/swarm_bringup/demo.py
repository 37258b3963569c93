"""``swarm-demo`` (``make demo``): the main job on the default setup.

10 foot-bots start in a cluster beside the cross payload and spread around it with the paper's potential method,
on the real ROS 2 graph, recorded to MCAP; then the summary and the figure are written next to the bag under runs/.
Extra arguments go to ``swarm-launch`` (e.g. ``swarm-demo --method potential-refine``).
"""
from __future__ import annotations

import sys

from .launch import main as launch_main


def main(argv=None) -> int:
    args = list(sys.argv[1:] if argv is None else argv)
    defaults = ["--shape", "cross", "--robots", "10", "--method", "potential", "--duration", "60", "--plot"]
    code = launch_main(defaults + args, prog="swarm-demo")
    print("demo files: run.mcap (open it in Foxglove, or 'swarm-replay <bag>'), run.summary.json, run.png "
          "in the run folder above")
    return code


if __name__ == "__main__":
    sys.exit(main())
