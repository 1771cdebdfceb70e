#include "Dictionary.h"

#include "InputError.h"
#include "TextFile.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>

namespace fnz::foam {

namespace fs = std::filesystem;

std::string Value::describe() const
{
    Token t;
    t.kind = kind;
    t.text = text;
    return t.describe();
}

Dictionary::Dictionary(const Dictionary& other)
    : file_(other.file_), scope_(other.scope_), line_(other.line_)
{
    entries_.reserve(other.entries_.size());
    for (const Entry& e : other.entries_) {
        Entry copy;
        copy.keyword = e.keyword;
        copy.line = e.line;
        copy.tokens = e.tokens;
        if (e.dict) copy.dict = std::make_unique<Dictionary>(*e.dict);
        entries_.push_back(std::move(copy));
    }
}

Dictionary& Dictionary::operator=(const Dictionary& other)
{
    if (this != &other) *this = Dictionary(other);
    return *this;
}

// ---------------------------------------------------------------------------------------
// Parser

namespace {

constexpr int maxIncludeDepth = 16;
constexpr int maxNesting = 64;   // sub-dictionary depth; real dictionaries stay below ~10

Value toValue(const Token& t)
{
    Value v;
    v.kind = t.kind;
    v.text = std::string(t.text);
    v.number = t.number;
    v.integer = t.integer;
    v.line = t.line;
    return v;
}

[[noreturn]] void refuseDirective(const Tokenizer& tok, const Token& t)
{
    const std::string d(t.text);
    if (d == "#codeStream" || d == "#calc" || d == "#eval" || d == "#includeFunc" ||
        d == "#includeFuncs")
        tok.fail(t.line, "directive '" + d +
                             "' refused: it would execute or compile code, which fiber-nozzle never "
                             "does with input files (write the value out instead)");
    tok.fail(t.line, "directive '" + d + "' is not supported (supported: #include, #includeIfPresent)");
}

} // namespace

class DictionaryParser {
public:
    // `stopAtBrace`: a top-level '}' ends parsing instead of being an error (parseEntries).
    DictionaryParser(Tokenizer& tok, fs::path dir, int depth, bool stopAtBrace = false)
        : tok_(tok), dir_(std::move(dir)), depth_(depth), stopAtBrace_(stopAtBrace)
    {
    }

    // Parse entries into `dict` until End (top level) or '}' (nested; consumed by caller).
    void parseInto(Dictionary& dict, bool nested)
    {
        for (;;) {
            Token t = tok_.peek();
            if (t.kind == Token::Kind::End) {
                if (nested) tok_.fail(t.line, "unexpected end of file: missing '}' to close '" + dict.scope_ + "'");
                return;
            }
            if (t.isPunct('}')) {
                if (!nested && !stopAtBrace_) tok_.fail(t.line, "unmatched '}'");
                return;
            }
            tok_.next();
            if (t.isPunct(';')) continue; // stray semicolons are harmless
            if (t.kind == Token::Kind::Directive) {
                directive(dict, t);
                continue;
            }
            if (t.kind == Token::Kind::Variable) { // "$otherDict;" merges a dictionary
                const Dictionary::Entry* src = lookupVariable(dict, std::string(t.text), t.line);
                if (!src->isDict()) tok_.fail(t.line, "'$" + std::string(t.text) + "' at dictionary level must name a dictionary");
                // Copy first: the source may be `dict` itself or enclose it, and storing into `dict`
                // would then reallocate the entries being read (found by libFuzzer, scene harness).
                std::vector<Dictionary::Entry> copies;
                for (const Dictionary::Entry& e : src->dict->entries_) copies.push_back(copyEntry(e, dict));
                for (Dictionary::Entry& e : copies) store(dict, std::move(e));
                if (tok_.peek().isPunct(';')) tok_.next();
                continue;
            }
            if (t.kind != Token::Kind::Word && t.kind != Token::Kind::String)
                tok_.fail(t.line, "expected a keyword, found " + t.describe());
            keywordEntry(dict, std::string(t.text), t.line);
        }
    }

private:
    void keywordEntry(Dictionary& dict, std::string keyword, int line)
    {
        Dictionary::Entry e;
        e.keyword = std::move(keyword);
        e.line = line;
        if (tok_.peek().isPunct('{')) {
            tok_.next();
            if (++nesting_ > maxNesting)
                tok_.fail(line, "sub-dictionaries nested deeper than " + std::to_string(maxNesting) + " levels");
            e.dict = std::make_unique<Dictionary>();
            e.dict->file_ = dict.file_;
            e.dict->scope_ = dict.scope_.empty() ? e.keyword : dict.scope_ + "/" + e.keyword;
            e.dict->line_ = line;
            e.dict->parent_ = &dict;
            parseInto(*e.dict, true);
            e.dict->parent_ = nullptr; // $variable look-ups only happen while parsing
            tok_.next();               // the closing '}'
            --nesting_;
            store(dict, std::move(e));
            return;
        }
        int depth = 0;
        for (;;) {
            Token t = tok_.next();
            if (t.kind == Token::Kind::End)
                tok_.fail(line, "entry '" + dict.entryName(e.keyword) + "' is not terminated by ';'");
            if (t.kind == Token::Kind::Directive) refuseDirective(tok_, t);
            if (t.isPunct('(') || t.isPunct('[') || t.isPunct('{')) ++depth;
            if (t.isPunct(')') || t.isPunct(']') || t.isPunct('}')) {
                if (depth == 0) tok_.fail(t.line, "unbalanced " + t.describe() + " in entry '" + dict.entryName(e.keyword) + "'");
                --depth;
            }
            if (t.isPunct(';') && depth == 0) break;
            if (t.kind == Token::Kind::Variable) {
                const Dictionary::Entry* src = lookupVariable(dict, std::string(t.text), t.line);
                if (src->isDict()) tok_.fail(t.line, "'$" + std::string(t.text) + "' names a dictionary, expected a value");
                e.tokens.insert(e.tokens.end(), src->tokens.begin(), src->tokens.end());
                continue;
            }
            e.tokens.push_back(toValue(t));
        }
        store(dict, std::move(e));
    }

