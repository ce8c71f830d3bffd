"""`python -m ftarm`: the command line (see `ftarm.cli`)."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
