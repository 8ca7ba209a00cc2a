"""The numba set-up every package shares (``ancf._config``): typing order and kernel options.

Numba types ``a[i]`` by trying the templates registered for ``operator.getitem`` in order
until one accepts the arguments (``numba.core.types.functions.Function.get_call_type``).
"""

from __future__ import annotations

import operator

from numba.core import types, utils
from numba.core.registry import cpu_target
from numba.core.target_extension import get_local_target
from numba.core.typing.templates import _OverloadFunctionTemplate

import ancf  # noqa: F401  (the packages' numba set-up runs on import)
import contact  # noqa: F401
import track  # noqa: F401


def _templates_tried(key, args):
    """The templates numba tries for ``key(*args)`` before the first that accepts them."""
    ctx = cpu_target.typing_context
    fnty = ctx.resolve_value_type(key)
    order = utils.order_by_target_specificity(get_local_target(ctx), fnty.templates,
                                              fnkey=fnty.key[0])
    for i, tmpl in enumerate(order):
        if tmpl(ctx).apply(args, {}) is not None:
            return order[:i]
    raise AssertionError(f"no template accepts {key}{args}")


def test_array_indexing_is_typed_before_the_overloads():
    """Array indexing is resolved by numba's array template before any ``@overload``
    template of ``getitem`` / ``setitem`` (str, bytes, list, tuple, typed dict and list) is
    tried: with the registries loaded by the first cached compile of a process these came
    first, and every ``a[i]`` of every kernel was typed through all of them."""
    arr = types.float64[::1]
    for key, args in ((operator.getitem, (arr, types.int64)),
                      (operator.getitem, (types.float64[:, ::1], types.UniTuple(types.int64, 2))),
                      (operator.setitem, (arr, types.int64, types.float64))):
        tried = _templates_tried(key, args)
        overloads = [t for t in tried if issubclass(t, _OverloadFunctionTemplate)]
        assert not overloads, (key, [t._overload_func.__module__ for t in overloads])

