"""The version of pysmooth, in one place: pyproject.toml reads it
([tool.setuptools.dynamic]) and pysmooth/__init__.py imports it.  The C
header's PS_VERSION_MAJOR / PS_VERSION_MINOR carry the same major.minor
(tests/test_packaging.py checks that they agree)."""

__version__ = "0.3.0"
