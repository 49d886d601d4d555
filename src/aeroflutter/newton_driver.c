/* Newton's method on y -> (r(y, data), J(y, data)) in one compiled call (aeroflutter).
 *
 * Compiled in one translation unit after CasADi's generated C of the residual and Jacobian
 * function and after the configuration block that aeroflutter.newton_driver writes:
 *
 *   AF_FUN                        the CasADi function (inputs y, data..., outputs r, J dense)
 *   AF_N, AF_N_IN                 unknowns; inputs (y and the data inputs)
 *   af_in_offset[AF_N_IN]         offset of each data input in the data vector (entry 0 unused)
 *   AF_SZ_ARG, AF_SZ_RES, AF_SZ_IW, AF_SZ_W   CasADi's work sizes of AF_FUN
 *   AF_CONVERGED, AF_MAX_ITER, AF_SINGULAR, AF_NONFINITE_START, AF_NONFINITE_STEP,
 *   AF_DIVERGED, AF_STAGNATED, AF_NO_MEMORY, AF_EVAL_FAILED   the exit codes
 *
 * The loop is location._newton's, test for test and in the same order: convergence
 * (|r| <= tol), the iteration limit, the LU singularity test (pivot ratio), halving a step
 * only when it gives non-finite values, divergence, stagnation. Python turns the exit code
 * and the residual history into a status and a message (location._outcome).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

/* The LU and its substitutions are compiled at -O3 whatever the kernel cache's flags (-O1,
 * enough for CasADi's straight-line code): their inner loops are elementwise updates of
 * contiguous columns, which -O3 vectorises (no reassociation: the same values; no
 * contraction into fused multiply-adds: -ffp-contract=off holds). */
#if defined(__GNUC__) && !defined(__clang__)
#define AF_HOT __attribute__((optimize("O3")))
#else
#define AF_HOT
#endif

/* LU with partial pivoting of the column-major n x n matrix a, in place (LAPACK dgetf2: the
 * first entry of largest modulus in the column is the pivot, the column below it scaled by
 * the pivot's reciprocal, then the rank-1 update). Returns the pivot ratio
 * min |U_ii| / max |U_ii| (0 when a pivot is exactly zero: the factorisation stops there). */
AF_HOT static double af_lu(int n, double *a, int *piv) {
  double umin = INFINITY, umax = 0.0;
  for (int k = 0; k < n; ++k) {
    double *ak = a + (size_t)k * n;
    int p = k;
    double best = fabs(ak[k]);
    for (int i = k + 1; i < n; ++i) {
      double t = fabs(ak[i]);
      if (t > best) { best = t; p = i; }
    }
    piv[k] = p;
    if (best == 0.0) return 0.0;
    if (!(best == best)) return NAN;            /* a NaN column */
    if (p != k) {
      for (int j = 0; j < n; ++j) {
        double *aj = a + (size_t)j * n;
        double t = aj[k]; aj[k] = aj[p]; aj[p] = t;
      }
    }
    if (best < umin) umin = best;
    if (best > umax) umax = best;
    double inv = 1.0 / ak[k];
    for (int i = k + 1; i < n; ++i) ak[i] *= inv;
    for (int j = k + 1; j < n; ++j) {
      double *aj = a + (size_t)j * n;
      double f = aj[k];
      if (f != 0.0)
        for (int i = k + 1; i < n; ++i) aj[i] -= ak[i] * f;
    }
  }
  return n > 0 ? umin / umax : 0.0;
}

/* Solve LU x = P b in place (b holds x on return): forward, then back substitution. */
AF_HOT static void af_lu_apply(int n, const double *lu, const int *piv, double *b) {
  for (int k = 0; k < n; ++k) {
    if (piv[k] != k) { double t = b[k]; b[k] = b[piv[k]]; b[piv[k]] = t; }
  }
  for (int j = 0; j < n; ++j) {
    const double *lj = lu + (size_t)j * n;
    double bj = b[j];
    if (bj != 0.0)
      for (int i = j + 1; i < n; ++i) b[i] -= lj[i] * bj;
  }
  for (int j = n - 1; j >= 0; --j) {
    const double *uj = lu + (size_t)j * n;
    b[j] /= uj[j];
    double bj = b[j];
    if (bj != 0.0)
      for (int i = 0; i < j; ++i) b[i] -= uj[i] * bj;
  }
}

