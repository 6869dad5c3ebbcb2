"""Arrays of rumoca's DAE export, scalarised for the FMU route.

rumoca 0.10.2 keeps arrays whole: a variable has a value type with
dimensions, equations may be ``structured`` (a ``for`` loop, substituted once
per binder value, or an array equation, projected element by element in
row-major order), and expressions index, slice and build arrays.  Here an
array value is a numpy ``object`` array whose elements are CasADi scalars or
floats; every array variable becomes one scalar variable per element, named
as FMI's structured naming convention asks (``x[1]``, ``m[2,3]``).
Dimensions, ranges and loop bounds are structural: rumoca has already
evaluated them at flattening time, so they are plain integers here.
"""
from __future__ import annotations

import itertools
from typing import Any, Callable, Iterator, Mapping, Sequence

import casadi as ca
import numpy as np

from .errors import UnsupportedModelError

Value = Any  # float, casadi.SX scalar, or numpy object array of those


def element_names(name: str, dimensions: Sequence[int]) -> list[tuple[str, tuple[int, ...]]]:
    """FMI names and 1-based positions of an array's elements, in row-major order."""
    if not dimensions:
        return [(name, ())]
    positions = itertools.product(*[range(1, int(d) + 1) for d in dimensions])
    return [(f"{name}[{','.join(map(str, p))}]", tuple(p)) for p in positions]


def is_array(value: Value) -> bool:
    return isinstance(value, np.ndarray)


def as_array(value: Value) -> np.ndarray:
    """An object array (a scalar becomes a 0-d array, so numpy broadcasts it)."""
    if isinstance(value, np.ndarray):
        return value if value.dtype == object else value.astype(object)
    out = np.empty((), dtype=object)
    out[()] = value
    return out


def from_list(items: Sequence[Value]) -> np.ndarray:
    """``{a, b, c}``: a new leading dimension over equally shaped items."""
    arrays = [as_array(i) for i in items]
    shapes = {a.shape for a in arrays}
    if len(shapes) > 1:
        raise UnsupportedModelError(f"array constructor with elements of different shapes {sorted(shapes)}")
    shape = arrays[0].shape if arrays else ()
    out = np.empty((len(arrays), *shape), dtype=object)
    for k, a in enumerate(arrays):
        if a.ndim == 0:
            out[k] = a[()]  # an object array would otherwise hold the 0-d array itself
        else:
            out[k] = a
    return out


def flatten(value: Value) -> list[Value]:
    """Row-major list of the scalars of a value."""
    if is_array(value):
        return list(value.ravel())
    return [value]


def elementwise(f: Callable[..., Value], *args: Value) -> Value:
    """``f`` applied element by element (scalars broadcast); scalars in, scalar out."""
    if not any(is_array(a) for a in args):
        return f(*args)
    shapes = {a.shape for a in args if is_array(a) and a.ndim > 0}
    if len(shapes) > 1:
        raise UnsupportedModelError(f"element-wise operation on arrays of different shapes {sorted(shapes)}")
    return np.frompyfunc(f, len(args), 1)(*[as_array(a) for a in args])


def multiply(a: Value, b: Value) -> Value:
    """Modelica's ``*``: scalar product, matrix-vector and matrix-matrix products, else element-wise."""
    if is_array(a) and is_array(b) and a.ndim >= 1 and b.ndim >= 1:
        if a.ndim > 2 or b.ndim > 2:
            raise UnsupportedModelError("'*' of arrays with more than two dimensions")
        if a.shape[-1] != b.shape[0]:
            raise UnsupportedModelError(f"'*' of arrays with incompatible sizes {a.shape} and {b.shape}")
        rows = a if a.ndim == 2 else a.reshape(1, -1)
        cols = b if b.ndim == 2 else b.reshape(-1, 1)
        out = np.empty((rows.shape[0], cols.shape[1]), dtype=object)
        for i in range(rows.shape[0]):
            for j in range(cols.shape[1]):
                out[i, j] = _sum(rows[i, k] * cols[k, j] for k in range(rows.shape[1]))
        if a.ndim == 1 and b.ndim == 1:
            return out[0, 0]
        if a.ndim == 1:
            return out[0]
        if b.ndim == 1:
            return out[:, 0]
        return out
    return elementwise(lambda x, y: x * y, a, b)


