#pragma once
/// @file
/// The requirements' verdicts (core/requirements.h) as `waterbed design --json` and
/// `waterbed tune --json` print them, and the requirement options of `waterbed tune`.

#include <QJsonArray>

#include "app/cli_common.h"
#include "core/requirements.h"

namespace waterbed::app {

/// One object per requirement: name, met, marginDb, value, limit, atHz.
/// @throws NumericError naming the field of a non-finite figure
QJsonArray requirementsJson(const RequirementsReport& r);

/// HZ:DB:WIDTH_HZ (the `--require-attenuation` syntax), checked against fs.
/// @throws InputError naming `option` and the text
BandRequirement parseAttenuationRequirement(const QString& text, double fs,
                                            const std::string& option);

}  // namespace waterbed::app
