# The checks CI runs before the tests (.ci/run), at each commit, from the project's .venv
# (deploy/setup.sh makes it): local hooks only, so pre-commit downloads nothing.
# Enable once per clone: .venv/bin/pip install pre-commit && .venv/bin/pre-commit install
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types_or: [python, pyi]
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format --force-exclude
        language: system
        types_or: [python, pyi]
      - id: mypy
        name: mypy
        # the whole configured tree ([tool.mypy] files), as CI checks it
        entry: .venv/bin/mypy
        language: system
        types_or: [python, pyi]
        pass_filenames: false
        require_serial: true
