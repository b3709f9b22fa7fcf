"""``python -m analysis.cli``: the ``hybridkit`` command line."""

from analysis.cli import main

raise SystemExit(main())
