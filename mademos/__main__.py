import sys

from mademos.cli import main

sys.exit(main())