    void directive(Dictionary& dict, const Token& t)
    {
        const bool optional = t.text == "#includeIfPresent";
        if (t.text != "#include" && !optional) refuseDirective(tok_, t);
        Token name = tok_.next();
        if (name.kind != Token::Kind::String && name.kind != Token::Kind::Word)
            tok_.fail(t.line, std::string(t.text) + " expects a file name in quotes");
        if (depth_ >= maxIncludeDepth)
            tok_.fail(t.line, "#include nested more than " + std::to_string(maxIncludeDepth) + " levels (recursive include?)");
        fs::path path = dir_ / std::string(name.text);
        std::optional<fs::path> found;
        try {
            found = findFoamFile(path);
        } catch (const InputError& e) {
            tok_.fail(t.line, std::string(t.text) + ": " + e.what()); // the including file and line first
        }
        if (!found) {
            if (optional) return;
            tok_.fail(t.line, "#include: file '" + path.string() + "' not found");
        }
        const std::string text = readFile(*found);
        Tokenizer sub(text, found->string());
        DictionaryParser parser(sub, found->parent_path(), depth_ + 1);
        // Included entries land in the current dictionary, keeping their own file for messages.
        const std::string savedFile = dict.file_;
        dict.file_ = found->string();
        parser.parseInto(dict, false);
        dict.file_ = savedFile;
    }

    Dictionary::Entry copyEntry(const Dictionary::Entry& e, const Dictionary& into)
    {
        Dictionary::Entry c;
        c.keyword = e.keyword;
        c.line = e.line;
        c.tokens = e.tokens;
        if (e.dict) {
            c.dict = std::make_unique<Dictionary>(*e.dict);
            c.dict->scope_ = into.scope_.empty() ? e.keyword : into.scope_ + "/" + e.keyword;
        }
        return c;
    }

    // $name: the nearest enclosing scope that has it; $a/b walks into sub-dictionaries.
    const Dictionary::Entry* lookupVariable(const Dictionary& from, const std::string& name, int line)
    {
        std::vector<std::string> parts;
        std::stringstream ss(name);
        for (std::string p; std::getline(ss, p, '/');) parts.push_back(p);
        if (parts.empty() || parts[0].empty()) tok_.fail(line, "malformed variable '$" + name + "'");
        for (const Dictionary* scope = &from; scope; scope = scope->parent_) {
            const Dictionary::Entry* e = scope->findEntry(parts[0]);
            for (std::size_t i = 1; e && i < parts.size(); ++i)
                e = e->isDict() ? e->dict->findEntry(parts[i]) : nullptr;
            if (e) return e;
        }
        tok_.fail(line, "undefined variable '$" + name + "'");
    }

