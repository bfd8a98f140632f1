"""``python -m apps``: the ``medgest`` command."""

import sys

from apps.cli import main

sys.exit(main())
