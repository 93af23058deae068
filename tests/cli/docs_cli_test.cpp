// The pages say what --help says: every command that `solidkit --help` lists has
// a page docs/<command>.md that names each option its `--help` lists (long and
// short spellings), and the README's command table links that page. Commands
// are discovered from `solidkit --help`, so a new command fails here until its
// page exists.
#include <cctype>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "cli_fixture.h"

namespace {

// The names in the "Subcommands:" block of the main help: one per line,
// indented, up to the first blank line.
std::vector<std::string> commandsOf(const std::string& help) {
    std::vector<std::string> names;
    std::istringstream lines(help);
    bool in_block = false;
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("Subcommands:", 0) == 0) {
            in_block = true;
            continue;
        }
        if (!in_block) continue;
        if (line.find_first_not_of(' ') == std::string::npos) break;
        std::istringstream words(line);
        std::string name;
        words >> name;
        names.push_back(name);
    }
    return names;
}

// Every option a command's help lists: the first word of each line of the
// "Options:" block that starts, after its two-space indent, with a dash, split
// at the commas ("-o,--output" gives "-o" and "--output"). Continuation lines of
// a description are indented further and never start with a dash there.
std::vector<std::string> optionsOf(const std::string& help) {
    std::vector<std::string> options;
    std::istringstream lines(help);
    bool in_block = false;
    for (std::string line; std::getline(lines, line);) {
        if (line.rfind("Options:", 0) == 0) {
            in_block = true;
            continue;
        }
        if (!in_block) continue;
        if (line.find_first_not_of(' ') == std::string::npos) break;
        if (line.rfind("  -", 0) != 0) continue;
        std::istringstream words(line);
        std::string spellings;
        words >> spellings;
        std::istringstream parts(spellings);
        for (std::string part; std::getline(parts, part, ',');)
            if (!part.empty()) options.push_back(part);
    }
    return options;
}

bool isNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_'; }

// `option` occurs in `text` as a whole word: not inside a longer option
// ("-o" in "--output", "--max-vertices" in "--max-vertices-x").
bool mentions(const std::string& text, const std::string& option) {
    for (size_t at = text.find(option); at != std::string::npos; at = text.find(option, at + 1)) {
        const bool starts = at == 0 || !isNameChar(text[at - 1]);
        const size_t end = at + option.size();
        const bool ends = end == text.size() || !isNameChar(text[end]);
        if (starts && ends) return true;
    }
    return false;
}

fs::path source(const std::string& relative) { return fs::path(SOLIDKIT_SOURCE_DIR) / relative; }

}  // namespace

TEST_F(Cli, DocsParseTheHelpLayout) {
    // The parsers on a help text written here, so that a change in CLI11's layout
    // shows up as this failure rather than as an empty, passing comparison.
    const std::string main_help =
        "Usage: solidkit [OPTIONS] SUBCOMMAND\n\nOptions:\n  -h,--help     Print this help message and exit\n\n"
        "Subcommands:\n  info          Counts\n  simplify-hull A convex hull\n\n\nRun 'solidkit COMMAND --help'\n";
    EXPECT_EQ(commandsOf(main_help), (std::vector<std::string>{"info", "simplify-hull"}));
    const std::string command_help =
        "Usage: solidkit hull [OPTIONS] INPUT\n\nPositionals:\n  INPUT TEXT REQUIRED  mesh\n\nOptions:\n"
        "  -h,--help                   Print this help message and exit\n"
        "  --format TEXT:{obj,off}\n"
        "                              input format -x when the extension does not tell\n"
        "  -o,--output TEXT            hull mesh file\n"
        "  --max-faces-per-vertex UINT at most this many planes\n\n\nExample:\n  solidkit hull a.ply --bogus\n";
    EXPECT_EQ(optionsOf(command_help),
              (std::vector<std::string>{"-h", "--help", "--format", "-o", "--output", "--max-faces-per-vertex"}));
    EXPECT_TRUE(mentions("`-o OUTPUT`", "-o"));
    EXPECT_TRUE(mentions("--max-vertices.", "--max-vertices"));
    EXPECT_FALSE(mentions("--output only", "-o"));
    EXPECT_FALSE(mentions("--max-vertices-x", "--max-vertices"));
    EXPECT_FALSE(mentions("--formats", "--format"));
}

TEST_F(Cli, DocsEveryCommandHasAPageNamingEveryOption) {
    const Result main_help = run("--help");
    ASSERT_EQ(main_help.status, 0) << main_help.err;
    const std::vector<std::string> commands = commandsOf(main_help.out);
    ASSERT_FALSE(commands.empty()) << "no commands found in `solidkit --help`:\n" << main_help.out;
    const std::string readme = slurp(source("README.md"));
    ASSERT_FALSE(readme.empty()) << source("README.md") << " is missing or empty";

    for (const std::string& command : commands) {
        SCOPED_TRACE("solidkit " + command);
        const std::string page_name = "docs/" + command + ".md";
        EXPECT_NE(readme.find("](" + page_name + ")"), std::string::npos)
            << "README.md: the command table does not link " << page_name << " for `" << command << "`";

        // Each command is checked to the end, so that one run names every gap.
        const fs::path page_path = source(page_name);
        if (!fs::is_regular_file(page_path)) {
            ADD_FAILURE() << page_name << ": missing; `" << command << "` is listed by `solidkit --help` and needs its page";
            continue;
        }
        const std::string page = slurp(page_path);

        const Result help = run(quote(command) + " --help");
        if (help.status != 0) {
            ADD_FAILURE() << "`solidkit " << command << " --help` exits " << help.status << ":\n" << help.err;
            continue;
        }
        const std::vector<std::string> options = optionsOf(help.out);
        // Every command has at least --help; none found means the layout was misread.
        if (options.empty()) {
            ADD_FAILURE() << "no options found in `solidkit " << command << " --help`:\n" << help.out;
            continue;
        }

        // A command with subcommands of its own (simulate rigid, ...): their
        // options belong on the same page.
        std::vector<std::pair<std::string, std::vector<std::string>>> listed{{command, options}};
        for (const std::string& sub : commandsOf(help.out)) {
            const Result sub_help = run(quote(command) + " " + quote(sub) + " --help");
            if (sub_help.status != 0) {
                ADD_FAILURE() << "`solidkit " << command << " " << sub << " --help` exits " << sub_help.status;
                continue;
            }
            listed.emplace_back(command + " " + sub, optionsOf(sub_help.out));
        }
        for (const auto& [what, listed_options] : listed) {
            std::vector<std::string> missing;
            for (const std::string& option : std::set<std::string>(listed_options.begin(), listed_options.end()))
                if (!mentions(page, option)) missing.push_back(option);
            std::string list;
            for (const std::string& m : missing) list += " " + m;
            EXPECT_TRUE(missing.empty()) << page_name << ": does not name" << list << " (listed by `solidkit " << what
                                         << " --help`)";
        }
    }
}
