#include "lumen3DSCheck.h"

#include "lumenError.h"
#include "lumenJson.h"

#include <algorithm>
#include <cstdint>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <utility>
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

/// vtk3DSImporter copies names into 80-byte buffers (and one more character when it prefixes
/// a name that starts with a digit).
constexpr size_t MaximumNameLength = 64;
constexpr int MaximumDepth = 16;

class ChunkWalker
{
public:
  ChunkWalker(const fs::path& path, std::vector<unsigned char> bytes)
    : Path(path)
    , Bytes(std::move(bytes))
  {
  }

  void Run()
  {
    if (this->Bytes.size() < 6 || this->U16(0) != 0x4D4D)
    {
      this->Fail("it does not start with a 3DS main chunk (0x4D4D)");
    }
    this->WalkList(0, this->Bytes.size(), 0);
    // The importer looks a group's material up by name and dereferences what it finds.
    for (const auto& group : this->Groups)
    {
      if (std::find(this->Materials.begin(), this->Materials.end(), group.first) ==
        this->Materials.end())
      {
        this->Fail("the material group at byte " + std::to_string(group.second) +
          " names material '" + Excerpt(group.first, MaximumNameLength) +
          "', which the file does not define");
      }
    }
  }

private:
  [[noreturn]] void Fail(const std::string& why) const
  {
    throw Error("cannot read '" + this->Path.string() + "': not a valid 3DS file (" + why + ")");
  }

  static std::string Hex(unsigned tag)
  {
    std::ostringstream s;
    s << "0x" << std::hex << std::uppercase << tag;
    return s.str();
  }

  unsigned U16(size_t at) const
  {
    return static_cast<unsigned>(this->Bytes[at]) |
      (static_cast<unsigned>(this->Bytes[at + 1]) << 8);
  }

  std::uint64_t U32(size_t at) const
  {
    return static_cast<std::uint64_t>(this->U16(at)) |
      (static_cast<std::uint64_t>(this->U16(at + 2)) << 16);
  }

  /// The chunks in [begin, end); a tail shorter than a chunk header is ignored (the importer
  /// reads one header past every list and stops there).
  void WalkList(size_t begin, size_t end, int depth)
  {
    if (depth > MaximumDepth)
    {
      this->Fail("chunks nested deeper than " + std::to_string(MaximumDepth) + " levels");
    }
    for (size_t at = begin; at + 6 <= end;)
    {
      const unsigned tag = this->U16(at);
      const std::uint64_t length = this->U32(at + 2);
      if (length < 6 || at + length > end)
      {
        this->Fail("chunk " + Hex(tag) + " at byte " + std::to_string(at) + " claims " +
          std::to_string(length) + " bytes, which do not fit between its header and byte " +
          std::to_string(end) + (end == this->Bytes.size() ? ", the end of the file" : "") +
          ": a bogus chunk length");
      }
      this->WalkChunk(tag, at, at + 6, at + static_cast<size_t>(length), depth);
      at += static_cast<size_t>(length);
    }
    if (depth > 0) // the importer reads only the file's first chunk
    {
      this->CheckTail(begin, end);
    }
  }

  /// The importer reads a chunk header at the end of every list, and goes on while the chunk
  /// it announces ends inside the list. A list that ends in 1 to 5 stray bytes can so hand it a
  /// chunk whose header lies partly outside the list (its count and values then come from the
  /// next chunk's bytes, or from nothing past the end of the file).
  void CheckTail(size_t begin, size_t end) const
  {
    size_t at = begin;
    while (at + 6 <= end)
    {
      at += static_cast<size_t>(this->U32(at + 2)); // lengths checked by the caller
    }
    if (at >= end)
    {
      return;
    }
    // As the importer reads it: a length cut by the end of the file reads as 0, and 0 as 1.
    const std::uint64_t length = at + 6 <= this->Bytes.size() ? this->U32(at + 2) : 0;
    if (at + std::max<std::uint64_t>(length, 1) <= end)
    {
      this->Fail("the " + std::to_string(end - at) + " bytes at byte " + std::to_string(at) +
        " before the end of their chunk at byte " + std::to_string(end) +
        " are read as a chunk whose header runs past it");
    }
  }

  /// A zero-terminated name at `at`; returns the position after it.
  size_t Name(unsigned tag, size_t at, size_t end) const
  {
    const size_t limit = std::min(end, at + MaximumNameLength + 1);
    for (size_t i = at; i < limit; ++i)
    {
      if (this->Bytes[i] == 0)
      {
        return i + 1;
      }
    }
    this->Fail("the name in chunk " + Hex(tag) + " at byte " + std::to_string(at - 6) +
      " has no terminating zero within " + std::to_string(MaximumNameLength) + " characters");
  }

  /// The name that Name() found between `begin` and `after` (its zero excluded).
  std::string Text(size_t begin, size_t after) const
  {
    return std::string(this->Bytes.begin() + static_cast<std::ptrdiff_t>(begin),
      this->Bytes.begin() + static_cast<std::ptrdiff_t>(after - 1));
  }

  /// A count at `body` followed by `count` records of `record` bytes; returns the count.
  unsigned Records(unsigned tag, size_t body, size_t end, size_t record, const char* what) const
  {
    if (body + 2 > end)
    {
      this->Fail("chunk " + Hex(tag) + " at byte " + std::to_string(body - 6) + " has no count");
    }
    const unsigned count = this->U16(body);
    if (body + 2 + count * record > end)
    {
      this->Fail("chunk " + Hex(tag) + " at byte " + std::to_string(body - 6) + " announces " +
        std::to_string(count) + " " + what + " but holds " +
        std::to_string((end - body - 2) / record));
    }
    return count;
  }

