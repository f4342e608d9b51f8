"""A vectorized evaluator of the JSBSim function subset the project's aircraft files use.

JSBSim flies the aircraft XML; this module reads the same ``<function>`` elements and evaluates
them over numpy batches, so the controllers' model (``nnfc_gym.plant.model``) and the simulated
aircraft share one source of truth. Supported: ``<product>``, ``<sum>``, ``<property>``,
``<value>`` and ``<table>`` with one or two independent variables, interpolated linearly and
clamped at the ends exactly as JSBSim's ``FGTable`` does. Anything else raises ``ValueError``,
so a hand edit of the XML outside this subset is caught by the model's load, not silently
mis-evaluated.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from bisect import bisect_right
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

Inputs = Mapping[str, np.ndarray | float]


def interp1(x: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """Linear interpolation clamped at the ends (JSBSim FGTable, one variable)."""
    return np.interp(x, xp, fp)


def interp2(
    r: np.ndarray, c: np.ndarray, rp: np.ndarray, cp: np.ndarray, data: np.ndarray
) -> np.ndarray:
    """Bilinear interpolation clamped at the ends (JSBSim FGTable, row and column keys)."""
    r = np.clip(np.asarray(r, dtype=float), rp[0], rp[-1])
    c = np.clip(np.asarray(c, dtype=float), cp[0], cp[-1])
    i = np.clip(np.searchsorted(rp, r, side="right") - 1, 0, len(rp) - 2)
    j = np.clip(np.searchsorted(cp, c, side="right") - 1, 0, len(cp) - 2)
    fr = (r - rp[i]) / (rp[i + 1] - rp[i])
    fc = (c - cp[j]) / (cp[j + 1] - cp[j])
    d00 = data[i, j]
    d01 = data[i, j + 1]
    d10 = data[i + 1, j]
    d11 = data[i + 1, j + 1]
    return (d00 + fc * (d01 - d00)) * (1.0 - fr) + (d10 + fc * (d11 - d10)) * fr


def bracket(grid, x: float) -> tuple[int, float]:
    """Interval ``i`` of the sorted sequence ``grid`` holding ``x`` (clamped to its ends) and
    the fraction of the way through it: the index arithmetic of :func:`interp2_scalar`."""
    x = min(max(x, grid[0]), grid[-1])
    i = min(max(bisect_right(grid, x) - 1, 0), len(grid) - 2)
    return i, (x - grid[i]) / (grid[i + 1] - grid[i])


def interp2_scalar(r: float, c: float, rp, cp, data) -> float:
    """:func:`interp2` for one point, in plain floats (``rp``, ``cp`` sorted sequences,
    ``data`` a nested sequence or 2-D array): for per-step use, an order of magnitude
    cheaper than the numpy path."""
    i, fr = bracket(rp, r)
    j, fc = bracket(cp, c)
    d0, d1 = data[i], data[i + 1]
    a = d0[j] + fc * (d0[j + 1] - d0[j])
    b = d1[j] + fc * (d1[j + 1] - d1[j])
    return float(a + fr * (b - a))


@dataclass(frozen=True)
class Table:
    """A JSBSim table of one (``cols`` is None) or two independent variables."""

    row_var: str
    rows: np.ndarray
    data: np.ndarray
    col_var: str | None = None
    cols: np.ndarray | None = None

    def __call__(self, env: Inputs) -> np.ndarray:
        if self.col_var is None:
            return interp1(np.asarray(env[self.row_var], dtype=float), self.rows, self.data)
        return interp2(env[self.row_var], env[self.col_var], self.rows, self.cols, self.data)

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


Node = Callable[[Inputs], np.ndarray]


def compile_node(el: ET.Element) -> tuple[Node, set[str]]:
    """Compile a function-body element into a callable over a mapping of input arrays."""
    tag = el.tag
    if tag == "property":
        name = el.text.strip()
        return (lambda env, n=name: np.asarray(env[n], dtype=float)), {name}
    if tag == "value":
        v = float(el.text)
        return (lambda env, v=v: np.asarray(v)), set()
    if tag == "table":
        t = parse_table(el)
        return t, set(t.variables)
    if tag in ("product", "sum"):
        parts = [compile_node(child) for child in el]
        fns = [p[0] for p in parts]
        names = set().union(*(p[1] for p in parts)) if parts else set()
        if tag == "product":

            def product(env: Inputs, fns=fns) -> np.ndarray:
                out = fns[0](env)
                for f in fns[1:]:
                    out = out * f(env)
                return out

            return product, names

        def total(env: Inputs, fns=fns) -> np.ndarray:
            out = fns[0](env)
            for f in fns[1:]:
                out = out + f(env)
            return out

        return total, names
    raise ValueError(f"JSBSim function element <{tag}> is not supported by nnfc_gym.plant.xmlfunc")


@dataclass(frozen=True)
class Function:
    """A named JSBSim ``<function>``: ``evaluate(env)`` over numpy batches."""

    name: str
    evaluate: Node
    inputs: frozenset[str]


def parse_function(el: ET.Element) -> Function:
    """Parse a ``<function name=...>`` element (its single body element)."""
    body = [c for c in el if c.tag != "description"]
    if len(body) != 1:
        raise ValueError(f"function {el.get('name')!r}: expected one body element")
    fn, names = compile_node(body[0])
    return Function(el.get("name", ""), fn, frozenset(names))
