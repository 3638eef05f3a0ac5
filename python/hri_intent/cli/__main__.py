"""``python -m hri_intent.cli``: the same as the ``hri-intent`` command."""

import sys

from . import main

sys.exit(main())