  void WalkChunk(unsigned tag, size_t start, size_t body, size_t end, int depth)
  {
    switch (tag)
    {
      case 0x4D4D: // main
      case 0x3D3D: // editor
      case 0xAFFF: // material
      case 0xA200: // texture map (a percentage chunk, then the map's chunks)
      case 0xA220:
      case 0xA230:
      case 0x1200: // background colour
      case 0x2100: // ambient colour
        this->WalkList(body, end, depth + 1);
        break;
      case 0x2200: // fog: four floats, then its colour chunk
        this->WalkList(std::min(end, body + 16), end, depth + 1);
        break;
      case 0xA000: // material name
        this->Materials.push_back(this->Text(body, this->Name(tag, body, end)));
        break;
      case 0xA300: // map file name
        this->Name(tag, body, end);
        break;
      case 0x4000: // named object
        this->WalkList(this->Name(tag, body, end), end, depth + 1);
        break;
      case 0x4100:
        this->TriangleMesh(body, end);
        break;
      case 0x4600: // light: a point, then chunks
        this->WalkList(std::min(end, body + 12), end, depth + 1);
        break;
      case 0x4700: // camera: position, target, bank, lens
        if (end - body < 32)
        {
          this->Fail("camera chunk at byte " + std::to_string(start) + " is too short");
        }
        break;
      default:
        break;
    }
  }

  /// A triangle mesh: one vertex and one face list, every face index below the vertex count,
  /// and every face of a material group below the face count.
  void TriangleMesh(size_t begin, size_t end)
  {
    unsigned vertices = 0;
    unsigned vertexLists = 0;
    unsigned faceLists = 0;
    std::vector<unsigned> indices;
    for (size_t at = begin; at + 6 <= end;)
    {
      const unsigned tag = this->U16(at);
      const std::uint64_t length = this->U32(at + 2);
      if (length < 6 || at + length > end)
      {
        this->Fail("chunk " + Hex(tag) + " at byte " + std::to_string(at) + " has length " +
          std::to_string(length) + ", past the end of its mesh at byte " + std::to_string(end));
      }
      const size_t body = at + 6;
      const size_t chunkEnd = at + static_cast<size_t>(length);
      if (tag == 0x4110 || tag == 0x4120)
      {
        // The importer replaces the list of an earlier chunk of the same kind without freeing it.
        unsigned& seen = tag == 0x4110 ? vertexLists : faceLists;
        if (++seen > 1)
        {
          this->Fail("the mesh ending at byte " + std::to_string(end) + " has a second " +
            (tag == 0x4110 ? "vertex" : "face") + " list (chunk " + Hex(tag) + " at byte " +
            std::to_string(at) + ")");
        }
      }
      if (tag == 0x4110)
      {
        vertices = this->Records(tag, body, chunkEnd, 12, "vertices");
      }
      else if (tag == 0x4120)
      {
        const unsigned faces = this->Records(tag, body, chunkEnd, 8, "faces");
        for (unsigned f = 0; f < faces; ++f)
        {
          for (size_t c = 0; c < 3; ++c)
          {
            indices.push_back(this->U16(body + 2 + 8 * f + 2 * c));
          }
        }
        this->FaceSubchunks(body + 2 + 8 * static_cast<size_t>(faces), chunkEnd, faces);
      }
      at = chunkEnd;
    }
    this->CheckTail(begin, end);
    for (size_t i = 0; i < indices.size(); ++i)
    {
      if (indices[i] >= vertices)
      {
        this->Fail("face " + std::to_string(i / 3) + " of a mesh uses vertex " +
          std::to_string(indices[i]) + " but the mesh has " + std::to_string(vertices) +
          " vertices");
      }
    }
  }

  void FaceSubchunks(size_t begin, size_t end, unsigned faces)
  {
    for (size_t at = begin; at + 6 <= end;)
    {
      const unsigned tag = this->U16(at);
      const std::uint64_t length = this->U32(at + 2);
      if (length < 6 || at + length > end)
      {
        this->Fail("chunk " + Hex(tag) + " at byte " + std::to_string(at) + " has length " +
          std::to_string(length) + ", past the end of its face list at byte " +
          std::to_string(end));
      }
      const size_t chunkEnd = at + static_cast<size_t>(length);
      if (tag == 0x4130) // material group: a name, then the faces it covers
      {
        const size_t list = this->Name(tag, at + 6, chunkEnd);
        this->Groups.emplace_back(this->Text(at + 6, list), at);
        const unsigned count = this->Records(tag, list, chunkEnd, 2, "faces");
        for (unsigned i = 0; i < count; ++i)
        {
          if (this->U16(list + 2 + 2 * i) >= faces)
          {
            this->Fail("material group at byte " + std::to_string(at) + " names face " +
              std::to_string(this->U16(list + 2 + 2 * i)) + " of a mesh with " +
              std::to_string(faces) + " faces");
          }
        }
      }
      at = chunkEnd;
    }
    this->CheckTail(begin, end);
  }

  fs::path Path;
  std::vector<unsigned char> Bytes;
  std::vector<std::string> Materials;
  std::vector<std::pair<std::string, size_t>> Groups; // material name, chunk offset
};

} // namespace

void Check3DS(const fs::path& path)
{
  std::ifstream stream(path, std::ios::binary);
  if (!stream)
  {
    throw Error("cannot open '" + path.string() + "'");
  }
  std::vector<unsigned char> bytes(
    (std::istreambuf_iterator<char>(stream)), std::istreambuf_iterator<char>());
  ChunkWalker(path, std::move(bytes)).Run();
}

} // namespace detail
} // namespace io
} // namespace lumen
