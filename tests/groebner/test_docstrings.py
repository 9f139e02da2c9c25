"""The examples in groebner's docstrings run, as python-flint runs its own: a wrong example fails here."""

from __future__ import annotations

import doctest
import importlib
import pkgutil

import pytest

import groebner

MODULES = sorted(m.name for m in pkgutil.iter_modules(groebner.__path__, "groebner."))


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0


def test_the_public_functions_have_examples():
    """Every public function the README names as groebner's vocabulary carries a runnable example."""
    from groebner.basis import groebner_basis
    from groebner.certify import krawczyk
    from groebner.exact import solve_zero_dimensional
    from groebner.isolated import separate
    from groebner.quotient import f2_kernel, sign_symmetries
    from groebner.solver import solve
    from groebner.strata import solve_by_strata, zero_patterns
    from groebner.system import System, saturated

    for f in (
        groebner_basis,
        krawczyk,
        solve_zero_dimensional,
        separate,
        f2_kernel,
        sign_symmetries,
        solve,
        solve_by_strata,
        zero_patterns,
        System.from_sympy,
        saturated,
    ):
        assert ">>>" in (f.__doc__ or ""), f.__qualname__
