#!/usr/bin/python3
"""Independent QP oracle for the solver tests: solves every problem of a QP file (docs/qp_file_format.md)
with cvxopt and writes a solutions file, one line per problem: a status word, then the solution.

Run with Debian's /usr/bin/python3 (python3-cvxopt, python3-numpy):
    /usr/bin/python3 cvxopt_oracle.py IN.qp OUT.sol

Status words:
  optimal     cvxopt.solvers.qp converged with abstol = reltol = feastol = 1e-12 (or, when it
              stalls there, 1e-11 or 1e-10); the solution follows
  optimal_loose  it converged only at 1e-9 (a less accurate solution follows)
  unknown     solvers.qp stopped without certifying optimality at any level (last iterate follows)
  infeasible  the constraints are inconsistent: equalities with no solution (least squares residual),
              or a feasibility LP (solvers.lp, zero cost) certified primal infeasibility
  error       cvxopt rejected the problem (e.g. rank conditions); no solution follows

Rows with lb == ub go to cvxopt as equalities, other finite bounds as one-sided rows of G x <= h,
rows with both bounds infinite are dropped.
"""
import math
import sys

import numpy as np
from cvxopt import matrix, solvers

solvers.options["show_progress"] = False
solvers.options["maxiters"] = 200

# solvers.qp is asked for 1e-12 first; when it stalls short of that (status 'unknown') the next,
# looser level is tried, so 'optimal' always means certified at some level of this ladder.
TOLERANCE_LADDER = (1e-12, 1e-11, 1e-10, 1e-9)
TIGHT = 1e-10  # converged at or below this: status 'optimal'
LEVELS_USED = {}


def set_tolerance(tol):
    solvers.options["abstol"] = tol
    solvers.options["reltol"] = tol
    solvers.options["feastol"] = tol


def parse_problems(path):
    """Yields dicts with H, g, A, b, C, lb, ub (numpy arrays) from a QP file."""
    with open(path) as f:
        lines = [(i + 1, l.split()) for i, l in enumerate(f)]
    lines = [(n, t) for n, t in lines if t and not t[0].startswith("#")]
    k = 0

    def row(tag, count):
        nonlocal k
        if k >= len(lines):
            raise ValueError(f"{path}: unexpected end of file, expected '{tag}'")
        n, t = lines[k]
        k += 1
        if t[0] != tag or len(t) - 1 != count:
            raise ValueError(f"{path}:{n}: expected '{tag}' with {count} numbers")
        return [float(v) for v in t[1:]]

    while k < len(lines):
        n, t = lines[k]
        k += 1
        if t[0] != "qp" or len(t) != 4:
            raise ValueError(f"{path}:{n}: expected header 'qp N ME MI'")
        nv, me, mi = int(t[1]), int(t[2]), int(t[3])
        p = {}
        p["H"] = np.array([row("H", nv) for _ in range(nv)]).reshape(nv, nv)
        p["g"] = np.array(row("g", nv))
        p["A"] = np.array([row("A_eq", nv) for _ in range(me)]).reshape(me, nv)
        p["b"] = np.array(row("b_eq", me))
        p["C"] = np.array([row("C", nv) for _ in range(mi)]).reshape(mi, nv)
        p["lb"] = np.array(row("lb", mi))
        p["ub"] = np.array(row("ub", mi))
        yield p


def independent_rows(A, b):
    """Drops equality rows dependent on earlier ones; returns (A, b, consistent)."""
    if A.shape[0] == 0:
        return A, b, True
    keep = []
    for i in range(A.shape[0]):
        trial = keep + [i]
        if np.linalg.matrix_rank(A[trial], tol=1e-10 * max(1.0, np.abs(A).max())) == len(trial):
            keep = trial
    Ak, bk = A[keep], b[keep]
    x, *_ = np.linalg.lstsq(Ak, bk, rcond=None)
    residual = np.abs(A @ x - b).max()
    return Ak, bk, residual <= 1e-9 * max(1.0, np.abs(b).max())


def solve(p):
    H, g, C, lb, ub = p["H"], p["g"], p["C"], p["lb"], p["ub"]
    n = H.shape[0]
    if np.any(lb > ub) or np.any(lb == math.inf) or np.any(ub == -math.inf):
        return "infeasible", None
    eq_rows = [i for i in range(len(lb)) if lb[i] == ub[i]]
    A = np.vstack([p["A"], C[eq_rows]]) if eq_rows else p["A"]
    b = np.concatenate([p["b"], lb[eq_rows]]) if eq_rows else p["b"]
    A, b, consistent = independent_rows(A.reshape(-1, n), b)
    if not consistent:
        return "infeasible", None
    G, h = [], []
    for i in range(len(lb)):
        if lb[i] == ub[i]:
            continue
        if math.isfinite(ub[i]):
            G.append(C[i])
            h.append(ub[i])
        if math.isfinite(lb[i]):
            G.append(-C[i])
            h.append(-lb[i])
    args = {}
    if G:
        args["G"] = matrix(np.array(G))
        args["h"] = matrix(np.array(h))
    if A.shape[0] > 0:
        args["A"] = matrix(A)
        args["b"] = matrix(b)
    P = matrix(0.5 * (H + H.T))
    q = matrix(g)
    r = None
    for tol in TOLERANCE_LADDER:
        set_tolerance(tol)
        try:
            r = solvers.qp(P, q, **args)
        except (ValueError, ArithmeticError):
            return "error", None
        if r["status"] == "optimal":
            LEVELS_USED[tol] = LEVELS_USED.get(tol, 0) + 1
            word = "optimal" if tol <= TIGHT else "optimal_loose"
            return word, np.array(r["x"]).ravel()
    set_tolerance(1e-8)
    try:
        f = solvers.lp(matrix(np.zeros(n)), **args)
        if f["status"] == "primal infeasible":
            return "infeasible", None
    except (ValueError, ArithmeticError):
        pass
    return "unknown", np.array(r["x"]).ravel()


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: cvxopt_oracle.py IN.qp OUT.sol")
    with open(sys.argv[2], "w") as out:
        for p in parse_problems(sys.argv[1]):
            status, x = solve(p)
            entries = "" if x is None else " " + " ".join("%.17g" % v for v in x)
            out.write(status + entries + "\n")
    levels = ", ".join("%g: %d" % (t, LEVELS_USED[t]) for t in sorted(LEVELS_USED))
    sys.stderr.write("cvxopt_oracle: solvers.qp converged at tolerance {%s}\n" % levels)


if __name__ == "__main__":
    main()
