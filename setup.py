"""The compiled part of the project (metadata is in pyproject.toml): the planner's
Dubins kernel, planner/_dubins_fast.c, a plain CPython extension (gcc and the
Python headers; no other build dependency). Optional: where it cannot be built the
install goes on with the Python kernel (slower planning, and a test says so)."""
from setuptools import Extension, setup

setup(ext_modules=[Extension("planner._dubins_fast", sources=["planner/_dubins_fast.c"],
                             extra_compile_args=["-O2", "-ffp-contract=off"], optional=True)])
