"""`python scenarios/lab.py [--quick] [--out DIR]`: the lab scenario (see `tdfg scenario --list`)."""

import sys

from tdfg.scenarios import _common

if __name__ == "__main__":
    sys.exit(_common.main("lab", sys.argv[1:]))
