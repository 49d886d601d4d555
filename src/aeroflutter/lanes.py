"""A CasADi SX function's algorithm emitted as C in which every value is a vector of W points.

CasADi's ``map`` evaluates a one-point kernel point after point in scalar code. Here the SX
function's instruction list (``Function.instruction_id``, ``instruction_input``,
``instruction_output``, ``instruction_constant``) is written as C with GCC's vector extensions
(``typedef double vd __attribute__((vector_size(8 * W)))``): the same algorithm, operation for
operation, on W points at once, in a loop over blocks of W points. Point j of input i is read
from ``arg[i] + j * step[i]`` (``step[i]`` its number of values, CasADi's map layout with a
point's values contiguous; 0 for an input shared by every point, read in place), and output i
of point j is written to ``res[i] + j * nnz_i``, where CasADi's map writes it. A block's
outputs are collected value by value and then stored point by point (contiguous stores),
with non-temporal (streaming) stores when asked: a large batch's outputs are then written
without first reading every cache line they land on. The last n mod W points go through a
padded block whose extra lanes repeat the last point and are not stored.

**Bit for bit the scalar compiled kernel.** Each lane performs the operations of the scalar C
that CasADi's code generator emits (``ca.CodeGenerator``, with its ``casadi_sq``,
``casadi_sign``, ``casadi_fabs``, ``casadi_fmin``, ... helpers), with the same rounding: the
arithmetic (+, -, *, /, negation, ``2.*x``, ``1./x``, ``x*x``) is IEEE-754 lane by lane;
comparisons and logic give 1.0 or 0.0, as C's ``(a<b)`` converted to double does (a vector
comparison gives -1 or 0 per lane: masked with the bits of 1.0); ``(c?x:0)`` keeps x's bits
where c != 0 (NaN included, as in C) and +0 elsewhere; constants are written as hexadecimal
floats (their exact bits, -0 included); every libm function (sin, cos, exp, atan2, sqrt,
fmin, ...) is called lane by lane, the same function of the same libm as the scalar kernel.
The library is compiled with :data:`CFLAGS`: ``-ffp-contract=off`` (no fused multiply-add,
as :data:`aeroflutter.kernels.CFLAGS`) and no fast-math. Functions that are not an
``SXFunction``, have free variables, sparse outputs, an op outside :data:`OPS` or a block
larger than :data:`STACK_BYTES` are not emitted (:class:`Unsupported`); their callers keep
CasADi's map.

**One library for every x86-64 CPU.** The kernel function carries GCC's ``target_clones``
(:data:`TARGETS`): it is compiled once per ISA level and the dynamic loader picks the clone
the running CPU supports, so a cache entry shared between machines (e.g. over NFS) never runs
an instruction the CPU lacks. On another architecture it is compiled for the baseline only;
the architecture is part of the cache digest (:func:`digest_of`).

Used by :class:`aeroflutter.casadi_buffers.BatchedFunction` on the compiled kernel path (for
batches of at least ``LANES_MIN_POINTS`` points); docs/performance.md ("The lanes kernel")
has the timings behind :data:`W`, :data:`TARGETS`, :data:`CFLAGS` and :data:`STREAM_BYTES`.
"""
from __future__ import annotations

import ctypes
import hashlib
import platform
from pathlib import Path

import casadi as ca

from . import kernels

#: points per vector: 4 doubles, one AVX2 register (two SSE2 ones). Measured here (Zen 4, f + J
#: of model B at 10^4 points, docs/performance.md): W = 4 the fastest, W = 8 about 15 % slower,
#: W = 2 (SSE2) about 15 % slower: the libm calls and the output stores, not the arithmetic, set
#: the pace
W = 4
#: the ISA levels compiled on x86-64 (GCC ``target_clones``; the loader picks one per CPU)
TARGETS = ("avx512f", "avx2", "default")
#: compiler flags of the library (part of the cache key): no contraction, no fast-math (see
#: the module docstring); -O3 unrolls the lane loops (at -O2 each gather and each libm
#: result goes through memory lane by lane: 1.6x slower); fmin and fmax not as built-ins:
#: GCC takes them for commutative and may swap their operands, which changes the sign of a
#: zero result (glibc's fmin(-0., 0.) is +0., fmin(0., -0.) is -0.), while the scalar kernel
#: calls them through CasADi's helpers, operands in order
CFLAGS = ("-O3", "-ffp-contract=off", "-fno-builtin-fmin", "-fno-builtin-fmax", "-Wno-psabi",
          "-shared", "-fPIC")
