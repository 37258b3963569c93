"""An agent-process wrapper for ``swarm-launch --agent-prefix``: runs the command it is given, and when asked to
stop (SIGINT) passes the signal on and exits only ``SECONDS`` after the command has: an agent process as slow to
stop as one on a loaded machine. Usage: ``python tests/slow_exit.py SECONDS CMD...``."""
import signal
import subprocess
import sys
import time

delay, cmd = float(sys.argv[1]), sys.argv[2:]
child = subprocess.Popen(cmd)
signal.signal(signal.SIGINT, lambda *_: child.send_signal(signal.SIGINT))
code = child.wait()
time.sleep(delay)
sys.exit(code)
