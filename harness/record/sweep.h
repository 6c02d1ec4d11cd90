// Long measurement sweeps that survive being killed: every finished row is
// appended to a JSON-lines log in one write and fsync'd, so SIGINT or
// SIGKILL loses at most the row in progress; a rerun of the same command
// skips the rows already in the log and carries on.
#pragma once

#include <nlohmann/json.hpp>

#include <set>
#include <string>
#include <vector>

namespace oct {

class ResultLog {
public:
    // Opens (creating) the log. A torn last line from a killed writer is cut
    // off; every complete row's "key" is remembered.
    explicit ResultLog(const std::string& path);

    bool has(const std::string& key) const { return mKeys.count(key) != 0; }
    std::size_t size() const { return mKeys.size(); }
    // Appends one row (must hold a string "key") as one line, then fsync.
    void append(const nlohmann::json& row);

private:
    std::string mPath;
    std::set<std::string> mKeys;
};

}  // namespace oct
