// Configure-time check (CMakeLists.txt, try_run): the Simbody library CMake
// found matches the NDEBUG setting neckval_simbody compiles with. Same test
// as neckval's start-up check (src/cli/simbody_guard.h).
#include <cstdio>

#include "cli/simbody_guard.h"

int main() {
    const std::string problem = neckval::checkSimbodyBuild();
    if (problem.empty()) {
        std::printf("ok\n");
        return 0;
    }
    std::printf("%s\n", problem.c_str());
    return 1;
}