static int af_finite(int n, const double *v) {
  for (int i = 0; i < n; ++i)
    if (!isfinite(v[i])) return 0;
  return 1;
}

static double af_norm(int n, const double *v) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += v[i] * v[i];
  return sqrt(s);
}

/* Solve a x = b (a column-major n x n, overwritten by its LU; b overwritten by x) with the
 * singularity test of location._lu_solve: singular when the pivot ratio is not above
 * rcond_min (NaN included) or x is not finite. Returns 0 or AF_SINGULAR; *ratio: the ratio. */
static int af_solve(int n, double *a, int *piv, double *b, double rcond_min, double *ratio) {
  *ratio = af_lu(n, a, piv);
  if (!(*ratio > rcond_min)) return AF_SINGULAR;
  af_lu_apply(n, a, piv, b);
  return af_finite(n, b) ? 0 : AF_SINGULAR;
}

/* The LU solve alone, for tests: a (n*n, column-major) and b (n) are overwritten. */
CASADI_SYMBOL_EXPORT int aeroflutter_lu_solve(int n, double *a, double *b, double rcond_min,
                                              double *ratio) {
  int *piv = (int *)malloc((size_t)(n > 0 ? n : 1) * sizeof(int));
  if (!piv) return AF_NO_MEMORY;
  int code = af_solve(n, a, piv, b, rcond_min, ratio);
  free(piv);
  return code;
}

#ifndef AF_CHORD  /* the Newton loop of a square system (location._newton) */

/* One evaluation of AF_FUN at y: r (AF_N) and J (AF_N x AF_N, column-major). */
static int af_eval(const double *y, const double *data, double *r, double *J,
                   const casadi_real **arg, casadi_real **res, casadi_int *iw, casadi_real *w) {
  arg[0] = y;
  for (int i = 1; i < AF_N_IN; ++i) arg[i] = data + af_in_offset[i];
  res[0] = r;
  res[1] = J;
  return AF_FUN(arg, res, iw, w, 0);
}

/* Newton from y (AF_N, overwritten by the last accepted iterate) with the data inputs
 * concatenated in data. out (max_iter + 3 values): the residual 2-norm of every iterate
 * (initial guess first, out[0 .. iterations]), then the iterations taken and the LU pivot
 * ratio (of the failed factorisation for AF_SINGULAR, of J at the solution for
 * AF_CONVERGED: the test that the root is isolated), at out[max_iter + 1], out[max_iter + 2].
 * Returns the exit code. */
CASADI_SYMBOL_EXPORT int aeroflutter_newton(double *y, const double *data, double *out,
                                            double tol, int max_iter, double diverge,
                                            double stagnation, double rcond_min,
                                            int halvings) {
  const int n = AF_N;
  double *hist = out, *iters = out + max_iter + 1, *ratio = out + max_iter + 2;
  size_t nn = (size_t)n * n;
  double *mem = (double *)malloc((2 * nn + 5 * (size_t)n + AF_SZ_W + 1) * sizeof(double));
  int *piv = (int *)malloc((size_t)n * sizeof(int));
  const casadi_real **arg = (const casadi_real **)malloc((AF_SZ_ARG + 1) * sizeof(void *));
  casadi_real **res = (casadi_real **)malloc((AF_SZ_RES + 1) * sizeof(void *));
  casadi_int *iw = (casadi_int *)malloc((AF_SZ_IW + 1) * sizeof(casadi_int));
  int code;
  *iters = 0.0;
  *ratio = NAN;
  if (!mem || !piv || !arg || !res || !iw) { code = AF_NO_MEMORY; goto done; }
  {
    /* J is factorised in place: it is not needed once its LU is known (the next iterate
     * brings its own, evaluated into J_try) */
    double *J = mem, *J_try = J + nn;
    double *r = J_try + nn, *r_try = r + n, *dy = r_try + n, *y_try = dy + n, *sdy = y_try + n;
    double *w = sdy + n;
    if (af_eval(y, data, r, J, arg, res, iw, w)) { code = AF_EVAL_FAILED; goto done; }
    if (!af_finite(n, r)) { hist[0] = INFINITY; code = AF_NONFINITE_START; goto done; }
    double res_norm = af_norm(n, r);
    hist[0] = res_norm;
    for (int it = 0; it <= max_iter; ++it) {
      if (res_norm <= tol) {
        *iters = it;
        *ratio = af_lu(n, J, piv);
        code = AF_CONVERGED;
        goto done;
      }
      if (it == max_iter) break;
      for (int i = 0; i < n; ++i) dy[i] = -r[i];
      if (af_solve(n, J, piv, dy, rcond_min, ratio)) {
        *iters = it; code = AF_SINGULAR; goto done;
      }
      double step = 1.0;
      int ok = 0;
      for (int h = 0; h < halvings; ++h) {
        for (int i = 0; i < n; ++i) y_try[i] = y[i] + step * dy[i];
        if (af_eval(y_try, data, r_try, J_try, arg, res, iw, w)) {
          code = AF_EVAL_FAILED; goto done;
        }
        if (af_finite(n, r_try) && af_finite((int)nn, J_try)) { ok = 1; break; }
        step *= 0.5;
      }
      if (!ok) { *iters = it; code = AF_NONFINITE_STEP; goto done; }
      memcpy(y, y_try, (size_t)n * sizeof(double));
      { double *t = r; r = r_try; r_try = t; t = J; J = J_try; J_try = t; }
      res_norm = af_norm(n, r);
      hist[it + 1] = res_norm;
      double ref = hist[0] > tol ? hist[0] : tol;
      if (res_norm > diverge * ref) { *iters = it + 1; code = AF_DIVERGED; goto done; }
      for (int i = 0; i < n; ++i) sdy[i] = step * dy[i];
      if (af_norm(n, sdy) <= stagnation * (1.0 + af_norm(n, y)) && res_norm > tol) {
        *iters = it + 1; code = AF_STAGNATED; goto done;
      }
    }
    *iters = max_iter;
    code = AF_MAX_ITER;
  }
done:
  free(mem); free(piv); free(arg); free(res); free(iw);
  return code;
}

