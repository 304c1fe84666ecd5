#include "error.hpp"
#include "memory.hpp"

#include <cstdarg>
#include <cstdio>

namespace iseam {

string format(const char* fmt, ...) {
    va_list args;
    va_start(args, fmt);
    va_list copy;
    va_copy(copy, args);
    int n = std::vsnprintf(nullptr, 0, fmt, copy);
    va_end(copy);
    string out;
    if (n > 0) {
        vector<char> buf(size_t(n) + 1);
        std::vsnprintf(buf.data(), buf.size(), fmt, args);
        out.assign(buf.data(), size_t(n));
    }
    va_end(args);
    return out;
}

void fail(iseam_status status, const char* message) { throw Error(status, message); }

// The C++ runtime's string, not the hook's: it outlives every handle (and
// the message of a failing call is the runtime's memory anyway, iseam.h §7).
static thread_local std::string g_last_error;

void set_last_error(const char* message) { g_last_error = message; }
const char* last_error() { return g_last_error.c_str(); }

}  // namespace iseam
