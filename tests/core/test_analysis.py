"""Eigen-analysis of local subdivision matrices (thesis 2.3) against closed forms and against
matrices built here from the published rules."""

import json
import os
from fractions import Fraction as Fr

import numpy as np
import pytest

from SubdivWorkbench import cli
from SubdivWorkbench.core import CageError
from SubdivWorkbench.core import analysis as A
from SubdivWorkbench.core import curves

VALENCES = range(3, 13)


# ---- curves ---------------------------------------------------------------------------------
THESIS_CUBIC = [[1, 6, 1, 0, 0], [0, 4, 4, 0, 0], [0, 1, 6, 1, 0], [0, 0, 4, 4, 0],
                [0, 0, 1, 6, 1]]                            # x 1/8, thesis 2.3.1


def test_thesis_cubic_example():
    S = A.curve_local_matrix(3)
    np.testing.assert_array_equal(S * 8, THESIS_CUBIC)
    np.testing.assert_allclose(A.curve_eigenvalues(3), [1, 1 / 2, 1 / 4, 1 / 8, 1 / 8],
                               atol=1e-14)
    # the thesis' eigenvectors, exactly
    Sf = [[Fr(v, 8) for v in row] for row in THESIS_CUBIC]
    X = [[1, -1, 1, 1, 0], [1, Fr(-1, 2), Fr(2, 11), 0, 0], [1, 0, Fr(-1, 11), 0, 0],
         [1, Fr(1, 2), Fr(2, 11), 0, 0], [1, 1, 1, 0, 1]]
    lam = [1, Fr(1, 2), Fr(1, 4), Fr(1, 8), Fr(1, 8)]
    for c in range(5):
        x = [X[r][c] for r in range(5)]
        Sx = [sum(Sf[r][j] * x[j] for j in range(5)) for r in range(5)]
        assert Sx == [lam[c] * v for v in x]
    # the left eigenvector of 1 is the limit mask (p_-1 + 4 p_0 + p_1) / 6
    left = [0, Fr(1, 6), Fr(4, 6), Fr(1, 6), 0]
    assert [sum(left[r] * Sf[r][j] for r in range(5)) for j in range(5)] == left
    values, vectors = A.curve_eigenvectors(3)
    np.testing.assert_allclose(S @ vectors, vectors * values, atol=1e-13)


@pytest.mark.parametrize("degree", range(1, 8))
def test_uniform_bspline_spectra(degree):
    expected = [2.0 ** -k for k in range(degree + 1)] + [2.0 ** -degree]
    np.testing.assert_allclose(A.curve_eigenvalues(degree), expected, atol=1e-12)
    chk = A.check_spectrum(A.curve_eigenvalues(degree), surface=False)
    # Proposition 1: the polyline (degree 1: 1, 1/2, 1/2) has no tangent at its vertices
    assert chk["ok"] is (degree >= 2)
    if degree == 1:
        assert not chk["checks"]["|lambda2| < lambda1"]


@pytest.mark.parametrize("degree", range(1, 7))
def test_curve_local_matrix_is_the_curve_schemes_own(degree):
    """The mask-built matrix equals the rows and columns of curves.refinement_matrix."""
    n = 4 * degree + 12
    R, _ = curves.refinement_matrix(n, degree, closed=True)
    nb = A.curve_neighbourhood(degree)
    new, old = nb % (2 * n), nb % n                     # refined points, cage points
    np.testing.assert_allclose(R.toarray()[np.ix_(new, old)], A.curve_local_matrix(degree),
                               atol=1e-15)
    rows = R.toarray()[new]
    outside = np.ones(n, dtype=bool)
    outside[old] = False
    assert np.abs(rows[:, outside]).max() == 0            # the neighbourhood is invariant


# ---- Catmull-Clark -----------------------------------------------------------------------------
def cc_lambda(n):
    c = np.cos(2 * np.pi / n)
    return 5 / 16 + (c + np.cos(np.pi / n) * np.sqrt(2 * (9 + c))) / 16


def stam_one_ring(n):
    """Catmull-Clark's (2n+1) matrix on [V, e_0, f_0, e_1, f_1, ...] (Stam 1998), from the rules:
    V' = (1 - 7/(4n)) V + 3/(2n^2) sum e + 1/(4n^2) sum f; E_k = 3/8 (V + e_k) + 1/16 (e_k-1 +
    e_k+1 + f_k-1 + f_k); F_k = (V + e_k + f_k + e_k+1) / 4."""
    S = np.zeros((2 * n + 1, 2 * n + 1))
    e = lambda k: 1 + 2 * (k % n)                          # noqa: E731
    f = lambda k: 2 + 2 * (k % n)                          # noqa: E731
    S[0, 0] = 1 - 7 / (4 * n)
    for k in range(n):
        S[0, e(k)] = 3 / (2 * n * n)
        S[0, f(k)] = 1 / (4 * n * n)
        r = e(k)
        S[r, 0] += 3 / 8
        S[r, e(k)] += 3 / 8
        for j in (e(k - 1), e(k + 1), f(k - 1), f(k)):
            S[r, j] += 1 / 16
        r = f(k)
        for j in (0, e(k), f(k), e(k + 1)):
            S[r, j] += 1 / 4
    return S


