#include "lumenTIFFCheck.h"

#include "lumenError.h"

#include <cstdint>
#include <fstream>
#include <set>
#include <string>

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{
namespace detail
{
namespace
{

constexpr unsigned TypeASCII = 2;
/// DateTime, "YYYY:MM:DD HH:MM:SS" and its NUL: libtiff's field has a fixed count of 20, and
/// ITK copies that many bytes from the value libtiff read, however short.
constexpr unsigned TagDateTime = 306;
constexpr std::uint64_t DateTimeBytes = 20;
/// DotRange: libtiff hands its two values back through two pointers, and ITK passes one, so
/// libtiff writes the second through whatever follows on the stack.
constexpr unsigned TagDotRange = 336;
/// The walk stops (and leaves the rest to libtiff) after this many directory entries.
constexpr std::uint64_t MaxEntries = 1u << 24;

/// Reads the file's integers in its byte order ("II" little endian, "MM" big endian).
class TIFFFile
{
public:
  explicit TIFFFile(const fs::path& path)
    : Stream(path, std::ios::binary)
  {
    if (!this->Stream)
    {
      throw Error("cannot open " + Quoted(path));
    }
    this->Stream.seekg(0, std::ios::end);
    this->Size = static_cast<std::uint64_t>(this->Stream.tellg());
  }

  /// The `bytes`-byte integer at `at`; false when the file ends first.
  bool Get(std::uint64_t at, int bytes, std::uint64_t& value)
  {
    unsigned char b[8] = {};
    if (at > this->Size || this->Size - at < static_cast<std::uint64_t>(bytes))
    {
      return false;
    }
    this->Stream.seekg(static_cast<std::streamoff>(at));
    this->Stream.read(reinterpret_cast<char*>(b), bytes);
    value = 0;
    for (int k = 0; k < bytes; ++k)
    {
      const int shift = 8 * (this->BigEndian ? bytes - 1 - k : k);
      value |= static_cast<std::uint64_t>(b[k]) << shift;
    }
    return static_cast<bool>(this->Stream);
  }

  std::ifstream Stream;
  std::uint64_t Size = 0;
  bool BigEndian = false;
};

[[noreturn]] void Refuse(const fs::path& path, const std::string& why)
{
  throw Error("cannot read " + Quoted(path) + ": not a valid TIFF file (" + why + ")");
}

} // namespace

void CheckTIFF(const fs::path& path)
{
  TIFFFile file(path);
  std::uint64_t order = 0;
  std::uint64_t version = 0;
  if (!file.Get(0, 2, order) || (order != 0x4949 && order != 0x4D4D))
  {
    return;
  }
  file.BigEndian = order == 0x4D4D;
  if (!file.Get(2, 2, version) || (version != 42 && version != 43))
  {
    return;
  }
  const bool big = version == 43; // BigTIFF: 8-byte counts and offsets, 20-byte entries
  const int word = big ? 8 : 4;
  const int entrySize = big ? 20 : 12;
  std::uint64_t directory = 0;
  if (!file.Get(big ? 8 : 4, word, directory))
  {
    return;
  }
  std::set<std::uint64_t> seen;
  std::uint64_t walked = 0; // entries read, bounded: directories may overlap
  for (int d = 0; directory != 0 && walked < MaxEntries; ++d)
  {
    if (!seen.insert(directory).second)
    {
      Refuse(path,
        "its image directories form a loop: directory " + std::to_string(d) +
          " is the one at byte " + std::to_string(directory) +
          " again, which ITK's TIFF reader would count forever");
    }
    std::uint64_t entries = 0;
    if (!file.Get(directory, big ? 8 : 2, entries))
    {
      return;
    }
    const std::uint64_t first = directory + (big ? 8 : 2);
    for (std::uint64_t e = 0; e < entries; ++e, ++walked)
    {
      const std::uint64_t at = first + e * static_cast<std::uint64_t>(entrySize);
      std::uint64_t tag = 0;
      std::uint64_t type = 0;
      std::uint64_t count = 0;
      std::uint64_t value = 0;
      if (!file.Get(at, 2, tag) || !file.Get(at + 2, 2, type) || !file.Get(at + 4, word, count) ||
        !file.Get(at + 4 + word, 1, value))
      {
        return; // libtiff refuses a directory the file cuts short
      }
      const std::string where = " in image directory " + std::to_string(d);
      if (type == TypeASCII && count == 1 && value != 0)
      {
        Refuse(path,
          "tag " + std::to_string(tag) + where +
            " holds a one-byte ASCII value that is not the NUL every TIFF ASCII value ends with");
      }
      if (tag == TagDotRange)
      {
        Refuse(path,
          "it holds a DotRange (tag 336)" + where +
            ", which ITK's TIFF reader cannot read without writing outside its memory");
      }
      if (tag == TagDateTime && count < DateTimeBytes)
      {
        Refuse(path,
          "its DateTime (tag 306)" + where + " has a count of " + std::to_string(count) +
            "; TIFF gives it " + std::to_string(DateTimeBytes) +
            " bytes, which ITK's TIFF reader copies whatever the file holds");
      }
    }
    const std::uint64_t next = first + entries * static_cast<std::uint64_t>(entrySize);
    if (!file.Get(next, word, directory))
    {
      return;
    }
  }
}

} // namespace detail
} // namespace io
} // namespace lumen
