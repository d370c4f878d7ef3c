#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>

#include "core/error.hpp"

namespace talus {

namespace {

std::string errno_text(int e) { return std::strerror(e); }

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw Error("cannot write '" + path + "': " + reason);
}

// Flushes the file's data to the disk, so that the rename cannot become durable before
// the contents (otherwise a crash could leave an empty file under the final name).
void sync_file(const std::string& tmp, const std::string& path) {
  const int fd = ::open(tmp.c_str(), O_RDONLY);
  if (fd < 0) fail(path, "cannot reopen temporary file '" + tmp + "': " + errno_text(errno));
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    fail(path, "cannot flush temporary file '" + tmp + "': " + errno_text(e));
  }
  ::close(fd);
}

}  // namespace

std::string atomic_temp_path(const std::string& path) {
  return path + ".tmp." + std::to_string(static_cast<long long>(::getpid()));
}

void write_atomically(const std::string& path,
                      const std::function<void(const std::string& tmp)>& write) {
  if (path.empty()) throw Error("cannot write a file with an empty path");
  const std::string tmp = atomic_temp_path(path);
  try {
    write(tmp);
    sync_file(tmp, path);
    if (std::rename(tmp.c_str(), path.c_str()) != 0)
      fail(path, "cannot rename '" + tmp + "' onto it: " + errno_text(errno));
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    const std::string what = e.what();
    // Errors from this file already name the path; others get it added.
    if (what.rfind("cannot write '" + path + "'", 0) == 0) throw;
    fail(path, what);
  } catch (...) {
    std::remove(tmp.c_str());
    fail(path, "unknown error");
  }
}

void write_text_atomically(const std::string& path, std::string_view text) {
  write_atomically(path, [&](const std::string& tmp) {
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) fail(path, "cannot create temporary file '" + tmp + "': " + errno_text(errno));
    const char* p = text.data();
    std::size_t left = text.size();
    while (left > 0) {
      const ssize_t n = ::write(fd, p, left);
      if (n < 0) {
        if (errno == EINTR) continue;
        const int e = errno;
        ::close(fd);
        fail(path, "cannot write temporary file '" + tmp + "': " + errno_text(e));
      }
      p += n;
      left -= std::size_t(n);
    }
    if (::close(fd) != 0)
      fail(path, "cannot close temporary file '" + tmp + "': " + errno_text(errno));
  });
}

}  // namespace talus
