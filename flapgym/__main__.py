import sys

from flapgym.cli import main

sys.exit(main())
