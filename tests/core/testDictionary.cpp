// Dictionary parsing and typed look-ups; cross-checked against OpenFOAM's own foamDictionary.
#include "Dictionary.h"
#include "InputError.h"
#include "TestSupport.h"

#include <catch2/catch.hpp>

using fnz::InputError;
using fnz::foam::Dictionary;
using fnz::foam::DictWriter;
using Catch::Contains;

namespace {

const char* scene = R"(
FoamFile { version 2.0; format ascii; class dictionary; object fiberCloudProperties; }
flow
{
    type        simpleShear;
    shearRate   10;        // 1/s
}
fluid { mu 1000; rho [1 -3 0 0 0 0 0] 1200; }
fibers
{
    model       rigid;
    direction   (1 0 0.5);
    rings       8;
    list        3(1 2 3.5);
    flag        on;
    name        "quoted value";
}
time { endTime 1.5; deltaT auto; }
)";

} // namespace

TEST_CASE("dictionary typed look-ups", "[core][dictionary]")
{
    const Dictionary d = Dictionary::parse(scene, "scene");
    CHECK(d.subDict("flow").get<std::string>("type") == "simpleShear");
    CHECK(d.subDict("flow").get<double>("shearRate") == 10.0);
    CHECK(d.subDict("fluid").get<double>("rho") == 1200.0); // dimension set skipped
    const Dictionary& f = d.subDict("fibers");
    CHECK(f.get<Eigen::Vector3d>("direction").isApprox(Eigen::Vector3d(1, 0, 0.5)));
    CHECK(f.get<int>("rings") == 8);
    CHECK(f.get<std::vector<double>>("list") == std::vector<double>{1, 2, 3.5});
    CHECK(f.get<bool>("flag"));
    CHECK(f.get<std::string>("name") == "quoted value");
    CHECK(f.getOrDefault<double>("absent", 7.0) == 7.0);
    CHECK(d.subDict("time").get<std::string>("deltaT") == "auto");
    CHECK(d.isDict("FoamFile"));
}

TEST_CASE("dictionary errors name file, line, entry and expectation", "[core][dictionary]")
{
    const Dictionary d = Dictionary::parse(scene, "case/constant/fiberCloudProperties");
    const Dictionary& f = d.subDict("fibers");
    CHECK_THROWS_WITH(f.get<double>("model"),
                      Contains("case/constant/fiberCloudProperties:11") && Contains("fibers/model") &&
                          Contains("expected a single number"));
    CHECK_THROWS_WITH(f.get<int>("direction"), Contains("expected an integer"));
    CHECK_THROWS_WITH(f.get<Eigen::Vector3d>("rings"), Contains("expected a vector (x y z)"));
    CHECK_THROWS_WITH(d.subDict("flow").get<double>("extensionRate"), Contains("missing entry 'flow/extensionRate'"));
    CHECK_THROWS_WITH(d.subDict("time").getPositive("endTime") * 0 + d.subDict("fluid").getInRange("mu", 1, 10, "Pa s"),
                      Contains("fluid/mu") && Contains("1000 Pa s is out of range: expected 1 to 10 Pa s"));
    CHECK_THROWS_WITH(d.subDict("flow").getChoice("type", {"uniaxialExtension", "foam"}),
                      Contains("unknown value 'simpleShear': expected one of uniaxialExtension, foam"));
    CHECK_THROWS_WITH(d.subDict("flow").requireOnly({"type"}), Contains("unknown entry 'flow/shearRate'"));
    CHECK_NOTHROW(d.subDict("flow").requireOnly({"type", "shearRate"}));
    CHECK_THROWS_WITH(d.subDict("flow").get<bool>("type"), Contains("expected on/off"));
    CHECK_THROWS_WITH(d.subDict("flow").subDict("type"), Contains("expected a sub-dictionary"));
}

TEST_CASE("dictionary syntax errors are reported with their line", "[core][dictionary]")
{
    CHECK_THROWS_WITH(Dictionary::parse("a 1;\nb { c 2;\n", "f"), Contains("f:3") && Contains("missing '}'"));
    CHECK_THROWS_WITH(Dictionary::parse("a 1\n", "f"), Contains("not terminated by ';'"));
    CHECK_THROWS_WITH(Dictionary::parse("a (1 2;\n", "f"), Contains("not terminated"));
    CHECK_THROWS_WITH(Dictionary::parse("a 1; }\n", "f"), Contains("unmatched '}'"));
    CHECK_THROWS_WITH(Dictionary::parse("x $nothing;", "f"), Contains("undefined variable '$nothing'"));
    CHECK_THROWS_WITH(Dictionary::parse("x 1.2.3;", "f").get<double>("x"), Contains("expected a single number, found '1.2.3'"));
    // Deep nesting is refused before it can exhaust the stack.
    std::string deep;
    for (int i = 0; i < 100000; ++i) deep += "a {";
    CHECK_THROWS_WITH(Dictionary::parse(deep, "f"), Contains("nested deeper than 64"));
}

