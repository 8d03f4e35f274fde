# Documentation site of hydrajax: `pip install -e ".[docs]"`, then
#   python -m mkdocs build --strict --site-dir /tmp/hydrajax-site   (or `mkdocs serve`)
# tests/test_docs.py builds it the same way; .ci/run builds it after the test stages.
site_name: hydrajax
site_description: >-
  A JAX differentiable simulator of a deep-sea hydraulic force-control joint, with PI, EABC
  and EFABC controllers, robust gradient tuning and Monte-Carlo verification.
docs_dir: docs
# Nothing in docs/ but the pages and their assets goes into the site.
exclude_docs: |
  hooks/

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - toc.follow
  palette:
    - scheme: default
      primary: indigo

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - "Tutorial: your own rig": tutorials/own-rig.md
  - The model: model.md
  - "Physics: the evidence": physics.md
  - Closed loop: closed-loop.md
  - Tuning and verification: tuning-and-verification.md
  - Stability margins: margins.md
  - "Deployment: C code": deployment.md
  - Performance: performance.md
  - Findings: findings.md
  - Failure modes: failure-modes.md
  - Command line: cli.md
  - Python API: api.md
  - Working on hydrajax: development.md

# Broken links, including links to a missing heading, are warnings (--strict: errors).
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

hooks:
  # The command-line reference is rendered from the argparse parsers at build time.
  - docs/hooks/cli_reference.py
  # Committed figures under experiments/results/ and tuning/results/ are served from
  # their repository paths (no copies in docs/): pages link them as repo/<path>.
  - docs/hooks/repo_figures.py

markdown_extensions:
  - admonition
  - attr_list
  - footnotes
  - tables
  - toc:
      permalink: true
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.inlinehilite
  - pymdownx.superfences
  # Tables a study script writes (e.g. experiments/results/verify_table.md) are included at
  # build time, so a page cannot drift from its results file; a missing file fails the build.
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

extra_javascript:
  # MathJax renders the pymdownx.arithmatex (generic) output in the browser; the build
  # itself fetches nothing.
  - javascripts/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          # Static analysis (griffe): the modules are read, not imported, so no JAX
          # configuration (float64) is needed to build the reference.
          paths: [.]
          options:
            docstring_style: google
            # The docstrings document related arguments together ("amplitude_n,
            # frequency_hz: ...") and wrap attribute lists, which griffe's Google parser
            # reports as warnings (and --strict would fail on); the text renders as written.
            docstring_options:
              warnings: false
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2
            show_signature_annotations: true
            separate_signature: true
