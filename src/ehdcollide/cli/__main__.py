"""``python -m ehdcollide.cli``: the ``ehd`` command."""

import sys

from ehdcollide.cli.main import main

sys.exit(main())
