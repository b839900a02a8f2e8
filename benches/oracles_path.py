"""Makes the test oracles (``tests/oracles``) importable as ``oracles`` for a
bench run as a script: ``import oracles_path`` before ``from oracles ...``."""

import sys
from pathlib import Path

TESTS = Path(__file__).resolve().parents[1] / "tests"
if str(TESTS) not in sys.path:
    sys.path.append(str(TESTS))
