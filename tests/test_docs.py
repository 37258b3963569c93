"""The README says what is true of the code: its test count, its markup, the example it ships."""
import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def test_readme_bold_markers_pair_up_in_every_paragraph():
    for para in re.split(r"\n\s*\n", README):
        if para.lstrip().startswith("```"):
            continue
        para = re.sub(r"`[^`]*`", "", para)                            # (code spans: `/**` is not markup)
        assert para.count("**") % 2 == 0, para[:200]
        assert not re.search(r"\*\*\w+\*\*\w", para), para[:200]         # e.g. '**The s**How'


def test_readme_test_count_is_the_real_one():
    said = re.search(r"make test\s+# ruff, then the whole suite: (\d+) tests", README)
    assert said, "the quick start's test-count line is missing"
    out = subprocess.run([sys.executable, "-m", "pytest", "--collect-only", "-q", "-p", "no:cacheprovider"],
                         cwd=ROOT, capture_output=True, text=True, timeout=300).stdout
    collected = re.search(r"(\d+) tests? collected", out)
    assert collected, out[-2000:]
    assert int(said.group(1)) == int(collected.group(1)), (said.group(0), collected.group(0))


def test_the_example_controller_uses_standard_messages_only_and_is_short():
    src = (ROOT / "examples" / "scan_follower.py").read_text()
    imports = set(re.findall(r"^(?:from|import) (\w+)", src, re.M))
    assert imports <= {"math", "rclpy", "geometry_msgs", "sensor_msgs"}, imports
    assert len(src.splitlines()) < 60
