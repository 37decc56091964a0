"""`python -m cone_mj` / `cone-mj`: the experiment runner (a Hydra app; `cone-mj --help`).

Playing one heuristic epoch moved to `python -m cone_mj.play`.
"""

from __future__ import annotations

import sys


def main(argv=None) -> int:
    from cone_mj.experiment.cli import main as cli_main

    return cli_main(argv)


if __name__ == "__main__":
    sys.exit(main())
