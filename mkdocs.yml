site_name: mademos
site_description: DEMOS (decentralized motor skill learning) for legged robots, as multi-agent RL on PettingZoo
repo_url: https://github.com/mademos/mademos
docs_dir: docs
strict: true
theme:
  name: material
  features: [navigation.sections, content.code.copy]
hooks:
  - docs/hooks/generated_pages.py
plugins:
  - search
  - mkdocstrings:
      handlers:
        python:
          # mademos.envs and mademos.algos are the top-level envs/ and algos/ (package-dir),
          # which griffe does not map: api.md names them by their folders
          paths: [.]
          options:
            show_source: false
            docstring_style: google
            members_order: source
markdown_extensions:
  - tables
  - admonition
  - pymdownx.arithmatex:
      generic: true
  - pymdownx.superfences
  - toc:
      permalink: true
extra_javascript:
  - https://unpkg.com/mathjax@3/es5/tex-mml-chtml.js
not_in_nav: |
  /data/**
exclude_docs: |
  hooks/
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - Envs and robots: envs.md
  - Your own robot: own-robot.md
  - Python: python.md
  - Algorithms: algorithms.md
  - Decoupling: decoupling.md
  - Broken motors: robustness.md
  - Transfer: transfer.md
  - Other tools: ecosystem.md
  - Scaling out: scaling.md
  - CLI: cli.md
  - Python API: api.md
  - Experiments:
      - The paper's claims: RESULTS.md
      - "Claim 1: DEMOS as PPO": results/claim-1.md
      - "Claim 2: removal costs little": results/claim-2.md
      - "Claim 3: which connections stay": results/claim-3.md
      - "Claim 4: broken motors": results/claim-4.md
      - "Claim 5: transfer": results/claim-5.md
  - Benchmarks: BENCHMARKS.md
  - Development:
      - Layout: layout.md
      - Testing: TESTING.md
      - URDF survey: URDF_SURVEY.md
  - Changelog: changelog.md
