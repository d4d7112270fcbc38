"""``python -m railvib`` runs the command line."""
import sys

from railvib.cli import main

sys.exit(main())
