# Documentation site: `scripts/build_docs.sh` (or `mkdocs build --strict`, output in site/).
#
# Why MkDocs (Material theme) + mkdocstrings-python + markdown-exec rather than Sphinx:
# the hand-written pages in docs/ are Markdown that reads as it is on the repository host,
# and MkDocs builds them unchanged; mkdocstrings renders the numpydoc docstrings of the
# package (the house style) into the API pages; markdown-exec runs the worked examples'
# ```python exec="on"``` blocks in the build process itself (no Jupyter kernel, as
# myst-nb would need), and a block that raises logs a warning, which `strict: true`
# turns into a failed build, so a broken example cannot be published. The whole build
# takes well under a minute.
site_name: bogie_rs
site_description: >-
  Hunting stability of two-axle railway bogies: eigenvalues over speed, exact critical
  speeds, stability maps, simulations, sensitivities, optimisation (Rust core).
site_url: https://bogie-rs.github.io/bogie_rs/
repo_url: https://github.com/bogie-rs/bogie_rs
repo_name: bogie_rs
edit_uri: blob/main/docs/
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  *.py

nav:
  - Getting started: index.md
  - Worked examples:
      - A stability map study: examples/stability-map.md
      - Optimisation under uncertainty: examples/optimise-monte-carlo.md
  - Guides:
      - The model: model.md
      - Sensitivities: sensitivities.md
      - Nonlinear hunting: nonlinear.md
      - Optimisation and Monte Carlo: optimise.md
      - Errors and refused inputs: errors.md
      - Command line: cli.md
      - Performance: performance.md
  - API reference:
      - Overview: api/index.md
      - Parameters: api/parameters.md
      - Stability: api/stability.md
      - Maps: api/maps.md
      - Simulation: api/simulation.md
      - Nonlinear hunting: api/hunting.md
      - Contact: api/contact.md
      - Sensitivities: api/sensitivities.md
      - Optimisation and uncertainty: api/optimisation.md
      - Plotting: api/plotting.md
      - Errors: api/errors.md
  - Changelog: changelog.md

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.details
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.snippets:
      base_path: ["."]
      check_paths: true

plugins:
  - search
  - markdown-exec
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            extensions:
              - scripts/griffe_sphinx_roles.py:SphinxRoles
            show_root_heading: true
            show_root_full_path: true
            show_source: false
            show_signature_annotations: true
            separate_signature: true
            signature_crossrefs: true
            members_order: source
            filters: ["!^_"]
            merge_init_into_class: true
            docstring_section_style: table
            heading_level: 2

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