TEST_CASE("code-executing directives are refused, never run", "[core][dictionary]")
{
    const char* code = "x #codeStream { code #{ system(\"touch /tmp/fnz-pwned\"); #}; };";
    CHECK_THROWS_WITH(Dictionary::parse(code, "f"), Contains("'#codeStream' refused") && Contains("execute"));
    CHECK_THROWS_WITH(Dictionary::parse("#calc \"1+1\";", "f"), Contains("'#calc' refused"));
    CHECK_THROWS_WITH(Dictionary::parse("a #eval{ 1+1 };", "f"), Contains("'#eval' refused"));
    CHECK_THROWS_WITH(Dictionary::parse("#includeEtc \"caseDicts/x\"", "f"), Contains("not supported"));
}

TEST_CASE("variables expand through enclosing scopes and #include reads relative files", "[core][dictionary]")
{
    fnz::test::TempDir dir("dict");
    fnz::test::writeText(dir / "included", "fromInclude 3; sub { deep 4; }\n");
    fnz::test::writeText(dir / "main", "r 0.5; inner { d $r; v ($r 1 2); }\n#include \"included\"\nsub { more 5; }\n"
                                       "copy { $sub; }\n#includeIfPresent \"absent\"\n");
    const Dictionary d = Dictionary::read(dir / "main");
    CHECK(d.subDict("inner").get<double>("d") == 0.5);
    CHECK(d.subDict("inner").get<Eigen::Vector3d>("v").isApprox(Eigen::Vector3d(0.5, 1, 2)));
    CHECK(d.get<int>("fromInclude") == 3);
    CHECK(d.subDict("sub").get<int>("deep") == 4); // dictionaries merge
    CHECK(d.subDict("sub").get<int>("more") == 5);
    CHECK(d.subDict("copy").get<int>("deep") == 4);
    fnz::test::writeText(dir / "loop", "#include \"loop\"\n");
    CHECK_THROWS_WITH(Dictionary::read(dir / "loop"), Contains("nested more than"));
    CHECK_THROWS_WITH(Dictionary::read(dir / "nothere"), Contains("nothere") && Contains("not found"));
}

TEST_CASE("an #include of a path that cannot be looked up is refused naming the line and the path", "[core][dictionary]")
{
    // Found by the libFuzzer scene harness: a file name longer than NAME_MAX (255 bytes on Linux) made
    // std::filesystem throw filesystem_error out of the parser instead of an InputError.
    fnz::test::TempDir dir("dict-include-long");
    const std::string name(300, 'x');
    for (const char* directive : {"#include", "#includeIfPresent"}) {
        INFO(directive);
        fnz::test::writeText(dir / "main", "a 1;\n" + std::string(directive) + " \"" + name + "\"\n");
        CHECK_THROWS_WITH(Dictionary::read(dir / "main"), Contains((dir / "main").string() + ":2: " + directive + ": ") &&
                                                            Contains((dir / name).string()) &&
                                                            Contains("cannot look up the file: File name too long"));
    }
    CHECK_THROWS_AS(Dictionary::read(dir / name), fnz::InputError);
    CHECK_THROWS_WITH(Dictionary::read(dir / name), Contains((dir / name).string() + ": cannot look up the file"));
    // A name that fits NAME_MAX with its ".gz" (252 + 3 bytes) is merely missing.
    fnz::test::writeText(dir / "main", "a 1;\n#include \"" + std::string(252, 'x') + "\"\n");
    CHECK_THROWS_WITH(Dictionary::read(dir / "main"), Contains(":2: #include: file '") && Contains("' not found"));
}

TEST_CASE("written dictionaries read back, by us and by OpenFOAM's foamDictionary", "[core][dictionary][openfoam]")
{
    DictWriter w("testDict", "constant");
    w.beginDict("flow").entry("type", "simpleShear").entry("shearRate", 0.1 + 0.2).endDict();
    w.entry("direction", Eigen::Vector3d(1.0 / 3.0, -2e-300, 7));
    fnz::test::TempDir dir("dictw");
    fnz::test::writeText(dir / "testDict", w.str());

    const Dictionary d = Dictionary::read(dir / "testDict");
    CHECK(d.subDict("flow").get<double>("shearRate") == 0.1 + 0.2); // exact round trip
    CHECK(d.get<Eigen::Vector3d>("direction") == Eigen::Vector3d(1.0 / 3.0, -2e-300, 7));

    const auto probe = fnz::test::run("command -v foamDictionary");
    if (probe.status != 0) {
        WARN("foamDictionary not installed: OpenFOAM cross-check skipped");
        return;
    }
    const auto r = fnz::test::run("foamDictionary -entry flow/type -value " + (dir / "testDict").string());
    REQUIRE(r.status == 0);
    CHECK(r.output.find("simpleShear") != std::string::npos);
    const auto s = fnz::test::run("foamDictionary -entry flow/shearRate -set 25 " + (dir / "testDict").string());
    REQUIRE(s.status == 0);
    CHECK(Dictionary::read(dir / "testDict").subDict("flow").get<double>("shearRate") == 25.0);
}
