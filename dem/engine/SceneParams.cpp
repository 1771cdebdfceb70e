#include "SceneParams.h"

#include "Dictionary.h"
#include "FoamFlow.h"
#include "InputError.h"

#include <cmath>
#include <stdexcept>

namespace fnz::dem {

using foam::Dictionary;
using foam::DictWriter;
using foam::formatNumber;

namespace {

// Defaults for a carbon fiber (T300-like) in a polymer melt; see dem/README.md.
constexpr double defaultFiberDiameter = 7e-6;   // m
constexpr double defaultFiberDensity = 1800.0;  // kg/m3
constexpr double defaultYoungsModulus = 230e9;  // Pa
constexpr double defaultPoissonRatio = 0.3;     // isotropic estimate for G = E / (2 (1 + nu))
constexpr double defaultTensileStrength = 3.5e9; // Pa
constexpr double defaultBentTolerance = 0.01;
constexpr double defaultMaxStrainPerStep = 0.01;
constexpr double defaultSafety = 0.2;
constexpr double defaultMaxSteps = 1e8;
// Contacts (dem/README.md, "Contact stiffness in the melt"): a contact modulus softened from carbon
// fiber's ~230 GPa keeps the overdamped contact time scale c/k near 1e-3/shearRate while overlaps stay
// ~1 % of a sphere diameter; the orientation statistics do not depend on it (testSuspension).
constexpr double defaultContactModulus = 1e9;   // Pa
constexpr double defaultContactPoisson = 0.3;
constexpr double defaultRestitution = 0.5;      // irrelevant in a melt (the contact damping is ~1e-4 of the drag)
constexpr double defaultFriction = 0.67;        // the paper's representative fiber-fiber friction
constexpr double defaultMaxOverlap = 0.02;      // of the sphere diameter: the overlap that sets k for dt
constexpr double defaultSkin = 0.2;             // of the sphere diameter (as the LAMMPS peer's 2 um at d = 10 um)
constexpr double defaultHardTolerance = 1e-3;   // hard contacts: allowed residual (penetration), of the sphere diameter
constexpr double defaultLubricationCutoff = 0.25; // of the sphere diameter: h_c = a/2
constexpr double defaultLubricationMinGap = 0.005; // of the sphere diameter: 1 % of a, a surface roughness
constexpr int defaultSortInterval = 50;       // steps between spatial sorts of the fibers (dem/bench/sortComparison.md)
constexpr double defaultHardSkin = 0.4;         // hard contacts: at 0.01 strain per step the lists last ~5 steps
                                                // (0.2: a rebuild every 1.5 steps; 0.3-0.5 cost the same, measured)
constexpr int defaultHardIterations = 1000;     // hard contacts: Gauss-Seidel sweeps per step at most
constexpr double defaultMaxCourant = 0.5;       // flow foam: half a cell per step keeps the tet-hint walks short
constexpr double defaultLostTolerance = 0.01;   // flow foam: 1 % of the inserted fibers may leave through a wall

// flow/type foam: the case's own field unless flow/case names another case (relative to this one).
FoamFlow loadFoamFlow(const Dictionary& d)
{
    FoamFlowSettings settings;
    const std::filesystem::path file(d.file());
    const std::filesystem::path own = file.has_parent_path() ? file.parent_path().parent_path() : std::filesystem::path(".");
    settings.caseDir = own.empty() ? std::filesystem::path(".") : own;
    if (d.found("case")) {
        const std::filesystem::path given(d.get<std::string>("case"));
        settings.caseDir = given.is_absolute() ? given : settings.caseDir / given;
        settings.caseEntry = given.string();
    }
    settings.time = d.getOrDefault<std::string>("time", "latestTime");
    if (d.found("scheme")) settings.scheme = mesh::schemeFromName(d.get<std::string>("scheme"), d.where("scheme"));
    const char* key = d.found("case") ? "case" : "type";
    if (!std::filesystem::is_directory(settings.caseDir / "constant" / "polyMesh"))
        d.fail(key, "the flow case '" + settings.caseDir.string() +
                        "' has no mesh (constant/polyMesh): run blockMesh and the flow solver first, or set flow/case");
    try {
        return FoamFlow{std::make_shared<const FoamField>(settings)};
    } catch (const InputError& e) {
        d.fail(d.found("time") ? "time" : key, std::string("cannot load the flow of '") + settings.caseDir.string() + "': " + e.what());
    }
}

Flow parseFlow(const Dictionary& d)
{
    d.requireOnly({"type", "shearRate", "extensionRate", "rampTime", "case", "time", "scheme"});
    Flow flow;
    const std::string type = d.getChoice("type", {"simpleShear", "uniaxialExtension", "foam"});
    if (type != "foam")
        for (const char* name : {"case", "time", "scheme"})
            if (d.found(name)) d.fail(name, "only used by flow type foam");
    if (type == "simpleShear") {
        if (d.found("extensionRate")) d.fail("extensionRate", "only used by flow type uniaxialExtension");
        flow.field = SimpleShear{d.getPositive("shearRate")};
    } else if (type == "uniaxialExtension") {
        if (d.found("shearRate")) d.fail("shearRate", "only used by flow type simpleShear");
        const double rate = d.get<double>("extensionRate");
        if (rate == 0.0) d.fail("extensionRate", "value 0 1/s: expected a non-zero extension rate");
        flow.field = UniaxialExtension{rate};
    } else {
        for (const char* name : {"shearRate", "extensionRate"})
            if (d.found(name)) d.fail(name, "not used by flow type foam (the rates come from the field)");
        flow.field = loadFoamFlow(d);
    }
    flow.rampTime = d.found("rampTime") ? d.getNonNegative("rampTime") : 0.0;
    return flow;
}

PhysicsSwitches parsePhysics(const Dictionary* d, FiberModel model)
{
    PhysicsSwitches p;
    p.bonds = model == FiberModel::elastic;
    p.lostTolerance = defaultLostTolerance;
    if (!d) return p;
    d->requireOnly({"drag", "bonds", "contacts", "walls", "periodic", "lostTolerance"});
    p.lostTolerance = d->found("lostTolerance") ? d->getInRange("lostTolerance", 0.0, 1.0, "(fraction of the inserted fibers)")
                                                : defaultLostTolerance;
    p.drag = d->getOrDefault<bool>("drag", true);
    p.bonds = d->getOrDefault<bool>("bonds", p.bonds);
    p.contacts = d->getOrDefault<bool>("contacts", false);
    p.walls = d->getOrDefault<bool>("walls", false);
    p.periodic = d->getOrDefault<bool>("periodic", false);
    if (model == FiberModel::rigid && p.bonds)
        d->fail("bonds", "is on, but rigid fibers have no bond forces at all: set it off or use fibers/model elastic");
    if (model == FiberModel::elastic && !p.bonds)
        d->fail("bonds", "is off, but elastic fibers are held together by their bonds: set it on or use fibers/model rigid");
    return p;
}

BondMaterial parseBondMaterial(const Dictionary* d, double& radius, double sphereRadius, BondType& type)
{
    type = BondType::beam;
    BondMaterial m;
    m.youngsModulus = defaultYoungsModulus;
    m.shearModulus = defaultYoungsModulus / (2.0 * (1.0 + defaultPoissonRatio));
    m.tensileStrength = defaultTensileStrength;
    m.shearStrength = 0.5 * defaultTensileStrength;
    radius = sphereRadius;
    if (!d) return m;
    d->requireOnly({"type", "youngsModulus", "shearModulus", "tensileStrength", "shearStrength", "radius"});
    if (d->found("type")) type = d->getChoice("type", {"beam", "truss"}) == "truss" ? BondType::truss : BondType::beam;
    if (d->found("youngsModulus")) {
        m.youngsModulus = d->getInRange("youngsModulus", 1e3, 1e13, "Pa");
        m.shearModulus = m.youngsModulus / (2.0 * (1.0 + defaultPoissonRatio));
    }
    if (d->found("shearModulus")) m.shearModulus = d->getInRange("shearModulus", 1e2, 1e13, "Pa");
    if (d->found("tensileStrength")) m.tensileStrength = d->getNonNegative("tensileStrength");
    if (d->found("shearStrength")) m.shearStrength = d->getNonNegative("shearStrength");
    if (d->found("radius")) radius = d->getInRange("radius", 1e-3 * sphereRadius, 2.0 * sphereRadius, "m");
    return m;
}

FiberLayout parseLayout(const Dictionary& d, FiberParams& f, bool rotationalDrag)
{
    const LayoutShape shape =
        d.getOrDefault<std::string>("layout", "hexagon") == "chain" ? LayoutShape::chain : LayoutShape::hexagon;
    if (d.found("layout")) d.getChoice("layout", {"hexagon", "chain"});
    const bool explicitLayout = d.found("rings") || d.found("ringRadius") || d.found("ringSpacing") ||
                                d.found("sphereDiameter");
    if (explicitLayout == d.found("aspectRatio"))
        d.fail("aspectRatio", explicitLayout
                                  ? "given together with an explicit layout (rings, ringRadius, ringSpacing, "
                                    "sphereDiameter): give one or the other"
                                  : "missing: give the target equivalent aspect ratio, or an explicit layout "
                                    "(rings, ringRadius, ringSpacing, sphereDiameter)");
    if (!explicitLayout) {
        f.targetAspectRatio = d.getInRange("aspectRatio", 1.01, 1000.0, "");
        f.diameter = d.found("diameter") ? d.getInRange("diameter", 1e-9, 1.0, "m") : defaultFiberDiameter;
        try {
            return layoutForAspectRatio(shape, f.targetAspectRatio, f.diameter, rotationalDrag);
        } catch (const std::invalid_argument& e) {
            d.fail("aspectRatio", "value " + formatNumber(f.targetAspectRatio) + ": " + e.what());
        }
    }
    if (d.found("diameter")) d.fail("diameter", "only used with aspectRatio (an explicit layout sets sphereDiameter)");
    FiberLayout l;
    l.shape = shape;
    l.rotationalDrag = rotationalDrag;
    l.rings = d.get<int>("rings");
    if (l.rings < 2 || l.rings > 100000) d.fail("rings", "value " + std::to_string(l.rings) + ": expected 2 to 100000 rings");
    l.sphereDiameter = d.getInRange("sphereDiameter", 1e-9, 1.0, "m");
    l.ringSpacing = d.getInRange("ringSpacing", 1e-3 * l.sphereDiameter, 10.0 * l.sphereDiameter, "m");
    if (shape == LayoutShape::hexagon)
        l.ringRadius = d.getInRange("ringRadius", 1e-3 * l.sphereDiameter, 10.0 * l.sphereDiameter, "m");
    else if (d.found("ringRadius"))
        d.fail("ringRadius", "a chain has no rings of spheres: remove ringRadius or use layout hexagon");
    if (equivalentAspectRatio(l) <= 1.0 + 1e-12)
        d.fail("rings", "this layout never tumbles (equivalent aspect ratio 1): a chain needs rotationalDrag on");
    f.diameter = l.envelopeDiameter();
    return l;
}

std::vector<FiberPlacement> parsePlacements(const Dictionary& d, bool inertia)
{
    auto direction = [](const Dictionary& dict) {
        const Eigen::Vector3d p = dict.get<Eigen::Vector3d>("direction");
        if (!(p.norm() > 0.0)) dict.fail("direction", "is the zero vector: expected a direction (x y z)");
        return Eigen::Vector3d(p.normalized());
    };
    std::vector<FiberPlacement> out;
    if (const Dictionary* list = d.findDict("placement")) {
        for (const char* name : {"direction", "centre"})
            if (d.found(name)) d.fail(name, "given together with fibers/placement: put it inside a placement entry");
        for (const Dictionary::Entry& e : list->entries()) {
            if (!e.isDict()) list->fail(e.keyword, "expected a sub-dictionary { centre (x y z); direction (x y z); }");
            e.dict->requireOnly({"centre", "direction", "velocity"});
            if (e.dict->found("velocity") && !inertia)
                e.dict->fail("velocity", "an initial velocity needs fibers/inertia on (inertialess fibers move with "
                                         "the force balance)");
            out.push_back({e.keyword, e.dict->getOrDefault<Eigen::Vector3d>("centre", Eigen::Vector3d::Zero()),
                           direction(*e.dict), e.dict->getOrDefault<Eigen::Vector3d>("velocity", Eigen::Vector3d::Zero())});
        }
        if (out.empty()) d.fail("placement", "is empty: expected at least one fiber");
        return out;
    }
    out.push_back({"fiber0", d.getOrDefault<Eigen::Vector3d>("centre", Eigen::Vector3d::Zero()), direction(d),
                   Eigen::Vector3d::Zero()});
    return out;
}

FiberParams parseFibers(const Dictionary& d)
{
    d.requireOnly({"model", "layout", "aspectRatio", "diameter", "rings", "ringRadius", "ringSpacing",
                   "sphereDiameter", "rotationalDrag", "density", "inertia", "direction", "centre", "placement",
                   "bonds", "bentTolerance", "volumeFraction", "seed", "count", "seeding", "inflow", "region"});
    FiberParams f;
    f.model = d.getChoice("model", {"rigid", "elastic"}) == "rigid" ? FiberModel::rigid : FiberModel::elastic;
    f.inertia = d.getOrDefault<bool>("inertia", false);
    const bool rotationalDrag = d.getOrDefault<bool>("rotationalDrag", true);
    if (f.model == FiberModel::elastic && !f.inertia && !rotationalDrag)
        d.fail("rotationalDrag", "is off, but the spheres of an inertialess elastic fiber need a rotational "
                                 "resistance (their spin would be undetermined): set it on, or inertia on");
    f.layout = parseLayout(d, f, rotationalDrag);
    f.density = d.found("density") ? d.getInRange("density", 1e-3, 1e12, "kg/m3") : defaultFiberDensity;
    const Dictionary* bonds = d.findDict("bonds");
    if (d.found("bonds") && !bonds) d.fail("bonds", "expected a sub-dictionary { youngsModulus ...; }");
    if (bonds && f.model == FiberModel::rigid) d.fail("bonds", "rigid fibers have no bonds: remove fibers/bonds or use model elastic");
    f.bondMaterial = parseBondMaterial(bonds, f.bondRadius, 0.5 * f.layout.sphereDiameter, f.bondType);
    if (f.bondType == BondType::truss && f.layout.shape != LayoutShape::hexagon)
        bonds->fail("type", "truss needs layout hexagon (a chain of central springs has no bending stiffness)");
    f.bentTolerance = d.found("bentTolerance") ? d.getInRange("bentTolerance", 0.0, 1.0, "") : defaultBentTolerance;
    if (d.found("volumeFraction") || d.found("count")) {
        for (const char* name : {"placement", "direction", "centre"})
            if (d.found(name))
                d.fail(name, std::string("given together with fibers/") + (d.found("count") ? "count" : "volumeFraction") +
                                 " (seeding): give one or the other");
        if (d.found("volumeFraction") && d.found("count"))
            d.fail("count", "given together with fibers/volumeFraction: give one or the other");
        SeedingParams& sp = f.seeding;
        if (d.found("volumeFraction")) sp.volumeFraction = d.getInRange("volumeFraction", 1e-9, 0.6, "(fiber volume fraction)");
        if (d.found("count")) sp.count = static_cast<long>(d.getInRange("count", 1.0, 1e8, "fibers"));
        sp.seed = d.found("seed") ? static_cast<unsigned long>(d.getInRange("seed", 0, 4294967295.0, "")) : 1ul;
        if (d.found("seeding"))
            sp.mode = d.getChoice("seeding", {"random", "aligned"}) == "random" ? SeedingMode::random : SeedingMode::aligned;
        sp.inflow = d.getOrDefault<bool>("inflow", false);
        if (sp.inflow && sp.count > 0 && !d.found("volumeFraction"))
            d.fail("inflow", "needs fibers/volumeFraction (the inflow keeps that fraction), not fibers/count");
        if (d.found("region")) {
            const std::vector<double> z = d.get<std::vector<double>>("region");
            if (z.size() != 2 || !(z[1] > z[0])) d.fail("region", "expected (zMin zMax) with zMax > zMin, m");
            sp.hasRegion = true;
            sp.zMin = z[0];
            sp.zMax = z[1];
        }
        return f;
    }
    for (const char* name : {"seed", "seeding", "inflow", "region"})
        if (d.found(name)) d.fail(name, "only used with fibers/volumeFraction or fibers/count (seeding)");
    f.placements = parsePlacements(d, f.inertia);
    return f;
}

TimeScheme parseScheme(const Dictionary& d, const FiberParams& f)
{
    if (f.inertia) {
        if (!d.found("scheme")) return TimeScheme::exponential;
        if (f.model == FiberModel::elastic) d.getChoice("scheme", {"exponential"});
        return d.getChoice("scheme", {"exponential", "exponentialMidpoint"}) == "exponential" ? TimeScheme::exponential
                                                                                                : TimeScheme::exponentialMidpoint;
    }
    if (f.model == FiberModel::rigid) {
        if (!d.found("scheme")) return TimeScheme::rk4;
        const std::string s = d.getChoice("scheme", {"euler", "midpoint", "rk4"});
        return s == "euler" ? TimeScheme::euler : s == "midpoint" ? TimeScheme::midpoint : TimeScheme::rk4;
    }
    if (!d.found("scheme")) return TimeScheme::bdf2;
    const std::string s = d.getChoice("scheme", {"euler", "implicitEuler", "bdf2"});
    return s == "euler" ? TimeScheme::euler : s == "implicitEuler" ? TimeScheme::implicitEuler : TimeScheme::bdf2;
}

TimeParams parseTime(const Dictionary& d, const FiberParams& f)
{
    d.requireOnly({"endTime", "writeInterval", "deltaT", "scheme", "maxStrainPerStep", "maxCourant", "safety", "maxSteps"});
    TimeParams t;
    t.endTime = d.getPositive("endTime");
    t.writeInterval = d.getPositive("writeInterval");
    const Dictionary::Entry& dt = d.entry("deltaT");
    if (!dt.isDict() && dt.tokens.size() == 1 && dt.tokens[0].kind == foam::Token::Kind::Word) {
        if (dt.tokens[0].text != "auto")
            d.fail("deltaT", "unknown value '" + dt.tokens[0].text + "': expected a time step in s or auto");
        t.deltaT = 0.0;
    } else {
        t.deltaT = d.getPositive("deltaT");
    }
    t.scheme = parseScheme(d, f);
    t.maxStrainPerStep = d.found("maxStrainPerStep") ? d.getInRange("maxStrainPerStep", 1e-9, 1.0, "")
                                                     : defaultMaxStrainPerStep;
    t.maxCourant = d.found("maxCourant") ? d.getInRange("maxCourant", 1e-6, 1.0, "(cells per step)") : defaultMaxCourant;
    t.safety = d.found("safety") ? d.getInRange("safety", 1e-6, 1.0, "") : defaultSafety;
    t.maxSteps = d.found("maxSteps") ? d.getInRange("maxSteps", 1.0, 1e15, "") : defaultMaxSteps;
    return t;
}

ContactMaterial parseMaterial(const Dictionary* d, const ContactMaterial& defaults)
{
    ContactMaterial m = defaults;
    if (!d) return m;
    if (d->found("youngsModulus")) m.youngsModulus = d->getInRange("youngsModulus", 1e3, 1e13, "Pa");
    if (d->found("poissonRatio")) m.poissonRatio = d->getInRange("poissonRatio", -0.99, 0.5, "");
    if (d->found("restitution")) m.restitution = d->getInRange("restitution", 1e-6, 1.0, "");
    if (d->found("friction")) m.friction = d->getInRange("friction", 0.0, 100.0, "");
    if (d->found("rollingFriction")) m.rollingFriction = d->getInRange("rollingFriction", 0.0, 100.0, "");
    return m;
}

ContactSettings parseContacts(const Dictionary* d)
{
    ContactSettings c;
    c.fiber = {defaultContactModulus, defaultContactPoisson, defaultRestitution, defaultFriction, 0.0};
    c.maxOverlap = defaultMaxOverlap;
    c.skin = defaultSkin;
    c.sortInterval = defaultSortInterval;
    c.tolerance = defaultHardTolerance;
    c.maxIterations = defaultHardIterations;
    if (d) {
        if (d->found("model")) {
            const std::string model = d->getChoice("model", {"hertzMindlin", "hard"});
            c.model = model == "hard" ? ContactModel::hard : ContactModel::hertzMindlin;
        }
        d->requireOnly({"model", "youngsModulus", "poissonRatio", "restitution", "friction", "rollingFriction",
                        "maxOverlap", "skin", "sortInterval", "wall", "tolerance", "maxIterations", "frictionCone"});
        // Entries of the other law are refused rather than ignored (a modulus that does nothing misleads).
        const bool hard = c.model == ContactModel::hard;
        static const std::vector<std::string> softOnly{"youngsModulus", "poissonRatio", "restitution"};
        static const std::vector<std::string> hardOnly{"tolerance", "maxIterations", "frictionCone"};
        for (const std::string& name : hard ? softOnly : hardOnly)
            if (d->found(name))
                d->fail(name, std::string("is not used by contacts/model ") + (hard ? "hard" : "hertzMindlin") +
                                  (hard ? " (rigid constraints have no stiffness or damping)"
                                        : " (set contacts/model hard for constraint contacts)"));
        c.fiber = parseMaterial(d, c.fiber);
        if (d->found("maxOverlap"))
            c.maxOverlap = d->getInRange("maxOverlap", 1e-6, 0.5, "(fraction of the sphere diameter)");
        if (c.model == ContactModel::hard) c.skin = defaultHardSkin;
        if (d->found("skin")) c.skin = d->getInRange("skin", 0.01, 2.0, "(fraction of the sphere diameter)");
        if (d->found("sortInterval")) {
            const double n = d->get<double>("sortInterval");
            if (!(n >= 0.0 && n <= 1e9 && n == std::floor(n)))
                d->fail("sortInterval", "value " + formatNumber(n) +
                                            " is not a whole number of steps from 0 to 1e9 (steps between spatial sorts; 0: never)");
            c.sortInterval = static_cast<int>(n);
        }
        if (d->found("tolerance")) {
            c.tolerance = d->get<double>("tolerance");
            if (!(c.tolerance > 0.0 && c.tolerance < 0.5))
                d->fail("tolerance", "value " + formatNumber(c.tolerance) +
                                         " is out of range: expected more than 0 and less than 0.5 (allowed penetration, "
                                         "fraction of the sphere diameter)");
        }
        if (d->found("maxIterations")) {
            const double n = d->get<double>("maxIterations");
            if (!(n >= 1.0 && n <= 1e8 && n == std::floor(n)))
                d->fail("maxIterations", "value " + formatNumber(n) + " is out of range: expected a whole number from 1 to 1e8");
            c.maxIterations = static_cast<int>(n);
        }
        if (d->found("frictionCone"))
            c.cone = d->getChoice("frictionCone", {"exact", "convex"}) == "convex" ? FrictionCone::convex : FrictionCone::exact;
        if (hard && c.tolerance * 10.0 > c.maxOverlap && !d->found("maxOverlap")) c.maxOverlap = std::min(0.5, 10.0 * c.tolerance);
        if (hard && c.maxOverlap <= c.tolerance)
            d->fail("maxOverlap", "value " + formatNumber(c.maxOverlap) + " must exceed contacts/tolerance " +
                                      formatNumber(c.tolerance) + " (it stops the run; the solver allows the tolerance)");
    }
    const Dictionary* wall = d ? d->findDict("wall") : nullptr;
    if (d && d->found("wall") && !wall) d->fail("wall", "expected a sub-dictionary { friction ...; }");
    if (wall) {
        if (c.model == ContactModel::hard) wall->requireOnly({"friction", "rollingFriction"});
        else wall->requireOnly({"youngsModulus", "poissonRatio", "restitution", "friction", "rollingFriction"});
    }
    c.wall = parseMaterial(wall, c.fiber);
    return c;
}

InteractionParams parseInteractions(const Dictionary& scene, const SceneParams& s)
{
    InteractionParams p;
    p.cutoff = defaultLubricationCutoff;
    p.minGap = defaultLubricationMinGap;
    if (!scene.found("interactions")) return p;
    if (!scene.isDict("interactions")) scene.fail("interactions", "expected a sub-dictionary { lubrication on; ... }");
    const Dictionary& d = scene.subDict("interactions");
    d.requireOnly({"lubrication", "cutoff", "minGap"});
    p.lubrication = d.getOrDefault<bool>("lubrication", false);
    if (d.found("cutoff")) p.cutoff = d.getInRange("cutoff", 1e-3, 2.0, "(fraction of the sphere diameter)");
    if (d.found("minGap")) p.minGap = d.getInRange("minGap", 1e-6, 1.0, "(fraction of the sphere diameter)");
    if (!p.lubrication) return p;
    if (!s.physics.contacts || s.contacts.model != ContactModel::hard)
        d.fail("lubrication", "needs physics/contacts on and contacts/model hard (the squeeze film is solved implicitly "
                              "with the contact constraints)");
    if (p.cutoff > s.contacts.skin)
        d.fail("cutoff", "value " + formatNumber(p.cutoff) + " exceeds contacts/skin " + formatNumber(s.contacts.skin) +
                             ": the lubricated pairs come from the contact candidates within the skin");
    if (p.minGap >= p.cutoff)
        d.fail("minGap", "value " + formatNumber(p.minGap) + " must be below interactions/cutoff " + formatNumber(p.cutoff));
    return p;
}

Domain parseDomain(const Dictionary* d, const PhysicsSwitches& p)
{
    Domain dom;
    dom.periodic = p.periodic;
    dom.walls = p.walls;
    if (!d) return dom;
    d->requireOnly({"min", "max"});
    dom.box = true;
    dom.lo = d->get<Eigen::Vector3d>("min");
    dom.hi = d->get<Eigen::Vector3d>("max");
    for (int a = 0; a < 3; ++a)
        if (!(dom.hi[a] > dom.lo[a])) d->fail("max", "expected max > min in every component (the box corners, m)");
    return dom;
}

// Consistency of the suspension entries (contacts, walls, periodic images, seeding) with the rest.
void checkSuspension(const Dictionary& d, const SceneParams& s)
{
    const PhysicsSwitches& p = s.physics;
    const FiberLayout& l = s.fibers.layout;
    const Dictionary* physics = d.findDict("physics");
    if (d.found("contacts") && !p.contacts && !p.walls)
        d.fail("contacts", "only used when physics/contacts or physics/walls is on");
    const bool foam = s.flow.foam() != nullptr;
    const Dictionary& fibers = d.subDict("fibers");
    if (p.periodic && !std::holds_alternative<SimpleShear>(s.flow.field))
        physics->fail("periodic", "is on, but periodic images need flow/type simpleShear (the shear cell)");
    if (p.walls && !foam && !std::holds_alternative<SimpleShear>(s.flow.field))
        physics->fail("walls", "is on, but walls are the moving planes of flow/type simpleShear (the shear cell) or the "
                               "wall patch of flow/type foam");
    if (!foam)
        for (const char* name : {"inflow", "region"})
            if (fibers.found(name)) fibers.fail(name, "only used with flow/type foam (the nozzle)");
    if (!foam && physics && physics->found("lostTolerance"))
        physics->fail("lostTolerance", "only used with flow/type foam (spheres leaving the mesh)");
    const bool needsBox = !foam && (p.periodic || p.walls || s.fibers.seeding.seeded());
    if (needsBox && !s.domain.box) {
        const std::string what = p.periodic ? "physics/periodic" : p.walls ? "physics/walls" : "fibers seeding";
        d.fail("domain", "missing: " + what + " needs the box domain { min (x y z); max (x y z); } (m)");
    }
    if (!needsBox && d.found("domain"))
        d.fail("domain", foam ? "not used with flow/type foam (the mesh is the domain)"
                              : "only used with physics/periodic, physics/walls or seeded fibers");
    if (!s.domain.box) return;
    const Dictionary& box = d.subDict("domain");
    const Eigen::Vector3d size = s.domain.size();
    // Minimum images are unique and a fiber never meets its own image when each periodic length exceeds
    // a fiber length plus two contact cutoffs.
    const double cutoff = l.sphereDiameter * (1.0 + s.contacts.skin);
    for (int a = 0; a < 2 && p.periodic; ++a)
        if (size[a] <= l.length() + 2.0 * cutoff)
            box.fail("max", std::string("periodic length along ") + "xy"[a] + " is " + formatNumber(size[a]) +
                                " m: expected more than a fiber length plus two contact cutoffs (" +
                                formatNumber(l.length() + 2.0 * cutoff) + " m)");
    if (p.walls && size.z() <= l.envelopeDiameter() + l.sphereDiameter)
        box.fail("max", "the walls are " + formatNumber(size.z()) + " m apart: expected more than a fiber diameter "
                        "plus a sphere diameter (" + formatNumber(l.envelopeDiameter() + l.sphereDiameter) + " m)");
}

} // namespace

namespace {

// fluid { mu; rho; viscosity constant | transportModel; }: the drag's viscosity is mu everywhere, or the flow
// case's melt (constant/transportProperties) at each sphere's sampled shear rate.
FluidParams parseFluid(const Dictionary& fluid, const Flow& flow)
{
    fluid.requireOnly({"mu", "rho", "viscosity"});
    FluidParams p;
    p.rho = fluid.getInRange("rho", 0.0, 1e5, "kg/m3");
    const bool local = fluid.found("viscosity") && fluid.getChoice("viscosity", {"constant", "transportModel"}) == "transportModel";
    if (!local) {
        p.mu = fluid.getInRange("mu", 1e-6, 1e9, "Pa s");
        return p;
    }
    const FoamField* foam = flow.foam();
    if (!foam) fluid.fail("viscosity", "transportModel takes the viscosity from the flow case, but flow/type is not foam: "
                                       "expected constant (with fluid/mu)");
    if (fluid.found("mu"))
        fluid.fail("mu", "is given, but fluid/viscosity transportModel takes the viscosity from " +
                             (foam->settings().caseDir / "constant" / "transportProperties").string() + ": remove mu");
    p.melt = foam::readMeltViscosity(foam->settings().caseDir / "constant" / "transportProperties");
    p.mu = p.melt->mu0;
    return p;
}

} // namespace

SceneParams parseScene(const Dictionary& d)
{
    d.requireOnly({"flow", "fluid", "fibers", "time", "physics", "contacts", "domain", "checkpoint", "interactions"});
    SceneParams s;
    s.file = d.file();
    s.flow = parseFlow(d.subDict("flow"));
    s.fibers = parseFibers(d.subDict("fibers"));
    if (d.found("physics") && !d.isDict("physics")) d.fail("physics", "expected a sub-dictionary { drag on; ... }");
    s.physics = parsePhysics(d.findDict("physics"), s.fibers.model);
    s.fluid = parseFluid(d.subDict("fluid"), s.flow);
    s.time = parseTime(d.subDict("time"), s.fibers);
    if (d.found("contacts") && !d.isDict("contacts")) d.fail("contacts", "expected a sub-dictionary { friction ...; }");
    s.contacts = parseContacts(d.findDict("contacts"));
    s.interactions = parseInteractions(d, s);
    if (s.contacts.model == ContactModel::hard && (s.physics.contacts || s.physics.walls)) {
        const Dictionary& c = d.subDict("contacts");
        if (s.fibers.model != FiberModel::rigid)
            c.fail("model", "hard contacts need the mobility of rigid fibers, but fibers/model is " + toString(s.fibers.model) +
                                ": use contacts/model hertzMindlin for elastic fibers");
        if (s.fibers.inertia)
            c.fail("model", "hard contacts are constraints on inertialess fibers, but fibers/inertia is on: use "
                            "contacts/model hertzMindlin for inertial fibers");
    }
    if (d.found("domain") && !d.isDict("domain")) d.fail("domain", "expected a sub-dictionary { min (..); max (..); }");
    s.domain = parseDomain(d.findDict("domain"), s.physics);
    if (s.flow.foam()) s.domain.walls = false; // the walls are the mesh's
    checkSuspension(d, s);
    if (d.found("checkpoint") && !d.isDict("checkpoint"))
        d.fail("checkpoint", "expected a sub-dictionary { interval ...; wallInterval ...; }");
    if (const Dictionary* c = d.findDict("checkpoint")) {
        c->requireOnly({"interval", "wallInterval"});
        if (c->found("interval")) s.checkpoint.interval = c->getNonNegative("interval");
        if (c->found("wallInterval")) s.checkpoint.wallInterval = c->getNonNegative("wallInterval");
    }
    if (s.fibers.bondType == BondType::truss && s.time.scheme != TimeScheme::euler &&
        s.time.scheme != TimeScheme::exponential)
        d.subDict("fibers").subDict("bonds").fail(
            "type", "truss bonds are implemented for the explicit schemes (time/scheme euler or exponential), not " +
                        toString(s.time.scheme));
    if (!s.physics.drag && !s.fibers.inertia)
        d.subDict("physics").fail("drag", "is off, but inertialess fibers move only by drag: set it on or "
                                          "fibers/inertia on");
    return s;
}

SceneParams readScene(const std::filesystem::path& caseDir)
{
    const std::filesystem::path file = caseDir / "constant" / "fiberCloudProperties";
    if (!std::filesystem::is_directory(caseDir))
        throw InputError("case directory '" + caseDir.string() + "' does not exist");
    return parseScene(Dictionary::read(file));
}

std::string toString(FiberModel m) { return m == FiberModel::rigid ? "rigid" : "elastic"; }

std::string toString(BondType t) { return t == BondType::beam ? "beam" : "truss"; }

std::string toString(SeedingMode m) { return m == SeedingMode::random ? "random" : "aligned"; }

std::string toString(ContactModel m) { return m == ContactModel::hard ? "hard" : "hertzMindlin"; }

std::string toString(TimeScheme s)
{
    switch (s) {
    case TimeScheme::euler: return "euler";
    case TimeScheme::midpoint: return "midpoint";
    case TimeScheme::rk4: return "rk4";
    case TimeScheme::implicitEuler: return "implicitEuler";
    case TimeScheme::bdf2: return "bdf2";
    case TimeScheme::exponential: return "exponential";
    case TimeScheme::exponentialMidpoint: return "exponentialMidpoint";
    }
    return "?";
}

std::string effectiveSceneText(const SceneParams& s)
{
    auto onOff = [](bool b) { return b ? "on" : "off"; };
    DictWriter w("fiberCloudProperties", "constant");
    w.comment("effective scene: every entry with its default filled in (written by fiberDEM)");
    w.beginDict("flow");
    if (const auto* sh = std::get_if<SimpleShear>(&s.flow.field)) {
        w.entry("type", "simpleShear").entry("shearRate", sh->shearRate);
    } else if (const FoamField* foam = s.flow.foam()) {
        w.entry("type", "foam").entry("case", "\"" + foam->settings().caseEntry + "\"");
        w.entry("time", foam->timeName()).entry("scheme", mesh::schemeName(foam->settings().scheme));
    } else {
        w.entry("type", "uniaxialExtension").entry("extensionRate", std::get<UniaxialExtension>(s.flow.field).extensionRate);
    }
    w.entry("rampTime", s.flow.rampTime).endDict();
    w.beginDict("fluid");
    if (s.fluid.melt) w.entry("viscosity", "transportModel").comment(s.fluid.melt->describe());
    else w.entry("viscosity", "constant").entry("mu", s.fluid.mu);
    w.entry("rho", s.fluid.rho).endDict();
    const FiberParams& f = s.fibers;
    w.beginDict("fibers").entry("model", toString(f.model)).entry("layout", toString(f.layout.shape));
    w.entry("rings", double(f.layout.rings));
    if (f.layout.shape == LayoutShape::hexagon) w.entry("ringRadius", f.layout.ringRadius);
    w.entry("ringSpacing", f.layout.ringSpacing).entry("sphereDiameter", f.layout.sphereDiameter);
    w.entry("rotationalDrag", onOff(f.layout.rotationalDrag)).entry("density", f.density);
    w.entry("inertia", onOff(f.inertia)).entry("bentTolerance", f.bentTolerance);
    if (f.model == FiberModel::elastic) {
        w.beginDict("bonds").entry("type", toString(f.bondType)).entry("youngsModulus", f.bondMaterial.youngsModulus);
        w.entry("shearModulus", f.bondMaterial.shearModulus).entry("tensileStrength", f.bondMaterial.tensileStrength);
        w.entry("shearStrength", f.bondMaterial.shearStrength).entry("radius", f.bondRadius).endDict();
    }
    if (f.seeding.seeded()) {
        if (f.seeding.count > 0) w.entry("count", double(f.seeding.count));
        else w.entry("volumeFraction", f.seeding.volumeFraction);
        w.entry("seeding", toString(f.seeding.mode)).entry("seed", double(f.seeding.seed));
        if (s.flow.foam()) {
            w.entry("inflow", onOff(f.seeding.inflow));
            if (f.seeding.hasRegion)
                w.entry("region", "(" + formatNumber(f.seeding.zMin) + " " + formatNumber(f.seeding.zMax) + ")");
        }
    } else {
        w.beginDict("placement");
        for (const FiberPlacement& p : f.placements) {
            w.beginDict(p.name).entry("centre", p.centre).entry("direction", p.direction);
            if (f.inertia) w.entry("velocity", p.velocity);
            w.endDict();
        }
        w.endDict();
    }
    w.endDict();
    w.beginDict("time").entry("endTime", s.time.endTime).entry("writeInterval", s.time.writeInterval);
    w.entry("deltaT", s.time.deltaT > 0.0 ? formatNumber(s.time.deltaT) : std::string("auto"));
    w.entry("scheme", toString(s.time.scheme)).entry("maxStrainPerStep", s.time.maxStrainPerStep);
    if (s.flow.foam()) w.entry("maxCourant", s.time.maxCourant);
    w.entry("safety", s.time.safety).entry("maxSteps", s.time.maxSteps).endDict();
    w.beginDict("physics").entry("drag", onOff(s.physics.drag)).entry("bonds", onOff(s.physics.bonds));
    w.entry("contacts", onOff(s.physics.contacts)).entry("walls", onOff(s.physics.walls));
    w.entry("periodic", onOff(s.physics.periodic));
    if (s.flow.foam()) w.entry("lostTolerance", s.physics.lostTolerance);
    w.endDict();
    if (s.physics.contacts || s.physics.walls) {
        const bool hard = s.contacts.model == ContactModel::hard;
        auto material = [&](const ContactMaterial& m) {
            if (!hard) {
                w.entry("youngsModulus", m.youngsModulus).entry("poissonRatio", m.poissonRatio);
                w.entry("restitution", m.restitution);
            }
            w.entry("friction", m.friction).entry("rollingFriction", m.rollingFriction);
        };
        w.beginDict("contacts").entry("model", toString(s.contacts.model));
        material(s.contacts.fiber);
        w.entry("maxOverlap", s.contacts.maxOverlap).entry("skin", s.contacts.skin)
            .entry("sortInterval", double(s.contacts.sortInterval));
        if (hard) {
            w.entry("tolerance", s.contacts.tolerance).entry("maxIterations", double(s.contacts.maxIterations));
            w.entry("frictionCone", s.contacts.cone == FrictionCone::exact ? "exact" : "convex");
        }
        w.beginDict("wall");
        material(s.contacts.wall);
        w.endDict().endDict();
    }
    if (s.interactions.lubrication)
        w.beginDict("interactions").entry("lubrication", "on").entry("cutoff", s.interactions.cutoff)
            .entry("minGap", s.interactions.minGap).endDict();
    if (s.domain.box) w.beginDict("domain").entry("min", s.domain.lo).entry("max", s.domain.hi).endDict();
    w.beginDict("checkpoint").entry("interval", s.checkpoint.interval).entry("wallInterval", s.checkpoint.wallInterval);
    w.endDict();
    return w.str();
}

} // namespace fnz::dem
