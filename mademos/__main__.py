"""`python -m mademos`: the `mademos` command."""

import sys

from mademos.cli import main

if __name__ == "__main__":  # importing it (a docs builder does) runs nothing
    sys.exit(main())
