"""``python -m hri_intent``: the same as the ``hri-intent`` command."""

import sys

from .cli import main

sys.exit(main())