#: the most stack a block may take (its work vectors and its outputs, W values each): a
#: bigger function is not emitted (a thread's stack is 8 MiB by default on Linux)
STACK_BYTES = 2 << 20
#: outputs of at least this many bytes per call (per thread) are written with streaming
#: stores: beyond a core's L2 cache (1 MiB here) they would not stay cached for the caller
#: anyway, and a plain store first reads the line it writes
STREAM_BYTES = 1 << 20


class Unsupported(ValueError):
    """The function cannot be emitted (its caller keeps CasADi's map); the message says why."""


def _op(name):
    return getattr(ca, f"OP_{name}")


#: the C of each supported op on the vectors ``{x}``, ``{y}``: the scalar kernel's C lane by
#: lane; ("lane", f): libm's ``f`` called lane by lane
OPS = {
    _op("ADD"): "({x}+{y})", _op("SUB"): "({x}-{y})", _op("MUL"): "({x}*{y})",
    _op("DIV"): "({x}/{y})", _op("NEG"): "(-{x})", _op("TWICE"): "(2.*{x})",
    _op("INV"): "(1./{x})", _op("SQ"): "({x}*{x})",                      # casadi_sq
    _op("LT"): "truth({x}<{y})", _op("LE"): "truth({x}<={y})", _op("EQ"): "truth({x}=={y})",
    _op("NE"): "truth({x}!={y})", _op("NOT"): "truth({x}==ZERO)",
    _op("AND"): "truth(({x}!=ZERO)&({y}!=ZERO))", _op("OR"): "truth(({x}!=ZERO)|({y}!=ZERO))",
    _op("IF_ELSE_ZERO"): "if_else_zero({x},{y})", _op("SIGN"): "sign({x})",  # casadi_sign
    **{_op(n): ("lane", n.lower()) for n in (
        "SQRT", "SIN", "COS", "TAN", "ASIN", "ACOS", "ATAN", "SINH", "COSH", "TANH", "ASINH",
        "ACOSH", "ATANH", "EXP", "LOG", "LOG1P", "EXPM1", "ERF", "FLOOR", "CEIL", "FABS")},
    **{_op(n): ("lane", f) for n, f in (
        ("ATAN2", "atan2"), ("POW", "pow"), ("CONSTPOW", "pow"), ("FMOD", "fmod"),
        ("COPYSIGN", "copysign"), ("HYPOT", "hypot"), ("FMIN", "fmin"), ("FMAX", "fmax"))},
}

_BINARY = {_op(n) for n in ("ADD", "SUB", "MUL", "DIV", "LT", "LE", "EQ", "NE", "AND", "OR",
                            "IF_ELSE_ZERO", "ATAN2", "POW", "CONSTPOW", "FMOD", "COPYSIGN",
                            "HYPOT", "FMIN", "FMAX")}

_PRELUDE = """\
/* generated by aeroflutter.lanes: {name} at n points, W at a time */
#include <math.h>
#include <string.h>
#if defined(__x86_64__)
#include <immintrin.h>
#endif
#define W {W}
typedef double vd __attribute__((vector_size(8 * W)));
typedef long long vl __attribute__((vector_size(8 * W)));
#define INLINE static inline __attribute__((always_inline))
static const vd ZERO = {{0}};
INLINE vd bcast(double c) {{ vd r; for (int l = 0; l < W; l++) r[l] = c; return r; }}
/* C's (a<b) as a double: a comparison's lanes are -1 or 0; keep the bits of 1.0 */
INLINE vd truth(vl m) {{ return (vd)(m & (vl)bcast(1.)); }}
/* (c?x:0): x's bits where c != 0 (NaN included), +0 elsewhere */
INLINE vd if_else_zero(vd c, vd x) {{ return (vd)((c != ZERO) & (vl)x); }}
/* casadi_sign */
INLINE vd sign(vd x) {{
  vd r; for (int l = 0; l < W; l++) r[l] = x[l]<0 ? -1 : x[l]>0 ? 1 : x[l]; return r; }}
/* value q of each lane's point (p[l]: the point's values) */
INLINE vd gather(const double *const *p, long long q) {{
  vd r; for (int l = 0; l < W; l++) r[l] = p[l][q]; return r; }}
/* the first m lanes of an output of k values (o[q]: value q of every lane) to out, lane l's
   values at out + l * k; streaming stores when asked */
INLINE void store(double *out, const vd *o, int k, int m, int stream) {{
#if defined(__x86_64__)
  if (stream) {{
    for (int l = 0; l < m; l++)
      for (int q = 0; q < k; q++) {{
        long long b;
        double v = o[q][l];
        memcpy(&b, &v, 8);
        _mm_stream_si64((long long *)(out + l * k + q), b);
      }}
    return;
  }}
#endif
  for (int l = 0; l < m; l++)
    for (int q = 0; q < k; q++) out[l * k + q] = o[q][l];
}}
"""

