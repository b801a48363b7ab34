import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

PAPER_1 = ("[S: 38.7969, -75.1538] [Cr: 1, 10, cw, a, 1] [Mv: 180, 30, 1, n, n] [Mv: 180, 10, 1, n, n] "
           "[Mv: 180, 100, 1, n, n] [Tr: left, 14, 100, n, n] [E: 38.7968, -75.1535]")
PAPER_2 = ("[S: 38.867, -75.1356] [Mv: 180, 30, 1, n, n] [Az: d, 7.5] [Mv: 180, 30, 1, n, n] "
           "[Mv: 90, 120, 1, n, n] [Tr: right, 100, 100, n, n] [Mv: 0, 100, 1, n, n] "
           "[Tr: right, 120, 120, n, n] [Mv: 180, 20, 1, n, n] [Az: d, 2] [E: 38.867, -75.1642]")
DATA = ROOT / "tests" / "data"
# The hand-written evaluation cases the tests use: the project's own copy of the shared set
# (shared/eval/dev.jsonl), so that a clone of the repository alone runs every test.
DEV_CASES = DATA / "dev.jsonl"


@pytest.fixture(scope="module")
def browser():
    """One Debian Chromium for a module's browser tests (skipped where Playwright is missing)."""
    from tests.browser_util import launched_browser

    with launched_browser() as b:
        yield b
