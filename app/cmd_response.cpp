// `waterbed response`: the frequency responses of the loop (Q, 1 - z^-m Q, S_o, S, T, P C) on
// the core's log grid, refined around every band, as CSV; with --frf at the measured frequencies
// with the measured plant in the role of P.

#include <cmath>
#include <cstdio>

#include "app/cli_common.h"
#include "app/command.h"
#include "app/loop_options.h"
#include "core/errors.h"
#include "core/frequency_grid.h"
#include "core/responses.h"
#include "io/project_io.h"

namespace waterbed::app {

namespace {

int runResponse(const QStringList& args) {
    CommandLine cl(QStringLiteral("response"),
                   QStringLiteral("Writes the frequency responses as CSV (magnitudes in dB, "
                                  "unwrapped phases in degrees). Needs a project or preset."));
    cl.addSourceOptions();
    cl.addDesignOptions();
    addLoopOptions(cl, true);
    cl.addOption({"points", "Log-spaced grid points before the refinement around bands.", "N"});
    cl.addOption({"csv", "Write the CSV to FILE (`-` or absent: standard output).", "FILE"});
    if (const auto code = cl.parse(args)) {
        return *code;
    }
    return guarded(QStringLiteral("response"), [&] {
        GridOptions grid;
        if (cl.isSet(QStringLiteral("points"))) {
            grid.points = optionInt(cl, QStringLiteral("points"));
            constexpr int kMaxPoints = 1000000;
            if (grid.points < 2 || grid.points > kMaxPoints) {
                throw InputError("--points", "--points = " + std::to_string(grid.points) +
                                                 " is out of range: allowed 2 to " +
                                                 std::to_string(kMaxPoints));
            }
        }
        const DesignRun run = runDesign(cl, true);
        const LoopModel& loop = run.built->loop;
        Responses r;
        if (cl.isSet(QStringLiteral("frf"))) {
            // At the measured frequencies, with the measured plant as P (Y eq. 9; issue 13).
            const MeasuredPoints& m = run.built->measured;
            if (m.empty()) {
                throw InputError("--frf", "--frf: no measured point lies below fs/2 = " +
                                              formatExact(loop.fs / 2) + " Hz");
            }
            computeResponses(loop, m.hz, m.p, r);
        } else {
            r = computeResponses(loop, frequencyGrid(loop, grid));
        }

        struct Column {
            const char* name;
            const std::vector<double>* values;
        };
        const Column columns[] = {
            {"hz", &r.hz},
            {"q_db", &r.qDb},
            {"q_deg", &r.qDeg},
            {"one_minus_zmq_db", &r.omDb},
            {"one_minus_zmq_deg", &r.omDeg},
            {"s0_db", &r.s0Db},
            {"s_db", &r.sDb},
            {"s_deg", &r.sDeg},
            {"t_db", &r.tDb},
            {"l_db", &r.lDb},
            {"l_deg", &r.lDeg},
        };
        std::string csv;
        for (const Column& c : columns) {
            csv += (c.values == &r.hz ? "" : ",") + std::string(c.name);
            if (c.values->size() != r.hz.size()) {
                throw NumericError(std::string("response column ") + c.name + " has " +
                                   std::to_string(c.values->size()) + " values for " +
                                   std::to_string(r.hz.size()) + " frequencies");
            }
        }
        csv += '\n';
        char buf[40];
        for (std::size_t i = 0; i < r.hz.size(); ++i) {
            for (const Column& c : columns) {
                const double v = (*c.values)[i];
                if (!std::isfinite(v)) {
                    throw NumericError(std::string(c.name) + " at " + std::to_string(r.hz[i]) +
                                       " Hz is not finite; no CSV was written");
                }
                std::snprintf(buf, sizeof buf, "%s%.15g", c.values == &r.hz ? "" : ",", v);
                csv += buf;
            }
            csv += '\n';
        }
        saveProjectIfAsked(cl, run);
        writeOutput(cl.value(QStringLiteral("csv")), QByteArray::fromStdString(csv), "--csv");
        for (const std::string& w : run.warnings) {
            printError(QStringLiteral("warning: %1").arg(QString::fromStdString(w)));
        }
        return int{kOk};
    });
}

const CommandRegistrar registrar{
    {QStringLiteral("response"),
     QStringLiteral("Frequency responses (Q, 1 - z^-m Q, S_o, S, T, P C) as CSV."), &runResponse}};

}  // namespace

}  // namespace waterbed::app
