#pragma once
/// @file
/// The loop on the command line (issue 13, section 4): the plant, true plant and controller
/// given as a MATLAB/Octave line, a coefficient file or variables of a .mat file, a measured
/// frequency response, and --save-project to keep the result. Shared by design, analyze and
/// response.

#include <optional>
#include <string>
#include <vector>

#include "app/cli_common.h"

namespace waterbed::app {

/// --plant TF --plant-file FILE --plant-mat FILE.mat:NUM,DEN (and --true-plant*, --controller*),
/// --mat-form z|zinv|s, --discretize zoh|tustin|matched, --prewarp HZ, --save-project FILE;
/// with `frf`: --frf FILE and --frf-convention re_im|mag_db_phase_deg.
void addLoopOptions(CommandLine& cl, bool frf);

/// Applies the loop options to `source` (creates a project with C = 0 if there is none and a
/// plant was given) at the sample rate `spec.fs`; a sample time the TF carries must agree with
/// it, and sets spec.fs when neither --fs nor a project gave one. Returns true if anything was
/// changed (the project must be built again). @throws InputError naming the option, IoError
bool applyLoopOptions(const CommandLine& cl, std::optional<Source>& source, DesignSpec& spec,
                      std::vector<std::string>& notes);

/// --save-project FILE: writes the project (with its simulation section) atomically.
void saveProjectIfAsked(const CommandLine& cl, const DesignRun& run);

}  // namespace waterbed::app
