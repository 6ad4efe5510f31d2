"""For tools and legged_gym-style instructions that look for setup.py (`pip install -e .` works with or without it):
the project's metadata, dependencies and package list are all in pyproject.toml, which setuptools reads here."""

from setuptools import setup

setup()
