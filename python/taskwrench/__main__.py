import sys

from taskwrench.cli import main

sys.exit(main())
