// Reading a case's input pulse (the CSV its [input] and [[input.extra]]
// name) into the drive of its first body: the column's unit checked against
// the SI unit the drive needs, its time span against simulation.t_end. A
// problem is a CsvError naming the file and column. (The [input] section
// itself is read with the case, io/spec_io.h; this reads the files it names.)
#pragma once
#include <string>

#include "model/drive.h"
#include "model/spec.h"

namespace neckval {
// The case's input pulse as a drive of its first body (reads input.file).
BaseDrive loadDrive(const CaseSpec& cs);
// Reads an [[input.extra]]'s table (x.file, relative to the case folder)
// into x.t, x.accel (SI); CsvError naming the file and column.
void loadInputExtra(InputExtraSpec& x, const CaseSpec& cs);
// The case driven by one run's own input: `file` (relative to the case
// folder) replaces [input] file and every [[input.extra]] file, with the
// same column names.
CaseSpec withRunInput(const CaseSpec& cs, const std::string& file);
}  // namespace neckval
