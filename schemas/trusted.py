"""Response models from values the server built itself, not validated again (issue 29, item 7).

`BaseModel.model_validate` checks and copies every list of an answer (a two-body answer: 576 equilibria, each of
4 matrices, 2 quaternions, 2 angle triples), and `BaseModel.model_construct` loops over the fields in Python: both
cost more than the rest of building the answer. `trusted` does what `model_construct` does for a model whose every
field is given (no defaults to fill, no aliases, no private attributes, no extra fields), in a few attribute stores.
It is only for values of their fields' types by construction (floats from numpy's `tolist`, ints, bools, strings,
models already made): nothing is checked but that every field, and no other, is given. The answers built with it are
compared byte for byte with validated ones (tests/service/test_answer_cost.py, test_answer_trusted.py).
"""

from __future__ import annotations

from functools import cache
from typing import Any, TypeVar

from pydantic import BaseModel

Model = TypeVar("Model", bound=BaseModel)

_new = object.__new__
# BaseModel.__setattr__ would validate and record each field: as model_construct does, bypass it
_store = object.__setattr__


@cache
def trusted_fields(cls: type[BaseModel]) -> frozenset[str]:
    """The fields a `trusted` instance of `cls` must be given: all of them; TypeError for a model `trusted` cannot
    build as `model_construct` would (private attributes, a root model, a post-init hook, extra fields, aliases)."""
    if (
        cls.__private_attributes__
        or cls.__pydantic_root_model__
        or cls.__pydantic_post_init__
        or cls.model_config.get("extra") == "allow"
    ):
        raise TypeError(
            f"{cls.__name__}: private attributes, a root, a post-init or extras: use model_validate"
        )
    if any(f.alias is not None and f.alias != name for name, f in cls.model_fields.items()):
        raise TypeError(f"{cls.__name__}: aliased fields, build it with model_validate")
    return frozenset(cls.model_fields)


def trusted(cls: type[Model], values: dict[str, Any]) -> Model:
    """An instance of `cls` holding `values` as they are, as `cls.model_construct(**values)` makes it: every field
    of `cls` given, each already of its field's type (the caller's guarantee: not checked)."""
    names = trusted_fields(cls)
    if values.keys() != names:
        raise TypeError(f"{cls.__name__}: fields {sorted(names ^ values.keys())} missing or unknown")
    m = _new(cls)
    _store(m, "__dict__", values)
    _store(m, "__pydantic_fields_set__", set(names))
    _store(m, "__pydantic_extra__", None)
    _store(m, "__pydantic_private__", None)
    return m
