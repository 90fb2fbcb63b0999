# The documentation site: `make docs` (mkdocs build --strict) writes it into build/site.
# Generated pages (scenario, CLI and API reference, gallery) come from docs/_gen/gen_pages.py at
# build time and are never stored in git. docs/development.md says why mkdocs and how it is tested.
site_name: marine
site_description: Simulation, control and fault diagnosis of marine surface vessels (Rust core, Python front)
docs_dir: docs
site_dir: build/site
strict: true
use_directory_urls: true
exclude_docs: |
  _gen/
validation:
  nav:
    omitted_files: warn
    not_found: warn
    absolute_links: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - content.code.copy
  palette:
    scheme: default
    primary: indigo

markdown_extensions:
  - admonition
  - attr_list
  - md_in_html
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
  - pymdownx.arithmatex:
      generic: true

plugins:
  - search
  - gen-files:
      scripts:
        - docs/_gen/gen_pages.py
  - literate-nav:
      nav_file: SUMMARY.md
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            filters: public
            show_source: false
            show_root_heading: false
            show_root_toc_entry: false
            heading_level: 2
            members_order: source
            merge_init_into_class: true
            separate_signature: true
            show_signature_annotations: true
            signature_crossrefs: false
            show_submodules: false
            show_if_no_docstring: true

nav:
  - Home: index.md
  - Getting started: getting-started.md
  - User guide:
      - Waves and sea states: guide/waves.md
      - Vessels and the closed loop: guide/vessels.md
      - Roll damping: guide/roll-damping.md
      - Dynamic positioning: guide/dp.md
      - Fault diagnosis: guide/fdi.md
      - Sweeps: guide/sweeps.md
      - DP capability: guide/capability.md
  - Conventions and units: conventions.md
  - Architecture: ARCHITECTURE.md
  - Ambiguity register: ambiguities.md
  - Reference:
      - Scenario files: reference/scenarios.md
      - Command line: reference/cli.md
      - Python API: reference/api/
  - Gallery: gallery/
  - Design decisions: decisions/
  - Development: development.md
