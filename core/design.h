#pragma once
/// @file
/// Q-filter designs of the narrow-band disturbance observer / pseudo Youla-Kucera loop.
///
/// Papers: "O" = Chen & Tomizuka, overview of DOB-based adaptive vibration rejection;
///         "Y" = Chen, Jiang & Tomizuka, pseudo Youla-Kucera parameterization (waterbed control).

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/factored.h"
#include "core/sos.h"

namespace waterbed {

enum class Method {
    Direct,  ///< Diophantine solution, O eq. (11), Y eq. (11)/(15)
    MultiQ,  ///< cascade of m first-order-delay sub filters, O eq. (13)-(14)
};

/// A fixed zero (factor of B0 in Y eq. (15)). All lie in the closed unit disk.
struct FixedZero {
    enum class Kind { Dc, Nyquist, Real, Pair };
    Kind kind = Kind::Dc;
    double value = 0.0;  ///< Real: the zero r in [-1, 1]; Pair: the radius rho in (0, 1]
    double hz = 0.0;     ///< Pair: the angle as a frequency in Hz, (0, fs/2)
    friend bool operator==(const FixedZero&, const FixedZero&) = default;
};

struct DesignSpec {
    double fs = 2500.0;           ///< sample rate, Hz
    int m = 2;                    ///< relative degree / delay of the estimate, 0..20
    std::vector<double> bandsHz;  ///< centre frequencies, (0, fs/2), distinct, at most 24
    double alpha = 0.99;          ///< pole radius of A_alpha, (0, 1)
    double beta = 1.0;            ///< zero radius of A_beta, (alpha, 1]
    double g = 1.0;               ///< detuning, Q~ = g Q (Y Prop. 5), (0, 1]
    double k0 = 1.0;              ///< K = k for m = 0 (Y eq. 11), (0, 1]
    Method method = Method::Direct;
    std::optional<double>
        eta;  ///< cascaded IIR enhancement B = 1 - eta A_1/A_alpha (Y eq. 17), (0, 1]
    std::vector<FixedZero> fixedZeros;  ///< B0 of Y eq. (15); direct method only
    friend bool operator==(const DesignSpec&, const DesignSpec&) = default;
};

constexpr int kMaxBands = 24;
/// Storage per band of the evaluation scratch (QDesign::UnitCircleAngles).
constexpr std::size_t kMaxBandsStorage = kMaxBands;
constexpr int kMaxDelay = 20;

/// Validates every field; @throws InputError naming the field ("design.alpha", ...) and range.
void validate(const DesignSpec& spec);

/// Digital frequency in rad/sample of a frequency in Hz.
inline double toRad(double hz, double fs) {
    return 2.0 * 3.14159265358979323846 * hz / fs;
}
inline double toHz(double w, double fs) {
    return w * fs / (2.0 * 3.14159265358979323846);
}

/// What QDesign::design computes besides Q itself.
enum class DesignParts {
    All,  ///< everything, including the zeros and sections of 1 - z^-m Q
    /// No zeros or sections of 1 - z^-m Q (oneMinusZmQSos() and oneMinusZmQZeros() are empty and
    /// no warning is given about those zeros). Its evaluation (oneMinusZmQ, structural) and Q's
    /// sections are the same as with All. For the tuner's many evaluations: for g < 1, eta or
    /// multi-Q those zeros came from a companion matrix and were 70% of a tune (issue 16).
    Evaluation,
};

/// The designed Q filter with everything needed to evaluate it accurately.
///
/// 1 - z^-m Q is evaluated structurally from the factored A_beta/A_alpha (Y eq. 12, O eq. 14),
/// never from expanded polynomials; Q itself is evaluated from its second-order sections.
class QDesign {
public:
    /// Designs Q. @throws InputError for an invalid spec (see validate()).
    static QDesign design(const DesignSpec& spec, DesignParts parts = DesignParts::All);

    const DesignSpec& spec() const { return m_spec; }

    /// Q(e^{jw}) (including detuning g and the eta cascade), from the SOS realization.
    cplx q(double w) const { return m_qSos.evalW(w); }
    /// 1 - e^{-jmw} Q(e^{jw}), structural evaluation (accurate near notches).
    /// On the unit circle the band factors enter as e^{jw} (1 - 2 r cos w_i e^{-jw} + r^2 e^{-j2w})
    /// = (1 - r)^2 cos w - 4 r sin((w_i - w)/2) sin(-(w_i + w)/2) + j (1 - r^2) sin w
    /// (docs/numerics.md), which keeps full relative accuracy right at the notch (no
    /// cancellation).
    cplx oneMinusZmQ(double w) const;
    /// 1 - x^m Q(x) at any complex x = z^-1, structural evaluation.
    cplx oneMinusZmQX(cplx x) const;
    /// |1 - e^{-jmw} Q(e^{jw})|, the same value as std::abs(oneMinusZmQ(w)); for the direct
    /// method with g = 1 and no eta in real arithmetic on |K| |A_beta| / |A_alpha| (Y eq. 12), a
    /// few times cheaper (the tuner's peak and band searches call it thousands of times).
    double oneMinusZmQAbs(double w) const;