def _sum(items: Iterator[Value] | Sequence[Value]) -> Value:
    total: Value = 0.0
    first = True
    for item in items:
        total = item if first else total + item
        first = False
    return total


def constant(value: Value) -> float | None:
    """The numeric value of a constant scalar, else None."""
    if isinstance(value, (int, float, np.integer, np.floating)):
        return float(value)
    if isinstance(value, (ca.SX, ca.DM)) and value.numel() == 1 and value.is_constant():
        return float(ca.DM(value))
    return None


def integer(value: Value, what: str) -> int:
    """A structural integer (subscript, size, count); refuses values that are not constant."""
    number = constant(value)
    if number is None or number != round(number):
        raise UnsupportedModelError(f"{what} must be a constant integer, got {value}")
    return int(round(number))


def select(items: Sequence[Value], position: Value) -> Value:
    """``a[i]`` where ``i`` is only known at run time: a chain of if-expressions over the candidates.

    A position outside the array gives NaN, which stops the integration, rather than a wrong value.
    """
    out: Value = elementwise(lambda a: a * np.nan, items[-1]) if items else np.nan
    for k in range(len(items) - 1, -1, -1):
        out = elementwise(lambda p, a, b, k=k: ca.if_else(p == k + 1, a, b), position, items[k], out)
    return out


def subscript(base: Value, subscripts: Sequence[tuple[str, Value]]) -> Value:
    """Apply Modelica subscripts: ("index", i), ("slice", positions) or ("whole", None)."""
    array = as_array(base)
    if array.ndim < len(subscripts):
        raise UnsupportedModelError(f"{len(subscripts)} subscripts on an array with {array.ndim} dimensions")
    return _subscript(array, list(subscripts))


def _subscript(array: Value, subs: list[tuple[str, Value]]) -> Value:
    if not subs:
        if isinstance(array, np.ndarray) and array.ndim == 0:
            return array[()]
        return array
    kind, value = subs[0]
    size = array.shape[0]
    if kind == "whole":
        return _stack([_subscript(array[k], subs[1:]) for k in range(size)], size)
    if kind == "slice":
        positions = [integer(p, "a slice position") for p in flatten(value)]
        return _stack([_subscript(array[_position(p, size)], subs[1:]) for p in positions], len(positions))
    number = constant(value)
    if number is not None:
        return _subscript(array[_position(integer(number, "a subscript"), size)], subs[1:])
    if is_array(value):
        raise UnsupportedModelError("an array used as a subscript")
    return select([_subscript(array[k], subs[1:]) for k in range(size)], value)


def _position(p: int, size: int) -> int:
    if not 1 <= p <= size:
        raise UnsupportedModelError(f"subscript {p} is out of the range 1..{size}")
    return p - 1


def _stack(items: list[Value], size: int) -> np.ndarray:
    if size == 0:
        return np.empty((0,), dtype=object)
    return from_list(items)


def update(base: Value, subscripts: Sequence[tuple[str, Value]], value: Value) -> np.ndarray:
    """``a[i] := v`` as a new array (rumoca's ``array_update``)."""
    out = as_array(base).copy()
    index: list[Any] = []
    for kind, sub in subscripts:
        if kind == "whole":
            index.append(slice(None))
        elif kind == "slice":
            index.append([integer(p, "a slice position") - 1 for p in flatten(sub)])
        else:
            number = constant(sub)
            if number is None:
                raise UnsupportedModelError("assignment to an array element whose subscript is only known at run time")
            index.append(_position(integer(number, "a subscript"), out.shape[len(index)]))
    if sum(isinstance(i, list) for i in index) > 1:
        raise UnsupportedModelError("assignment through more than one slice")
    target = out[tuple(index)]
    if is_array(target):
        out[tuple(index)] = np.broadcast_to(as_array(value), target.shape)
    else:
        out[tuple(index)] = value
    return out


def promote(value: Value) -> np.ndarray:
    """Modelica's promotion to a matrix for ``[a, b; c, d]``: scalar 1x1, vector n x 1."""
    array = as_array(value)
    if array.ndim == 0:
        return array.reshape(1, 1)
    if array.ndim == 1:
        return array.reshape(-1, 1)
    return array


