"""Whether two runs' bags hold the same ``/swarm/state`` bytes, message by message (a refactoring's check: the same
seed must give the same run). Exit 0 when they do, 1 when not (the first differing tick is named), 2 on a bad bag.

    python scripts/same_states.py before.mcap after.mcap [--topic /swarm/state]
"""
from __future__ import annotations

import argparse
import hashlib
import sys

from swarm_bags.bag import BagError, iter_messages


def raw(path, topic: str) -> list[bytes]:
    return [bytes(m) for _, _, _, _, m in iter_messages(path, {topic}, decode=False)]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--topic", default="/swarm/state")
    o = ap.parse_args(argv)
    try:
        a, b = raw(o.a, o.topic), raw(o.b, o.topic)
    except BagError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2
    digest = [hashlib.sha256(b"".join(x)).hexdigest()[:12] for x in (a, b)]
    if a == b:
        print(f"same: {len(a)} {o.topic} messages, sha256 {digest[0]}")
        return 0
    first = next((i for i, (x, y) in enumerate(zip(a, b)) if x != y), min(len(a), len(b)))
    print(f"different: {len(a)} vs {len(b)} messages (sha256 {digest[0]} vs {digest[1]}); first difference at message "
          f"{first}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
