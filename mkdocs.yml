# The MountFMI handbook: `mkdocs build --strict` (CI does) writes site/ (a build output,
# not checked in).  Needs the `docs` extra: pip install -e '.[docs]'.
site_name: MountFMI handbook
site_description: Series and parallel suspension mounts as Modelica components and FMUs, with a co-simulation harness
repo_name: MountFMI
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  hooks/
hooks:
  - docs/hooks/generate.py
theme:
  name: material
  features:
    - navigation.sections
    - navigation.indexes
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: indigo
extra_css:
  - stylesheets/fmu-pages.css
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [python]
          options:
            extensions:
              - docs/hooks/griffe_plain.py:PlainDocstrings
            docstring_style: null
            show_source: false
            show_root_heading: true
            show_root_full_path: true
            members_order: source
            show_if_no_docstring: false
            heading_level: 2
            show_signature_annotations: true
            separate_signature: true
            filters: ["!^_"]
markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.highlight
  - pymdownx.details
validation:
  omitted_files: info
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - The physics: physics.md
  - The FMUs:
      - fmus/index.md
      - Rebuilding the FMUs: fmus/building.md
      - FMU reference: []
  - Experiments and methods: experiments.md
  - The sweep: sweep.md
  - Examples:
      - examples/index.md
  - CLI reference: cli.md
  - Importing into other tools:
      - importing/index.md
      - Base-motion sources: importing/sources.md
      - The Modelica library: importing/modelica.md
      - The FMU files: importing/fmu-files.md
      - OpenModelica and OMSimulator: importing/openmodelica.md
      - Dymola: importing/dymola.md
      - Simulink: importing/simulink.md
      - PyFMI: importing/pyfmi.md
      - fmpy: importing/fmpy.md
      - The container FMU: importing/container.md
      - What was verified: importing/verified.md
  - Regression in your CI: regression.md
  - Performance:
      - performance/index.md
      - Benchmark history: performance/history.md
  - Reliability and security: reliability.md
  - API reference:
      - api/index.md
      - The core flow: api/core.md
      - Co-simulation: api/cosim.md
      - Experiments and sweeps: api/experiments.md
      - Studies beyond the article: api/studies.md
      - Tools for CI and maintainers: api/tools.md
      - The exporter: api/export.md
  - For contributors:
      - Architecture: contributing/architecture.md
      - Adding a mount, method, verb or platform: contributing/extending.md
      - Tests and CI: contributing/tests.md
