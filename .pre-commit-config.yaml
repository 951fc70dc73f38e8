# pre-commit hooks: the same checks as `make check`, run with the project's own tools in .venv/
# (install them with `make install-dev`, then `.venv/bin/pre-commit install` once).
#   ruff check   lint (rules and settings from [tool.ruff] in pyproject.toml)
#   ruff format  formatting (rewrites the staged files; re-stage and commit again)
#   mypy         strict type check of the whole package, run on all of it (not just the staged
#                files) so the result matches `make check`
#   numpydoc     docstring completeness of the library modules ([tool.numpydoc_validation])
repos:
  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: .venv/bin/ruff check --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: ruff-format
        name: ruff format
        entry: .venv/bin/ruff format --force-exclude
        language: system
        types_or: [python, pyi]
        require_serial: true
      - id: mypy-strict
        name: mypy --strict (passym)
        entry: .venv/bin/mypy --strict passym
        language: system
        files: ^passym/.*\.pyi?$
        pass_filenames: false
        require_serial: true
      - id: lint-imports
        name: import contracts (layers, no cycles)
        entry: .venv/bin/lint-imports
        language: system
        files: ^passym/.*\.py$
        pass_filenames: false
        require_serial: true
      - id: numpydoc
        name: numpydoc lint (library modules)
        entry: .venv/bin/python -W ignore tools/lint_docstrings.py
        language: system
        files: ^passym/.*\.py$
        exclude: ^passym/cli/
        require_serial: true
