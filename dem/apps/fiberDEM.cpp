// fiberDEM -case DIR: runs the bonded-sphere fiber scene of DIR/constant/fiberCloudProperties and
// writes DIR/dem/fibers.h5, fibers.xmf and effectiveProperties (dem/README.md).
#include "CaseRunner.h"
#include "InputError.h"
#include "Parallel.h"

#include <cstdlib>
#include <cstring>
#include <iostream>
#include <string>

namespace {

void usage(std::ostream& out)
{
    out << "Usage: fiberDEM [-case DIR] [-threads N] [-fresh] [-help]\n"
           "  Runs the fiber scene DIR/constant/fiberCloudProperties (default DIR: current directory),\n"
           "  writes DIR/dem/fibers.h5, DIR/dem/fibers.xmf and DIR/dem/effectiveProperties.\n"
           "  Checkpoints go to DIR/dem/checkpoint (scene entry checkpoint { interval; wallInterval; } and on\n"
           "  SIGINT/SIGTERM, which end the run cleanly with exit status 130/143); a run with a checkpoint\n"
           "  of the same scene continues from it, bit for bit. -fresh: start at t = 0 (removes it).\n"
           "  -threads N: shared-memory threads (default: OMP_NUM_THREADS, else 1); results are the\n"
           "  same for every N.\n"
           "  Progress and the summary go to stderr. See dem/README.md.\n";
}

} // namespace

int main(int argc, char** argv)
{
    std::string caseDir = ".";
    fnz::dem::RunOptions options;
    try {
        // One thread unless asked for more (the machine may be shared); OMP_NUM_THREADS is honoured.
        if (!std::getenv("OMP_NUM_THREADS")) fnz::dem::setThreadCount(1);
        for (int i = 1; i < argc; ++i) {
            const std::string a = argv[i];
            if (a == "-help" || a == "--help" || a == "-h") {
                usage(std::cout);
                return 0;
            }
            if (a == "-threads") {
                if (i + 1 >= argc) throw fnz::InputError("option -threads needs a number");
                const std::string v = argv[++i];
                char* end = nullptr;
                const long n = std::strtol(v.c_str(), &end, 10);
                if (end == v.c_str() || *end != '\0' || n < 1 || n > 1024)
                    throw fnz::InputError("option -threads: '" + v + "': expected a whole number from 1 to 1024");
                fnz::dem::setThreadCount(static_cast<int>(n));
                continue;
            }
            if (a == "-fresh") {
                options.fresh = true;
                continue;
            }
            if (a == "-case") {
                if (i + 1 >= argc) throw fnz::InputError("option -case needs a directory");
                caseDir = argv[++i];
                continue;
            }
            throw fnz::InputError("unknown option '" + a + "' (see fiberDEM -help)");
        }
        fnz::dem::installInterruptHandlers();
        fnz::dem::runCase(caseDir, std::cerr, options);
        return 0;
    } catch (const fnz::dem::Interrupted& e) {
        std::cerr << "fiberDEM: " << e.what() << "\n";
        return 128 + e.signal();
    } catch (const fnz::InputError& e) {
        std::cerr << "fiberDEM: error: " << e.what() << "\n";
        return 1;
    } catch (const fnz::dem::NumericalError& e) {
        std::cerr << "fiberDEM: error: numerical failure at " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << "fiberDEM: error: " << e.what() << "\n";
        return 3;
    }
}
