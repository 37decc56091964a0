# The documentation site: `make docs` builds it into site/ with --strict (a broken link, a missing page or an
# API name the code no longer has fails the build). Needs the docs extra: pip install -e '.[docs]'.
site_name: cone_mj
site_description: A MuJoCo multi-robot pursuit-evasion benchmark and the reference implementation of CONE
docs_dir: docs
site_dir: site

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.suggest

# docs/results/ is data (campaign runs and the reports and leaderboard generated from them): built and
# link-checked with the site, so pages can link to it, but kept out of the navigation
not_in_nav: |
  results/

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.highlight
  - pymdownx.superfences

hooks:
  - tools/docs_api.py  # `::: public MODULE`: one block per name of MODULE's __all__

plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: google
            heading_level: 2
            show_root_heading: true
            show_root_full_path: false
            show_source: false
            show_symbol_type_heading: true
            members_order: source
            merge_init_into_class: true
            separate_signature: true

nav:
  - Getting started: index.md
  - The world:
      - world.md
      - behaviour.md
  - The methods: algorithms.md
  - Protocols and regimes: protocols.md
  - Running experiments:
      - experiments.md
      - scaling.md
  - Reading results: reading-results.md
  - The environment for other algorithms: contracts.md
  - Extending: extending.md
  - Reinforcement learning: rl.md
  - Reproducibility: reproducibility.md
  - Performance: performance.md
  - Internals:
      - architecture.md
      - interfaces.md
  - API reference:
      - api/index.md
      - api/cone_mj.md
      - api/env.md
      - api/gym.md
      - api/vector.md
      - api/pettingzoo.md
      - api/evo.md
      - api/report.md
      - api/analysis.md
