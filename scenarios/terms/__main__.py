"""`python -m scenarios.terms`: every error-model cross-check; table, JSON and CSV into out/terms."""

import sys

from scenarios.terms import main

sys.exit(main())
