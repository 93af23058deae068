// solidkit errors: one exception type with a code, for failures a user can cause.
//
// The core throws; only cli/main.cpp catches and maps the code to an exit status
// (docs/conventions.md, "Errors and exit codes"). Messages state the fact and the fix.
#pragma once

#include <stdexcept>
#include <string>
#include <string_view>

namespace solidkit {

enum class Errc {
    Usage,            // the request itself is malformed (bad option value)          -> exit 2
    InvalidInput,     // a file cannot be read, parsed, or holds invalid data         -> exit 3
    Geometry,         // valid input, but the operation is impossible on it           -> exit 4
    OutputFailed,     // the output cannot be written                                 -> exit 5
    Internal,         // a broken invariant: a bug in solidkit                        -> exit 70
};

class Error : public std::runtime_error {
public:
    Error(Errc code, const std::string& message) : std::runtime_error(message), code_(code) {}
    Errc code() const noexcept { return code_; }

private:
    Errc code_;
};

}  // namespace solidkit
