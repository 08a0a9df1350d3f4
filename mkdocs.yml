# The documentation site: `make docs` (= mkdocs build --strict) writes site/.
# Offline by design: no web fonts, no CDN scripts; the search index is local.
site_name: confiner
site_description: From gel stiffness and cell diameters to cell stiffness
docs_dir: docs
site_dir: site
strict: true
use_directory_urls: false

theme:
  name: material
  font: false
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
  palette:
    scheme: default
    primary: teal

exclude_docs: |
  /data/**/*.jsonl
  /data/**/*.json
  /data/mesh_convergence.md
  /_hooks/

hooks:
  - docs/_hooks/cli_help.py

validation:
  nav:
    omitted_files: info
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.details

plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            merge_init_into_class: true
            show_signature_annotations: true
            separate_signature: true
            filters: ["!^_"]
            heading_level: 2

# One line per page. A page in docs/ but not here still builds (reported as INFO); a
# line naming a missing page fails the strict build, so uncomment a line below only
# together with its page.
nav:
  - Home: index.md
  - Getting started: getting_started.md
  - Guide:
      - How to measure D0 and Df: measuring.md
      - Measuring cells from images: measuring_images.md
      - Input format: input_format.md
      - Identification: identification.md
      - Identifying from a time series: time_series.md
      - Interpreting results: results.md
      - Comparing conditions and the HTML report: report.md
      - Command line: cli.md
      - Using confiner in the browser: browser.md
  - Model:
      - Assumptions and when they break: assumptions.md
      - The model in detail: model.md
      - The measured cell shape (spherical caps): cell_shape.md
      - The cortex-shell cell: cortex.md
      - Configuration: configuration.md
      - Material laws: materials.md
      - A culture under the confiner: culture.md
      - Is the gel big enough? (gel size): gel_size.md
      - Three dimensions: 3d.md
      - Sweeps on Dask: sweeps.md
      - The seed thesis's study: seed_study.md
  - Verification:
      - Verification report: verification.md
      - Range scan: data/range.md
  - Architecture: architecture.md
  - API reference:
      - Overview: api/index.md
      - confiner.identify: api/identify.md
      - confiner.curves: api/curves.md
      - confiner.charts: api/charts.md
      - confiner.config: api/config.md
      - Composing a model: api/model.md
