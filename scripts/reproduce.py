"""Thin entry for the paper's experiments: the same as ``taskwrench reproduce [--quick]``."""

import sys

from taskwrench.cli import main

if __name__ == "__main__":
    sys.exit(main(["reproduce", *sys.argv[1:]]))
