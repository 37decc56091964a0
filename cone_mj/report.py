"""`python -m cone_mj.report SWEEP_DIR [--out DIR]`: the report command of cone_mj.analysis.report."""

import sys

from cone_mj.analysis.report import main

__all__ = ["main"]

if __name__ == "__main__":
    sys.exit(main())
