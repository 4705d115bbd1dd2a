// A throw-away copy of a case folder with the model and parameter files its
// case.toml points to (../../models, ../../params), for tests that edit a
// case and load it: the copy's relative paths resolve as the source's do.
#pragma once
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace neckval::testing {

class CaseCopy {
public:
    // `tag` keeps concurrent tests apart (with the process id).
    CaseCopy(const std::string& case_id, const std::string& tag)
        : root_(std::filesystem::temp_directory_path() / ("neckval_" + tag + "_" + std::to_string(::getpid()))) {
        namespace fs = std::filesystem;
        const fs::path src(NECKVAL_SOURCE_DIR);
        fs::remove_all(root_);
        fs::create_directories(root_ / "cases");
        fs::copy(src / "cases" / case_id, root_ / "cases" / case_id, fs::copy_options::recursive);
        fs::copy(src / "models", root_ / "models", fs::copy_options::recursive);
        fs::copy(src / "params", root_ / "params", fs::copy_options::recursive);
        dir_ = root_ / "cases" / case_id;
    }
    ~CaseCopy() {
        std::error_code ec;
        std::filesystem::remove_all(root_, ec);
    }
    CaseCopy(const CaseCopy&) = delete;
    CaseCopy& operator=(const CaseCopy&) = delete;
    const std::filesystem::path& dir() const { return dir_; }
    std::filesystem::path toml() const { return dir_ / "case.toml"; }
    // The copy's case.toml, to edit and write back.
    std::string readToml() const {
        std::ifstream in(toml());
        std::stringstream ss;
        ss << in.rdbuf();
        return ss.str();
    }
    void writeToml(const std::string& text) const { std::ofstream(toml()) << text; }

private:
    std::filesystem::path root_, dir_;
};

}  // namespace neckval::testing
