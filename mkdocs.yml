# The docs site: `make docs` builds it into site/; the test command builds it with --strict.
site_name: residual-gait
site_description: Analytic LIPM-family walking patterns for a MuJoCo biped, with PPO residual corrections
repo_name: residual-gait
docs_dir: docs
exclude_docs: |
  *.py
strict: true
validation:  # strict turns each of these into a failure: a broken link, anchor or a page left out of nav
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
theme:
  name: material
  features: [navigation.sections, content.code.copy]
nav:
  - Home: index.md
  - Method: method.md
  - Using the environment: environment.md
  - Results:
      - The paper, replicated: replication.md
      - Physics of the nominal gaits: physics.md
      - Model-based comparators: comparators.md
      - Shipped policies: policies.md
      - The walking envelope: envelope.md
      - Stepping, and a capture-point stepper: stepping.md
      - Noise, latency and unknown ground: realism.md
  - Training: training.md
  - Sweeps: sweeps.md
  - Performance: performance.md
  - Development: development.md
  - API reference:
      - residual_gait.pattern: api/pattern.md
      - residual_gait.envs: api/envs.md
      - residual_gait.training: api/training.md
hooks:
  - docs/hooks.py
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [build/docs_src]  # made by docs/hooks.py: residual_gait/{envs,pattern,training} as installed
          options:
            docstring_style: google
            docstring_options: {warnings: false}  # grouped parameters ("dx, dz: ...") read as prose
            show_source: false
            members_order: source
            show_root_heading: true
            heading_level: 2
            extensions:
              - docs/sphinx_roles.py:SphinxRoles
markdown_extensions:
  - admonition
  - tables
  - toc: {permalink: true}
  - pymdownx.highlight
  - pymdownx.superfences
