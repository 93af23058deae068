// batch's manifest (docs/batch.md): one job a line, NDJSON objects or CSV
// with a header, and the results file a batch wrote, read back by --resume.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace solidkit::io {

struct ManifestJob {
    size_t line = 0;  // 1-based, in the manifest
    std::string id;
    std::string command;                      // one or two words ("simulate rigid")
    std::vector<std::string> inputs, args;
    std::string output;                       // empty: none
    // What identifies the job in a results file: command, inputs, output, args (JSON).
    std::string key() const;
};

enum class ManifestFormat { Ndjson, Csv };

// The jobs of a manifest's text. Blank lines and lines starting with '#' are
// skipped. NDJSON: an object a line with "command", "input" or "inputs",
// "output", "args" and "id" (strings, numbers taken as written; "inputs" and
// "args" lists). CSV: a header naming columns of command, input, output, args
// and id, fields quoted as RFC 4180 has it, input and args split on spaces.
// Throws Error{InvalidInput} "<name>: line N: <fact>; <fix>" for a line it
// cannot read, a job with no command, a command that is an option or is
// `batch`, and a manifest with no jobs.
std::vector<ManifestJob> parseManifest(std::string_view text, ManifestFormat format, const std::string& name);

// A results line read back: the job's key (ManifestJob::key) and exit code.
struct EarlierResult {
    std::string key;
    std::optional<int> exit_code;  // none: a signal ended the job
};

// The lines of a results file that parse as a job's result; any other line
// (a torn last line, say) is skipped. Never throws.
std::vector<EarlierResult> parseResults(std::string_view text);

}  // namespace solidkit::io