def domain_points(domains: Sequence[Mapping[str, Any]], index: int,
                  with_parents: bool = True) -> list[dict[tuple[int, int], int]]:
    """Every binder assignment of an iteration domain, outer loops first, in loop order.

    ``with_parents``: also iterate the enclosing domains (for an equation); a loop
    statement nested in another one (``with_parents=False``) iterates its own binders only.
    """
    chain = []
    current: int | None = index
    while current is not None:
        chain.append(current)
        current = domains[current].get("parent") if with_parents else None
    axes: list[list[tuple[tuple[int, int], int]]] = []
    for d in reversed(chain):
        for ordinal, binder in enumerate(domains[d]["domain"]["binders"]):
            axes.append([((d, ordinal), v) for v in binder_values(binder)])
    return [dict(p) for p in itertools.product(*axes)]


def binder_values(binder: Mapping[str, Any]) -> list[int]:
    """``lower:step:upper`` with both ends included when reached, as Modelica's range."""
    lower, upper, step = binder["lower"], binder["upper"], binder.get("step", 1)
    if not all(isinstance(v, (int, float)) for v in (lower, upper, step)) or step == 0:
        raise UnsupportedModelError(
            f"loop {binder.get('display_name')!r} has bounds that are not structural constants: {lower}:{step}:{upper}"
        )
    count = int(np.floor((upper - lower) / step + 1e-9)) + 1
    return [lower + k * step for k in range(max(count, 0))]


def linspace(a: Value, b: Value, n: int) -> np.ndarray:
    if n < 2:
        raise UnsupportedModelError(f"linspace needs at least 2 points, got {n}")
    return from_list([a + (b - a) * (k / (n - 1)) for k in range(n)])


def fill(value: Value, dims: Sequence[int]) -> np.ndarray:
    out = np.empty(tuple(dims), dtype=object)
    for index in np.ndindex(*dims):
        out[index] = value
    if is_array(value):
        raise UnsupportedModelError("fill() of an array value")
    return out


def reduce(values: Sequence[Value], f: Callable[[Value, Value], Value], empty: float) -> Value:
    items = [v for v in values]
    if not items:
        return empty
    out = items[0]
    for item in items[1:]:
        out = f(out, item)
    return out


def array_builtin(name: str, args: list[Value]) -> Value:
    """Array built-ins of Modelica (§10.3); None when ``name`` is not one of them."""
    if name == "sum":
        return reduce(flatten(args[0]), lambda a, b: a + b, 0.0)
    if name == "product":
        return reduce(flatten(args[0]), lambda a, b: a * b, 1.0)
    if name in ("min", "max") and len(args) == 1:
        return reduce(flatten(args[0]), ca.fmin if name == "min" else ca.fmax, np.inf if name == "min" else -np.inf)
    if name == "size":
        shape = as_array(args[0]).shape
        if len(args) == 1:
            return from_list([float(s) for s in shape])
        return float(shape[integer(args[1], "size()'s dimension") - 1])
    if name == "ndims":
        return float(as_array(args[0]).ndim)
    if name in ("zeros", "ones"):
        return fill(0.0 if name == "zeros" else 1.0, [integer(a, f"{name}()'s size") for a in args])
    if name == "fill":
        return fill(args[0], [integer(a, "fill()'s size") for a in args[1:]])
    if name == "linspace":
        return linspace(args[0], args[1], integer(args[2], "linspace()'s count"))
    if name == "identity":
        n = integer(args[0], "identity()'s size")
        out = fill(0.0, [n, n])
        for k in range(n):
            out[k, k] = 1.0
        return out
    if name == "transpose":
        return as_array(args[0]).T.copy()
    if name == "promoted_cat2":  # one row of [a, b; c, d]
        return np.concatenate([promote(a) for a in args], axis=1)
    if name == "promoted_cat1":  # the rows of [a, b; c, d]
        return np.concatenate([promote(a) for a in args], axis=0)
    if name == "cat":
        axis = integer(args[0], "cat()'s dimension") - 1
        return np.concatenate([as_array(a) for a in args[1:]], axis=axis)
    if name == "scalar":
        items = flatten(args[0])
        if len(items) != 1:
            raise UnsupportedModelError(f"scalar() of an array with {len(items)} elements")
        return items[0]
    if name == "vector":
        return from_list(flatten(args[0]))
    if name == "cross":
        x, y = flatten(args[0]), flatten(args[1])
        return from_list([x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]])
    return None
