#include "app/requirements_json.h"

#include <QJsonObject>

#include "core/errors.h"
#include "io/project_io.h"

namespace waterbed::app {

QJsonArray requirementsJson(const RequirementsReport& r) {
    QJsonArray a;
    for (std::size_t i = 0; i < r.results.size(); ++i) {
        const RequirementResult& x = r.results[i];
        const std::string f = "requirements[" + std::to_string(i) + "]";
        a.append(QJsonObject{{"name", QString::fromStdString(x.name)},
                             {"met", x.met},
                             {"marginDb", io::finiteJson(x.marginDb, f + ".marginDb")},
                             {"value", io::finiteJson(x.value, f + ".value")},
                             {"limit", io::finiteJson(x.limit, f + ".limit")},
                             {"atHz", io::finiteJson(x.atHz, f + ".atHz")}});
    }
    return a;
}

BandRequirement parseAttenuationRequirement(const QString& text, double fs,
                                            const std::string& option) {
    const std::string what = option + " " + text.toStdString();
    const QStringList parts = text.split(QLatin1Char(':'));
    if (parts.size() != 3) {
        throw InputError(option, what +
                                     ": expected HZ:DB:WIDTH_HZ (e.g. 100:30:10: at least 30 dB "
                                     "over 10 Hz centred on 100 Hz)");
    }
    BandRequirement b;
    b.hz = parseFiniteDouble(parts[0], option + " (HZ)");
    b.attenuationDb = parseFiniteDouble(parts[1], option + " (DB)");
    b.widthHz = parseFiniteDouble(parts[2], option + " (WIDTH_HZ)");
    Requirements one;
    one.bands = {b};
    try {
        validateRequirements(one, fs);
    } catch (const InputError& e) {
        std::string msg = e.what();  // "requirements.bands[0].widthHz = ..." -> "widthHz = ..."
        const std::string prefix = "requirements.bands[0].";
        for (std::size_t at = msg.find(prefix); at != std::string::npos; at = msg.find(prefix)) {
            msg.erase(at, prefix.size());
        }
        throw InputError(option, what + ": " + msg);
    }
    return b;
}

}  // namespace waterbed::app
