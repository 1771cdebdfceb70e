#include "WallLoads.h"

#include "Dictionary.h"
#include "InputError.h"
#include "SteadyState.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <sstream>
#include <stdexcept>

namespace fnz::postproc {

using Eigen::Vector3d;

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string num(double x) { return foam::formatNumber(x); }

// The per-face scalars of a tally, in a fixed order, for the checks.
struct ScalarColumn {
    const char* name;
    const std::vector<double> WallTally::*values;
};
constexpr ScalarColumn scalarColumns[] = {{"normalImpulse", &WallTally::normalImpulse},
                                          {"tangentialImpulse", &WallTally::tangentialImpulse},
                                          {"wear", &WallTally::wear},
                                          {"contactTime", &WallTally::contactTime}};

} // namespace

bool isWallPatch(const mesh::Patch& p) { return p.type == "wall" || p.name == "wall" || p.inGroup("wall"); }

struct WallLoadWindow::Impl {
    const mesh::PolyMesh& mesh;
    nozzle::NozzleGeometry g;
    int bins;
    std::optional<WallTally> first, last;
    std::string firstWhere;
    std::vector<int> bin; // axial bin of each tally entry
    // Per interval between consecutive frames: rates per axial bin and of the whole wall.
    std::vector<std::vector<double>> normalRate, wearRate; // [interval][bin]
    std::vector<double> totalNormalRate, totalWearRate;

    Impl(const mesh::PolyMesh& m, const nozzle::NozzleGeometry& geometry, int axialBins)
        : mesh(m), g(geometry), bins(axialBins)
    {
        if (bins < 1) throw std::invalid_argument("WallLoadWindow: axialBins must be >= 1");
    }

    int binOf(double z) const
    {
        const double h = g.totalLength() / bins;
        return std::clamp(static_cast<int>(std::floor(z / h)), 0, bins - 1);
    }

    void checkFirst(const WallTally& t, const std::string& where)
    {
        const long internal = mesh.nInternalFaces(), faces = mesh.nFaces();
        for (std::size_t k = 0; k < t.face.size(); ++k) {
            const long f = t.face[k];
            const std::string entry = where + ": wall/face entry " + std::to_string(k) + ": mesh face " + std::to_string(f);
            if (f < 0 || f >= faces)
                throw InputError(entry + " is not a face of the mesh " + mesh.source() + " (" + std::to_string(faces) +
                                 " faces); expected the face indices of the mesh the DEM ran in");
            if (f < internal)
                throw InputError(entry + " is an internal face of " + mesh.source() +
                                 "; expected a face of a wall patch (the DEM's mesh wall)");
            const mesh::Patch& p = mesh.patches()[static_cast<std::size_t>(mesh.whichPatch(static_cast<int>(f)))];
            if (!isWallPatch(p))
                throw InputError(entry + " is on patch '" + p.name + "' (type " + p.type + ") of " + mesh.source() +
                                 "; expected a face of a wall patch (the DEM's mesh wall)");
            if (k > 0 && f <= t.face[k - 1])
                throw InputError(entry + " does not follow mesh face " + std::to_string(t.face[k - 1]) +
                                 "; expected increasing face indices, each once");
        }
    }

    void checkValues(const WallTally& t, const std::string& where) const
    {
        const std::size_t n = t.face.size();
        if (t.impulse.size() != n || t.normalImpulse.size() != n || t.tangentialImpulse.size() != n ||
            t.wear.size() != n || t.contactTime.size() != n)
            throw InputError(where + ": wall/impulse, normalImpulse, tangentialImpulse, wear and contactTime need one "
                             "entry per wall/face (" + std::to_string(n) + ")");
        if (!std::isfinite(t.time)) throw InputError(where + ": time " + num(t.time) + " is not finite");
        for (std::size_t k = 0; k < n; ++k) {
            if (!t.impulse[k].allFinite())
                throw InputError(where + ": wall/impulse of mesh face " + std::to_string(t.face[k]) + " is not finite");
            for (const ScalarColumn& c : scalarColumns) {
                const double x = (t.*c.values)[k];
                if (!(x >= 0.0) || !std::isfinite(x))
                    throw InputError(where + ": wall/" + c.name + " of mesh face " + std::to_string(t.face[k]) + " is " +
                                     num(x) + "; expected a finite value >= 0 (summed from the start of the run)");
            }
        }
    }

