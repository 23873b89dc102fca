#include "ui/block_info.h"

#include <QCoreApplication>
#include <QStringList>
#include <algorithm>
#include <cmath>
#include <exception>
#include <map>

#include "core/sim/simulator.h"
#include "ui/design_document.h"

namespace waterbed::ui {

namespace {

/// The info texts are the block diagram's (translation context BlockDiagram).
QString tr(const char* text) {
    return QCoreApplication::translate("waterbed::ui::BlockDiagram", text);
}

QString num(double v) {
    return QString::number(v, 'g', 6);
}

QString db(double mag) {
    return num(toDb(mag)) + QStringLiteral(" dB");
}

/// p[0] + p[1] z^-1 + ... (ascending in z^-1), exact zeros skipped.
QString polyText(const std::vector<double>& c) {
    QString out;
    bool first = true;
    for (std::size_t k = 0; k < c.size(); ++k) {
        const double v = c[k];
        if (v == 0.0) {
            continue;
        }
        const QString power = k == 0   ? QString()
                              : k == 1 ? QStringLiteral("z^-1")
                                       : QStringLiteral("z^-%1").arg(k);
        // A unit coefficient of a power of z^-1 is not written ("1 - 2 z^-1 + z^-2").
        const bool unit = k > 0 && std::abs(v) == 1.0;
        QString coef = unit ? QString() : num(first ? v : std::abs(v));
        if (first && unit && v < 0) {
            coef = QStringLiteral("-");
        } else if (!first) {
            out += v < 0 ? QStringLiteral(" - ") : QStringLiteral(" + ");
        }
        const bool gap = !coef.isEmpty() && coef != QLatin1String("-") && !power.isEmpty();
        out += coef + (gap ? QStringLiteral(" ") : QString()) + power;
        first = false;
    }
    return first ? QStringLiteral("0") : out;
}

QString tfText(const std::vector<double>& numC, const std::vector<double>& denC) {
    QString n = polyText(numC);
    const QString d = polyText(denC);
    if (d == QStringLiteral("1")) {
        return n;
    }
    return QStringLiteral("(%1) / (%2)").arg(n, d);
}

QString tfText(const TransferFunction& tf) {
    return tfText(tf.numX().coeffs(), tf.denX().coeffs());
}

QString hzList(const std::vector<double>& hz) {
    QStringList parts;
    for (const double f : hz) {
        parts << num(f);
    }
    return parts.isEmpty() ? QStringLiteral("none") : parts.join(QStringLiteral(", ")) + " Hz";
}

QString peakText(const Peak& p, bool asDb) {
    return QStringLiteral("%1 at %2 Hz").arg(asDb ? db(p.value) : num(p.value), num(p.hz));
}

QString algorithmName(sim::PaaAlgorithm a, sim::OeVariant v) {
    QString oe = v == sim::OeVariant::FixedCompensator
                     ? QStringLiteral("output-error with fixed compensator, O eq. 25-36")
                     : QStringLiteral("output-error, filtered regressor");
    switch (a) {
        case sim::PaaAlgorithm::Rls:
            return QStringLiteral("RLS on the equation error (O eq. 16-24)");
        case sim::PaaAlgorithm::OutputError:
            return oe;
        case sim::PaaAlgorithm::RlsThenOe:
            return QStringLiteral("RLS, then ") + oe;
    }
    return {};
}

/// What every block's text reads from.
struct BlockContext {
    const DesignDocument& doc;
    const BuiltProject& built;
    const LoopModel& loop;
    const QDesign& q;
    const DesignSpec& spec;
    const WaterbedMetrics& metrics;
    const LoopAnalysis& analysis;
    bool fig7;
    NoiseBlockCache& noise;
};

QStringList plantLines(const BlockContext& x) {
    QStringList lines;
    const bool mismatch = x.doc.project().truePlant.has_value();
    lines << (mismatch ? tr("Plant P(z^-1): the true plant (mismatch analysis)")
                       : tr("Plant P(z^-1) (= the nominal model P_n)"));
    lines << QStringLiteral("P(z^-1) = ") + tfText(x.loop.plant);
    if (mismatch) {
        try {
            lines << QStringLiteral("P_n(z^-1) = ") + tfText(x.doc.project().plant.build("plant"));
        } catch (const std::exception& e) {
            lines << tr("P_n: %1").arg(QString::fromStdString(e.what()));
        }
    }
    lines << tr("relative degree %1, fs = %2 Hz; d is lumped at the plant input (O Fig. 1)")
                 .arg(x.loop.plant.relativeDegree())
                 .arg(num(x.loop.fs));
    lines << tr("baseline sensitivity S_o = 1/(1 + P C): peak |S_o| = %1")
                 .arg(peakText(x.analysis.peakBaselineSensitivity, true));
    return lines;
}

QStringList controllerLines(const BlockContext& x) {
    QStringList lines;
    lines << tr("Baseline feedback controller C(z^-1)");
    lines << QStringLiteral("C(z^-1) = ") + tfText(x.loop.controller);
    lines << tr("phase margin %1 deg at %2 Hz; peak |S_o| = %3")
                 .arg(num(x.analysis.phaseMarginDeg), num(x.analysis.crossoverHz),
                      peakText(x.analysis.peakBaselineSensitivity, true));
    return lines;
}

QStringList inverseLines(const BlockContext& x) {
    QStringList lines;
    const NominalInverse& inv = x.built.inverse;
    const InverseRule& rule = x.doc.project().inverse;
    lines << tr("Nominal inverse P_n^-1 = z^-m Phat^-1(z^-1), stable (Y Prop. 3)");
    lines << QStringLiteral("z^-%1 Phat^-1(z^-1) = ").arg(inv.m) + tfText(x.loop.zmPhatInv);
    switch (rule.kind) {
        case InverseRule::Kind::Move:
        case InverseRule::Kind::Mirror:
            lines << tr("m = %1; zeros of P_n outside the unit circle %2; gain matched at %3")
                         .arg(inv.m)
                         .arg(rule.kind == InverseRule::Kind::Move
                                  ? tr("moved to radius %1").arg(num(rule.rho))
                                  : tr("mirrored to 1/conj(z)"))
                         .arg(rule.matchHz > 0 ? num(rule.matchHz) + " Hz" : tr("DC"));
            break;
        case InverseRule::Kind::Given:
            lines
                << tr("m = %1; the inverse filter given in the project (inverse.given)").arg(inv.m);
            break;
        case InverseRule::Kind::Selective:
            lines << tr("m = %1; selective inverse: FIR of %2 taps fitted over %3 to %4 Hz, "
                        "fit error |z^m P F - 1| max %5, rms %6")
                         .arg(inv.m)
                         .arg(rule.taps)
                         .arg(num(rule.fitLoHz), num(rule.fitHiHz), num(inv.fitErrorMax),
                              num(inv.fitErrorRms));
            break;
    }
    for (const std::string& w : inv.warnings) {
        lines << QString::fromStdString(w);
    }
    lines << tr("robust stability (Y eq. 9): max |Q (P Phat^-1 - 1)| / |1 + P C| = %1 "
                "(< 1: robustly stable)")
                 .arg(peakText(x.analysis.robustMargin, false));
    return lines;
}

QStringList delayLines(const BlockContext& x) {
    QStringList lines;
    lines << tr("Delay z^-m, m = %1 (relative degree of P_n)").arg(x.built.inverse.m);
    lines << tr(
        "P_n^-1 P ~ z^-m, so u reaches d_r through both paths and cancels: Q is "
        "designed independently of C (O sec. 2.1)");
    if (x.spec.m != x.built.inverse.m) {
        lines << tr("note: Q is designed for the delay m = %1").arg(x.spec.m);
    }
    lines
        << tr("waterbed: peak |1 - z^-m Q| = %1").arg(peakText(x.metrics.peakAmplification, true));
    return lines;
}

QStringList qLines(const BlockContext& x) {
    QStringList lines;
    const int order = std::max(x.q.qNum().degree(), x.q.qDen().degree());
    const QString method = x.spec.method == Method::Direct ? tr("direct (O eq. 11)")
                                                           : tr("multi-Q cascade (O eq. 13-14)");
    lines << (x.fig7 ? tr("Q filter Q(theta), order %1, %2") : tr("Q filter Q(z^-1), order %1, %2"))
                 .arg(order)
                 .arg(method);
    QString params =
        tr("bands %1; alpha = %2, beta = %3, g = %4, m = %5")
            .arg(hzList(x.spec.bandsHz), num(x.spec.alpha), num(x.spec.beta), num(x.spec.g))
            .arg(x.spec.m);
    if (x.spec.eta) {
        params += tr(", eta = %1").arg(num(*x.spec.eta));
    }
    if (!x.spec.fixedZeros.empty()) {
        params += tr(", %1 fixed zero(s) B0").arg(x.spec.fixedZeros.size());
    }
    lines << params;
    lines << tr("Q(z^-1) = gain * prod (b0 + b1 z^-1 + b2 z^-2) / (a0 + a1 z^-1 + a2 z^-2), "
                "gain = %1, %2 section(s), rows [b0, b1, b2, a0, a1, a2]:")
                 .arg(num(x.q.qSos().gain()))
                 .arg(x.q.qSos().sections().size());
    for (const Biquad& s : x.q.qSos().sections()) {
        lines << QStringLiteral("[%1, %2, %3, %4, %5, %6]")
                     .arg(num(s.b0), num(s.b1), num(s.b2), num(s.a0), num(s.a1), num(s.a2));
    }
    QStringList att;
    for (const double a : x.metrics.bandAttenuationDb) {
        att << (a <= kDbFloor ? tr("-inf dB (exact zero)") : num(a) + " dB");
    }
    if (!att.isEmpty()) {
        lines << tr("|1 - z^-m Q| at the bands: %1").arg(att.join(QStringLiteral(", ")));
    }
    if (x.fig7) {
        lines << tr(
            "In the simulation Q(theta) is rebuilt from the PAA's theta; shown here: "
            "the design at the project's bands");
    }
    return lines;
}

QStringList sumRLines(const BlockContext& x) {
    QStringList lines;
    lines << tr("Junction e = r - y with r = 0 (regulation: the controller sees -y)");
    lines << tr("baseline loop S_o = 1/(1 + P C): peak |S_o| = %1")
                 .arg(peakText(x.analysis.peakBaselineSensitivity, true));
    return lines;
}

QStringList sumULines(const BlockContext& x) {
    QStringList lines;
    lines << tr("Junction u = C e - d_hat: the estimate cancels the disturbance");
    lines << tr("d - d_hat ~ (1 - z^-m Q) d (O eq. 1); peak |1 - z^-m Q| = %1")
                 .arg(peakText(x.metrics.peakAmplification, true));
    return lines;
}

QStringList sumDLines(const BlockContext& x) {
    QStringList lines;
    lines << tr("Junction u + d: the disturbance d enters at the plant input");
    lines << tr("S = (1 - z^-m Q) / (1 + P C + z^-m Q (Phat^-1 P - 1)) (Y eq. 9); peak |S| = "
                "%1; closed loop %2 (max pole radius %3)")
                 .arg(peakText(x.analysis.peakSensitivity, true),
                      x.analysis.stable ? tr("stable") : tr("UNSTABLE"),
                      num(x.analysis.maxPoleRadius));
    return lines;
}

QStringList sumDrLines(const BlockContext& /*x*/) {
    QStringList lines;
    lines << tr("Junction d_r = z^-m Phat^-1 y - z^-m u: the raw, delayed estimate ~ z^-m d");
    lines << tr("d_hat = Q d_r; 1 - z^-m Q is what is left of d (O eq. 1)");
    return lines;
}

QStringList noiseLines(const BlockContext& x) {
    QStringList lines;
    lines << tr("Noise reduction P_n / (1 + P_n C), nominal (O sec. 3)");
    if (!x.noise.tf && x.noise.error.isEmpty()) {
        try {
            const sim::LoopDescription d = sim::LoopDescription::fromProject(x.doc.project());
            x.noise.tf.emplace(d.noiseBlock.b, d.noiseBlock.a);
        } catch (const std::exception& e) {
            x.noise.error = QString::fromStdString(e.what());
        }
    }
    if (x.noise.tf) {
        lines << QStringLiteral("P_n/(1 + P_n C) = ") +
                     tfText(x.noise.tf->first, x.noise.tf->second);
    } else {
        lines << x.noise.error;
    }
    lines << tr(
        "w ~ y_o = P/(1 + P C) d, the output without the DOB, whatever Q does; the "
        "simulator forms it as w = y + P_n/(1 + P_n C) d_hat");
    const sim::PaaSettings paa = x.doc.scenario() ? x.doc.scenario()->paa : sim::PaaSettings{};
    lines << (paa.prefilterHiHz > 0 ? tr("band-pass prefilter %1 - %2 Hz")
                                          .arg(num(paa.prefilterLoHz), num(paa.prefilterHiHz))
                                    : tr("no band-pass prefilter"));
    return lines;
}

QStringList paaLines(const BlockContext& x) {
    QStringList lines;
    const bool fromScenario = x.doc.scenario().has_value();
    const sim::PaaSettings paa = fromScenario ? x.doc.scenario()->paa : sim::PaaSettings{};
    const std::vector<double>& guesses = paa.guessHz.empty() ? x.spec.bandsHz : paa.guessHz;
    lines << tr("Parameter adaptation algorithm (PAA), O sec. 3");
    lines << (fromScenario ? tr("settings of the simulation scenario")
                           : tr("default settings (no simulation scenario yet)"));
    lines << tr("algorithm: %1").arg(algorithmName(paa.algorithm, paa.oeVariant));
    lines << tr("order n = %1, initial guesses %2%3")
                 .arg(guesses.size())
                 .arg(hzList(guesses))
                 .arg(paa.guessHz.empty() ? tr(" (the design's bands)") : QString());
    lines << tr("lambda = %1 (lambda(0) = %2, rate %3), F0 = %4, F0 (OE) = %5, alpha_PAA = %6")
                 .arg(num(paa.lambda), num(paa.lambdaStart), num(paa.lambdaRate), num(paa.f0),
                      num(paa.f0Oe), num(paa.alpha));
    lines << tr("theta = [a_1 ... a_n] (O eq. 17) from w; Q(theta) rebuilt every %1 sample(s)")
                 .arg(paa.qUpdateInterval);
    return lines;
}

}  // namespace

QString blockInfoText(const QString& id, const DesignDocument& doc, bool fig7,
                      NoiseBlockCache& noise) {
    const BuiltProject& built = doc.built();
    const BlockContext x{
        doc,           built,          built.loop, built.loop.q, built.loop.q.spec(),
        doc.metrics(), doc.analysis(), fig7,       noise};
    using Lines = QStringList (*)(const BlockContext&);
    static const std::map<QString, Lines> texts = {
        {QStringLiteral("P"), &plantLines},       {QStringLiteral("C"), &controllerLines},
        {QStringLiteral("PnInv"), &inverseLines}, {QStringLiteral("Delay"), &delayLines},
        {QStringLiteral("Q"), &qLines},           {QStringLiteral("SumR"), &sumRLines},
        {QStringLiteral("SumU"), &sumULines},     {QStringLiteral("SumD"), &sumDLines},
        {QStringLiteral("SumDr"), &sumDrLines},   {QStringLiteral("NoiseReduction"), &noiseLines},
        {QStringLiteral("PAA"), &paaLines},
    };
    const auto it = texts.find(id);
    return it == texts.end() ? QString() : it->second(x).join(QLatin1Char('\n'));
}

}  // namespace waterbed::ui
