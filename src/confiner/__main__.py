"""``python -m confiner``."""

import sys

from confiner.cli import main

sys.exit(main())
