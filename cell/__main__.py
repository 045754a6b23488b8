"""`python -m cell` runs the workcell command line."""

from cell.cli import main

raise SystemExit(main())
