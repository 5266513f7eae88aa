"""`python -m gear_core` runs the `gearcore` command."""

import sys

from .cli import main

sys.exit(main())
