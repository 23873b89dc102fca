#include "ui/requirements_eval.h"

#include <QCoreApplication>
#include <algorithm>
#include <string>
#include <vector>

#include "ui/number_format.h"

namespace waterbed::ui {

namespace {

/// The names evaluateRequirements gives the results of `req`, in its order.
std::vector<std::string> resultNames(const Requirements& req) {
    std::vector<std::string> n;
    for (std::size_t i = 0; i < req.bands.size(); ++i) {
        n.push_back("bands[" + std::to_string(i) + "]");
    }
    if (req.maxAmplificationDb) {
        n.emplace_back("maxAmplification");
    }
    if (req.maxSensitivityDb) {
        n.emplace_back("maxSensitivity");
    }
    if (req.minRobustMargin) {
        n.emplace_back("minRobustMargin");
    }
    if (req.closedLoopStable) {
        n.emplace_back("closedLoopStable");
    }
    return n;
}

void summarize(RequirementsReport& report) {
    report.allMet = true;
    report.worstMarginDb = 0;
    for (std::size_t i = 0; i < report.results.size(); ++i) {
        const RequirementResult& r = report.results[i];
        report.allMet = report.allMet && r.met;
        report.worstMarginDb = i == 0 ? r.marginDb : std::min(report.worstMarginDb, r.marginDb);
    }
}

}  // namespace

bool refreshQuickRequirements(const LoopModel& loop, const Requirements& req,
                              RequirementsReport& report) {
    const std::vector<std::string> names = resultNames(req);
    if (report.results.size() != names.size()) {
        return false;
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (report.results[i].name != names[i]) {
            return false;
        }
    }
    // The quick part: band requirements on 1 - z^-m Q and the cap, with their original indices.
    Requirements quick;
    std::vector<std::size_t> bandIndex;
    for (std::size_t i = 0; i < req.bands.size(); ++i) {
        if (req.bands[i].response == RequirementResponse::OneMinusZmQ) {
            quick.bands.push_back(req.bands[i]);
            bandIndex.push_back(i);
        }
    }
    quick.maxAmplificationDb = req.maxAmplificationDb;
    quick.amplificationLoHz = req.amplificationLoHz;
    quick.amplificationHiHz = req.amplificationHiHz;
    const RequirementsReport fresh = evaluateRequirements(loop, quick);
    for (std::size_t k = 0; k < fresh.results.size(); ++k) {
        // The bands come first in both reports, the cap right after the bands.
        const std::size_t at = k < bandIndex.size() ? bandIndex[k] : req.bands.size();
        RequirementResult r = fresh.results[k];
        r.name = names[at];
        report.results[at] = r;
    }
    summarize(report);
    return true;
}

QString requirementsSummary(const RequirementsReport& report, double fs) {
    if (report.results.empty()) {
        return {};
    }
    const auto met = std::count_if(report.results.begin(), report.results.end(),
                                   [](const RequirementResult& r) { return r.met; });
    QString s = QCoreApplication::translate("Requirements", "requirements: %1 of %2 met")
                    .arg(met)
                    .arg(report.results.size());
    if (!report.allMet) {
        const auto worst =
            std::min_element(report.results.begin(), report.results.end(),
                             [](const RequirementResult& a, const RequirementResult& b) {
                                 return a.marginDb < b.marginDb;
                             });
        s += QCoreApplication::translate("Requirements", "; worst %1 by %2 dB")
                 .arg(QString::fromStdString(worst->name), readableNumber(-worst->marginDb, 3));
        if (worst->name != "closedLoopStable") {
            s += QCoreApplication::translate("Requirements", " at %1 Hz")
                     .arg(readableHz(worst->atHz, fs, 4));
        }
    }
    return s;
}

}  // namespace waterbed::ui
