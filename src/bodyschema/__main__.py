"""``python -m bodyschema`` runs the command line."""

import sys

from bodyschema.cli import main

sys.exit(main())
