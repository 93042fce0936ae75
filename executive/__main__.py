"""``python -m executive``: the athome command line."""

import sys

from executive.cli import main

sys.exit(main())
