"""Build of the pysmooth package: metadata lives in pyproject.toml; this file
only hooks the cffi extension (pysmooth._kernels, built from csrc/) in."""
from setuptools import setup

setup(cffi_modules=["pysmooth/_build.py:ffibuilder"])
