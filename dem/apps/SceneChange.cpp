#include "SceneChange.h"

#include "Dictionary.h"

#include <map>

namespace fnz::dem {

namespace {

// Entry path -> its tokens as text, sub-dictionaries flattened ("contacts/wall/friction").
void flatten(const foam::Dictionary& d, const std::string& prefix, std::map<std::string, std::string>& out)
{
    for (const foam::Dictionary::Entry& e : d.entries()) {
        const std::string path = prefix.empty() ? e.keyword : prefix + "/" + e.keyword;
        if (e.isDict()) {
            flatten(*e.dict, path, out);
            continue;
        }
        std::string value;
        for (const foam::Value& v : e.tokens) value += (value.empty() || v.isPunct(')') ? "" : " ") + v.text;
        out[path] = value;
    }
}

std::map<std::string, std::string> entries(const std::string& text, const std::string& name)
{
    std::map<std::string, std::string> out;
    flatten(foam::Dictionary::parse(text, name), "", out);
    std::erase_if(out, [](const auto& e) { return e.first.rfind("FoamFile/", 0) == 0; });
    return out;
}

bool isExtent(const std::string& e)
{
    // contacts/sortInterval sets the order of the spheres in memory, not the physics: a run continued with
    // another one differs from the uninterrupted run by round-off only.
    return e == "time/endTime" || e == "time/writeInterval" || e == "time/maxSteps" || e == "contacts/sortInterval" ||
           e.rfind("checkpoint/", 0) == 0;
}

bool isStep(const std::string& e)
{
    return e == "time/deltaT" || e == "time/maxStrainPerStep" || e == "time/maxCourant" || e == "time/safety";
}

} // namespace

bool SceneChange::changed(const std::string& entry) const
{
    for (const auto* list : {&physics, &step, &extent})
        for (const EntryChange& c : *list)
            if (c.entry == entry) return true;
    return false;
}

SceneChange compareScenes(const std::string& was, const std::string& now)
{
    const auto a = entries(was, "the checkpoint's scene"), b = entries(now, "the scene");
    SceneChange out;
    auto add = [&](const std::string& entry, const std::string& x, const std::string& y) {
        (isExtent(entry) ? out.extent : isStep(entry) ? out.step : out.physics).push_back({entry, x, y});
    };
    for (const auto& [entry, value] : a) {
        const auto it = b.find(entry);
        if (it == b.end()) add(entry, value, "");
        else if (it->second != value) add(entry, value, it->second);
    }
    for (const auto& [entry, value] : b)
        if (a.count(entry) == 0) add(entry, "", value);
    return out;
}

std::string describe(const std::vector<EntryChange>& changes)
{
    std::string s;
    for (const EntryChange& c : changes) {
        s += s.empty() ? "" : ", ";
        if (c.was.empty()) s += c.entry + " " + c.now + " (new)";
        else if (c.now.empty()) s += c.entry + " removed (was " + c.was + ")";
        else s += c.entry + " " + c.now + " (was " + c.was + ")";
    }
    return s;
}

} // namespace fnz::dem
