"""`python -m cone_mj.experiment.ippo key=value ...` (cone_mj/experiment/ippo/command.py; docs/rl.md)."""

from __future__ import annotations

import sys

from cone_mj.experiment.ippo.command import main

if __name__ == "__main__":
    sys.exit(main())
