// Progress reporting with cancellation (STYLE.md: xatlas-like callback).
#pragma once

#include "iseam/iseam.h"

namespace iseam {

// Calls the user's callback; a nonzero return becomes ISEAM_STATUS_CANCELLED.
class Progress {
public:
    Progress(iseam_progress_fn fn, void* user) : fn_(fn), user_(user) {}
    void operator()(const char* stage, double fraction) const;
    // The stage last reported (for messages; "input" before any).
    const char* stage() const { return stage_; }

private:
    iseam_progress_fn fn_;
    void* user_;
    mutable const char* stage_ = "input";  // called on the building thread only
};

}  // namespace iseam
