# `python -m drake_manip`: the command line.
from .cli import main

raise SystemExit(main())
