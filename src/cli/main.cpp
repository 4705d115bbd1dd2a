// neckval: engineering validation of head-neck impact models on Simbody.
#include <CLI/CLI.hpp>

#include <iostream>
#include <string>
#include <vector>

#include "cli/simbody_guard.h"
#include "cli/verbs.h"
#include "io/version.h"

int main(int argc, char** argv) {
    // Before any Simbody object exists: on a library built with the other
    // NDEBUG setting, State's layout differs and code crashes or misreads it.
    if (const std::string problem = neckval::checkSimbodyBuild(); !problem.empty()) {
        std::cerr << "neckval: error: " << problem << "\n";
        return 1;
    }
    CLI::App app{
        "neckval: runs documented head-neck impact experiments (case folders) on Simbody,\n"
        "scores them against corridors and published targets, and writes plot reports."};
    neckval::setCommandLine(std::vector<std::string>(argv, argv + argc));
    app.set_version_flag("--version", "neckval " + neckval::versionString() + " (git " + neckval::gitCommit() + ")");
    app.require_subcommand(1);
    neckval::addRunVerb(app);
    neckval::addSimulateVerb(app);
    neckval::addBaselineVerb(app);
    neckval::addDiagnoseVerbs(app);
    neckval::addCompareVerb(app);
    neckval::addFilterVerb(app);
    neckval::addCriteriaVerb(app);
    neckval::addSweepVerb(app);
    neckval::addCalibrateVerb(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        // --help and --version print their text; a bad argument is one line
        // naming the option, what was found and what was expected.
        if (e.get_exit_code() == 0) return app.exit(e);
        if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
            std::string verbs;
            for (const CLI::App* s : app.get_subcommands([](CLI::App*) { return true; }))
                verbs += (verbs.empty() ? "" : ", ") + s->get_name();
            std::cerr << "neckval: error: unknown verb '" << argv[1] << "'; expected one of: " << verbs << "\n";
            return e.get_exit_code();
        }
        std::cerr << "neckval: error: " << e.what() << " (see neckval --help)\n";
        return e.get_exit_code();
    } catch (const std::exception& e) {
        std::string msg = e.what();  // one line, whatever the message
        while (!msg.empty() && msg.back() == '\n') msg.pop_back();
        for (char& c : msg)
            if (c == '\n') c = ' ';
        std::cerr << "neckval: error: " << msg << "\n";
        return 1;
    }
    return 0;
}