    /// Per-frequency quantities shared by the unit-circle evaluations at one w: x = e^{-jw} and,
    /// per band, sin((w_i - w)/2) sin(-(w_i + w)/2) (accurate at the notch and at Nyquist).
    struct UnitCircleAngles {
        cplx x;
        std::array<double, kMaxBandsStorage> sinProduct{};
    };
    void unitCircleAngles(double w, UnitCircleAngles& a) const;
    /// oneMinusZmQ at the frequency of `a`.
    cplx oneMinusZmQ(const UnitCircleAngles& a) const;
    /// Q and 1 - z^-m Q at the frequency of `a` together, for the response grids: Q's
    /// denominator A_alpha^p is the band product oneMinusZmQ forms anyway (every pole of Q is a
    /// band pole), its numerator the product of the sections' numerators; the same values as
    /// qSos().evalX(a.x) and oneMinusZmQ(a) to rounding.
    void qAndOneMinusZmQ(const UnitCircleAngles& a, cplx& q, cplx& om) const;

    /// Q as second-order sections: poles from A_alpha (exact), zeros from the numerator.
    const Sos& qSos() const { return m_qSos; }
    /// 1 - z^-m Q as second-order sections.
    const Sos& oneMinusZmQSos() const { return m_omSos; }

    /// K(z^-1) of the Diophantine equation (direct method, before detuning); for the multi-Q
    /// method K is IIR (O eq. 14) and this is empty.
    const Polynomial& k() const { return m_k; }
    /// B'_Q of Y eq. (15) (B_Q when there are no fixed zeros), direct method; before detuning.
    const Polynomial& bqPrime() const { return m_bqPrime; }
    /// Expanded numerator / denominator of the final Q (display and export only). For the direct
    /// method the numerator is g B0 B'_Q (times the eta numerator) from the solve's coefficients,
    /// accurate where the SOS zeros of many bands are not (issue 16; a warning says when the
    /// sections depart from it by more than 1e-10 relative); otherwise the SOS's own.
    Polynomial qNum() const { return m_qNum.empty() ? m_qSos.numerator() : m_qNum; }
    Polynomial qDen() const { return m_qSos.denominator(); }

    const FactoredPoly& aAlpha() const { return m_aAlpha; }
    const FactoredPoly& aBeta() const { return m_aBeta; }
    const FactoredPoly& b0() const { return m_b0; }

    /// max |coeff| of K A_beta + z^-m B0 B'_Q - A_alpha, relative to max |coeff of A_alpha|
    /// (expanded in double precision; direct method). 0 for multi-Q (closed form).
    double diophantineResidual() const { return m_residual; }

    /// All z-plane zeros of 1 - z^-m Q (including g and eta).
    std::vector<cplx> oneMinusZmQZeros() const { return m_omSos.zeros(); }
    /// Value of 1 - z^-m Q at z = infinity (x = 0); sigma + 1 of Y Corollary 4 is its inverse.
    cplx oneMinusZmQAtInfinity() const { return oneMinusZmQX(0.0); }

    const std::vector<double>& bandsRad() const { return m_w; }
    const std::vector<std::string>& warnings() const { return m_warnings; }

private:
    /// 1 - z^-m Q given bandProduct(r) = c prod_i (1 - 2 r cos(w_i) x + r^2 x^2), where c may be
    /// any nonzero factor the same for every r (only ratios of the products enter).
    /// `aAlpha`: if not null, receives bandProduct(alpha).
    template <class BandProduct>
    cplx evalOneMinus(const BandProduct& bandProduct, cplx x, cplx* aAlpha = nullptr) const;
    /// e^{jnw} A_r(e^{jw}) at the frequency of `a`, n bands: prod_i [(1 - r)^2 cos w -
    /// 4 r a.sinProduct[i] + j (1 - r^2) sin w]; real at r = 1.
    cplx shiftedBandProduct(double r, const UnitCircleAngles& a) const;
    DesignSpec m_spec;
    std::vector<double> m_w;
    std::vector<double> m_sinHalf, m_cosHalf;  // sin(w_i/2), cos(w_i/2): unit-circle evaluation
    std::vector<double> m_cosW;                // cos(w_i): evaluation off the unit circle
    FactoredPoly m_aAlpha, m_aBeta, m_b0;
    Polynomial m_k, m_bqPrime, m_qNum;
    Sos m_qSos, m_omSos;
    int m_qPolePower = 1;  ///< Q's denominator is A_alpha^m_qPolePower (QStage::p)
    double m_residual = 0.0;
    std::vector<std::string> m_warnings;
};

/// Notch width <-> alpha. The width is the -3 dB width (Hz) of the single-band prototype notch
/// A(z^-1)/A(alpha z^-1) of O eq. (5). The tan-based formula alpha^2 = (1 - tan(pi W/fs)) /
/// (1 + tan(pi W/fs)) is exact for the gain-normalized notch; for A/A_alpha it is the starting
/// point of a Newton solve on the exact -3 dB width, so both directions are exact inverses.
double alphaToWidthHz(double alpha, double centerHz, double fs);
double widthHzToAlpha(double widthHz, double centerHz, double fs);
/// The tan-based closed form alone.
double widthHzToAlphaTan(double widthHz, double fs);

}  // namespace waterbed
