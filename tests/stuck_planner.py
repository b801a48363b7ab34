"""The real planner service, except that planning a mission by the author ``stuck`` never
returns: what a planner caught in a loop looks like from outside (alive, token held, answering
nobody). Run as ``python -m tests.stuck_planner``, in place of ``w2w planner``, by the test of
the launcher's restart of a degraded service; production code carries no such hook."""

from __future__ import annotations

import sys
import threading

from services.cli import main
from services.planner.drafts import DraftStore

STUCK_AUTHOR = "stuck"
_propose = DraftStore.propose


def propose(self, tokens, author, *args, **kwargs):
    if author == STUCK_AUTHOR:
        threading.Event().wait()  # forever: only the supervisor's kill ends it
    return _propose(self, tokens, author, *args, **kwargs)


DraftStore.propose = propose

if __name__ == "__main__":
    sys.exit(main(["planner"]))
