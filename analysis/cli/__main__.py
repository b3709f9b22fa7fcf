"""``python -m analysis.cli``: the ``hybridkit`` command line."""

from analysis.cli import main

if __name__ == "__main__":  # not when a documentation tool imports the module
    raise SystemExit(main())
