"""`python -m teamplay`: the command line."""

import sys

from teamplay.cli.main import main

sys.exit(main())
