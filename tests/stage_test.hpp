// Shared bits of the stage tests (C++ tests of lib/ internals with cmocka).
#pragma once

// lib/ headers first: cmocka defines a fail() macro.
#include "common/models.h"
#include "error.hpp"
#include "build/input.hpp"

// cmocka needs these before its header.
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <setjmp.h>

extern "C" {
#include <cmocka.h>
}

#include <functional>
#include <string>

// Runs f and returns the iseam::Error it throws (fails the test if none).
inline iseam::Error expect_error(const std::function<void()>& f) {
    try {
        f();
    } catch (const iseam::Error& e) {
        return e;
    }
    fail_msg("expected an iseam::Error");
    return iseam::Error(ISEAM_STATUS_OK, "");
}

inline bool contains(const iseam::string& haystack, const char* needle) { return haystack.find(needle) != iseam::string::npos; }

inline iseam::Mesh mesh_of(const model_mesh& m) { return iseam::mesh_from_desc(model_desc(&m)); }