/* The number of unknowns the driver was built for (checked when the library is loaded). */
CASADI_SYMBOL_EXPORT int aeroflutter_newton_size(void) { return AF_N; }

#else  /* AF_CHORD: the chord corrector of a bordered system (continuation.py) */

/* The bordered system R(y) = 0 (AF_M = AF_N - 1 equations), wt.y = target, by the chord
 * (Shamanskii) corrector of corrector._chord_correct, test for test and in the same order.
 * AF_FUN: (y, data...) -> (R, J = dR/dy dense, AF_M x AF_N column-major); AF_RFUN: the same
 * inputs -> R alone. */

static int af_call(int which, const double *y, const double *data, double *r, double *J,
                   const casadi_real **arg, casadi_real **res, casadi_int *iw, casadi_real *w) {
  arg[0] = y;
  for (int i = 1; i < AF_N_IN; ++i) arg[i] = data + af_in_offset[i];
  res[0] = r;
  res[1] = J;
  return which ? AF_FUN(arg, res, iw, w, 0) : AF_RFUN(arg, res, iw, w, 0);
}

/* J (AF_M x AF_N) into the first AF_M rows of the bordered B (AF_N x AF_N), wt its last. */
static void af_border(const double *J, const double *wt, double *B) {
  for (int j = 0; j < AF_N; ++j) {
    memcpy(B + (size_t)j * AF_N, J + (size_t)j * AF_M, AF_M * sizeof(double));
    B[(size_t)j * AF_N + AF_M] = wt[j];
  }
}

