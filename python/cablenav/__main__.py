"""python -m cablenav: the cablenav command line."""

import sys

from .cli import main

sys.exit(main())
