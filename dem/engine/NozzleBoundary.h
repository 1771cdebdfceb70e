// The open boundaries of a nozzle scene (flow/type foam): fibers leave through the outlet plane (centroid
// below zOutlet: removed, exit state recorded), spheres that leave the mesh through a wall are lost (counted,
// the run stops past physics/lostTolerance), and with fibers/inflow on new fibers enter a slab at the top of
// the seeding region at the rate phi Q / V_f that keeps the target volume fraction; mass balance
// inserted = inside + exited + lost at every step. Ref: README.md, Architecture (outlet at z = 0); dem/README.md, Watchdog.
#pragma once

#include "Engine.h"
#include "StateArchive.h"

#include <Eigen/Core>

#include <random>
#include <vector>

namespace fnz::dem {

// One fiber leaving through the outlet (a row of dem/exits.csv).
struct ExitRecord {
    double time = 0.0;
    long fiber = 0;
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    Eigen::Vector3d p = Eigen::Vector3d::UnitZ();
    double bending = 0.0;       // rad, largest angle between consecutive ring-centroid segments
    long contacts = 0;          // contact events over the fiber's life
    double maxContactForce = 0; // N, over its life
    double wallForce = 0;       // N, wall contact force at exit
    int brokenBonds = 0;        // the fiber's bonds broken by its exit (its pieces leave as one record)
};

struct FiberBalance {
    long inserted = 0, inside = 0, exited = 0, lost = 0;
};

// Largest angle between consecutive ring-centroid segments of fiber n, rad (0 for a straight fiber).
double fiberBending(const ParticleStore& store, int fiber);

class NozzleBoundary {
public:
    // The engine's scene must have flow/type foam; its fibers at construction count as inserted.
    explicit NozzleBoundary(const Engine& engine);

    // After every step: removes exited and lost fibers (returning the exits of this step in `exits`), inserts
    // the inflow due, and throws NumericalError (step, fiber, term) once lost > lostTolerance x inserted.
    void update(Engine& engine, std::vector<ExitRecord>& exits);

    const FiberBalance& balance() const { return balance_; }
    double inflowRate() const { return rate_; } // fibers/s (0 without inflow)
    // Checkpoints: the balance, the inflow owed and its random-number state.
    void saveState(StateWriter& out) const;
    void loadState(const StateReader& in);

private:
    // The checkpointed members, for saveState (Self const) and loadState.
    template <class Self, class IO> static void stateFields(Self& self, const IO& io);
    void insertInflow(Engine& engine);

    FiberBalance balance_;
    double rate_ = 0.0;       // fibers/s
    double due_ = 0.0;        // fibers owed by the inflow so far
    long inflowInserted_ = 0;
    double slabLo_ = 0.0, slabHi_ = 0.0, radius_ = 0.0, axialSpeed_ = 0.0;
    std::mt19937_64 rng_;
};

} // namespace fnz::dem
