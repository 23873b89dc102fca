#include "core/presets.h"

#include <cmath>

#include "core/errors.h"

namespace waterbed {

namespace {

/// Y sec. 4.1: P_n(z) = 3.129e-7 (z + 1) / (z (z - 1)^2), fs = 2500 Hz, m = 2.
TfSpec waferStagePlant() {
    TfSpec s;
    s.form = TfSpec::Form::Zpk;
    s.zeros = {-1.0};
    s.poles = {0.0, 1.0, 1.0};
    s.k = 3.129e-7;
    return s;
}

/// Baseline PI-lead for the wafer stage: 40 Hz crossover, lead ratio 12 centred on it, integral
/// zero at 4 Hz (docs/presets.md derives it: phase margin ~43 degrees, |S_o| peak ~3.8 dB).
TfSpec waferStageController() {
    const TransferFunction p = waferStagePlant().build("plant");
    const Zpk c = designPiLead(p, 2500.0, 40.0, 12.0, 4.0);
    TfSpec s;
    s.form = TfSpec::Form::Zpk;
    s.zeros = c.zeros;
    s.poles = c.poles;
    s.k = c.k;
    return s;
}

Project waferStage(const std::string& name, const std::string& desc) {
    Project p;
    p.name = name;
    p.description = desc;
    p.plant = waferStagePlant();
    p.controller = waferStageController();
    p.inverse = InverseRule{InverseRule::Kind::Move, 0.8, 0.0};
    p.design.fs = 2500.0;
    p.design.m = 2;
    p.design.bandsHz = {100.0};
    p.design.alpha = 0.98;
    return p;
}

/// The O sec. 2.3 study: a design-only loop (P = z^-2 modelled exactly, C = 0), so that
/// S = 1 - z^-m Q (Y eq. 4 with S_o = 1).
Project delayOnly(const std::string& name, const std::string& desc, double fs) {
    Project p;
    p.name = name;
    p.description = desc;
    p.plant.form = TfSpec::Form::ZInverse;
    p.plant.num = {0.0, 0.0, 1.0};
    p.plant.den = {1.0};
    p.controller.form = TfSpec::Form::ZInverse;
    p.controller.num = {0.0};
    p.controller.den = {1.0};
    p.design.fs = fs;
    p.design.m = 2;
    return p;
}

/// The 2012-13 international benchmark on adaptive regulation (Landau et al., EJC 19(4), 2013):
/// the active suspension's secondary path G = B/A at 800 Hz (order 25/22), in ascending powers
/// of z^-1, as ../shared/benchmarks/active-suspension/benchmark.json ("secondaryPath", from
/// model_sec.mat) holds it. Zeros outside the unit circle at 98.5, 212 and 374 Hz, -1.17 and
/// -6.54, a double zero at DC: no gain match at DC exists (issue 15), hence a selective inverse.
TfSpec activeSuspensionPlant() {
    TfSpec s;
    s.form = TfSpec::Form::ZInverse;
    s.num = {0.0,
             -0.014676093340437549,
             -0.09565755981487249,
             0.014097933043882063,
             0.07131754405326007,
             -0.04629184744358886,
             0.04373742616421633,
             -0.014535718785156249,
             -0.020842952930694658,
             0.09455120536676265,
             0.02288015534397897,
             -0.049407035567920976,
             0.009071885703583693,
             -0.02395351625068154,
             -0.02099009805588309,
             0.02491614972402001,
             -0.01464707298408846,
             0.05158539718851263,
             0.03425274992324806,
             -0.039792089228608385,
             0.03495164888902369,
             0.007427310569135204,
             0.0013075731907004895,
             -0.010840507367373353,
             -0.02634512860730394,
             -0.03211735878371432};
    s.den = {1.0,
             -0.9888543631485933,
             0.07567262330088496,
             0.6014956913135061,
             0.06502352463279672,
             0.14234721435183148,
             -0.42750851461016315,
             -0.3643286785101026,
             0.6294235941577013,
             0.6051032035448651,
             -0.28613753146740684,
             -0.4750485497348983,
             0.32154703269760143,
             0.30369375806180177,
             0.5153280062893363,
             -0.6255483193609701,
             -0.21171549022978134,
             0.3212249944529374,
             0.02391868694761038,
             0.0076347792672280465,
             0.1441624240708167,
             -0.39091106195308584,
             0.40696587799692474};
    return s;
}

FixedZero pair(double rho, double hz) {
    return {FixedZero::Kind::Pair, rho, hz};
}
FixedZero real(double r) {
    return {FixedZero::Kind::Real, r, 0.0};
}

}  // namespace

std::vector<PresetInfo> presetList() {
    return {
        {"wafer-stage",
         "Y sec. 4.1 reticle stage (2500 Hz, m = 2) with a PI-lead baseline; notch at 100 Hz"},
        {"o-sec2.3-direct", "O sec. 2.3: 900 Hz at 26.4 kHz, m = 2, direct Q, alpha = 0.9882"},
        {"o-sec2.3-multi", "O sec. 2.3: 900 Hz at 26.4 kHz, m = 2, multi-Q, alpha = 0.9765"},
        {"o-fig5-five-band",
         "O Fig. 5: direct Q for five narrow bands at 26.4 kHz (illustrative frequencies)"},
        {"y-fig2-dc-zero",
         "Y Fig. 2: fixed zero at DC, B0 = 1 - z^-1, beta = 1, g = 0.8 (illustrative bands)"},
        {"y-fig3-zero-modulation",
         "Y Fig. 3: B0 = (1 + 0.7z^-1)(1 - 0.86z^-1)(pairs 0.8 @ 6 kHz, 0.7 @ 10 kHz)"},
        {"y-sec4.1-prototype", "Y sec. 4.1 / Fig. 6: prototype LLS at 100 Hz on the wafer stage"},
        {"y-sec4.1-eta", "Y sec. 4.1 / Fig. 6: cascaded IIR enhancement eta = 0.9 at 100 Hz"},
        {"y-sec4.1-fixed-zeros", "Y sec. 4.1 / Fig. 6: fixed zeros at 200 Hz, 700 Hz and -0.7"},
        {"active-suspension",
         "Adaptive-regulation benchmark: active suspension at 800 Hz, C = 0, selective inverse "
         "over 45-100 Hz, 70 Hz band"},
    };
}

Project preset(const std::string& name) {
    if (name == "active-suspension") {
        // C = 0 (the benchmark's secondary path is stable, poles up to radius 0.9949); the
        // inverse is the selective FIR fit of docs/simulation.md (m = 8, 24 taps, outside weight
        // 1e-2: peak |S| 0.6 dB for a 70 Hz band at alpha = 0.99, cf. the prototype in
        // notes/proto/selinv2.py); the band is where the adaptation starts (50-95 Hz tones).
        Project p;
        p.name = name;
        p.description =
            "Active-suspension benchmark (Landau et al. 2013), secondary path at 800 Hz, C = 0, "
            "selective inverse over 45-100 Hz";
        p.plant = activeSuspensionPlant();
        p.controller.form = TfSpec::Form::ZInverse;
        p.controller.num = {0.0};
        p.controller.den = {1.0};
        p.inverse.kind = InverseRule::Kind::Selective;
        p.inverse.fitLoHz = 45.0;
        p.inverse.fitHiHz = 100.0;
        p.inverse.taps = 24;
        p.inverse.outsideWeight = 1e-2;
        p.design.fs = 800.0;
        p.design.m = 8;
        p.design.bandsHz = {70.0};
        p.design.alpha = 0.99;
        return p;
    }
    if (name == "wafer-stage") {
        return waferStage(name, "Wafer-scanner reticle stage of Y sec. 4.1 with a 100 Hz notch");
    }
    if (name == "o-sec2.3-direct" || name == "o-sec2.3-multi") {
        const bool multi = name == "o-sec2.3-multi";
        Project p = delayOnly(name, "O sec. 2.3 comparison of Q designs", 26400.0);
        p.design.bandsHz = {900.0};
        p.design.alpha = multi ? 0.9765 : 0.9882;
        p.design.method = multi ? Method::MultiQ : Method::Direct;
        return p;
    }
    if (name == "o-fig5-five-band") {
        Project p = delayOnly(name,
                              "O Fig. 5: five narrow bands (the paper does not list the "
                              "frequencies; these are illustrative)",
                              26400.0);
        p.design.bandsHz = {600.0, 900.0, 1300.0, 1800.0, 2400.0};
        p.design.alpha = 0.995;
        return p;
    }
    if (name == "y-fig2-dc-zero") {
        Project p = delayOnly(name,
                              "Y Fig. 2: a fixed zero at DC reduces |1 - z^-m Q| at low frequency "
                              "(bands illustrative)",
                              26400.0);
        p.design.bandsHz = {2500.0, 3000.0, 3500.0};
        p.design.alpha = 0.97;
        p.design.g = 0.8;
        p.design.fixedZeros = {{FixedZero::Kind::Dc, 0.0, 0.0}};
        return p;
    }
    if (name == "y-fig3-zero-modulation") {
        Project p = delayOnly(name, "Y Fig. 3: combined fixed zeros (bands illustrative)", 26400.0);
        p.design.bandsHz = {2500.0, 3000.0, 3500.0};
        p.design.alpha = 0.97;
        p.design.g = 0.8;
        p.design.fixedZeros = {real(-0.7), real(0.86), pair(0.8, 6000.0), pair(0.7, 10000.0)};
        return p;
    }
    if (name == "y-sec4.1-prototype" || name == "y-sec4.1-eta" || name == "y-sec4.1-fixed-zeros") {
        Project p = waferStage(name,
                               "Y sec. 4.1 wide-band LLS at 100 Hz (alpha is not given in the "
                               "paper; 0.93 is illustrative)");
        p.design.alpha = 0.93;
        if (name == "y-sec4.1-eta") {
            p.design.eta = 0.9;
        }
        if (name == "y-sec4.1-fixed-zeros") {
            p.design.fixedZeros = {pair(0.85, 200.0), pair(0.8, 700.0), real(-0.7)};
        }
        return p;
    }
    std::string names;
    for (const auto& i : presetList()) {
        names += (names.empty() ? "" : ", ") + i.name;
    }
    throw InputError("preset", "unknown preset '" + name + "': available presets are " + names);
}

}  // namespace waterbed
