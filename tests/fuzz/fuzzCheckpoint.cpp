#include "Dictionary.h"
#include "Engine.h"
#include "FuzzTargets.h"
#include "InputError.h"
#include "SceneParams.h"
#include "StateArchive.h"

#include <cstring>
#include <string>

namespace fnz::fuzz {

namespace {

// A small rigid shear cell with every checkpointed part in use: contacts with friction and their
// tangential histories, plane walls, periodic images, neighbour lists (three fibers placed close).
const char* const checkpointScene =
    "flow { type simpleShear; shearRate 10; }\n"
    "fluid { mu 1000; rho 0; }\n"
    "fibers { model rigid; aspectRatio 5.04; diameter 7e-06; density 1800;\n"
    "  placement { a { centre (8e-05 8e-05 0); direction (1 0 0); } b { centre (8e-05 8e-05 7.2e-06); direction (0.8 0.6 0); }\n"
    "              c { centre (1.5e-04 8e-05 4e-05); direction (0 1 0); } } }\n"
    "domain { min (0 0 -6e-05); max (1.6e-04 1.6e-04 6e-05); }\n"
    "contacts { youngsModulus 1e9; poissonRatio 0.3; restitution 0.5; friction 0.5; }\n"
    "time { endTime 0.01; writeInterval 0.005; deltaT auto; scheme rk4; }\n"
    "physics { drag on; contacts on; walls on; periodic on; }\n";

// Steps taken after a successful load, for checkpoints of up to stepSphereLimit times the scene's spheres.
constexpr int stepsAfterLoad = 3;
constexpr std::size_t stepSphereLimit = 4;

dem::SceneParams scene() { return dem::parseScene(foam::Dictionary::parse(checkpointScene, "/nonexistent-fuzz-dir/constant/fiberCloudProperties")); }

} // namespace

std::string checkpointSeed(int steps)
{
    dem::Engine engine(scene());
    for (int k = 0; k < steps; ++k) engine.step();
    dem::StateWriter out;
    engine.saveState(out);
    const std::filesystem::path file = std::filesystem::temp_directory_path() / "fnz-fuzz-checkpoint-seed";
    out.save(file);
    std::string bytes;
    {
        const dem::StateReader check(file); // the seed must read back
        (void)check;
    }
    std::FILE* f = std::fopen(file.c_str(), "rb");
    for (int c; f && (c = std::fgetc(f)) != EOF;) bytes.push_back(static_cast<char>(c));
    if (f) std::fclose(f);
    std::filesystem::remove(file);
    return bytes.substr(0, bytes.size() - sizeof(std::uint64_t)); // without its checksum
}

int checkpointSteps(const std::uint8_t* data, std::size_t size)
{
    // The input is a checkpoint without its checksum; the checksum is appended here, so every input gets
    // past it (a bypass that needs no change of the reader) and the fuzzer explores what follows.
    std::string bytes(reinterpret_cast<const char*>(data), size);
    const std::uint64_t sum = dem::checkpointChecksum(bytes.data(), bytes.size());
    bytes.append(reinterpret_cast<const char*>(&sum), sizeof sum);
    const dem::StateReader in("/nonexistent-fuzz-dir/dem/checkpoint", std::move(bytes));
    static const dem::SceneParams parsed = scene(); // parsed once: the fuzzer's time goes to the checkpoint
    dem::Engine engine(parsed);
    const std::size_t sceneSpheres = engine.store().spheres.size();
    engine.loadState(in);
    // A few steps only, and only for checkpoints of at most a few times the scene's spheres (a checkpoint
    // may hold inserted fibers, but a large one would cost seconds per input: libFuzzer's -timeout).
    if (engine.store().spheres.size() > stepSphereLimit * sceneSpheres) return 0;
    for (int k = 0; k < stepsAfterLoad; ++k) engine.step();
    return stepsAfterLoad;
}

int checkpoint(const std::uint8_t* data, std::size_t size)
{
    // A checkpoint that loads must leave an engine that steps, or stops with a numerical error naming the
    // fiber (non-finite or runaway state).
    try {
        checkpointSteps(data, size);
    } catch (const InputError&) {
    } catch (const dem::NumericalError&) {
    }
    return 0;
}

} // namespace fnz::fuzz
