// The drive from a case's input files (io/drive_io.h).
#include "io/drive_io.h"

#include <filesystem>
#include <stdexcept>
#include <string>

#include "io/csv.h"
#include "io/units.h"

namespace fs = std::filesystem;

namespace neckval {

namespace {
// An input column in SI, with the unit it must have, covering the
// simulated time.
const CsvColumn& checkedInputColumn(const CsvTable& t, const std::string& column, const std::string& si_unit,
                                    const CaseSpec& cs) {
    const CsvColumn& a = t.column(column);
    try {
        parseUnitExpecting(a.unit.text, si_unit);
    } catch (const std::invalid_argument& e) {
        throw CsvError(t.path + ": column '" + a.name + "': " + e.what());
    }
    if (t.time().back() < cs.sim.t_end * (1 - 1e-12))
        throw CsvError(t.path + ": the pulse ends at t = " + std::to_string(t.time().back()) +
                       " s; expected it to cover simulation.t_end = " + std::to_string(cs.sim.t_end) +
                       " s of " + cs.path);
    return a;
}

BaseDrive makeDrive(const CaseSpec& cs, const CsvTable& t, const CsvColumn& a) {
    const BodySpec& base = cs.model.bodies.front();
    if (cs.input.kind == "translational") {
        const auto& ax = cs.model.params.at(base.name + ".axis").value;
        const auto& g = cs.model.params.at("gravity").value;
        const double gAxis = cs.input.measure == "accelerometer" ? g[0] * ax[0] + g[1] * ax[1] + g[2] * ax[2] : 0.0;
        const auto x0 = cs.model.params.find(base.name + ".x0");
        return BaseDrive::translational(t.time(), a.values, cs.input.initial_speed, cs.input.direction,
                                        x0 == cs.model.params.end() ? 0.0 : x0->second.scalar(), gAxis);
    }
    const double q0 = cs.model.params.at(base.name + ".q0").scalar();
    return PendulumDrive(t.time(), a.values, cs.input.radius, cs.input.initial_speed,
                         cs.input.direction, q0);
}
}  // namespace

void loadInputExtra(InputExtraSpec& x, const CaseSpec& cs) {
    const CsvTable t = readCsv((fs::path(cs.dir) / x.file).lexically_normal().string());
    const CsvColumn& a = checkedInputColumn(t, x.column, x.motion == "translation" ? "m/s^2" : "rad/s^2", cs);
    x.t = t.time();
    x.accel = a.values;
}

CaseSpec withRunInput(const CaseSpec& cs, const std::string& file) {
    CaseSpec out = cs;
    out.input.file = file;
    for (auto& x : out.input.extra) {
        x.file = file;
        loadInputExtra(x, out);
    }
    return out;
}

BaseDrive loadDrive(const CaseSpec& cs) {
    const std::string path = (fs::path(cs.dir) / cs.input.file).lexically_normal().string();
    const CsvTable t = readCsv(path);
    const CsvColumn& a = checkedInputColumn(t, cs.input.column, "m/s^2", cs);
    try {
        return makeDrive(cs, t, a);
    } catch (const std::invalid_argument& e) {
        throw CsvError(path + ": column '" + a.name + "': " + e.what());
    }
}

}  // namespace neckval
