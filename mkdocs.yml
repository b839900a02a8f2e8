# The documentation site: `mkdocs build --strict` (run by .ci/run; `make docs`).
# docs/requirements.txt lists what it needs; the gallery pages are generated at
# build time by docs/hooks/gallery.py from docs/gallery/*.py.
site_name: passivewalk
site_description: Passive-dynamic walking research with a Rust core
repo_name: passivewalk
docs_dir: docs
site_dir: site
strict: true
theme:
  name: material
  features:
    - content.code.copy
    - navigation.sections
exclude_docs: |
  hooks/
  requirements.txt
not_in_nav: |
  gallery/*
hooks:
  - docs/hooks/gallery.py
markdown_extensions:
  - admonition
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [python]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_signature_annotations: true
            members_order: source
            filters: ["!^_"]
nav:
  - Getting started: index.md
  - Conventions: conventions.md
  - Models:
      - Simplest walker: models/simplest.md
      - Rimless wheel: models/rimless-wheel.md
      - Planar walkers: models/planar.md
      - "Planar walkers: validation": planar-walkers.md
      - "Kneed walkers: the thesis's readings": kneed-walkers.md
      - 3-D walker: models/walker3d.md
      - "3-D walker: stability studies": stability-3d.md
  - Describe your own walker: describe-a-walker.md
  - Multibody core: multibody.md
  - Analyses: analyses.md
  - Results and files: results.md
  - Cluster guide: cluster.md
  - Benchmarks: benchmarks.md
  - Gallery: gallery/index.md
  - API reference: api.md
