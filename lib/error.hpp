// Status + message errors (STYLE.md): internal code throws iseam::Error,
// lib/api/api.cpp catches everything at the ABI boundary and stores the message
// as the calling thread's last error.
#pragma once

#include "iseam/iseam.h"
#include "memory.hpp"

#include <cstring>
#include <stdexcept>

namespace iseam {

class Error : public std::runtime_error {
public:
    Error(iseam_status status, const char* message) : std::runtime_error(message), status_(status) {}
    iseam_status status() const { return status_; }

private:
    iseam_status status_;
};

// printf-style message formatting.
#if defined(__MINGW32__)
string format(const char* fmt, ...) __attribute__((format(gnu_printf, 1, 2)));  // C99 formats (%zu)
#else
string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
#endif

[[noreturn]] void fail(iseam_status status, const char* message);
[[noreturn]] inline void fail(iseam_status status, const string& message) { fail(status, message.c_str()); }
[[noreturn]] inline void fail(iseam_status status, const std::string& message) { fail(status, message.c_str()); }

// Thread-local last error, read by iseam_last_error().
void set_last_error(const char* message);
const char* last_error();

// Runs f() and maps every exception to a status, storing its message:
// the one exception barrier every extern "C" function goes through.
template <class F>
iseam_status guarded(F&& f) noexcept {
    try {
        f();
        return ISEAM_STATUS_OK;
    } catch (const Error& e) {
        set_last_error(e.what());
        return e.status();
    } catch (const std::bad_alloc&) {
        set_last_error("out of memory");
        return ISEAM_STATUS_OUT_OF_MEMORY;
    } catch (const std::exception& e) {
        set_last_error((string("internal error: ") + e.what()).c_str());
        return ISEAM_STATUS_INTERNAL_ERROR;
    } catch (...) {
        set_last_error("internal error: unknown exception");
        return ISEAM_STATUS_INTERNAL_ERROR;
    }
}

}  // namespace iseam

#define ISEAM_CHECK(cond, status, ...)                                 \
    do {                                                               \
        if (!(cond)) ::iseam::fail((status), ::iseam::format(__VA_ARGS__)); \
    } while (0)

// A precondition on a C API argument (NULL handles and the like).
#define ISEAM_REQUIRE_ARG(cond) \
    ISEAM_CHECK(cond, ISEAM_STATUS_INVALID_ARGUMENT, "%s: invalid argument: %s", __func__, #cond)

namespace iseam {

// A struct of the C API must carry this library's struct_size: another value
// means the caller was compiled against another version of the header.
template <class T>
void check_struct_size(const T& s, const char* name) {
    ISEAM_CHECK(s.struct_size == sizeof(T), ISEAM_STATUS_INVALID_ARGUMENT,
                "%s.struct_size is %zu, expected %zu (set it to sizeof(%s), or call %s_init)", name, s.struct_size,
                sizeof(T), name, name);
}

// An options argument of the C API: a copy of *options (its struct_size
// checked), or the defaults `init` gives when options is NULL.
template <class T>
T options_or_defaults(const T* options, void (*init)(T*), const char* name) {
    if (options) {
        check_struct_size(*options, name);
        return *options;
    }
    T defaults;
    init(&defaults);
    return defaults;
}

// The start of every _init function: all zero, struct_size set.
template <class T>
void zero_struct(T* s) {
    std::memset(s, 0, sizeof *s);
    s->struct_size = sizeof *s;
}

}  // namespace iseam
