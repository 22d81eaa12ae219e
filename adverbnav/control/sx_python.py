"""A small CasADi SX function as straight-line Python on floats, for calls from Python.

Calling a CasADi ``Function`` from Python costs ~50-90 us of argument conversion, whatever
the function computes; the plant calls the bicycle's RK4 step ten times per frame and the MHE
once more. Here the function's own instruction list (the SX algorithm CasADi evaluates) is
written out as Python statements, one per instruction, in CasADi's order, with the same IEEE
double operations and the same C library's ``sin``/``cos``/``tan``: the results are the very
bits CasADi returns (a test compares them on random inputs), in a tenth of the time.
Functions with an operation not listed here are not translated (``None``).
"""

from __future__ import annotations

from collections.abc import Callable

import casadi as ca

__all__ = ["python_function"]

_BINARY = {ca.OP_ADD: "+", ca.OP_SUB: "-", ca.OP_MUL: "*", ca.OP_DIV: "/"}
_UNARY = {
    ca.OP_NEG: "-{0}",
    ca.OP_TWICE: "2.0 * {0}",
    ca.OP_SQ: "{0} * {0}",
    ca.OP_SIN: "_sin({0})",
    ca.OP_COS: "_cos({0})",
    ca.OP_TAN: "_tan({0})",
    ca.OP_ATAN: "_atan({0})",
    ca.OP_SQRT: "_sqrt({0})",
    ca.OP_EXP: "_exp({0})",
}


def python_function(function: ca.Function) -> Callable[..., list[list[float]]] | None:
    """``f(*inputs) -> [output values]`` for a CasADi SX function with dense vector inputs
    and outputs (each input a sequence of floats); None when it cannot be translated."""
    if not function.is_a("SXFunction"):
        return None
    shapes = [function.sparsity_in(i) for i in range(function.n_in())]
    outs = [function.sparsity_out(i) for i in range(function.n_out())]
    if not all(s.is_dense() and s.is_column() for s in (*shapes, *outs)):
        return None
    lines = []
    for k in range(function.n_instructions()):
        op = function.instruction_id(k)
        args = [f"w{i}" for i in function.instruction_input(k)]
        out = function.instruction_output(k)
        if op == ca.OP_INPUT:
            i, j = function.instruction_input(k)
            lines.append(f"w{out[0]} = a{i}[{j}]")
        elif op == ca.OP_OUTPUT:
            i, j = out
            lines.append(f"r{i}[{j}] = w{function.instruction_input(k)[0]}")
        elif op == ca.OP_CONST:
            lines.append(f"w{out[0]} = {float(function.instruction_constant(k))!r}")
        elif op in _BINARY:
            lines.append(f"w{out[0]} = {args[0]} {_BINARY[op]} {args[1]}")
        elif op in _UNARY:
            lines.append(f"w{out[0]} = " + _UNARY[op].format(args[0]))
        else:
            return None
    params = ", ".join(f"a{i}" for i in range(len(shapes)))
    head = [f"r{i} = [0.0] * {s.nnz()}" for i, s in enumerate(outs)]
    tail = "return [" + ", ".join(f"r{i}" for i in range(len(outs))) + "]"
    body = "\n    ".join([*head, *lines, tail])
    source = f"def evaluate({params}):\n    {body}\n"
    import math

    scope = {
        "_sin": math.sin,
        "_cos": math.cos,
        "_tan": math.tan,
        "_atan": math.atan,
        "_sqrt": math.sqrt,
        "_exp": math.exp,
    }
    exec(compile(source, f"<{function.name()} as Python>", "exec"), scope)  # noqa: S102
    return scope["evaluate"]
