#include "TransportModel.h"

#include "Dictionary.h"

#include <cmath>
#include <sstream>

namespace fnz::foam {

double MeltViscosity::at(double gammaDot) const
{
    if (model == Model::newtonian) return mu0;
    return muInf + (mu0 - muInf) / (1.0 + std::pow(m * gammaDot, n));
}

std::string MeltViscosity::describe() const
{
    std::ostringstream s;
    if (model == Model::newtonian) s << "Newtonian mu " << mu0 << " Pa s";
    else s << "CrossPowerLaw mu0 " << mu0 << " Pa s muInf " << muInf << " Pa s m " << m << " s n " << n;
    return s.str();
}

MeltViscosity readMeltViscosity(const Dictionary& transport)
{
    MeltViscosity v;
    v.rho = transport.getPositive("rho");
    const std::string model = transport.getChoice("transportModel", {"Newtonian", "CrossPowerLaw"});
    if (model == "Newtonian") {
        v.mu0 = v.rho * transport.getPositive("nu");
        return v;
    }
    v.model = MeltViscosity::Model::crossPowerLaw;
    const Dictionary& c = transport.subDict("CrossPowerLawCoeffs");
    v.mu0 = v.rho * c.getPositive("nu0");
    v.muInf = v.rho * c.getNonNegative("nuInf");
    v.m = c.getNonNegative("m");
    v.n = c.getPositive("n");
    return v;
}

MeltViscosity readMeltViscosity(const std::filesystem::path& transportProperties)
{
    return readMeltViscosity(Dictionary::read(transportProperties));
}

} // namespace fnz::foam
