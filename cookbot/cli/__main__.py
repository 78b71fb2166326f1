"""``python -m cookbot.cli``: the ``cookbot`` command."""

import sys

from cookbot.cli import main

sys.exit(main())