    void checkLater(const WallTally& t, const std::string& where) const
    {
        const WallTally& p = *last;
        if (t.face != first->face)
            throw InputError(where + ": wall/face (" + std::to_string(t.face.size()) + " faces) differs from that of " +
                             firstWhere + " (" + std::to_string(first->face.size()) +
                             " faces); expected the same wall faces in every frame of one run");
        if (!(t.time > p.time))
            throw InputError(where + ": time " + num(t.time) + " s does not follow the previous frame's " + num(p.time) +
                             " s; expected frames in time order");
        for (std::size_t k = 0; k < t.face.size(); ++k)
            for (const ScalarColumn& c : scalarColumns)
                if ((t.*c.values)[k] < (p.*c.values)[k])
                    throw InputError(where + ": wall/" + c.name + " of mesh face " + std::to_string(t.face[k]) +
                                     " decreases from " + num((p.*c.values)[k]) + " (t = " + num(p.time) + " s) to " +
                                     num((t.*c.values)[k]) + "; expected tallies summed from the start of the run");
    }

    void addInterval(const WallTally& t)
    {
        const WallTally& p = *last;
        const double dt = t.time - p.time;
        std::vector<double> n(static_cast<std::size_t>(bins), 0.0), w(n.size(), 0.0);
        double tn = 0.0, tw = 0.0;
        for (std::size_t k = 0; k < t.face.size(); ++k) {
            const double dn = (t.normalImpulse[k] - p.normalImpulse[k]) / dt, dw = (t.wear[k] - p.wear[k]) / dt;
            n[static_cast<std::size_t>(bin[k])] += dn;
            w[static_cast<std::size_t>(bin[k])] += dw;
            tn += dn;
            tw += dw;
        }
        normalRate.push_back(std::move(n));
        wearRate.push_back(std::move(w));
        totalNormalRate.push_back(tn);
        totalWearRate.push_back(tw);
    }
};

WallLoadWindow::WallLoadWindow(const mesh::PolyMesh& mesh, const nozzle::NozzleGeometry& g, int axialBins)
    : impl_(std::make_unique<Impl>(mesh, g, axialBins))
{
}

WallLoadWindow::~WallLoadWindow() = default;

void WallLoadWindow::add(const WallTally& t, const std::string& where)
{
    Impl& m = *impl_;
    m.checkValues(t, where);
    if (!m.first) {
        m.checkFirst(t, where);
        m.first = t;
        m.firstWhere = where;
        m.bin.resize(t.face.size());
        for (std::size_t k = 0; k < t.face.size(); ++k)
            m.bin[k] = m.binOf(m.mesh.faceCentres()[static_cast<std::size_t>(t.face[k])].z());
    } else {
        m.checkLater(t, where);
        m.addInterval(t);
    }
    m.last = t;
}

std::size_t WallLoadWindow::frames() const { return impl_->first ? impl_->normalRate.size() + 1 : 0; }

