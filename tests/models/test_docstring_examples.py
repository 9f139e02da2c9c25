"""The runnable examples in the docstrings of the model packages and their shared core (doctest), one test each."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import mechanics

PACKAGES = ("core", "rigid_body", "two_body", "three_body", "chain", "precession", "atlas")


def modules() -> list[str]:
    """Every module of the model packages (the packages themselves included) and mechanics.models."""
    names = ["mechanics.models"]
    for package in PACKAGES:
        name = f"mechanics.{package}"
        names.append(name)
        path = importlib.import_module(name).__path__
        names += [m.name for m in pkgutil.walk_packages(path, prefix=f"{name}.")]
    return names


def test_every_model_package_has_examples():
    """Each model package shows its vocabulary by example (a package without one would pass unseen)."""
    finder = doctest.DocTestFinder()
    for package in PACKAGES[1:-1]:  # the models (not core, not atlas)
        module = importlib.import_module(f"mechanics.{package}")
        assert any(t.examples for t in finder.find(module)), package
    assert mechanics.__doc__


@pytest.mark.parametrize("name", modules())
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS, verbose=False)
    assert result.failed == 0, f"{result.failed} of {result.attempted} examples failed in {name}"
