add_library(neckval_diagnose STATIC effects.cpp effects_living.cpp fit.cpp diagnose.cpp confidence.cpp synthesize.cpp
            calibration.cpp diagnosis_page.cpp check_case.cpp)
find_package(Eigen3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt)
target_link_libraries(neckval_diagnose PUBLIC neckval_pipeline neckval_model neckval_report nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::NLOPT Eigen3::Eigen tomlplusplus::tomlplusplus fmt::fmt neckval_warnings)
# The bogus fmt 9 / GCC 12 -Wstringop-overflow (src/report/CMakeLists.txt).
set_source_files_properties(calibration.cpp PROPERTIES COMPILE_OPTIONS "-Wno-stringop-overflow")
