#pragma once
// Runs the real `waterbed` executable (WATERBED_EXE, set for every ui test) for the tests that
// check the command line. Returns its exit code, or -1 if it crashed or timed out.

#include <QByteArray>
#include <QProcess>
#include <QStringList>

inline int runWaterbed(const QStringList& args, QByteArray* err = nullptr, int timeoutMs = 120000) {
    QProcess p;
    p.start(QStringLiteral(WATERBED_EXE), args);
    if (!p.waitForFinished(timeoutMs)) {
        p.kill();
        p.waitForFinished();
        return -1;
    }
    if (err) {
        *err = p.readAllStandardError();
    }
    return p.exitStatus() == QProcess::NormalExit ? p.exitCode() : -1;
}
