"""Metrics, scenarios, studies and the ``hybridkit`` command line, by concept.

One room per concept: ``cli/`` (one module per subcommand), ``scenarios/``
(the registry of ``hybridkit run`` scenarios), ``seeking/`` (Chapter 3),
``gains/`` (Appendix C), ``studies/`` (basin studies and line M);
:mod:`analysis.metrics` holds the trajectory metrics
of Section 3-3 that every chapter's scenarios share.
"""

from hybrid import __version__ as __version__