@pytest.mark.parametrize("n", VALENCES)
def test_catmull_clark(n):
    S = A.local_matrix("catmull-clark", n)
    assert S.shape == (6 * n + 1, 6 * n + 1)
    np.testing.assert_allclose(S.sum(axis=1), 1, atol=1e-14)
    np.testing.assert_allclose(S[:2 * n + 1, :2 * n + 1], stam_one_ring(n), atol=1e-15)
    assert np.abs(S[:2 * n + 1, 2 * n + 1:]).max() == 0  # the 1-ring is invariant by itself
    values = A.eigenvalues("catmull-clark", n)
    assert abs(values[1] - cc_lambda(n)) < 1e-12 and abs(values[2] - cc_lambda(n)) < 1e-12
    np.testing.assert_allclose(np.sort(np.abs(np.linalg.eigvals(stam_one_ring(n))))[::-1][:3],
                               [1, cc_lambda(n), cc_lambda(n)], atol=1e-12)
    chk = A.check_spectrum(values)
    assert chk["ok"], chk
    assert A.closed_form_subdominant("catmull-clark", n) == pytest.approx(cc_lambda(n), abs=1e-15)


def test_regular_catmull_clark_is_the_tensor_product_bicubic():
    S1 = A.curve_local_matrix(3)
    expected = np.sort(np.linalg.eigvals(np.kron(S1, S1)).real)[::-1]
    np.testing.assert_allclose(A.eigenvalues("catmull-clark", 4), expected, atol=1e-7)


def test_stationary_scheme_gives_the_same_matrix_at_every_level():
    np.testing.assert_allclose(A.local_matrix("catmull-clark", 5, level=1),
                               A.local_matrix("catmull-clark", 5), atol=1e-14)
    np.testing.assert_allclose(A.local_matrix("doo-sabin", 5, level=1),
                               A.local_matrix("doo-sabin", 5), atol=1e-14)


# ---- Doo-Sabin --------------------------------------------------------------------------------
def doo_sabin_weights(n):
    """The paper's alpha_ij (SPEC §3) for an n-gon."""
    i = np.arange(n)
    a = (3 + 2 * np.cos(2 * np.pi * np.subtract.outer(i, i) / n)) / (4 * n)
    a[i, i] = (n + 5) / (4 * n)
    return a


@pytest.mark.parametrize("n", VALENCES)
def test_doo_sabin(n):
    S = A.local_matrix("doo-sabin", n)
    assert S.shape == (4 * n, 4 * n)
    np.testing.assert_allclose(S[:n, :n], doo_sabin_weights(n), atol=1e-15)
    assert np.abs(S[:n, n:]).max() == 0                  # the n-gon's corners: a block of their own
    # the circulant's spectrum is the DFT of its first row (derived here): 1, 1/2, 1/2, 1/4 ...
    circ = np.sort(np.fft.fft(doo_sabin_weights(n)[0]).real)[::-1]
    published = [1, 0.5, 0.5] + [0.25] * (n - 3)
    np.testing.assert_allclose(circ, published, atol=1e-14)
    values = A.eigenvalues("doo-sabin", n)
    np.testing.assert_allclose(values[:3], [1, 0.5, 0.5], atol=1e-12)
    assert abs(values[3]) == pytest.approx(0.25, abs=1e-6)
    chk = A.check_spectrum(values)
    assert chk["ok"], chk


def test_regular_doo_sabin_is_the_tensor_product_biquadratic():
    S1 = A.curve_local_matrix(2)
    expected = np.sort(np.linalg.eigvals(np.kron(S1, S1)).real)[::-1]
    np.testing.assert_allclose(A.eigenvalues("doo-sabin", 4), expected, atol=1e-7)


# ---- Loop ---------------------------------------------------------------------------------------
@pytest.mark.parametrize("n", VALENCES)
def test_loop(n):
    S = A.local_matrix("loop", n)
    assert S.shape == (3 * n + 1, 3 * n + 1)
    beta = (5 / 8 - (3 / 8 + np.cos(2 * np.pi / n) / 4) ** 2) / n
    one = np.zeros((n + 1, n + 1))
    one[0, 0], one[0, 1:] = 1 - n * beta, beta
    for k in range(n):
        one[1 + k, [0, 1 + k]] = 3 / 8
        one[1 + k, [1 + (k - 1) % n, 1 + (k + 1) % n]] = 1 / 8
    np.testing.assert_allclose(S[:n + 1, :n + 1], one, atol=1e-15)
    values = A.eigenvalues("loop", n)
    lam = 3 / 8 + np.cos(2 * np.pi / n) / 4
    np.testing.assert_allclose(values[1:3], [lam, lam], atol=1e-12)
    assert A.check_spectrum(values)["ok"]