    // Later entries replace earlier ones; dictionaries merge (OpenFOAM's default input mode).
    void store(Dictionary& dict, Dictionary::Entry e)
    {
        Dictionary::Entry* old = dict.findMutable(e.keyword);
        if (!old) {
            dict.entries_.push_back(std::move(e));
            return;
        }
        if (old->isDict() && e.isDict()) {
            for (Dictionary::Entry& sub : e.dict->entries_) store(*old->dict, std::move(sub));
            return;
        }
        *old = std::move(e);
    }

    Tokenizer& tok_;
    fs::path dir_;
    int depth_;
    bool stopAtBrace_;
    int nesting_ = 0;
};

Dictionary Dictionary::parseEntries(Tokenizer& tok, const std::string& name)
{
    Dictionary d;
    d.file_ = tok.file();
    d.scope_ = name;
    DictionaryParser parser(tok, fs::path(tok.file()).parent_path(), 0, true);
    parser.parseInto(d, false);
    return d;
}

Dictionary Dictionary::parse(std::string_view text, const std::string& file)
{
    Tokenizer tok(text, file);
    Dictionary d;
    d.file_ = file;
    DictionaryParser parser(tok, fs::path(file).parent_path(), 0);
    parser.parseInto(d, false);
    return d;
}

Dictionary Dictionary::read(const fs::path& file)
{
    auto found = findFoamFile(file);
    if (!found) throw InputError(locate(file.string(), 0, "file not found"));
    const std::string text = readFile(*found);
    return parse(text, found->string());
}

// ---------------------------------------------------------------------------------------
// Look-ups

Dictionary::Entry* Dictionary::findMutable(std::string_view key)
{
    for (Entry& e : entries_)
        if (e.keyword == key) return &e;
    return nullptr;
}

const Dictionary::Entry* Dictionary::findEntry(std::string_view key) const
{
    for (const Entry& e : entries_)
        if (e.keyword == key) return &e;
    return nullptr;
}

std::string Dictionary::entryName(std::string_view key) const
{
    return scope_.empty() ? std::string(key) : scope_ + "/" + std::string(key);
}

std::string Dictionary::where(std::string_view key) const
{
    const Entry* e = findEntry(key);
    return locate(file_, e ? e->line : line_, "entry '" + entryName(key) + "'");
}

void Dictionary::fail(std::string_view key, const std::string& message) const
{
    throw InputError(where(key) + ": " + message);
}

bool Dictionary::isDict(std::string_view key) const
{
    const Entry* e = findEntry(key);
    return e && e->isDict();
}

const Dictionary::Entry& Dictionary::entry(std::string_view key) const
{
    const Entry* e = findEntry(key);
    if (!e) {
        const std::string in = scope_.empty() ? "" : " in dictionary '" + scope_ + "'";
        throw InputError(locate(file_, line_, "missing entry '" + entryName(key) + "'" + in));
    }
    return *e;
}

const Dictionary& Dictionary::subDict(std::string_view key) const
{
    const Entry& e = entry(key);
    if (!e.isDict()) fail(key, "expected a sub-dictionary { ... }, found a value");
    return *e.dict;
}

const Dictionary* Dictionary::findDict(std::string_view key) const
{
    const Entry* e = findEntry(key);
    return e && e->isDict() ? e->dict.get() : nullptr;
}

std::vector<std::string> Dictionary::keys() const
{
    std::vector<std::string> k;
    for (const Entry& e : entries_) k.push_back(e.keyword);
    return k;
}

namespace {

// Tokens of a primitive entry with an optional leading dimension set "[...]" removed.
std::vector<Value> stripDimensions(const std::vector<Value>& tokens)
{
    if (tokens.size() < 2 || !tokens[0].isPunct('[')) return tokens;
    auto close = std::find_if(tokens.begin(), tokens.end(), [](const Value& v) { return v.isPunct(']'); });
    if (close == tokens.end()) return tokens;
    return std::vector<Value>(close + 1, tokens.end());
}

std::string describeTokens(const std::vector<Value>& tokens)
{
    if (tokens.empty()) return "nothing";
    std::string s;
    for (std::size_t i = 0; i < tokens.size() && i < 8; ++i) {
        if (i) s += ' ';
        s += tokens[i].kind == Token::Kind::String ? "\"" + tokens[i].text + "\"" : tokens[i].text;
    }
    if (tokens.size() > 8) s += " ...";
    return "'" + s + "'";
}

} // namespace

template <> double Dictionary::get<double>(std::string_view key) const
{
    const Entry& e = entry(key);
    if (e.isDict()) fail(key, "expected a number, found a sub-dictionary");
    std::vector<Value> t = stripDimensions(e.tokens);
    if (t.size() != 1 || t[0].kind != Token::Kind::Number)
        fail(key, "expected a single number, found " + describeTokens(e.tokens));
    if (!std::isfinite(t[0].number)) fail(key, "expected a finite number, found " + t[0].text);
    return t[0].number;
}

template <> long Dictionary::get<long>(std::string_view key) const
{
    const Entry& e = entry(key);
    if (e.isDict() || e.tokens.size() != 1 || e.tokens[0].kind != Token::Kind::Number || !e.tokens[0].integer)
        fail(key, "expected an integer, found " + (e.isDict() ? std::string("a sub-dictionary") : describeTokens(e.tokens)));
    const double x = e.tokens[0].number;
    if (std::abs(x) > 9.0e15) fail(key, "integer " + e.tokens[0].text + " is out of range");
    return static_cast<long>(x);
}

template <> int Dictionary::get<int>(std::string_view key) const
{
    const long x = get<long>(key);
    if (x < -2147483647L || x > 2147483647L) fail(key, "integer out of range for a 32-bit label");
    return static_cast<int>(x);
}

template <> bool Dictionary::get<bool>(std::string_view key) const
{
    const Entry& e = entry(key);
    if (!e.isDict() && e.tokens.size() == 1 && e.tokens[0].kind == Token::Kind::Word) {
        const std::string& w = e.tokens[0].text;
        if (w == "on" || w == "yes" || w == "true") return true;
        if (w == "off" || w == "no" || w == "false") return false;
    }
    fail(key, "expected on/off (or yes/no, true/false), found " +
                  (e.isDict() ? std::string("a sub-dictionary") : describeTokens(e.tokens)));
}

template <> std::string Dictionary::get<std::string>(std::string_view key) const
{
    const Entry& e = entry(key);
    if (!e.isDict() && e.tokens.size() == 1 &&
        (e.tokens[0].kind == Token::Kind::Word || e.tokens[0].kind == Token::Kind::String))
        return e.tokens[0].text;
    fail(key, "expected a word, found " + (e.isDict() ? std::string("a sub-dictionary") : describeTokens(e.tokens)));
}

template <> std::vector<double> Dictionary::get<std::vector<double>>(std::string_view key) const
{
    const Entry& e = entry(key);
    if (e.isDict()) fail(key, "expected a list of numbers ( ... ), found a sub-dictionary");
    std::vector<Value> t = e.tokens;
    std::size_t first = 0;
    long declared = -1;
    if (!t.empty() && t[0].kind == Token::Kind::Number && t[0].integer && t.size() > 1 && t[1].isPunct('(')) {
        if (!(t[0].number >= 0.0 && t[0].number < 1e15))
            fail(key, "list size " + t[0].text + " is out of range: expected a count >= 0");
        declared = static_cast<long>(t[0].number);
        first = 1;
    }
    if (t.size() < first + 2 || !t[first].isPunct('(') || !t.back().isPunct(')'))
        fail(key, "expected a list of numbers ( ... ), found " + describeTokens(e.tokens));
    std::vector<double> out;
    for (std::size_t i = first + 1; i + 1 < t.size(); ++i) {
        if (t[i].kind != Token::Kind::Number)
            fail(key, "expected a list of numbers, found " + t[i].describe() + " in it");
        out.push_back(t[i].number);
    }
    if (declared >= 0 && static_cast<long>(out.size()) != declared)
        fail(key, "list declares " + std::to_string(declared) + " values but holds " + std::to_string(out.size()));
    return out;
}

template <> Eigen::Vector3d Dictionary::get<Eigen::Vector3d>(std::string_view key) const
{
    const Entry& e = entry(key);
    const std::vector<Value> t = e.isDict() ? std::vector<Value>{} : stripDimensions(e.tokens);
    if (t.size() != 5 || !t[0].isPunct('(') || !t[4].isPunct(')') || t[1].kind != Token::Kind::Number ||
        t[2].kind != Token::Kind::Number || t[3].kind != Token::Kind::Number)
        fail(key, "expected a vector (x y z), found " + (e.isDict() ? std::string("a sub-dictionary") : describeTokens(e.tokens)));
    Eigen::Vector3d v(t[1].number, t[2].number, t[3].number);
    if (!v.allFinite()) fail(key, "expected finite components");
    return v;
}

double Dictionary::getPositive(std::string_view key) const
{
    const double x = get<double>(key);
    if (!(x > 0.0)) fail(key, "value " + formatNumber(x) + " must be positive (> 0)");
    return x;
}

double Dictionary::getNonNegative(std::string_view key) const
{
    const double x = get<double>(key);
    if (!(x >= 0.0)) fail(key, "value " + formatNumber(x) + " must not be negative (>= 0)");
    return x;
}

double Dictionary::getInRange(std::string_view key, double lo, double hi, std::string_view units) const
{
    const double x = get<double>(key);
    if (!(x >= lo && x <= hi)) {
        std::string u = units.empty() ? "" : " " + std::string(units);
        fail(key, "value " + formatNumber(x) + u + " is out of range: expected " + formatNumber(lo) +
                      " to " + formatNumber(hi) + u);
    }
    return x;
}

std::string Dictionary::getChoice(std::string_view key, std::initializer_list<std::string_view> choices) const
{
    const std::string w = get<std::string>(key);
    for (std::string_view c : choices)
        if (w == c) return w;
    std::string list;
    for (std::string_view c : choices) list += (list.empty() ? "" : ", ") + std::string(c);
    fail(key, "unknown value '" + w + "': expected one of " + list);
}

void Dictionary::requireOnly(std::initializer_list<std::string_view> allowed) const
{
    for (const Entry& e : entries_) {
        if (e.keyword == "FoamFile") continue;
        if (std::find(allowed.begin(), allowed.end(), e.keyword) != allowed.end()) continue;
        std::string list;
        for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        throw InputError(locate(file_, e.line, "unknown entry '" + entryName(e.keyword) +
                                                   "' (misspelled?): expected one of " + list));
    }
}

void Dictionary::set(std::string_view key, std::vector<Value> tokens)
{
    Entry* e = findMutable(key);
    if (!e) {
        entries_.emplace_back();
        e = &entries_.back();
        e->keyword = std::string(key);
    }
    e->dict.reset();
    e->tokens = std::move(tokens);
}

Dictionary& Dictionary::setDict(std::string_view key)
{
    Entry* e = findMutable(key);
    if (!e) {
        entries_.emplace_back();
        e = &entries_.back();
        e->keyword = std::string(key);
    }
    e->tokens.clear();
    e->dict = std::make_unique<Dictionary>();
    e->dict->file_ = file_;
    e->dict->scope_ = entryName(key);
    return *e->dict;
}

// ---------------------------------------------------------------------------------------
// Writing

std::string formatNumber(double x)
{
    char buf[64];
    const auto [ptr, ec] = std::to_chars(buf, buf + sizeof buf, x);
    if (ec != std::errc()) return "nan";
    return std::string(buf, ptr);
}

DictWriter::DictWriter(std::string_view object, std::string_view location)
{
    text_ = "/*--------------------------------*- C++ -*----------------------------------*\\\n"
            "  fiber-nozzle                                         (OpenFOAM format)\n"
            "\\*---------------------------------------------------------------------------*/\n"
            "FoamFile\n{\n    version     2.0;\n    format      ascii;\n    class       dictionary;\n";
    if (!location.empty()) text_ += "    location    \"" + std::string(location) + "\";\n";
    text_ += "    object      " + std::string(object) + ";\n}\n\n";
}

void DictWriter::indent() { text_.append(static_cast<std::size_t>(depth_) * 4, ' '); }

DictWriter& DictWriter::entry(std::string_view key, std::string_view rawValue)
{
    indent();
    std::string k(key);
    text_ += k;
    text_.append(k.size() < 15 ? 16 - k.size() : 1, ' ');
    text_ += std::string(rawValue) + ";\n";
    return *this;
}

DictWriter& DictWriter::entry(std::string_view key, double value) { return entry(key, formatNumber(value)); }

DictWriter& DictWriter::entry(std::string_view key, const Eigen::Vector3d& v)
{
    return entry(key, "(" + formatNumber(v.x()) + " " + formatNumber(v.y()) + " " + formatNumber(v.z()) + ")");
}

DictWriter& DictWriter::comment(std::string_view text)
{
    indent();
    text_ += "// " + std::string(text) + "\n";
    return *this;
}

DictWriter& DictWriter::beginDict(std::string_view key)
{
    indent();
    text_ += std::string(key) + "\n";
    indent();
    text_ += "{\n";
    ++depth_;
    return *this;
}

DictWriter& DictWriter::endDict()
{
    --depth_;
    indent();
    text_ += "}\n";
    return *this;
}

DictWriter& DictWriter::blank()
{
    text_ += "\n";
    return *this;
}

} // namespace fnz::foam
