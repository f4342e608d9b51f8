"""An evaluator of the JSBSim function subset the project's aircraft files use.

JSBSim flies the aircraft XML; this module reads the same ``<function>`` elements and evaluates
them, so the controllers' model (``nnfc_gym.plant.model``) and the simulated aircraft share one
source of truth. One compiled tree serves two paths with the same formulas (:func:`lerp`,
:func:`bilerp`) and so the same numbers: one point on Python floats (the controllers' per-step
path) and numpy batches. Supported: ``<product>``, ``<sum>``, ``<property>``, ``<value>`` and
``<table>`` with one or two independent variables, interpolated linearly and clamped at the
ends exactly as JSBSim's ``FGTable`` does. Anything else raises ``ValueError``, so a hand edit
of the XML outside this subset is caught by the model's load, not silently mis-evaluated.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from bisect import bisect_right
from collections.abc import Iterable, Mapping
from dataclasses import dataclass

import numpy as np

Inputs = Mapping[str, np.ndarray | float]


def lerp(f0, f1, dx, t):
    """The line from ``f0`` to ``f1`` over a step ``dx`` of its variable, at ``t`` past the
    step's start, written as ``np.interp`` computes it (slope first), on floats or arrays
    alike: ``lerp(f[j], f[j + 1], x[j + 1] - x[j], x - x[j])``."""
    return (f1 - f0) / dx * t + f0


def bilerp(fr, fc, d00, d01, d10, d11):
    """Bilinear blend of a cell's corners ``d[row][col]`` at the fractions ``fr`` (row) and
    ``fc`` (column) through it, on floats or arrays alike: along the columns, then the rows."""
    return (d00 + fc * (d01 - d00)) * (1.0 - fr) + (d10 + fc * (d11 - d10)) * fr


# -- brackets: where a point lies in a table's breakpoints (one point; a batch) ----------------
def bracket(grid, x: float) -> tuple[int, float]:
    """Interval ``i`` of the sorted sequence ``grid`` holding ``x`` (clamped to its ends) and
    the fraction of the way through it, for one point (:func:`bracket_array` for a batch)."""
    lo, hi = grid[0], grid[-1]
    x = lo if x < lo else (hi if x > hi else x)  # np.clip's minimum(maximum(x, lo), hi)
    i = bisect_right(grid, x, 1, len(grid) - 1) - 1
    return i, (x - grid[i]) / (grid[i + 1] - grid[i])


def bracket_array(grid: np.ndarray, x) -> tuple[np.ndarray, np.ndarray]:
    """:func:`bracket` for an array of points."""
    x = np.clip(np.asarray(x, dtype=float), grid[0], grid[-1])
    i = np.clip(np.searchsorted(grid, x, side="right") - 1, 0, len(grid) - 2)
    return i, (x - grid[i]) / (grid[i + 1] - grid[i])


def knot(xp, x: float) -> tuple[int, bool]:
    """One-variable table lookup as ``np.interp`` does it, for one point in the increasing
    sequence ``xp``: ``(j, True)`` when the value is breakpoint ``j``'s own (``x`` at it, or
    beyond an end), else ``(j, False)`` with ``xp[j] < x < xp[j + 1]``."""
    if x <= xp[0]:
        return 0, True
    n = len(xp)
    if x >= xp[n - 1]:
        return n - 1, True
    j = bisect_right(xp, x, 1, n - 1) - 1
    return j, x == xp[j]


def knot_array(xp: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """:func:`knot` for an array of points: the interval ``j`` and the breakpoint ``k`` whose
    own value it is (-1 where none)."""
    n = len(xp)
    j = np.clip(np.searchsorted(xp, x, side="right") - 1, 0, n - 2)
    k = np.where(x <= xp[0], 0, np.where(x >= xp[-1], n - 1, np.where(x == xp[j], j, -1)))
    return j, k


# -- table values at a bracket (one point; a batch) --------------------------------------------
def _at1(x: float, xp, fp, j: int, hit: bool) -> float:
    return fp[j] if hit else lerp(fp[j], fp[j + 1], xp[j + 1] - xp[j], x - xp[j])


def _at1_array(x, xp, fp, j, k) -> np.ndarray:
    with np.errstate(invalid="ignore", over="ignore"):
        return np.where(k >= 0, fp[k], lerp(fp[j], fp[j + 1], xp[j + 1] - xp[j], x - xp[j]))


def _at2(fr: float, fc: float, d, i: int, j: int) -> float:
    d0, d1 = d[i], d[i + 1]
    return bilerp(fr, fc, d0[j], d0[j + 1], d1[j], d1[j + 1])


def _at2_array(fr, fc, d, i, j) -> np.ndarray:
    return bilerp(fr, fc, d[i, j], d[i, j + 1], d[i + 1, j], d[i + 1, j + 1])


def interp1_point(x: float, xp, fp) -> float:
    """Linear interpolation clamped at the ends (JSBSim FGTable, one variable) at one point,
    as ``np.interp`` (the same numbers): ``xp`` (increasing) and ``fp`` sequences of floats."""
    return _at1(x, xp, fp, *knot(xp, x))


def interp1(x, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """:func:`interp1_point` for an array of points (``xp``, ``fp`` arrays)."""
    x = np.asarray(x, dtype=float)
    return _at1_array(x, xp, fp, *knot_array(xp, x))


def interp2_point(r: float, c: float, rp, cp, data) -> float:
    """Bilinear interpolation clamped at the ends (JSBSim FGTable, row and column keys) at one
    point: :func:`bilerp` in the cell :func:`bracket` finds; ``rp``, ``cp`` sorted sequences,
    ``data`` a nested sequence (rows of columns)."""
    i, fr = bracket(rp, r)
    j, fc = bracket(cp, c)
    return _at2(fr, fc, data, i, j)


def interp2(r, c, rp: np.ndarray, cp: np.ndarray, data: np.ndarray) -> np.ndarray:
    """:func:`interp2_point` for arrays of points (``rp``, ``cp``, ``data`` arrays)."""
    i, fr = bracket_array(rp, r)
    j, fc = bracket_array(cp, c)
    return _at2_array(fr, fc, data, i, j)


@dataclass(frozen=True)
class Table:
    """A JSBSim table of one (``cols`` is None) or two independent variables."""

    row_var: str
    rows: np.ndarray
    data: np.ndarray
    col_var: str | None = None
    cols: np.ndarray | None = None

    @property
    def variables(self) -> tuple[str, ...]:
        return (self.row_var,) if self.col_var is None else (self.row_var, self.col_var)


def parse_table(el: ET.Element) -> Table:
    """Parse a ``<table>`` element."""
    ivars = el.findall("independentVar")
    numbers = np.array(el.findtext("tableData", "").split(), dtype=float)
    if len(ivars) == 1:
        xy = numbers.reshape(-1, 2)
        return Table(ivars[0].text.strip(), xy[:, 0].copy(), xy[:, 1].copy())
    if len(ivars) == 2:
        by = {v.get("lookup", "row"): v.text.strip() for v in ivars}
        lines = [
            ln.split() for ln in el.findtext("tableData", "").strip().splitlines() if ln.strip()
        ]
        cols = np.array(lines[0], dtype=float)
        body = np.array(lines[1:], dtype=float)
        return Table(by["row"], body[:, 0].copy(), body[:, 1:].copy(), by["column"], cols)
    raise ValueError(f"table with {len(ivars)} independent variables is not supported")


def _value(x):
    """An input as the evaluation computes with it: a Python float as it is (the point path),
    anything else as a float array."""
    return x if type(x) is float else np.asarray(x, dtype=float)


class _TableGroup:
    """The tables of one program on one breakpoint grid, filled together: a point's bracket is
    found once for all of them."""

    def __init__(self, t: Table):
        self.variables = t.variables
        self.grids = (t.rows,) if t.cols is None else (t.rows, t.cols)
        self._grid_lists = tuple(g.tolist() for g in self.grids)
        self.slots: list[int] = []
        self._data: list[np.ndarray] = []
        self._points: list = []
        self._knots: np.ndarray | None = None

    def add(self, slot: int, data: np.ndarray) -> None:
        """Add a table's ``data`` (its values on the grid) with its program slot."""
        self.slots.append(slot)
        self._data.append(data)
        # the point path's data: all tables' values per breakpoint, as lists and as arrays (one
        # variable), or each table's rows of columns (two)
        d = np.array(self._data)
        self._points = d.T.tolist() if d.ndim == 2 else d.tolist()
        self._knots = d.T.copy() if d.ndim == 2 else None

    def fill(self, s: list, env: Inputs) -> None:
        """Put each table's value at the inputs ``env`` into its slot of ``s``."""
        v = self.variables
        x = env[v[0]]
        y = None if len(v) == 1 else env[v[1]]
        if type(x) is float and (y is None or type(y) is float):
            vals = self._point(x, y)
        elif y is None:
            x = _value(x)
            j, k = knot_array(self.grids[0], x)
            vals = [_at1_array(x, self.grids[0], d, j, k) for d in self._data]
        else:
            (i, fr), (j, fc) = bracket_array(self.grids[0], x), bracket_array(self.grids[1], y)
            vals = [_at2_array(fr, fc, d, i, j) for d in self._data]
        for k, val in zip(self.slots, vals, strict=True):
            s[k] = val

    def _point(self, x: float, y: float | None = None) -> list[float]:
        """Every table's value at one point (:func:`interp1_point`, :func:`interp2_point`)."""
        if y is None:
            xp, by_knot = self._grid_lists[0], self._points
            j, hit = knot(xp, x)
            if hit:
                return by_knot[j]
            # all tables at once (numpy's float64 arithmetic rounds as Python's: the same numbers)
            knots = self._knots
            return lerp(knots[j], knots[j + 1], xp[j + 1] - xp[j], x - xp[j]).tolist()
        (i, fr), (j, fc) = bracket(self._grid_lists[0], x), bracket(self._grid_lists[1], y)
        return [_at2(fr, fc, d, i, j) for d in self._points]