# ---- NURSS --------------------------------------------------------------------------------------
def test_nurss_with_equal_intervals_is_the_uniform_scheme():
    """The NURSS schemes (where this build has them) against their uniform schemes."""
    from SubdivWorkbench.core import available_schemes
    pairs = [(a, b) for a, b in (("nurss-cubic", "catmull-clark"), ("nurss-quadratic",
                                                                      "doo-sabin"))
             if a in available_schemes()]
    for nurss, uniform in pairs:
        for n in (3, 5, 7):
            np.testing.assert_allclose(A.local_matrix(nurss, n), A.local_matrix(uniform, n),
                                       atol=1e-12)
            np.testing.assert_allclose(A.local_matrix(nurss, n, intervals=[1.0] * n),
                                       A.local_matrix(uniform, n), atol=1e-12)
        S = A.local_matrix(nurss, 5, intervals=[1, 2, 1, 3, 1], level=1)
        np.testing.assert_allclose(S.sum(axis=1), 1, atol=1e-12)
        assert A.eigenvalues(nurss, 5, intervals=[1, 2, 1, 3, 1], level=1)[0] == pytest.approx(1)
    # spoke intervals reach the cage of the scheme (checked on the cage the analysis builds)
    cage = A._disk_cage("primal", 5, 3, [1, 2, 1, 3, 1])
    assert cage.knots[(0, int(A._point_id("primal", 5, 1, 1, 0)))] == 2.0


# ---- checks, eigenvectors, maps, reports ------------------------------------------------------
def test_check_spectrum_names_what_fails():
    assert A.check_spectrum([1, 0.5, 0.5, 0.25])["ok"]
    assert not A.check_spectrum([1, 0.5, 0.4, 0.25])["checks"]["lambda1 = lambda2"]
    assert not A.check_spectrum([1, 0.5, 0.5, 0.5])["checks"]["|lambda3| < lambda1"]
    assert not A.check_spectrum([1, 1, 0.5, 0.5])["checks"]["only one eigenvalue of modulus 1"]
    assert not A.check_spectrum([1.1, 0.5, 0.5, 0.2])["checks"]["lambda0 = 1"]
    assert not A.check_spectrum([1, 0.5 + 0.1j, 0.5 - 0.1j, 0.2])["checks"]["subdominant real"]
    assert A.check_spectrum([1, 0.5, 0.25], surface=False)["ok"]


@pytest.mark.parametrize("scheme", ["catmull-clark", "doo-sabin", "loop"])
def test_eigenvectors_and_characteristic_map(scheme):
    S = A.local_matrix(scheme, 5)
    values, vectors = A.eigenvectors(scheme, 5)
    np.testing.assert_allclose(S @ vectors, vectors * values, atol=1e-6)
    B = A.subdominant_basis(S)
    np.testing.assert_allclose(S @ B, values[1] * B, atol=1e-12)
    for n in (3, 5, 8):
        m = A.characteristic_map(scheme, n, levels=3)
        assert len(m["faces"]) > 8 * n and m["folds"] == 0
        assert np.all(np.abs(m["signed_areas"]) > 0)


def test_unknown_scheme_and_bad_arguments():
    with pytest.raises(CageError, match="unknown scheme"):
        A.eigenvalues("no-such-scheme", 5)
    with pytest.raises(CageError, match="valence"):
        A.eigenvalues("catmull-clark", 2)
    with pytest.raises(CageError, match="expected 5 intervals"):
        A.eigenvalues("catmull-clark", 5, intervals=[1, 1])


def test_report_and_cli(tmp_path, capsys):
    out = tmp_path / "a"
    r = A.report("catmull-clark", str(out), valences=[3, 5], map_levels=2)
    assert [row["valence"] for row in r["rows"]] == [3, 5] and all(x["ok"] for x in r["rows"])
    for path in r["files"]:
        assert os.path.getsize(path) > 0
    png = [p for p in r["files"] if p.endswith(".png")]
    assert len(png) == 2 and all(open(p, "rb").read(4) == b"\x89PNG" for p in png)
    rows = json.load(open(out / "catmull-clark.json"))["rows"]
    assert rows[0]["lambda1"] == pytest.approx(cc_lambda(3), abs=1e-12)
    code = cli.main(["analyse", "--scheme", "doo-sabin", "--valences", "3-4", "--curves", "2-3",
                     "--out", str(tmp_path / "b"), "--no-plots"])
    assert code == 0
    text = capsys.readouterr().out
    assert "doo-sabin" in text and "0.500000" in text and "FAILS" not in text
    assert os.path.exists(tmp_path / "b" / "curves.txt")
    code = cli.main(["analyse", "--scheme", "loop", "--valences", "6", "--json", "--no-plots",
                     "--out", str(tmp_path / "c")])
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and data["loop"]["rows"][0]["lambda1"] == pytest.approx(0.5)
    code = cli.main(["analyse", "--scheme", "catmull-clark", "--valences", "3,5",
                     "--intervals", "1,2,3", "--out", str(tmp_path / "d")])
    assert code == 1 and "single valence" in capsys.readouterr().err
