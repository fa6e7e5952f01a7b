#include "sensors/byte_io.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "common/error.h"

namespace laflector::sensors::detail {

MappedFile::MappedFile(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw InputError(path + ": cannot open (" + std::strerror(errno) + ")");
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw InputError(path + ": not a regular file");
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    void* m = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    if (m != MAP_FAILED) {
      map_ = m;
      data_ = static_cast<const uint8_t*>(m);
    } else {
      buffer_.resize(size_);
      std::size_t got = 0;
      while (got < size_) {
        const ssize_t n = ::read(fd, buffer_.data() + got, size_ - got);
        if (n <= 0) break;
        got += static_cast<std::size_t>(n);
      }
      buffer_.resize(got);
      size_ = got;
      data_ = buffer_.data();
    }
  }
  ::close(fd);
}

void MappedFile::forget(std::size_t begin, std::size_t end) const {
  if (!map_) return;
  end = std::min(end, size_);
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  begin = (begin + page - 1) / page * page;  // whole pages inside [begin, end) only
  end = end / page * page;
  if (end > begin) ::madvise(static_cast<uint8_t*>(map_) + begin, end - begin, MADV_DONTNEED);
}

MappedFile::~MappedFile() {
  if (map_) ::munmap(map_, size_);
}

}  // namespace laflector::sensors::detail
