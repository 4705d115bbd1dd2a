// neckval criteria IN.csv [--accel NAME | --accel-xyz X,Y,Z] [--nij FX,FZ,MY] [--json]
// HIC15 and HIC36 (with t1, t2) from the head resultant acceleration, the
// peak of every column, and Nij / neck peaks when the neck columns are named.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include "io/csv.h"
#include "score/injury.h"
#include "score/metrics.h"

namespace neckval {

namespace {

constexpr double kStandardGravity = 9.80665;  // m/s^2 per g, as io/units

bool isAcceleration(const CsvColumn& c) {
    return c.unit.dim.length == 1 && c.unit.dim.time == -2 && c.unit.dim.mass == 0 &&
           c.unit.dim.angle == 0;
}

// The resultant head acceleration in g: --accel-xyz (three components),
// --accel (already a resultant), or the only acceleration column in the file.
std::vector<double> resultantAccelG(const CsvTable& in, const std::string& accel,
                                    const std::vector<std::string>& xyz, std::string& source) {
    std::vector<double> res(in.time().size(), 0.0);
    if (!xyz.empty()) {
        if (xyz.size() != 3) throw std::invalid_argument("criteria: --accel-xyz takes 3 names");
        for (const auto& name : xyz) {
            const CsvColumn& c = in.column(name);
            for (std::size_t i = 0; i < res.size(); ++i) res[i] += c.values[i] * c.values[i];
        }
        for (double& v : res) v = std::sqrt(v) / kStandardGravity;
        source = "resultant of " + xyz[0] + ", " + xyz[1] + ", " + xyz[2];
        return res;
    }
    const CsvColumn* col = nullptr;
    if (!accel.empty()) {
        col = &in.column(accel);
    } else {
        for (std::size_t i = 1; i < in.columns.size(); ++i) {
            if (!isAcceleration(in.columns[i])) continue;
            if (col) throw std::invalid_argument("criteria: several acceleration columns in " + in.path +
                                                 "; pass --accel NAME or --accel-xyz X,Y,Z");
            col = &in.columns[i];
        }
        if (!col) return {};
    }
    if (!isAcceleration(*col))
        throw std::invalid_argument("criteria: '" + col->name + "' [" + col->unit.text +
                                    "] is not an acceleration");
    for (std::size_t i = 0; i < res.size(); ++i) res[i] = std::abs(col->values[i]) / kStandardGravity;
    source = col->name + " (taken as the resultant; |value|)";
    return res;
}

}  // namespace

void addCriteriaVerb(CLI::App& app) {
    auto* cmd = app.add_subcommand("criteria",
                                   "Injury criteria of one CSV: HIC15 and HIC36 with t1/t2 from the head resultant "
                                   "acceleration, the peak of every column, and Nij (Hybrid III 50th) with --nij.");
    auto inPath = std::make_shared<std::string>();
    auto accel = std::make_shared<std::string>();
    auto xyz = std::make_shared<std::vector<std::string>>();
    auto nij = std::make_shared<std::vector<std::string>>();
    auto json = std::make_shared<bool>(false);
    cmd->add_option("IN", *inPath, "input CSV, 'name [unit]' headers")->required();
    cmd->add_option("--accel", *accel, "resultant head acceleration column");
    cmd->add_option("--accel-xyz", *xyz, "three head acceleration components X,Y,Z")->delimiter(',');
    cmd->add_option("--nij", *nij, "upper neck FX,FZ,MY columns (SAE J211: Fz + tension, My + flexion)")
        ->delimiter(',');
    cmd->add_flag("--json", *json, "print JSON instead of text");
    cmd->callback([=] {
        const CsvTable in = readCsv(*inPath);
        const std::vector<double>& t = in.time();
        nlohmann::json out;
        out["file"] = in.path;
        std::ostringstream text;
        text << "criteria of " << in.path << "\n";

        std::string source;
        const std::vector<double> a_g = resultantAccelG(in, *accel, *xyz, source);
        if (!a_g.empty()) {
            for (const auto& [name, window] : {std::pair<const char*, double>{"HIC15", 0.015},
                                               std::pair<const char*, double>{"HIC36", 0.036}}) {
                const HicResult h = calcHic(t, a_g, window);
                out[name] = {{"value", h.hic}, {"t1_s", h.t1}, {"t2_s", h.t2}, {"max_window_s", h.window_max}, {"mean_accel_g", h.mean_accel_g}, {"source", source}, {"units", h.units}};
                text << "  " << name << " " << h.hic << "  t1 " << h.t1 << " s  t2 " << h.t2
                     << " s  (" << source << ", in g)\n";
            }
        } else {
            text << "  HIC: no acceleration column (use --accel or --accel-xyz)\n";
        }

        nlohmann::json peaks = nlohmann::json::array();
        for (std::size_t i = 1; i < in.columns.size(); ++i) {
            const CsvColumn& c = in.columns[i];
            const Peak p = findPeak(t, c.values);
            peaks.push_back({{"channel", c.name}, {"value_si", p.value}, {"time_s", p.time}, {"unit_as_read", c.unit.text}});
            text << "  peak " << c.name << " " << p.value << " (SI) at " << p.time << " s\n";
        }
        out["peaks"] = peaks;
        out["peak_definition"] = "largest |sample|, sign kept, SI units";

        if (!nij->empty()) {
            if (nij->size() != 3) throw std::invalid_argument("criteria: --nij takes FX,FZ,MY");
            const auto& fx = in.column((*nij)[0]).values;
            const auto& fz = in.column((*nij)[1]).values;
            const auto& my = in.column((*nij)[2]).values;
            const NijIntercepts intercepts;
            const NijResult n = calcNij(t, fx, fz, my, intercepts);
            const NeckPeaks np = calcNeckPeaks(t, fx, fz, my, intercepts.condyle_offset_m);
            out["Nij"] = {{"max", n.nij_max}, {"time_s", n.time}, {"mode", n.mode}, {"NTE", n.nte}, {"NTF", n.ntf}, {"NCE", n.nce}, {"NCF", n.ncf}, {"intercepts",
                                                                                                                                                     "Hybrid III 50th: 6806 N tension, 6160 N compression, "
                                                                                                                                                     "310 N m flexion, 135 N m extension; Moc = My - 0.01778 m Fx"}};
            out["neck_peaks"] = {{"tension_N", np.tension.value}, {"tension_time_s", np.tension.time}, {"compression_N", np.compression.value}, {"compression_time_s", np.compression.time}, {"shear_N", np.shear.value}, {"shear_time_s", np.shear.time}, {"flexion_Nm", np.flexion.value}, {"flexion_time_s", np.flexion.time}, {"extension_Nm", np.extension.value}, {"extension_time_s", np.extension.time}};
            text << "  Nij " << n.nij_max << " (" << n.mode << ") at " << n.time << " s;  NTE "
                 << n.nte << " NTF " << n.ntf << " NCE " << n.nce << " NCF " << n.ncf << "\n"
                 << "  neck: tension " << np.tension.value << " N, compression " << np.compression.value
                 << " N, shear " << np.shear.value << " N, flexion " << np.flexion.value
                 << " N m, extension " << np.extension.value << " N m (occipital condyle)\n";
        }
        std::cout << (*json ? out.dump(2) + "\n" : text.str());
    });
}

}  // namespace neckval
