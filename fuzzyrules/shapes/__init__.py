"""The mathematics of membership functions and footprints: the bottom of fuzzyrules.

It offers each shape's kernel (vectorised numpy, pure), parameters and their validity, exact peak and
support (`registry`: `SHAPES`, `KERNELS`, `PARAMETERS`, `peak`, `support`), the formulas of IT2 footprints
of uncertainty (`footprint`) and the sample points of output universes (`sampling`). It stands on numpy and
nothing of the project (not even `fuzzyrules.errors`: a bad parameter is a caller bug, a ValueError; the
model turns a user's mistakes into diagnostics). The kernels are numpy, not numba: the jitted paths of the
compiler (`compile/bank.py`, `compile/kernel.py`) have their own loops and are checked against these.

Modules by family: `basic` (triangle, trapezoid, rectangle, constant), `gaussians` (gaussian, gaussian2,
bell), `curves` (sigmoid, zshape, sshape, pishape, sigmoid_difference, sigmoid_product), `fuzzylite`
(ramp, spike, cosine, concave, binary, arc, semi_ellipse, discrete), `pyit2fls` (elliptic); `base` holds
what they share.

Kernel conventions
    Every kernel is a pure function ``kernel(x, *params) -> ndarray``: ``x`` is array-like of any shape
    (converted to float64) and the result always has ``x``'s shape (a 0-d array for a 0-d/scalar input).
    Values lie in ``[0, height]`` (``constant`` broadcasts its value instead). There are no Python loops
    over ``x``, and no kernel ever emits a numpy warning: overflow to ``inf`` inside an exponential or a
    power is the mathematically right limit, so each kernel runs under
    ``np.errstate(over="ignore", under="ignore")``; every other hazard (0/0, 0*inf, division by a zero
    width) is avoided by construction, so ``invalid``/``divide`` stay at the caller's setting.

Parameters
    All parameters must be finite floats; ``height`` must be ``>= 0``; orderings such as
    ``a <= b <= c`` must hold; widths (``sigma``, ``width``) must be ``>= 0`` and ``bell``'s ``slope``
    ``> 0``. A violation raises ``ValueError`` (a caller bug). A user's mistakes are the model's
    diagnostics, whose messages each `Shape` entry's checks give (`registry.problem`).
    Parameters whose *differences* overflow float64 (e.g. ``a=-1e308, c=1e308``) are not supported.

Special inputs (the same for every kernel)
    * ``nan`` -> ``nan``.
    * ``+inf`` / ``-inf`` -> the limit of the function at that infinity: 0 for ``triangle``,
      ``trapezoid``, ``gaussian``, ``gaussian2`` (non-degenerate sides), ``bell``, ``pishape`` and
      ``rectangle``; the asymptote for ``sigmoid`` (``height`` or 0), ``zshape`` (``height`` at -inf)
      and ``sshape`` (``height`` at +inf). The fuzzylite shapes: 0 for ``spike``, ``cosine``,
      ``semi_ellipse``; the flat side's value for ``ramp``, ``arc``, ``binary``, ``concave`` and
      ``discrete`` (its first / last point); the limit of each sigmoid for ``sigmoid_difference`` and
      ``sigmoid_product``. A shoulder (``a == b``) is a shoulder *at the point* ``a``:
      ``triangle(-inf, a=0, b=0, c=1)`` is 0. Write ``trapezoid(a=lo, b=lo, ...)`` with the universe
      bound ``lo`` for a shoulder covering the whole left side.

Degenerate shapes (never nan, never a warning)
    * ``triangle``/``trapezoid``: ``a == b`` is a left shoulder (``mu(a) = height``), ``b == c``
      (triangle) or ``c == d`` (trapezoid) a right shoulder (``mu(c) = height`` / ``mu(d) = height``);
      all vertices equal is a spike: ``height`` at that point, 0 elsewhere.
    * ``gaussian`` with ``sigma == 0`` and ``bell`` with ``width == 0``: ``height`` at the centre, 0
      elsewhere. In ``gaussian2`` a zero sigma makes that side a step (0 beyond the mean, the mean
      itself included in the core). ``gaussian2`` with ``mean1 > mean2`` and both sigmas zero is
      identically zero and rejected.
    * ``sigmoid`` with ``slope == 0``: ``height / 2`` everywhere.
    * ``sshape`` with ``a == b``: a step up, ``mu(x) = height`` for ``x >= a``. ``zshape`` with
      ``a == b``: a step down, ``mu(x) = height`` for ``x <= a``. (MATLAB's ``zmf`` gives 0 at the
      step point itself; closing both steps like the triangle's shoulders makes ``pishape`` with
      ``b == c == d`` or ``a == b == c == d`` reach ``height`` at its peak.)
    * ``rectangle`` with ``a == b``: a spike.
    * fuzzylite's shapes (fuzzylite gives nan at these points, or everywhere; we never do):
      ``spike``/``cosine`` with ``width == 0`` and ``semi_ellipse`` with ``start == end``: a spike
      (``height`` at the centre / start only). ``ramp``, ``arc`` with ``start == end`` and ``binary``
      with ``direction == start`` have no direction: 0 everywhere (fuzzylite: ``arc`` and ``binary``
      0, ``ramp`` nan). ``concave`` with ``inflection == end``: a spike at ``end`` (as in fuzzylite).
      ``discrete`` with a repeated x is a vertical jump; at the jump the last of those points holds.

Adding a shape: its kernel and a `Shape(kernel, peak, support, problem=, order=, parameter=)` entry in its
family's `SHAPES` (a new family module is listed in `registry`): the entry holds the shape's maths and the
model's checks of a user's parameters (`registry.problem`, `registry.parameter_problem`, their messages the
diagnostics'); the model's class in `fuzzyrules/model/terms.py` holds fields only, listed in its `Shape`
union; the grammar needs nothing (``NAME(args)``).
"""

from fuzzyrules.shapes.base import EMPTY_SUPPORT, Shape
from fuzzyrules.shapes.basic import constant, rectangle, trapezoid, triangle
from fuzzyrules.shapes.curves import pishape, sigmoid, sigmoid_difference, sigmoid_product, sshape, zshape
from fuzzyrules.shapes.fuzzylite import arc, binary, concave, cosine, discrete, ramp, semi_ellipse, spike
from fuzzyrules.shapes.gaussians import bell, gaussian, gaussian2
from fuzzyrules.shapes.pyit2fls import elliptic
from fuzzyrules.shapes.registry import KERNELS, PARAMETERS, SHAPES, bind, parameter_problem, peak, problem, support

__all__ = [
    "EMPTY_SUPPORT", "KERNELS", "PARAMETERS", "SHAPES", "Shape", "arc", "bell", "bind", "binary", "concave",
    "constant", "cosine", "discrete", "elliptic", "gaussian", "gaussian2", "parameter_problem", "peak", "pishape",
    "problem", "ramp", "rectangle", "semi_ellipse", "sigmoid", "sigmoid_difference", "sigmoid_product", "spike",
    "sshape", "support", "trapezoid", "triangle", "zshape",
]
