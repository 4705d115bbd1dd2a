add_library(neckval_report STATIC report.cpp plots.cpp result_json.cpp pages.cpp)
target_link_libraries(neckval_report PUBLIC neckval_pipeline nlohmann_json::nlohmann_json PRIVATE neckval_warnings)
# GCC 12 reports a bogus -Wstringop-overflow inside Debian's fmt 9 (fill_t
# on a parsed format spec; fmtlib/fmt PR 3054 silences it in fmt for GCC 11,
# MusicPlayerDaemon/MPD issue 1536 shows it on Debian's GCC 12 and libfmt):
# off for the one file that triggers it, every other warning kept.
set_source_files_properties(pages.cpp PROPERTIES COMPILE_OPTIONS "-Wno-stringop-overflow")
