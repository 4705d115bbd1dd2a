// Reading case and model files (TOML; the format is docs/case-format.md).
// Every key is checked: an unknown key, a missing required key, a wrong
// type, a unit of the wrong dimension or a number without its origin is a
// SpecError "<file>:<line>: <key>: <what was found>; expected <what>".
#pragma once
#include <stdexcept>
#include <string>

#include "io/drive_io.h"  // loadDrive, loadInputExtra, withRunInput: the case's input files
#include "model/spec.h"

namespace neckval {

class SpecError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

ModelSpec loadModel(const std::string& path);
// Loads <case_dir>/case.toml and the model it names.
CaseSpec loadCase(const std::string& case_dir);

}  // namespace neckval