_LANE1 = ("INLINE vd lane_{f}(vd x) {{\n"
          "  vd r; for (int l = 0; l < W; l++) r[l] = {f}(x[l]); return r; }}\n")
_LANE2 = ("INLINE vd lane_{f}(vd x, vd y) {{\n"
          "  vd r; for (int l = 0; l < W; l++) r[l] = {f}(x[l], y[l]); return r; }}\n")
# sin and cos of one value in one loop: GCC makes it glibc's sincos, as in the scalar kernel
_SINCOS = ("INLINE void lane_sincos(vd x, vd *s, vd *c) {\n"
           "  for (int l = 0; l < W; l++) { (*s)[l] = sin(x[l]); (*c)[l] = cos(x[l]); } }\n")

_FUNCTION = """
{attr}void {name}(long long n, const double *const *arg, const long long *step,
{indent}double *const *res, int stream) {{
  for (long long j0 = 0; j0 < n; j0 += W) {{
    const int m = n - j0 < W ? (int)(n - j0) : W;     /* points in this block */
{decl_in}    for (int l = 0; l < W; l++) {{
      const long long j = l < m ? j0 + l : n - 1;      /* a padded lane repeats the last */
{set_in}    }}
{decl_out}    vd {work};
{body}
{stores}  }}
#if defined(__x86_64__)
  if (stream) _mm_sfence();
#endif
}}
int {name}_width(void) {{ return W; }}
"""


def _const(v: float) -> str:
    """A constant's exact bits as a C double literal."""
    if v != v:
        return "__builtin_nan(\"\")"
    if v in (float("inf"), float("-inf")):
        return "__builtin_inf()" if v > 0 else "(-__builtin_inf())"
    return v.hex()


def emit(fun: ca.Function, name: str) -> str:
    """C source of ``void name(long long n, const double *const *arg, const long long *step,
    double *const *res, int stream)``: ``fun`` at n points (see the module docstring), the
    outputs written with streaming stores when ``stream`` is nonzero; :class:`Unsupported`
    when ``fun`` cannot be emitted.

    A libm call of the same function on the same values as an earlier one is not repeated
    (its result is kept in a variable of its own), and sin and cos of one value are computed
    in one loop: GCC does the same in the scalar kernel (value numbering; glibc's sincos),
    and libm's functions are deterministic, so the bits are the same."""
    if fun.class_name() != "SXFunction":
        raise Unsupported(f"`{fun.name()}` is a {fun.class_name()}, not an SXFunction")
    if fun.has_free():
        raise Unsupported(f"`{fun.name()}` has free variables")
    for i in range(fun.n_out()):
        if fun.nnz_out(i) != fun.numel_out(i):
            raise Unsupported(f"output {fun.name_out(i)!r} of `{fun.name()}` is sparse")
    op_input, op_output, op_const = _op("INPUT"), _op("OUTPUT"), _op("CONST")
    op_sin, op_cos = _op("SIN"), _op("COS")
    code = [(fun.instruction_id(k), fun.instruction_input(k), fun.instruction_output(k),
             fun.instruction_constant(k) if fun.instruction_id(k) == op_const else None)
            for k in range(fun.n_instructions())]
    names = {getattr(ca, n): n for n in dir(ca) if n.startswith("OP_")}
    for op, *_rest in code:
        if op not in OPS and op not in (op_input, op_output, op_const):
            raise Unsupported(f"`{fun.name()}` uses {names.get(op, op)}, which is not emitted")
    written = {tuple(r) for op, _a, r, _c in code if op == op_output}
    if len(written) != sum(fun.nnz_out(i) for i in range(fun.n_out())):
        raise Unsupported(f"`{fun.name()}` does not write every output value")

    def numbered():
        """Each instruction with the value numbers of its operands (a value: one
        assignment of a work slot)."""
        value, count = {}, 0
        for op, a, r, c in code:
            yield op, a, r, c, [value.get(i) for i in a]
            if op != op_output:
                count += 1
                value[r[0]] = count

    sin_of = {v[0] for op, _a, _r, _c, v in numbered() if op == op_sin}
    both = sin_of & {v[0] for op, _a, _r, _c, v in numbered() if op == op_cos}
    kept = {}                               # (libm function, operand values) -> its t<k>
    lanes1, lanes2, body = set(), set(), []
    for op, a, r, c, v in numbered():
        if op == op_input:
            body.append(f"w{r[0]} = gather(in{a[0]}, {a[1]});")
        elif op == op_output:
            body.append(f"o{r[0]}[{r[1]}] = w{a[0]};")
        elif op == op_const:
            body.append(f"w{r[0]} = bcast({_const(c)});")
        elif isinstance(OPS[op], str):
            y = f"w{a[1]}" if op in _BINARY else None
            body.append(f"w{r[0]} = {OPS[op].format(x=f'w{a[0]}', y=y)};")
        else:
            f = OPS[op][1]
            key = (f, *v[:2 if op in _BINARY else 1])
            if key not in kept and f in ("sin", "cos") and v[0] in both:
                kept[("sin", v[0])], kept[("cos", v[0])] = f"t{len(kept)}", f"t{len(kept) + 1}"
                body.append(f"lane_sincos(w{a[0]}, &{kept[('sin', v[0])]}, "
                            f"&{kept[('cos', v[0])]});")
            elif key not in kept:
                kept[key] = f"t{len(kept)}"
                args = f"w{a[0]}, w{a[1]}" if op in _BINARY else f"w{a[0]}"
                (lanes2 if op in _BINARY else lanes1).add(f)
                body.append(f"{kept[key]} = lane_{f}({args});")
            body.append(f"w{r[0]} = {kept[key]};")
    sizes = [fun.nnz_out(i) for i in range(fun.n_out())]
    work = [f"w{i}" for i in range(max(fun.sz_w(), 1))] + sorted(set(kept.values()))
    if 8 * W * (len(work) + sum(sizes)) > STACK_BYTES:
        raise Unsupported(f"`{fun.name()}` needs more than {STACK_BYTES >> 20} MiB of stack "
                          f"per block")
    attr = ("__attribute__((target_clones(" + ", ".join(f'"{t}"' for t in TARGETS) + ")))\n"
            if TARGETS and platform.machine() in ("x86_64", "AMD64") else "")
    return (_PRELUDE.format(name=fun.name(), W=W)
            + "".join(_LANE1.format(f=f) for f in sorted(lanes1))
            + "".join(_LANE2.format(f=f) for f in sorted(lanes2))
            + (_SINCOS if both else "")
            + _FUNCTION.format(
                attr=attr, name=name, indent=" " * (len(name) + 6),
                decl_in="".join(f"    const double *in{i}[W];\n" for i in range(fun.n_in())),
                set_in="".join(f"      in{i}[l] = arg[{i}] + j * step[{i}];\n"
                               for i in range(fun.n_in())),
                decl_out="".join(f"    vd o{i}[{k}];\n" for i, k in enumerate(sizes)),
                work=", ".join(work), body="\n".join(f"    {s}" for s in body),
                stores="".join(f"    store(res[{i}] + j0 * {k}, o{i}, {k}, m, stream);\n"
                               for i, k in enumerate(sizes))))


