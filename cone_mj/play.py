"""`python -m cone_mj.play`: the command line of cone_mj.experiment.play, kept at this short name."""

import sys

from cone_mj.experiment.play import main, play

__all__ = ["main", "play"]

if __name__ == "__main__":
    sys.exit(main())
