#pragma once
/// @file
/// The undo command of every DesignDocument edit: the state before and after. Commands with the
/// same merge id created in the same gesture (one slider sweep, one drag) merge into one step.

#include <QUndoCommand>

#include "ui/design_document.h"

namespace waterbed::ui {

/// Merge ids: one per quantity; fixed zeros get kFixedZero + index. Band frequencies share one
/// id because a dragged band may change its index when the bands are re-sorted.
enum MergeId : int {
    kNoMerge = -1,
    kAlpha = 1,
    kBeta = 2,
    kGain = 3,
    kDelay = 4,
    kK0 = 5,
    kEta = 6,
    kScenario = 7,
    kImplementation = 8,
    kBandFrequency = 1000,
    kFixedZero = 2000,
};

class EditCommand : public QUndoCommand {
public:
    /// `gesture` 0 means "not part of a gesture": the command never merges.
    EditCommand(DesignDocument* doc, const QString& text, io::ProjectDocument before,
                io::ProjectDocument after, int mergeId, quint64 gesture);

    void undo() override;
    void redo() override;
    int id() const override { return m_mergeId; }
    bool mergeWith(const QUndoCommand* other) override;

private:
    DesignDocument* m_doc;
    io::ProjectDocument m_before, m_after;
    int m_mergeId;
    quint64 m_gesture;
};

}  // namespace waterbed::ui
