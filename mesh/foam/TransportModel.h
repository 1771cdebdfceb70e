// The melt's viscosity as the flow case solved it: constant/transportProperties of an incompressible
// OpenFOAM case (simpleFoam's singlePhaseTransportModel), in SI dynamic units (Pa s) through the case's
// `rho` entry. Newtonian: mu = rho nu. CrossPowerLaw (OpenFOAM v1912's viscosityModels::CrossPowerLaw):
//     mu(gammaDot) = rho [nuInf + (nu0 - nuInf) / (1 + (m gammaDot)^n)],  gammaDot = sqrt(2 D:D).
// Read by nozzleSummary (the lubrication estimate) and fiberDEM (fluid/viscosity transportModel: the
// drag's local viscosity at each sphere's sampled shear rate).
#pragma once

#include <filesystem>
#include <string>

namespace fnz::foam {

class Dictionary;

struct MeltViscosity {
    enum class Model { newtonian, crossPowerLaw };
    Model model = Model::newtonian;
    double rho = 0.0;   // kg/m3, the case's rho
    double mu0 = 0.0;   // Pa s: Newtonian mu, CrossPowerLaw rho nu0 (zero shear)
    double muInf = 0.0; // Pa s: CrossPowerLaw rho nuInf (infinite shear)
    double m = 0.0;     // s, CrossPowerLaw time constant
    double n = 0.0;     // CrossPowerLaw exponent

    // Dynamic viscosity at effective shear rate gammaDot (1/s), Pa s.
    double at(double gammaDot) const;
    // "Newtonian mu 1000 Pa s" / "CrossPowerLaw mu0 1000 Pa s muInf 10 Pa s m 0.1 s n 0.7".
    std::string describe() const;
};

// Reads transportModel, rho and the model's coefficients; an unsupported model or a missing, non-positive
// coefficient is an InputError naming the file and entry.
MeltViscosity readMeltViscosity(const Dictionary& transport);
MeltViscosity readMeltViscosity(const std::filesystem::path& transportProperties);

} // namespace fnz::foam
