#include "lumenDicomInflate.h"

#include "lumenError.h"
#include "lumenMemory.h"

#include <zlib.h>

#include <fstream>
#include <limits>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace lumen
{
namespace io
{
namespace detail
{
namespace
{

/// Where no memory figure is known: 4 GiB, more than one element's value can hold.
constexpr std::uint64_t FallbackLimit = std::uint64_t(1) << 32;

[[noreturn]] void Refuse(const fs::path& path, const std::string& why)
{
  throw Error("cannot read " + Quoted(path) + ": not a valid DICOM file (" + why + ")");
}

/// Skips a gzip header at the stream's position as GDCM's zip_istream::check_header does (magic
/// bytes 1F 8B, method, flags, 6 bytes, then the extra field, name, comment and header CRC its
/// flags announce); leaves the position alone when there is none. GDCM ignores a method other
/// than deflate or a reserved flag and inflates from after the flags; the walk refuses both, as
/// it refuses a file that ends inside the header.
void SkipGzipHeader(std::ifstream& in, const fs::path& path, std::uint64_t at)
{
  char magic[2] = {};
  if (!in.read(magic, 2) || magic[0] != '\x1F' || magic[1] != '\x8B')
  {
    in.clear();
    in.seekg(static_cast<std::streamoff>(at));
    return;
  }
  const int method = in.get();
  const int flags = in.get();
  if (in && (method != Z_DEFLATED || (flags & 0xE0) != 0))
  {
    Refuse(path,
      "its deflated data set at byte " + std::to_string(at) +
        " starts with a gzip header of method " + std::to_string(method) + " and flags " +
        std::to_string(flags) + ", which GDCM does not inflate");
  }
  in.ignore(6); // modification time, extra flags, operating system
  if (in && (flags & 0x04) != 0)
  {
    const int low = in.get();
    const int high = in.get();
    in.ignore((low & 0xFF) | ((high & 0xFF) << 8));
  }
  for (const int text : { 0x08, 0x10 }) // a file name, a comment: each ends with a NUL
  {
    if (in && (flags & text) != 0)
    {
      in.ignore(std::numeric_limits<std::streamsize>::max(), '\0');
    }
  }
  if (in && (flags & 0x02) != 0)
  {
    in.ignore(2);
  }
  if (!in || in.eof())
  {
    Refuse(path, "the file ends inside the gzip header of its deflated data set");
  }
}

/// Ends the inflate stream however the inflation ends.
struct InflateGuard
{
  z_stream& Stream;
  ~InflateGuard() { inflateEnd(&this->Stream); }
};

} // namespace

std::string InflateDicomDataSet(const fs::path& path, std::uint64_t at, std::uint64_t limit)
{
  const std::uint64_t available = limit > 0 ? limit : AvailableMemoryBytes();
  const std::uint64_t bound = available > 0 ? available : FallbackLimit;
  std::ifstream in(path, std::ios::binary);
  in.seekg(static_cast<std::streamoff>(at));
  if (!in)
  {
    throw Error("cannot open " + Quoted(path));
  }
  SkipGzipHeader(in, path, at);

  z_stream stream{};
  if (inflateInit2(&stream, -MAX_WBITS) != Z_OK) // raw deflate, as GDCM reads it
  {
    throw Error("cannot read " + Quoted(path) + ": zlib cannot inflate its deflated data set");
  }
  InflateGuard guard{ stream };
  std::vector<unsigned char> input(64 * 1024);
  std::vector<unsigned char> output(256 * 1024);
  std::string inflated;
  int status = Z_OK;
  bool fileEnded = false;
  while (status != Z_STREAM_END)
  {
    if (stream.avail_in == 0 && !fileEnded)
    {
      in.read(reinterpret_cast<char*>(input.data()), static_cast<std::streamsize>(input.size()));
      stream.next_in = input.data();
      stream.avail_in = static_cast<uInt>(in.gcount());
      fileEnded = stream.avail_in == 0;
    }
    stream.next_out = output.data();
    stream.avail_out = static_cast<uInt>(output.size());
    status = inflate(&stream, Z_NO_FLUSH);
    if (status == Z_BUF_ERROR && fileEnded)
    {
      break; // no input left and no output to give: the file ends before the stream does
    }
    if (status == Z_DATA_ERROR || status == Z_NEED_DICT || status == Z_STREAM_ERROR)
    {
      Refuse(path,
        "its deflated data set at byte " + std::to_string(at) +
          " is not a valid deflate stream: " + (stream.msg ? stream.msg : "corrupt data") +
          " after " + std::to_string(stream.total_in) + " bytes");
    }
    if (status == Z_MEM_ERROR)
    {
      throw Error(
        "cannot read " + Quoted(path) + ": out of memory inflating its deflated data set");
    }
    const std::size_t produced = output.size() - stream.avail_out;
    if (produced > bound - inflated.size())
    {
      std::ostringstream why;
      why << "its deflated data set at byte " << at << " inflates to more than ";
      if (limit > 0)
      {
        why << bound << " bytes, the memory limit of the read";
      }
      else
      {
        why << "the " << static_cast<double>(bound) / 1e9 << " GB of memory available";
      }
      why << " (GDCM holds all of it)";
      Refuse(path, why.str());
    }
    inflated.append(reinterpret_cast<const char*>(output.data()), produced);
  }
  if (status != Z_STREAM_END)
  {
    Refuse(path,
      "its deflated data set at byte " + std::to_string(at) + " ends after " +
        std::to_string(stream.total_in) + " bytes, before its deflate stream does");
  }
  return inflated;
}

} // namespace detail
} // namespace io
} // namespace lumen
