#include "io_test_util.h"

#include <random>

#include <stdlib.h>

namespace solidkit::test {

std::vector<std::string> fastPathDecimals(size_t count, uint64_t seed, int max_digits, bool plus_signs) {
    std::mt19937_64 rng(seed);
    std::vector<std::string> out;
    for (size_t i = 0; i < count; ++i) {
        const int digits = 1 + static_cast<int>(rng() % static_cast<uint64_t>(max_digits));
        const int point = static_cast<int>(rng() % static_cast<uint64_t>(digits + 3));
        std::string n = rng() % 2 ? "-" : (plus_signs && rng() % 4 == 0 ? "+" : "");
        if (point > digits) n += "0." + std::string(static_cast<size_t>(point - digits), '0');
        for (int d = 0; d < digits; ++d) {
            if (d == digits - point) n += (d == 0 ? "0." : ".");
            n += static_cast<char>('0' + rng() % 10);
        }
        out.push_back(n);
    }
    for (const char* n : {"9007199254740992", "9007199254740993", "-0.9007199254740993", "900719925474099.3",
                          "1234567890123456789", "12345678901234567890", "0.0000000000000000000001",
                          "0.00000000000000000000001", "1.", "-.5", "0.", "-0", "5.000000000000000000000"})
        out.push_back(n);
    return out;
}

std::filesystem::path makeTempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "solidkit-test-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    return tmpl;
}

}  // namespace solidkit::test
