"""Elementary functions and a linear solve in Python's decimal arithmetic, shared by the
high-precision references (standard library only, so they run on any machine with python3)."""
from decimal import Decimal as D, getcontext


def num(x):
    """A JSON number as a Decimal: binary64 floats convert exactly."""
    return D(x) if isinstance(x, float) else D(str(x))


def cos(x):
    getcontext().prec += 2
    i, lasts, s, fact, n, sign = 0, 0, D(1), 1, D(1), 1
    while s != lasts:
        lasts = s
        i += 2
        fact *= i * (i - 1)
        n *= x * x
        sign *= -1
        s += n / fact * sign
    getcontext().prec -= 2
    return +s


def sin(x):
    getcontext().prec += 2
    i, lasts, s, fact, n, sign = 1, 0, x, 1, x, 1
    while s != lasts:
        lasts = s
        i += 2
        fact *= i * (i - 1)
        n *= x * x
        sign *= -1
        s += n / fact * sign
    getcontext().prec -= 2
    return +s


def solve(a, b):
    """Gaussian elimination with partial pivoting (a: list of rows, b: list)."""
    n = len(b)
    a = [row[:] for row in a]
    b = b[:]
    for k in range(n):
        p = max(range(k, n), key=lambda i: abs(a[i][k]))
        a[k], a[p] = a[p], a[k]
        b[k], b[p] = b[p], b[k]
        for i in range(k + 1, n):
            f = a[i][k] / a[k][k]
            for j in range(k, n):
                a[i][j] -= f * a[k][j]
            b[i] -= f * b[k]
    x = [D(0)] * n
    for k in reversed(range(n)):
        x[k] = (b[k] - sum(a[k][j] * x[j] for j in range(k + 1, n))) / a[k][k]
    return x


