# pre-commit hooks: `pip install pre-commit && pre-commit install` once, then
# they run on the files of each commit; `pre-commit run --all-files` runs
# them on the whole tree.  ruff, mypy and lint-imports are the ones
# `pip install -e ".[test]"` installs (the versions .ci/run uses, settings in
# pyproject.toml); clang-format uses .clang-format.
repos:
  - repo: https://github.com/pre-commit/pre-commit-hooks
    rev: v5.0.0
    hooks:
      - id: trailing-whitespace
      - id: end-of-file-fixer
      - id: check-yaml
      - id: check-toml
      - id: check-merge-conflict
      - id: check-added-large-files
        args: ["--maxkb=1024"]

  - repo: https://github.com/pre-commit/mirrors-clang-format
    rev: v18.1.8
    hooks:
      - id: clang-format
        files: ^csrc/
        types_or: [c]

  - repo: local
    hooks:
      - id: ruff-check
        name: ruff check
        entry: ruff check --fix
        language: system
        types: [python]
      - id: ruff-format
        name: ruff format
        entry: ruff format
        language: system
        types: [python]
      - id: mypy
        name: mypy
        entry: mypy
        language: system
        types: [python]
        pass_filenames: false
      - id: lint-imports
        name: import contracts (lint-imports)
        entry: lint-imports
        language: system
        types: [python]
        pass_filenames: false
