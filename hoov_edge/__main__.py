import sys

from hoov_edge.cli import main

sys.exit(main())
