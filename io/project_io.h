#pragma once
/// @file
/// The project file: JSON `{"format": "waterbed-project", "version": 1, ...}` <->
/// io::ProjectDocument (a waterbed::Project plus an optional simulation scenario). The format is
/// documented in docs/project-format.md.
///
/// Every function here throws waterbed::InputError whose field() is the JSON path of the offending
/// value ("design.alpha", "plant.num[2]", ...) and whose what() names that path and the allowed
/// values. Doubles are written in the shortest form that reads back bit-identically, so
/// save -> load is lossless.

#include <QByteArray>
#include <QJsonObject>
#include <QJsonValue>
#include <QString>
#include <optional>
#include <string>

#include "core/project.h"
#include "core/sim/scenario.h"
#include "io/errors.h"

namespace waterbed::io {

inline constexpr const char* kProjectFormat = "waterbed-project";
inline constexpr int kProjectVersion = 1;

/// The largest project file read (bytes). A real project is a few kilobytes (the largest preset
/// is under 4 KiB, and a transfer function of the maximum degree a few more): 16 MiB leaves room
/// for anything written by hand or by a script, and a larger file, a device (/dev/zero) or a
/// FIFO is refused before it is read, never read until memory runs out (issue 11 item 4).
inline constexpr qint64 kMaxProjectFileBytes = qint64{16} << 20;

/// `v` as a JSON number. @throws NumericError naming `field` if `v` is not finite.
QJsonValue finiteJson(double v, const std::string& field);

/// Everything a project file holds and an undo step of the window restores: the design project
/// and, optionally, the simulation scenario ("simulation" section; the core's Project is
/// simulation-agnostic because core/ does not depend on core/sim). nullopt: the scenario the
/// window and `waterbed simulate` start from, sim::defaultScenario(project).
struct ProjectDocument {
    Project project;
    std::optional<sim::Scenario> scenario;
    friend bool operator==(const ProjectDocument&, const ProjectDocument&) = default;
};

/// A document read from a file together with its build: validating a project means building it
/// (the core is the only judge), and the build is handed on so that opening a file builds the
/// project once.
struct LoadedProject {
    ProjectDocument document;
    BuiltProject built;
};

/// Checks a document's values with the core rules (waterbed::validate, buildProject,
/// sim::validateScenario: fields "design.alpha", "simulation.tones[0].hz", ...) and returns the
/// build. @throws InputError
BuiltProject validateProjectDocument(const ProjectDocument& d);

/// Parses a whole project file, including its "simulation" section, and validates it
/// (validateProjectDocument). `source` (a file name) prefixes syntax-error messages.
/// @throws InputError
LoadedProject parseLoadedProject(const QByteArray& json,
                                 const QString& source = QStringLiteral("project"));
/// parseLoadedProject without the build. @throws InputError
ProjectDocument parseProjectDocument(const QByteArray& json,
                                     const QString& source = QStringLiteral("project"));
/// Reads and parses a project file. Only a regular file of at most kMaxProjectFileBytes is read;
/// anything else (a directory, a device, a FIFO, a larger file) is an IoError naming the path
/// and the reason. @throws InputError, IoError
LoadedProject loadProjectFile(const QString& path);
/// loadProjectFile without the build. @throws InputError, IoError
ProjectDocument loadProjectDocument(const QString& path);
QByteArray serializeProjectDocument(const ProjectDocument& d);
/// Writes the document atomically (io/atomic_file.h). It does not validate or build the project:
/// the window saves only validated states (every state on its undo stack was built when it was
/// pushed), so a save never redesigns Q. Non-finite numbers are still refused.
/// @throws InputError (a non-finite value), IoError
void saveProjectDocument(const ProjectDocument& d, const QString& path);

/// The "simulation" object <-> sim::Scenario (structure and types only; see validateScenario).
QJsonObject scenarioToJson(const sim::Scenario& s);
sim::Scenario scenarioFromJson(const QJsonObject& o, const std::string& path);

/// Parses project JSON (a "simulation" section is checked and then ignored). `source` (a file name)
/// prefixes syntax-error messages. Checks structure and types (unknown keys, wrong types,
/// non-finite numbers), then the values with the core rules (waterbed::validate and
/// waterbed::buildProject).
/// @throws InputError
Project parseProject(const QByteArray& json, const QString& source = QStringLiteral("project"));

/// Reads and parses a project file. @throws InputError, IoError
Project loadProject(const QString& path);

/// The JSON object of a project (format and version included). Values are not range-checked
/// here (saveProject does that), but non-finite numbers cannot be written.
/// @throws InputError for non-finite values
QJsonObject projectToJson(const Project& p);
QByteArray serializeProject(const Project& p);

/// Validates the project (waterbed::validate, buildProject) and writes it atomically: either the
/// complete new file or the old one. @throws InputError, IoError
void saveProject(const Project& p, const QString& path);

/// The "design" object of the project file, also used to echo a design in CLI output.
QJsonObject designToJson(const DesignSpec& d);
/// The "implementation" object (issue 17, core/quantize.h) <-> ImplementationSpec. Structure and
/// types only; the ranges are waterbed::validate(ImplementationSpec)'s (run by buildProject).
QJsonObject implementationToJson(const ImplementationSpec& s);
ImplementationSpec implementationFromJson(const QJsonValue& v, const std::string& path);
/// Structural parse of a "design" object; `path` is the JSON path of the object ("design").
/// Does not range-check (see waterbed::validate).
DesignSpec designFromJson(const QJsonObject& o, const std::string& path);

}  // namespace waterbed::io