def digest_of(source: str) -> str:
    """The cache digest of a lanes library: its source and the machine's architecture (a
    library built for another architecture is never looked up here)."""
    return hashlib.sha256((platform.machine() + "\0" + source).encode()).hexdigest()


_P = ctypes.c_void_p


class LanesKernel:
    """A loaded lanes library: ``kernel.run(n, arg, step, res, stream)`` with ctypes arrays
    of the inputs' and outputs' addresses and of the inputs' steps (ctypes releases the GIL
    for the call, so several threads can run chunks of points at once)."""

    def __init__(self, lib: ctypes.CDLL, name: str, path: Path):
        self.lib, self.path = lib, path
        self.run = getattr(lib, name)
        self.run.restype = None
        self.run.argtypes = [ctypes.c_longlong, _P, _P, _P, ctypes.c_int]
        self.width = getattr(lib, f"{name}_width")()


def lanes_kernel(fun: ca.Function, kernel=None) -> LanesKernel | None:
    """``fun``'s lanes library through the kernel cache (:func:`kernels.compiled_library`:
    its key, lock, atomic replacement, digest check and fallback), or None on the ``vm``
    path and, after a one-line notice, where ``kernel="auto"`` cannot build it
    (``"compiled"``: :class:`~aeroflutter.kernels.KernelError`); :class:`Unsupported` when
    ``fun`` cannot be emitted."""
    kernel = kernels.check_kernel(kernel)
    if kernel == "vm":
        return None
    name = f"{fun.name()}_lanes"
    source = emit(fun, name)

    def load(so: Path):
        try:
            got = LanesKernel(ctypes.CDLL(str(so)), name, so)
        except (OSError, AttributeError):
            return None
        return got if got.width == W else None

    return kernels.compiled_library(name, digest_of(source), lambda: source, load, kernel,
                                    None, "CasADi's map evaluates it point by point",
                                    cflags=CFLAGS)
