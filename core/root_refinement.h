#pragma once
/// @file
/// Simultaneous refinement of polynomial roots on an accurate evaluator.
///
/// The zeros of B'_Q, of the multi-Q and eta numerators and of 1 - z^-m Q start from the
/// companion matrix of an expanded polynomial, which is inaccurate for clustered roots near the
/// unit circle (docs/numerics.md); they are refined here on the structural evaluation instead.

#include <functional>
#include <vector>

#include "core/polynomial.h"

namespace waterbed {

/// Refines all z-plane roots of N(1/z) = 0 at once by Aberth-Ehrlich iteration, where N is a
/// polynomial in x = z^-1 of degree d = z.size() given by an accurate evaluator `nOfX`. The
/// iteration runs on g(z) = z^d N(1/z), a polynomial in z with the same roots; Aberth's
/// simultaneous correction converges from starts where Newton alone does not (two starts near
/// one root). g' is a central difference with step 1e-7 |z|. A root stops moving once its step
/// is below 1e-15 |z| (at most 200 sweeps); non-finite starts and starts at z = 0 are replaced by
/// distinct points of radius 1e-3.
/// @param realPoly N has real coefficients: roots within 1e-13 relative of the real axis are
///        snapped onto it, so conjugate pairs and real roots stay exact for Sos::rootFactors.
std::vector<cplx> refineZRoots(std::vector<cplx> z, const std::function<cplx(cplx)>& nOfX,
                               bool realPoly = true);

/// The z-plane roots of a real polynomial p(z^-1) = p_0 + p_1 z^-1 + ... + p_d z^-d (ascending,
/// p_0 != 0, p_d != 0 after trimming), found by Aberth-Ehrlich iteration on the coefficients
/// (Horner in z inside the unit circle, in z^-1 outside, so every evaluation is stable), started
/// on a circle of the roots' geometric-mean radius; no companion matrix (its complex Schur form
/// was two thirds of the design time, issue 16).
struct CoefficientRoots {
    std::vector<cplx> roots;
    /// max over the roots of the estimated relative error eps sum_j |a_j| |z|^(d-j) /
    /// (|z| |g'(z)|) of g(z) = z^d p(1/z): how far the coefficients determine the roots. Infinity
    /// if the iteration did not converge.
    double conditionError = 0.0;
    int iterations = 0;  ///< sweeps used (at most 100)
};
/// @pre p has degree >= 1 after trimming and p[0] != 0 (leading z^-1 factors removed).
/// @param starts starting values (distinct, as many as the degree); empty: the circle.
CoefficientRoots aberthZRoots(const Polynomial& p, const std::vector<cplx>& starts = {});

}  // namespace waterbed
