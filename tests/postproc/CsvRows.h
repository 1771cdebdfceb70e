// The rows of a CSV table with a header line, as column name -> text, for the postproc tests that read
// fiberPost's tables.
#pragma once

#include "TestSupport.h"

#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace fnz::test {

inline std::vector<std::map<std::string, std::string>> readCsv(const std::filesystem::path& file)
{
    std::istringstream in(readText(file));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    {
        std::istringstream h(line);
        for (std::string c; std::getline(h, c, ',');) header.push_back(c);
    }
    std::vector<std::map<std::string, std::string>> rows;
    while (std::getline(in, line)) {
        std::istringstream l(line);
        std::map<std::string, std::string> row;
        std::size_t k = 0;
        for (std::string c; std::getline(l, c, ',');) row[header.at(k++)] = c;
        rows.push_back(row);
    }
    return rows;
}

inline double num(const std::map<std::string, std::string>& row, const std::string& key) { return std::stod(row.at(key)); }

} // namespace fnz::test
