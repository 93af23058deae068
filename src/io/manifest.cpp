#include "io/manifest.h"

#include <sstream>

#include "core/base/error.h"
#include "io/json.h"

namespace solidkit::io {
namespace {

[[noreturn]] void manifestError(const std::string& manifest, size_t line, const std::string& fact, const std::string& fix) {
    throw Error(Errc::InvalidInput, manifest + ": line " + std::to_string(line) + ": " + fact + "; " + fix);
}

std::vector<std::string> splitWords(const std::string& s) {
    std::vector<std::string> out;
    std::istringstream in(s);
    for (std::string w; in >> w;) out.push_back(w);
    return out;
}

void checkJob(const std::string& manifest, const ManifestJob& job) {
    const std::vector<std::string> command = splitWords(job.command);
    if (command.empty()) manifestError(manifest, job.line, "no command", "give \"command\", such as \"hull\"");
    if (command[0] == "batch") manifestError(manifest, job.line, "a batch job cannot be a batch", "list the inner manifest's jobs here");
    if (command[0][0] == '-')
        manifestError(manifest, job.line, "command \"" + job.command + "\" is an option", "give a command, such as \"hull\"");
}

ManifestJob jobFromJson(const std::string& manifest, size_t line, const std::string& text) {
    const Json j = Json::parse(text, nullptr, false);
    if (j.is_discarded()) manifestError(manifest, line, "not JSON", "write one JSON object a line");
    if (!j.is_object()) manifestError(manifest, line, "not a JSON object", "write one {\"command\": ..., \"input\": ...} a line");
    ManifestJob job;
    job.line = line;
    auto text_of = [&](const Json& v, const std::string& key) -> std::string {
        if (v.is_string()) return v.get<std::string>();
        if (v.is_number()) return v.dump();
        manifestError(manifest, line, "\"" + key + "\" holds " + std::string(v.type_name()), "give a string");
    };
    for (auto it = j.begin(); it != j.end(); ++it) {
        const std::string& key = it.key();
        const Json& v = it.value();
        if (key == "command") {
            job.command = text_of(v, key);
        } else if (key == "id") {
            job.id = text_of(v, key);
        } else if (key == "input") {
            job.inputs.push_back(text_of(v, key));
        } else if (key == "output") {
            job.output = text_of(v, key);
        } else if (key == "inputs" || key == "args") {
            if (!v.is_array()) manifestError(manifest, line, "\"" + key + "\" is not an array", "give a list of strings");
            for (const Json& a : v) (key == "args" ? job.args : job.inputs).push_back(text_of(a, key));
        } else {
            manifestError(manifest, line, "unknown key \"" + key + "\"", "use command, input, inputs, output, args and id");
        }
    }
    if (j.contains("input") && j.contains("inputs")) manifestError(manifest, line, "both \"input\" and \"inputs\"", "give one of them");
    checkJob(manifest, job);
    return job;
}

// The fields of one CSV record (RFC 4180: quoted fields, "" for a quote).
std::vector<std::string> csvFields(const std::string& manifest, size_t line, const std::string& text) {
    std::vector<std::string> fields(1);
    bool quoted = false;
    for (size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (quoted) {
            if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
                fields.back() += '"';
                ++i;
            } else if (c == '"') {
                quoted = false;
            } else {
                fields.back() += c;
            }
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            fields.emplace_back();
        } else if (c != '\r') {
            fields.back() += c;
        }
    }
    if (quoted) manifestError(manifest, line, "a quote is not closed", "close it, or write \"\" for a quote inside one");
    return fields;
}

}  // namespace

std::string ManifestJob::key() const {
    return Json{{"command", command}, {"inputs", inputs}, {"output", output}, {"args", args}}.dump();
}

std::vector<ManifestJob> parseManifest(std::string_view text, ManifestFormat format, const std::string& name) {
    std::vector<ManifestJob> jobs;
    std::vector<std::string> columns;
    size_t line = 0;
    std::istringstream in{std::string(text)};
    for (std::string row; std::getline(in, row);) {
        ++line;
        const size_t first = row.find_first_not_of(" \t\r");
        if (first == std::string::npos || row[first] == '#') continue;  // blank lines and comments
        if (format == ManifestFormat::Ndjson) {
            jobs.push_back(jobFromJson(name, line, row));
            continue;
        }
        const std::vector<std::string> fields = csvFields(name, line, row);
        if (columns.empty()) {  // the header
            for (const std::string& f : fields) {
                if (f != "command" && f != "input" && f != "output" && f != "args" && f != "id")
                    manifestError(name, line, "unknown column \"" + f + "\"", "name the columns command, input, output, args and id");
                columns.push_back(f);
            }
            continue;
        }
        if (fields.size() != columns.size())
            manifestError(name, line, std::to_string(fields.size()) + " fields under " + std::to_string(columns.size()) + " columns",
                          "give one field a column (quote a field with a comma)");
        ManifestJob job;
        job.line = line;
        for (size_t c = 0; c < columns.size(); ++c) {
            const std::string& f = fields[c];
            if (columns[c] == "command") job.command = f;
            if (columns[c] == "id") job.id = f;
            if (columns[c] == "output") job.output = f;
            if (columns[c] == "input") job.inputs = splitWords(f);
            if (columns[c] == "args") job.args = splitWords(f);
        }
        checkJob(name, job);
        jobs.push_back(std::move(job));
    }
    if (jobs.empty()) throw Error(Errc::InvalidInput, name + ": no jobs; write one job a line");
    return jobs;
}

std::vector<EarlierResult> parseResults(std::string_view text) {
    std::vector<EarlierResult> out;
    std::istringstream in{std::string(text)};
    auto strings = [](const Json& j, const char* key, std::vector<std::string>& into) {
        const auto it = j.find(key);
        if (it == j.end() || !it->is_array()) return false;
        for (const Json& v : *it) {
            if (!v.is_string()) return false;
            into.push_back(v.get<std::string>());
        }
        return true;
    };
    for (std::string row; std::getline(in, row);) {
        const Json j = Json::parse(row, nullptr, false);
        if (j.is_discarded() || !j.is_object()) continue;  // a torn last line, say
        ManifestJob job;
        const auto command = j.find("command"), output = j.find("output"), code = j.find("exit_code");
        if (command == j.end() || !command->is_string() || output == j.end() || !(output->is_string() || output->is_null()) ||
            code == j.end() || !strings(j, "inputs", job.inputs) || !strings(j, "args", job.args))
            continue;
        job.command = command->get<std::string>();
        if (output->is_string()) job.output = output->get<std::string>();
        EarlierResult r{job.key(), std::nullopt};
        if (code->is_number_integer() && code->get<long long>() >= 0 && code->get<long long>() <= 255)
            r.exit_code = static_cast<int>(code->get<long long>());
        out.push_back(std::move(r));
    }
    return out;
}

}  // namespace solidkit::io
