#include "harness/record/sweep.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

namespace oct {

namespace {

std::runtime_error sysError(const std::string& path, const char* what) {
    return std::runtime_error(path + ": " + what + ": " + std::strerror(errno));
}

}  // namespace

ResultLog::ResultLog(const std::string& path) : mPath(path) {
    int fd = ::open(path.c_str(), O_RDWR | O_CREAT, 0644);
    if (fd < 0) throw sysError(path, "cannot open result log");
    std::string text;
    char buf[1 << 16];
    for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) != 0;) {
        if (n < 0) {
            ::close(fd);
            throw sysError(path, "read failed");
        }
        text.append(buf, std::size_t(n));
    }
    // A writer killed mid-line leaves a tail without '\n': drop it so the
    // next row starts on a line of its own.
    std::size_t complete = text.rfind('\n');
    complete = complete == std::string::npos ? 0 : complete + 1;
    if (complete != text.size() && ::ftruncate(fd, off_t(complete)) != 0) {
        ::close(fd);
        throw sysError(path, "cannot cut a torn last line");
    }
    ::close(fd);
    std::istringstream in(text.substr(0, complete));
    std::string line;
    int lineNo = 0;
    while (std::getline(in, line)) {
        ++lineNo;
        if (line.empty()) continue;
        nlohmann::json row = nlohmann::json::parse(line, nullptr, false);
        if (row.is_discarded() || !row.contains("key") || !row["key"].is_string())
            throw std::runtime_error(path + ":" + std::to_string(lineNo) + ": not a result row");
        mKeys.insert(row["key"].get<std::string>());
    }
}

void ResultLog::append(const nlohmann::json& row) {
    std::string line = row.dump() + "\n";
    int fd = ::open(mPath.c_str(), O_WRONLY | O_APPEND);
    if (fd < 0) throw sysError(mPath, "cannot open result log");
    const char* p = line.data();
    std::size_t left = line.size();
    while (left > 0) {
        ssize_t n = ::write(fd, p, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            ::close(fd);
            throw sysError(mPath, "write failed");
        }
        p += n;
        left -= std::size_t(n);
    }
    if (::fsync(fd) != 0) {
        ::close(fd);
        throw sysError(mPath, "fsync failed");
    }
    ::close(fd);
    mKeys.insert(row["key"].get<std::string>());
}

}  // namespace oct
