"""flemc.min_snap against an independent dense solve of the same quadratic program in numpy."""

import math

import numpy as np
import pytest

import flemc

WAYPOINTS = np.array([[0.0, 0.0, 1.0], [1.0, 2.0, 1.5], [3.0, 2.5, 1.0], [4.0, 0.0, 2.0],
                      [2.0, -1.0, 1.2]])
DURATIONS = np.array([1.0, 0.7, 1.3, 0.9])


def derivative_row(degree, tau, d):
    """Row r with r @ c = d^d/dtau^d sum_m c_m tau^m."""
    row = np.zeros(degree + 1)
    for m in range(d, degree + 1):
        row[m] = math.perm(m, d) * tau ** (m - d)
    return row


def dense_min_derivative(waypoints, durations, order, start, end):
    """Coefficients (N, 3, 2k) of the equality-constrained QP, by one dense KKT solve per axis."""
    n, k = len(durations), order
    ncoef = 2 * k
    degree = ncoef - 1
    hessian = np.zeros((n * ncoef, n * ncoef))
    for i, t in enumerate(durations):
        for a in range(k, ncoef):
            for b in range(k, ncoef):
                p = a + b - 2 * k + 1
                hessian[i * ncoef + a, i * ncoef + b] = (
                    math.perm(a, k) * math.perm(b, k) * t ** p / p)
    rows, rhs = [], []

    def constraint(entries, value):
        row = np.zeros(n * ncoef)
        for segment, r in entries:
            row[segment * ncoef:(segment + 1) * ncoef] += r
        rows.append(row)
        rhs.append(value)

    for i, t in enumerate(durations):
        constraint([(i, derivative_row(degree, 0.0, 0))], waypoints[i])
        constraint([(i, derivative_row(degree, t, 0))], waypoints[i + 1])
    for d in range(1, k):
        for i in range(n - 1):
            constraint([(i, derivative_row(degree, durations[i], d)),
                        (i + 1, -derivative_row(degree, 0.0, d))], np.zeros(3))
        constraint([(0, derivative_row(degree, 0.0, d))], start[d - 1])
        constraint([(n - 1, derivative_row(degree, durations[-1], d))], end[d - 1])
    a = np.array(rows)
    b = np.array(rhs)
    kkt = np.block([[2 * hessian, a.T], [a, np.zeros((len(rows), len(rows)))]])
    solution = np.linalg.solve(kkt, np.vstack([np.zeros((n * ncoef, 3)), b]))
    return solution[:n * ncoef].reshape(n, ncoef, 3).transpose(0, 2, 1)


# The dense KKT matrix of degree-7 polynomials on ~1 s segments has a condition number near
# 1e8, so its solution carries errors ~1e8 x 1e-16 relative to the coefficients' scale.
DENSE_RTOL = 1e-7


@pytest.mark.parametrize("order", [3, 4, 5])
def test_matches_the_dense_solve_at_rest(order):
    coefficients = flemc.min_snap(WAYPOINTS, DURATIONS, order=order)
    assert coefficients.shape == (4, 3, 2 * order)
    rest = np.zeros((order - 1, 3))
    dense = dense_min_derivative(WAYPOINTS, DURATIONS, order, rest, rest)
    scale = np.abs(dense).max()
    np.testing.assert_allclose(coefficients, dense, rtol=0, atol=DENSE_RTOL * scale)


def test_matches_the_dense_solve_with_boundary_derivatives():
    start = np.array([[1.0, 0.0, 0.5], [0.0, 2.0, 0.0]])          # velocity, acceleration
    end = np.array([[0.0, -1.0, 0.0], [0.5, 0.0, 0.0], [0.0, 0.0, 3.0]])  # + jerk
    coefficients = flemc.min_snap(WAYPOINTS, DURATIONS, start=start, end=end)
    padded_start = np.vstack([start, np.zeros((1, 3))])  # missing rows are zero
    dense = dense_min_derivative(WAYPOINTS, DURATIONS, 4, padded_start, end)
    np.testing.assert_allclose(coefficients, dense, rtol=0, atol=DENSE_RTOL * np.abs(dense).max())


def evaluate(coefficients, segment, tau, d):
    row = derivative_row(coefficients.shape[2] - 1, tau, d)
    return coefficients[segment] @ row


# Interpolation and continuity are exact up to round-off of O(10) quantities.
EXACT_ATOL = 1e-9


def test_interpolates_and_is_snap_continuous_on_a_long_chain():
    rng = np.random.default_rng(7)
    n = 200
    waypoints = np.cumsum(rng.uniform(-1.0, 1.0, (n + 1, 3)), axis=0)
    durations = rng.uniform(0.5, 2.0, n)
    c = flemc.min_snap(waypoints, durations)
    for i in range(n):
        np.testing.assert_allclose(evaluate(c, i, 0.0, 0), waypoints[i], atol=EXACT_ATOL)
        np.testing.assert_allclose(evaluate(c, i, durations[i], 0), waypoints[i + 1],
                                   atol=EXACT_ATOL)
    for i in range(n - 1):
        for d in range(1, 4):
            left = evaluate(c, i, durations[i], d)
            right = evaluate(c, i + 1, 0.0, d)
            np.testing.assert_allclose(left, right, atol=EXACT_ATOL * 10 ** d)
    for d in range(1, 4):
        np.testing.assert_allclose(evaluate(c, 0, 0.0, d), 0.0, atol=EXACT_ATOL)
        np.testing.assert_allclose(evaluate(c, n - 1, durations[-1], d), 0.0, atol=EXACT_ATOL)


def test_result_is_a_read_only_view_not_a_copy():
    c = flemc.min_snap(WAYPOINTS, DURATIONS)
    assert c.base is not None
    assert not c.flags.writeable


def test_bad_input_raises_value_error():
    with pytest.raises(ValueError, match="waypoints"):
        flemc.min_snap(WAYPOINTS[:, :2], DURATIONS)
    with pytest.raises(ValueError):
        flemc.min_snap(WAYPOINTS, DURATIONS[:3])  # one duration per segment
    with pytest.raises(ValueError):
        flemc.min_snap(WAYPOINTS, -DURATIONS)
    with pytest.raises(ValueError):
        flemc.min_snap(WAYPOINTS, DURATIONS, order=7)
    with pytest.raises(ValueError):
        flemc.min_snap(WAYPOINTS, DURATIONS, start=np.zeros((4, 3)))  # more than order-1 rows
