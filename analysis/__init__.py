"""Metrics, scenarios, studies and the ``hybridkit`` command line, by concept.

One room per concept: ``cli/`` (one module per subcommand), ``scenarios/``
(the registry of ``hybridkit run`` scenarios), ``seeking/`` (Chapter 3),
``gains/`` (Appendix C), ``studies/`` (basin studies and line M),
``claims/`` (the ledger of the thesis's claims and the reproduction report);
:mod:`analysis.metrics` holds the trajectory metrics
of Section 3-3 that every chapter's scenarios share.
"""


def __getattr__(name: str):
    # the version is read on first use, so that importing the package (as the
    # console script does before anything else) loads none of the libraries
    if name == "__version__":
        from hybrid import __version__

        return __version__
    raise AttributeError(f"module 'analysis' has no attribute {name!r}")