WallLoads WallLoadWindow::result(std::size_t batches) const
{
    const Impl& m = *impl_;
    if (frames() < 2) throw std::logic_error("WallLoadWindow::result: needs two frames");
    const WallTally &a = *m.first, &b = *m.last;
    WallLoads w;
    w.tFirst = a.time;
    w.tLast = b.time;
    w.frames = frames();
    const double window = b.time - a.time;

    const nozzle::NozzleGeometry& g = m.g;
    const double h = g.totalLength() / m.bins;
    w.axial.resize(static_cast<std::size_t>(m.bins));
    for (int k = 0; k < m.bins; ++k) {
        WallAxialBin& x = w.axial[static_cast<std::size_t>(k)];
        x.zLo = k * h;
        x.zHi = k + 1 == m.bins ? g.totalLength() : (k + 1) * h;
        const double zc = 0.5 * (x.zLo + x.zHi);
        x.section = zc < g.capillaryLength ? "capillary" : zc < g.coneTopZ() ? "cone" : "barrel";
        x.radius = g.radiusAt(zc);
    }
    w.faces.resize(a.face.size());
    for (std::size_t k = 0; k < a.face.size(); ++k) {
        WallFaceLoad& f = w.faces[k];
        const auto face = static_cast<std::size_t>(a.face[k]);
        f.face = a.face[k];
        f.patch = m.mesh.whichPatch(static_cast<int>(face));
        f.centre = m.mesh.faceCentres()[face];
        f.area = m.mesh.faceAreas()[face].norm();
        f.force = (b.impulse[k] - a.impulse[k]) / window;
        f.normalLoad = (b.normalImpulse[k] - a.normalImpulse[k]) / window;
        f.tangentialLoad = (b.tangentialImpulse[k] - a.tangentialImpulse[k]) / window;
        f.wearPower = (b.wear[k] - a.wear[k]) / window;
        f.contactFraction = (b.contactTime[k] - a.contactTime[k]) / window;
        WallAxialBin& x = w.axial[static_cast<std::size_t>(m.bin[k])];
        ++x.faces;
        x.area += f.area;
        x.normalLoad += f.normalLoad;
        x.tangentialLoad += f.tangentialLoad;
        x.wearPower += f.wearPower;
        x.contacts += f.contactFraction;
        w.normalLoad += f.normalLoad;
        w.tangentialLoad += f.tangentialLoad;
        w.wearPower += f.wearPower;
    }
    const BatchMeans tn = batchMeans(m.totalNormalRate, batches);
    w.batches = tn.batches;
    w.normalLoadStdError = tn.standardError;
    w.wearPowerStdError = batchMeans(m.totalWearRate, batches).standardError;
    std::vector<double> series(m.normalRate.size());
    for (std::size_t k = 0; k < w.axial.size(); ++k) {
        for (std::size_t i = 0; i < series.size(); ++i) series[i] = m.normalRate[i][k];
        w.axial[k].normalLoadStdError = batchMeans(series, batches).standardError;
        for (std::size_t i = 0; i < series.size(); ++i) series[i] = m.wearRate[i][k];
        w.axial[k].wearPowerStdError = batchMeans(series, batches).standardError;
    }
    return w;
}

std::string wallLoadTable(const WallLoads& w, const mesh::PolyMesh& mesh)
{
    std::ostringstream t;
    t.precision(10);
    t << "face,patch,x,y,z,r,area,normalLoad,tangentialLoad,normalPressure,tangentialPressure,wearRate,"
         "contactFraction,forceX,forceY,forceZ\n";
    for (const WallFaceLoad& f : w.faces) {
        const Vector3d& c = f.centre;
        t << f.face << ',' << mesh.patches()[static_cast<std::size_t>(f.patch)].name << ',' << c.x() << ',' << c.y()
          << ',' << c.z() << ',' << std::hypot(c.x(), c.y()) << ',' << f.area << ',' << f.normalLoad << ','
          << f.tangentialLoad << ',' << f.normalLoad / f.area << ',' << f.tangentialLoad / f.area << ','
          << f.wearPower / f.area << ',' << f.contactFraction << ',' << f.force.x() << ',' << f.force.y() << ','
          << f.force.z() << '\n';
    }
    return t.str();
}

std::string wallLoadAxialTable(const WallLoads& w)
{
    std::ostringstream t;
    t.precision(10);
    t << "zLo,zHi,section,radius,faces,area,normalLoad,normalLoadPerLength,normalLoadPerLengthStdError,"
         "tangentialLoadPerLength,normalPressure,wearRate,wearRateStdError,contacts\n";
    for (const WallAxialBin& x : w.axial) {
        const double h = x.zHi - x.zLo, area = x.faces ? x.area : nan;
        t << x.zLo << ',' << x.zHi << ',' << x.section << ',' << x.radius << ',' << x.faces << ',' << x.area << ','
          << x.normalLoad << ',' << x.normalLoad / h << ',' << x.normalLoadStdError / h << ','
          << x.tangentialLoad / h << ',' << x.normalLoad / area << ',' << x.wearPower / area << ','
          << x.wearPowerStdError / area << ',' << x.contacts << '\n';
    }
    return t.str();
}

} // namespace fnz::postproc