static double af_dot(int n, const double *a, const double *b) {
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

/* y (AF_N): the predictor in, the last iterate out; data: the data inputs concatenated; wt
 * (AF_N) the border row; fix: the unknown held at target (-1: none). out (max_iter + 4):
 * the bordered residual norm of every iterate (out[0 .. iterations]), then the iterations,
 * the Jacobian refreshes and the LU pivot ratio of the last factorisation. lu (AF_N x AF_N,
 * column-major) and piv (AF_N, 0-based, LAPACK dgetf2's pivots as SciPy's dgetrf gives them):
 * the LU of the last bordered Jacobian, evaluated at y_lu (AF_N), valid unless the exit code
 * is AF_SINGULAR. Returns the exit code. */
CASADI_SYMBOL_EXPORT int aeroflutter_chord(double *y, const double *data, const double *wt,
                                           double target, double tol, int max_iter,
                                           double diverge, int fix, double rcond_min,
                                           int halvings, double stagnation, double chord_ratio,
                                           double *out, double *lu, int *piv, double *y_lu) {
  const int n = AF_N, m = AF_M;
  double *hist = out, *iters = out + max_iter + 1, *refr = out + max_iter + 2;
  double *ratio = out + max_iter + 3;
  double *mem = (double *)malloc(((size_t)m * n + 3 * (size_t)n + AF_SZ_W + 1)
                                 * sizeof(double));
  const casadi_real **arg = (const casadi_real **)malloc((AF_SZ_ARG + 1) * sizeof(void *));
  casadi_real **res = (casadi_real **)malloc((AF_SZ_RES + 1) * sizeof(void *));
  casadi_int *iw = (casadi_int *)malloc((AF_SZ_IW + 1) * sizeof(casadi_int));
  int code, it = 0, refreshes = 0;
  *iters = 0.0;
  *refr = 0.0;
  *ratio = NAN;
  if (!mem || !arg || !res || !iw) { code = AF_NO_MEMORY; goto done; }
  {
    double *J = mem, *rhs = J + (size_t)m * n, *d = rhs + n, *y_try = d + n, *w = y_try + n;
    if (fix >= 0) y[fix] = target;
    memcpy(y_lu, y, (size_t)n * sizeof(double));
    if (af_call(1, y, data, rhs, J, arg, res, iw, w)) { code = AF_EVAL_FAILED; goto done; }
    double g = af_dot(n, wt, y) - target;
    rhs[m] = g;
    double res_norm = sqrt(af_dot(m, rhs, rhs) + g * g);
    if (!isfinite(res_norm)) { hist[0] = INFINITY; code = AF_NONFINITE_START; goto done; }
    hist[0] = res_norm;
    af_border(J, wt, lu);
    *ratio = af_lu(n, lu, piv);
    if (!(*ratio > rcond_min)) { code = AF_SINGULAR; goto done; }
    double diverged = diverge * (res_norm > tol ? res_norm : tol);
    for (;;) {
      if (res_norm <= tol) { code = AF_CONVERGED; goto done; }
      if (it == max_iter) { code = AF_MAX_ITER; goto done; }
      memcpy(d, rhs, (size_t)n * sizeof(double));
      af_lu_apply(n, lu, piv, d);
      double dd = af_dot(n, d, d);
      if (!isfinite(dd)) { code = AF_NONFINITE_CORRECTION; goto done; }
      double step = 1.0, res_try = INFINITY, g_try = 0.0;
      int ok = 0;
      for (int h = 0; h < halvings; ++h) {
        for (int i = 0; i < n; ++i) y_try[i] = y[i] - step * d[i];
        if (fix >= 0) y_try[fix] = target;
        if (af_call(0, y_try, data, rhs, NULL, arg, res, iw, w)) {
          code = AF_EVAL_FAILED; goto done;
        }
        g_try = af_dot(n, wt, y_try) - target;
        res_try = sqrt(af_dot(m, rhs, rhs) + g_try * g_try);
        if (isfinite(res_try)) { ok = 1; break; }
        step *= 0.5;
      }
      if (!ok) { code = AF_NONFINITE_STEP; goto done; }
      memcpy(y, y_try, (size_t)n * sizeof(double));
      rhs[m] = g_try;
      ++it;
      *iters = it;
      hist[it] = res_try;
      if (res_try > diverged) { code = AF_DIVERGED; goto done; }
      if (res_try > tol && step * sqrt(dd) <= stagnation * (1.0 + sqrt(af_dot(n, y, y)))) {
        code = AF_STAGNATED; goto done;
      }
      double rate = res_try / res_norm;
      res_norm = res_try;
      if (res_norm > tol && it < max_iter
          && (rate > chord_ratio || log(tol / res_norm) / log(rate) > max_iter - it)) {
        if (af_call(1, y, data, rhs, J, arg, res, iw, w)) { code = AF_EVAL_FAILED; goto done; }
        rhs[m] = g_try;
        memcpy(y_lu, y, (size_t)n * sizeof(double));
        af_border(J, wt, lu);
        ++refreshes;
        *refr = refreshes;
        *ratio = af_lu(n, lu, piv);
        if (!(*ratio > rcond_min)) { code = AF_SINGULAR; goto done; }
      }
    }
  }
done:
  free(mem); free(arg); free(res); free(iw);
  return code;
}

/* The number of unknowns the driver was built for (checked when the library is loaded). */
CASADI_SYMBOL_EXPORT int aeroflutter_chord_size(void) { return AF_N; }

#endif  /* AF_CHORD */
