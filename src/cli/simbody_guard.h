// Refuses a Simbody library whose NDEBUG setting differs from the headers'
// one we were compiled with (issue 20). Simbody's classes change layout with
// NDEBUG: CacheEntryInfo (StateImpl.h, inline, stored in every State) has
// debug-only members m_qVersion.. m_cacheEntryVersions under #ifndef NDEBUG,
// next to two debug-only member functions the library then exports. Code
// compiled for one layout on a library of the other indexes State's arrays
// with the wrong stride: a Simbody program with Measures segfaults (NDEBUG
// code on Debian's library) or aborts on a bogus Simbody error (the other
// way round); one that never touches the layout runs on. Two signals from the
// library that is actually loaded, each compared with our own NDEBUG:
//  - SimTK_about_<lib>("debug"), the build type each of SimTKcommon,
//    SimTKmath and SimTKsimbody compiled into itself (About.cpp);
//  - whether CacheEntryInfo::recordPrerequisiteVersions is exported, i.e.
//    whether the library was compiled with the debug-only State members.
// Header-only: included by the neckval binary (src/cli/main.cpp) and by the
// configure-time check (cmake/check_simbody_ndebug.cpp), which must compile
// with the Simbody flags of neckval_simbody (it is what decides NDEBUG here).
#pragma once

#include <dlfcn.h>

#include <simbody/internal/common.h>  // SimTK_about_simbody (and SimTKcommon's)
#include <simmath/internal/common.h>  // SimTK_about_simmath

#include <string>

namespace neckval {

#ifdef NDEBUG
inline constexpr bool kSimbodyHeadersNdebug = true;
#else
inline constexpr bool kSimbodyHeadersNdebug = false;
#endif
#ifdef NECKVAL_SIMBODY_NDEBUG  // from CMake: what the linked library was built with
static_assert(kSimbodyHeadersNdebug == (NECKVAL_SIMBODY_NDEBUG != 0),
              "neckval_simbody's NDEBUG setting differs from the Simbody library CMake chose");
#endif

// Empty when the loaded Simbody matches our headers' NDEBUG; otherwise one
// line naming the library file, what it is and what we need.
inline std::string checkSimbodyBuild() {
    using AboutFn = void (*)(const char*, int, char*);
    struct Lib {
        const char* name;
        AboutFn about;
    };
    const Lib libs[] = {{"SimTKcommon", &SimTK_about_SimTKcommon},
                        {"SimTKmath", &SimTK_about_simmath},
                        {"SimTKsimbody", &SimTK_about_simbody}};
    const std::string want = kSimbodyHeadersNdebug ? "release" : "debug";
    const auto describe = [](bool ndebug) {
        return std::string(ndebug ? "release (NDEBUG)" : "checked (without NDEBUG)");
    };
    const auto fileOf = [](void* symbol) {
        Dl_info info{};
        return dladdr(symbol, &info) != 0 && info.dli_fname ? std::string(info.dli_fname) : std::string("?");
    };
    const auto refuse = [&](const std::string& file, const std::string& found) {
        return "the Simbody library " + file + " is a " + found + " build, but neckval was compiled for a " +
               describe(kSimbodyHeadersNdebug) +
               " Simbody: their class layouts differ (a mismatch crashes or misreads State). Run the neckval built for that "
               "library (cmake -DNECKVAL_FAST_SIMBODY=" +
               (kSimbodyHeadersNdebug ? "OFF" : "ON") +
               " links it), or check LD_LIBRARY_PATH / the binary's RUNPATH (README, A faster Simbody)";
    };
    for (const Lib& lib : libs) {
        char value[32] = {};
        lib.about("debug", sizeof value, value);
        if (want != value)
            return refuse(fileOf(reinterpret_cast<void*>(lib.about)),
                          std::string(value) == "release" ? describe(true)
                          : std::string(value) == "debug" ? describe(false)
                                                          : "'" + std::string(value) + "'");
    }
    // The layout itself: the debug-only members come with these exports.
    void* debugOnly = dlsym(RTLD_DEFAULT, "_ZN5SimTK14CacheEntryInfo26recordPrerequisiteVersionsERKNS_9StateImplE");
    if ((debugOnly == nullptr) != kSimbodyHeadersNdebug)
        return refuse(fileOf(reinterpret_cast<void*>(&SimTK_about_SimTKcommon)),
                      describe(debugOnly == nullptr) + " (State's CacheEntryInfo layout)");
    return {};
}

}  // namespace neckval