class Program:
    """Function bodies compiled into one straight-line evaluation over numbered slots: the
    inputs, the constants, the tables' values (by breakpoint grid, one bracket per grid) and
    each ``<product>`` or ``<sum>`` (combined left to right). The same code evaluates one point
    in Python floats (the controllers' per-step path) and a batch in numpy arrays (broadcast
    together), so both give the same numbers. ``outputs``: each body's slot."""

    def __init__(self, bodies: Iterable[ET.Element]):
        self._init: list = []
        self._inputs: dict[str, int] = {}
        self._groups: dict[tuple, _TableGroup] = {}
        self._ops: list[tuple[bool, int, int, tuple[int, ...]]] = []
        self._updates: dict[frozenset[str], tuple] = {}
        self.outputs = [self._compile(el) for el in bodies]

    def _slot(self, value=None) -> int:
        self._init.append(value)
        return len(self._init) - 1

    def _compile(self, el: ET.Element) -> int:
        tag = el.tag
        if tag == "property":
            name = el.text.strip()
            if name not in self._inputs:
                self._inputs[name] = self._slot()
            return self._inputs[name]
        if tag == "value":
            return self._slot(float(el.text))
        if tag == "table":
            t = parse_table(el)
            key = (t.variables, t.rows.tobytes(), None if t.cols is None else t.cols.tobytes())
            k = self._slot()
            self._groups.setdefault(key, _TableGroup(t)).add(k, t.data)
            return k
        if tag in ("product", "sum") and len(el):
            ins = [self._compile(child) for child in el]
            k = self._slot()
            self._ops.append((tag == "product", k, ins[0], tuple(ins[1:])))
            return k
        raise ValueError(
            f"JSBSim function element <{tag}> is not supported by nnfc_gym.plant.xmlfunc"
        )

    @property
    def inputs(self) -> frozenset[str]:
        """The properties the bodies read."""
        return frozenset(self._inputs).union(*(g.variables for g in self._groups.values()))

    def evaluate(self, env: Inputs) -> list:
        """Every slot's value at the inputs ``env`` (a mapping holding every input: Python
        floats for one point, else arrays); ``[slots[k] for k in outputs]`` are the bodies'."""
        s = self._init.copy()
        for name, k in self._inputs.items():
            s[k] = _value(env[name])
        for group in self._groups.values():
            group.fill(s, env)
        self._run(s, self._ops)
        return s

    def update(self, s: list, env: Inputs, names: frozenset[str]) -> None:
        """Re-evaluate in ``s`` (slots from :meth:`evaluate`) what reads the inputs ``names``,
        at their new values in ``env``: the same numbers as a fresh :meth:`evaluate`."""
        plan = self._updates.get(names)
        if plan is None:
            plan = self._updates[names] = self._plan(names)
        inputs, groups, ops = plan
        for name, k in inputs:
            s[k] = _value(env[name])
        for group in groups:
            group.fill(s, env)
        self._run(s, ops)

    def _plan(self, names: frozenset[str]) -> tuple:
        inputs = [(n, k) for n, k in self._inputs.items() if n in names]
        groups = [g for g in self._groups.values() if names.intersection(g.variables)]
        dirty = {k for _, k in inputs} | {k for g in groups for k in g.slots}
        ops = []
        for op in self._ops:
            if op[2] in dirty or dirty.intersection(op[3]):
                ops.append(op)
                dirty.add(op[1])
        return inputs, groups, ops

    @staticmethod
    def _run(s: list, ops) -> None:
        for product, k, first, rest in ops:
            out = s[first]
            if product:
                for i in rest:
                    out = out * s[i]
            else:
                for i in rest:
                    out = out + s[i]
            s[k] = out


@dataclass(frozen=True)
class Function:
    """A named JSBSim ``<function>``: ``evaluate(env)`` at one point (inputs Python floats) or
    over numpy batches (its own :class:`Program`)."""

    name: str
    program: Program
    inputs: frozenset[str]

    def evaluate(self, env: Inputs) -> np.ndarray | float:
        """The function's value at the inputs ``env``."""
        return self.program.evaluate(env)[self.program.outputs[0]]


def function_body(el: ET.Element) -> ET.Element:
    """The single body element of a ``<function>`` element."""
    body = [c for c in el if c.tag != "description"]
    if len(body) != 1:
        raise ValueError(f"function {el.get('name')!r}: expected one body element")
    return body[0]


def parse_function(el: ET.Element) -> Function:
    """Parse a ``<function name=...>`` element."""
    program = Program([function_body(el)])
    return Function(el.get("name", ""), program, program.inputs)
