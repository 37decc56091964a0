"""`python -m cone_mj` / `cone-mj`: the experiment runner (a Hydra app; `cone-mj --help`), on this process's
command line.

Playing one heuristic epoch moved to `python -m cone_mj.play`.
"""

from __future__ import annotations

import sys


def main() -> int:
    from cone_mj.experiment.cli import main as cli_main

    return cli_main()


if __name__ == "__main__":
    sys.exit(main())
