#!/usr/bin/env python3
"""Derives the plant's six-stage fourth-order Runge-Kutta tableau (plant/integrator_tableau.hpp).

Order 4 needs the eight order conditions of the rooted trees up to four nodes. An s-stage method's
stability polynomial is R(z) = 1 + sum_k (b^T A^(k-1) e) z^k; with order 4 its first five terms
are those of exp(z). Prescribing the z^5 and z^6 coefficients as 1/128 and 1/1152 cancels the
y^6 and y^8 terms of |R(iy)|^2 - 1, so an undamped oscillation loses energy as y^10 only.

Solved by Gauss-Newton with least-norm steps (10 equations, 21 unknowns) from Carpenter and
Kennedy's five-stage fourth-order 2N-storage scheme (NASA TM-109112, 1994) written as a Butcher
tableau, with a sixth stage appended (a[5][j] = 0.2, b scaled by 0.9, b[5] = 0.1). Pure Python,
no packages; prints the tableau and its properties. Run: python3 docs/integrator_design.py
"""
import math

STAGES = 6
EXTRA = [1.0 / 128.0, 1.0 / 1152.0]  # z^5, z^6 coefficients


def mv(a, x):
    return [sum(a[i][j] * x[j] for j in range(len(x))) for i in range(len(x))]


def dot(x, y):
    return sum(p * q for p, q in zip(x, y))


def had(x, y):
    return [p * q for p, q in zip(x, y)]


def unpack(v, s):
    a = [[0.0] * s for _ in range(s)]
    k = 0
    for i in range(1, s):
        for j in range(i):
            a[i][j] = v[k]
            k += 1
    return a, v[k:k + s]


def pack(a, b, s):
    return [a[i][j] for i in range(1, s) for j in range(i)] + list(b)


def residuals(v, s):
    a, b = unpack(v, s)
    e = [1.0] * s
    c = mv(a, e)
    c2, c3 = had(c, c), had(had(c, c), c)
    ac = mv(a, c)
    out = [dot(b, e) - 1, dot(b, c) - 1 / 2, dot(b, c2) - 1 / 3, dot(b, ac) - 1 / 6,
           dot(b, c3) - 1 / 4, dot(b, had(c, ac)) - 1 / 8, dot(b, mv(a, c2)) - 1 / 12,
           dot(b, mv(a, ac)) - 1 / 24]
    vec = mv(a, mv(a, ac))  # A^3 c = A^4 e
    for target in EXTRA:
        out.append(dot(b, vec) - target)
        vec = mv(a, vec)
    return out


def solve(m, r):
    n = len(m)
    m = [row[:] + [r[i]] for i, row in enumerate(m)]
    for col in range(n):
        p = max(range(col, n), key=lambda i: abs(m[i][col]))
        m[col], m[p] = m[p], m[col]
        for i in range(n):
            if i != col:
                f = m[i][col] / m[col][col]
                for k in range(col, n + 1):
                    m[i][k] -= f * m[col][k]
    return [m[i][n] / m[i][i] for i in range(n)]


def gauss_newton(v, s):
    for _ in range(50):
        r = residuals(v, s)
        eps = 1e-7
        jt = []  # transposed Jacobian, by forward differences
        for q in range(len(v)):
            vp = v[:]
            vp[q] += eps
            rp = residuals(vp, s)
            jt.append([(rp[k] - r[k]) / eps for k in range(len(r))])
        jjt = [[sum(jt[q][k] * jt[q][l] for q in range(len(v))) for l in range(len(r))]
               for k in range(len(r))]
        y = solve(jjt, r)
        v = [v[q] - sum(jt[q][k] * y[k] for k in range(len(r))) for q in range(len(v))]
        if max(abs(x) for x in residuals(v, s)) < 2e-16:
            break
    return v


def carpenter_kennedy():
    a2 = [0, -567301805773 / 1357537059087, -2404267990393 / 2016746695238,
          -3550918686646 / 2091501179385, -1275806237668 / 842570457699]
    b2 = [1432997174477 / 9575080441755, 5161836677717 / 13612068292357,
          1720146321549 / 2090206949498, 3134564353537 / 4481467310338,
          2277821191437 / 14882151754819]
    # 2N form: dU_i = A_i dU_(i-1) + h f_i, U += B_i dU_i; dU_i = sum_j w[i][j] h f_j.
    w = [[0.0] * 5 for _ in range(5)]
    for i in range(5):
        for j in range(5):
            w[i][j] = (a2[i] * w[i - 1][j] if i > 0 else 0.0) + (1.0 if i == j else 0.0)
    a = [[0.0] * 5 for _ in range(5)]
    for i in range(1, 5):
        for j in range(5):
            a[i][j] = sum(b2[k] * w[k][j] for k in range(i))
    b = [sum(b2[k] * w[k][j] for k in range(5)) for j in range(5)]
    return a, b


def stability(a, b):
    coef, vec = [1.0], [1.0] * len(b)
    for _ in range(len(b)):
        coef.append(dot(b, vec))
        vec = mv(a, vec)
    return coef


def order5_error_norm(a, b):
    s = len(b)
    c = mv(a, [1.0] * s)
    p = lambda k: [x ** k for x in c]
    ac, ac2, aac = mv(a, c), mv(a, p(2)), mv(a, mv(a, c))
    trees = [(dot(b, p(4)), 1 / 5, 24), (dot(b, had(p(2), ac)), 1 / 10, 2),
             (dot(b, had(c, ac2)), 1 / 15, 2), (dot(b, had(c, aac)), 1 / 30, 1),
             (dot(b, had(ac, ac)), 1 / 20, 2), (dot(b, mv(a, p(3))), 1 / 20, 6),
             (dot(b, mv(a, had(c, ac))), 1 / 40, 1), (dot(b, mv(a, ac2)), 1 / 60, 2),
             (dot(b, mv(a, aac)), 1 / 120, 1)]
    return math.sqrt(sum(((w - g) / sg) ** 2 for w, g, sg in trees))


def main():
    a5, b5 = carpenter_kennedy()
    a = [row + [0.0] for row in a5] + [[0.2] * 5 + [0.0]]
    b = [x * 0.9 for x in b5] + [0.1]
    a, b = unpack(gauss_newton(pack(a, b, STAGES), STAGES), STAGES)
    print("max residual %.3g" % max(abs(x) for x in residuals(pack(a, b, STAGES), STAGES)))
    for i in range(STAGES):
        print("a[%d] = %s" % (i, ", ".join(repr(a[i][j]) for j in range(i))))
    print("b = %s" % ", ".join(repr(x) for x in b))
    coef = stability(a, b)
    print("stability polynomial coefficients:", coef)
    for y in (0.25, 0.49, 1.0):
        r = sum(cf * (1j * y) ** k for k, cf in enumerate(coef))
        print("|R(%.2f i)|^2 - 1 = %.3g" % (y, abs(r) ** 2 - 1))
    x = 0.0
    while abs(sum(cf * (-x) ** k for k, cf in enumerate(coef))) <= 1.0:
        x += 0.001
    print("real-axis stability to z = -%.2f" % x)
    print("order-5 error norm %.4f (Carpenter-Kennedy: %.4f)"
          % (order5_error_norm(a, b), order5_error_norm(a5, b5)))


if __name__ == "__main__":
    main()
