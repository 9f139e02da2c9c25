"""mechanics.core.derivation.generated keys the code it derives by the sources' text and sympy's version, read without
importing sympy or importlib.metadata: the version must be the installed one."""

from __future__ import annotations

from importlib.metadata import version

from mechanics.core.derivation.generated import _sympy_version


def test_sympys_version_is_read_from_its_release_file_as_installed():
    assert _sympy_version() == version("sympy")
