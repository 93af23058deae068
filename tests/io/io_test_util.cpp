#include "io_test_util.h"

#include <stdlib.h>

namespace solidkit::test {

std::filesystem::path makeTempDir() {
    std::string tmpl = (std::filesystem::temp_directory_path() / "solidkit-test-XXXXXX").string();
    if (!mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    return tmpl;
}

}  // namespace solidkit::test
