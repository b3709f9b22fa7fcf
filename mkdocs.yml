site_name: hybridkit
site_description: Hybrid dynamical systems and multi-robot source seeking
docs_dir: docs
strict: true
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Composition and sampled data: composition.md
  - Source seeking (Chapter 3): source-seeking.md
  - Studies over many initial conditions: studies.md
  - Gain conditions (Appendix C): gains.md
  - Thesis mapping: thesis-mapping.md
  - Performance: performance.md
  - API reference:
      - hybrid: api/hybrid.md
      - models: api/models.md
      - analysis: api/analysis.md
exclude_docs: |
  _*.md
  scripts/
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - toc:
      permalink: true
