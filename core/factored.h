#pragma once
/// @file
/// Factored polynomials and transfer functions in z^-1.

#include <string>
#include <vector>

#include "core/polynomial.h"

namespace waterbed {

/// gain * prod(factors), each factor a low-order polynomial in z^-1 (ascending coefficients).
/// Evaluated as a product of factors, so roots near the unit circle cost no accuracy.
struct FactoredPoly {
    double gain = 1.0;
    std::vector<Polynomial> factors;

    cplx evalX(cplx x) const;
    cplx evalW(double w) const { return evalX(std::polar(1.0, -w)); }
    /// d/dx of the polynomial at x (product rule over the factors).
    cplx derivX(cplx x) const;
    Polynomial expand() const;
    /// z-plane roots of every factor (closed form for degree <= 2).
    std::vector<cplx> zRoots() const;
    int degree() const;

    /// prod_i (1 - 2 r cos(w_i) z^-1 + r^2 z^-2): A_alpha / A_beta of Y eq. (11) with r = alpha,
    /// beta.
    static FactoredPoly bandPoly(const std::vector<double>& w, double r);
    /// The same from the c_i = cos(w_i) (a design has them already: one cos per band, not one
    /// per band and polynomial).
    static FactoredPoly bandPolyFromCos(const std::vector<double>& cosW, double r);
    /// gain * prod(1 - r_i z^-1), conjugate pairs combined into real second-order factors.
    static FactoredPoly fromZRoots(const std::vector<cplx>& roots, double gain = 1.0);
};

/// D~ of A_r1 - A_r2 = (r1 - r2) D~ for the band polynomials
/// A_r = prod_i (1 - 2 r c_i z^-1 + r^2 z^-2), c_i = cos(w_i) (FactoredPoly::bandPoly):
/// telescoping the product gives D~ = sum_i (prod_{j<i} f_r1,j) d_i (prod_{j>i} f_r2,j) with
/// d_i = -2 c_i z^-1 + (r1 + r2) z^-2, so the small factor r1 - r2 (alpha - beta, alpha - 1) is
/// never produced by subtracting two nearly equal polynomials. This is what makes O eq. (12) and
/// Y eq. (14) come out to the last digit.
/// @param cosW the c_i = cos(w_i) of the bands
Polynomial bandDifference(const std::vector<double>& cosW, double r1, double r2);
/// D~ of bandDifference at x = z^-1, evaluated from the factors (prefix and suffix products), never
/// from the expanded polynomial.
cplx bandDifferenceX(const std::vector<double>& cosW, double r1, double r2, cplx x);

/// A discrete transfer function num/den in z^-1. `num` may start with zero coefficients: the
/// relative degree m is the number of leading zero factors z^-1 of num (den[0] must be nonzero).
struct TransferFunction {
    FactoredPoly num;
    FactoredPoly den;

    cplx evalX(cplx x) const { return divFast(num.evalX(x), den.evalX(x)); }
    cplx evalW(double w) const { return evalX(std::polar(1.0, -w)); }

    /// From polynomials in z^-1 (ascending). @throws InputError on zero / non-finite denominators.
    /// `allowZero` admits num = 0 (a zero controller: the baseline loop is open).
    static TransferFunction fromX(const std::vector<double>& num, const std::vector<double>& den,
                                  const std::string& field, bool allowZero = false);
    /// From polynomials in z (descending powers, as written b0 z^n + ... ).
    static TransferFunction fromZ(const std::vector<double>& num, const std::vector<double>& den,
                                  const std::string& field, bool allowZero = false);
    /// From z-plane zeros, poles and gain: k prod(z - z_i) / prod(z - p_i), exact factors.
    static TransferFunction fromZpk(const std::vector<cplx>& zeros, const std::vector<cplx>& poles,
                                    double k, const std::string& field);

    /// Relative degree: number of leading z^-1 factors of num minus those of den.
    int relativeDegree() const;
    /// Expanded num / den (ascending in z^-1) for export and characteristic polynomials.
    Polynomial numX() const { return num.expand(); }
    Polynomial denX() const { return den.expand(); }
};

}  // namespace waterbed
